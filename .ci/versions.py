"""Print the versions of the main dependencies in this environment (for the CI log)."""

from importlib.metadata import PackageNotFoundError, version

NAMES = ("numpy", "scipy", "numba", "pint", "pandas", "pyarrow", "xarray", "matplotlib",
         "dask", "distributed", "sympy", "panel", "bokeh", "pytest", "hypothesis")


def installed(name: str) -> str:
    try:
        return version(name)
    except PackageNotFoundError:
        return "not installed"


print("versions: " + ", ".join(f"{name} {installed(name)}" for name in NAMES))
