"""The tutorials (``docs/tutorials/*.md``) run from top to bottom.

Each tutorial is a Jupyter notebook stored as jupytext Markdown, so that it diffs as text.
The test converts it with jupytext and executes it with nbclient on the ``python3`` kernel
(the kernelspec that ipykernel installs into the environment's ``share/jupyter``; jupyter
starts it with the interpreter running the tests), in a temporary working folder. A cell
that raises, an ``assert`` of the tutorial's text included, fails the test.

Each tutorial runs once (:func:`executed`); a second test reads the numbers its cells
print and recomputes each one through the API in this process (:data:`CHECKS`, one
function per tutorial, required for every tutorial), so that a conversion slip -- radians
converted to degrees twice, feet printed as metres -- fails even where the tutorial's own
``assert`` lines would pass. Lengths and angles are recomputed from the SI attributes and
columns with explicit factors, not with the conversion the tutorial used.
"""

from __future__ import annotations

import math
import os
import re
import time
from decimal import Decimal
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
#: The notebooks (``index.md`` is the section's page that lists them).
TUTORIALS = sorted(p for p in (ROOT / "docs" / "tutorials").glob("*.md") if p.name != "index.md")

#: Seconds one cell may take before the run is stopped.
CELL_TIMEOUT = 300


def notebook_tools():
    """Skip unless the notebook tools are installed (the docs extra, part of dev)."""
    for module in ("jupytext", "nbclient", "nbformat", "ipykernel"):
        pytest.importorskip(module, reason='the notebook tools: pip install -e ".[docs]"')


def header(path: Path) -> dict:
    """The jupytext metadata of a tutorial (its YAML header)."""
    import jupytext

    return jupytext.read(path).metadata


def test_there_are_at_least_three_tutorials():
    assert len(TUTORIALS) >= 3, TUTORIALS


@pytest.mark.parametrize("path", TUTORIALS, ids=lambda p: p.stem)
def test_each_tutorial_is_a_jupytext_markdown_notebook_on_python3(path):
    notebook_tools()
    meta = header(path)
    assert meta["jupytext"]["text_representation"]["format_name"] in ("markdown", "myst")
    assert meta["kernelspec"]["name"] == "python3"
    assert meta["kernelspec"]["language"] == "python"


_RUNS: dict[Path, tuple] = {}


def executed(path: Path, tmp_path_factory) -> tuple:
    """``(notebook, seconds)`` of the tutorial run once, in a temporary working folder."""
    if path in _RUNS:
        return _RUNS[path]
    notebook_tools()
    import jupytext
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel
    from nbclient import NotebookClient

    try:
        KernelSpecManager().get_kernel_spec("python3")
    except NoSuchKernel:
        pytest.fail("no python3 kernelspec: pip install ipykernel (it ships one into the "
                    "environment's share/jupyter/kernels)")
    notebook = jupytext.read(path)
    # the kernel imports the chutedyn under test, also from a source tree
    src = str(ROOT / "src")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        p for p in (src, os.environ.get("PYTHONPATH")) if p)}
    env.pop("MPLBACKEND", None)
    folder = tmp_path_factory.mktemp(path.stem)
    client = NotebookClient(notebook, timeout=CELL_TIMEOUT, kernel_name="python3",
                            resources={"metadata": {"path": str(folder)}})
    start = time.perf_counter()
    client.execute(env=env)
    _RUNS[path] = notebook, time.perf_counter() - start
    return _RUNS[path]


@pytest.mark.slow
@pytest.mark.parametrize("path", TUTORIALS, ids=lambda p: p.stem)
def test_tutorial_runs_without_error(path, tmp_path_factory):
    notebook, elapsed = executed(path, tmp_path_factory)
    images = sum("image/png" in out.get("data", {})
                 for cell in notebook.cells if cell.cell_type == "code"
                 for out in cell.outputs)
    assert images >= 2, f"{path.name} shows {images} figures"
    print(f"{path.name}: {elapsed:.1f} s, {images} figures")


# -- the printed numbers, recomputed -------------------------------------------------------

FT = 0.3048  # m


def printed(notebook) -> str:
    """Everything the tutorial's cells print on standard output."""
    return "".join(out.get("text", "") for cell in notebook.cells if cell.cell_type == "code"
                   for out in cell.outputs
                   if out.get("output_type") == "stream" and out.get("name") == "stdout")


def grab(text: str, pattern: str) -> list[tuple[str, ...]]:
    """The groups of every match of ``pattern`` in ``text``; at least one match."""
    found = [m.groups() for m in re.finditer(pattern, text)]
    assert found, f"the tutorial no longer prints {pattern!r}:\n{text}"
    return found


def agrees(shown: str, value: float) -> bool:
    """``shown`` (a printed number) is ``value`` rounded to the digits printed."""
    half = 0.5 * 10.0 ** Decimal(shown.lstrip("+")).as_tuple().exponent
    return abs(float(shown) - value) <= half * (1 + 1e-9) + 1e-12


def check(shown: str, value: float, what: str) -> None:
    assert agrees(shown, value), f"{what}: the tutorial prints {shown}, the API gives {value!r}"


def check_reproduce_the_paper(text: str, tmp_path) -> None:
    import chutedyn
    from chutedyn.app.reproduce.table3 import table3_frame
    from chutedyn.linear.response import closed_form_response

    table = table3_frame()
    (largest,), = grab(text, r"largest \|L_L - L_L paper\|: (\S+) ft")
    check(largest, float((table["L_L [ft]"] - table["L_L paper [ft]"]).abs().max()), "|dL_L|")
    rows = grab(text, r"case (\w): L_L = +(\S+) ft \((\S+)% of L\), period +(\S+) s, "
                      r"regime (\w+)")
    assert [r[0] for r in rows] == list("abcdef")
    for case, l_l, share, period, regime in rows:
        scenario = chutedyn.preset(case)
        la = chutedyn.analyze(scenario)
        check(l_l, float(la.L_L) / FT, f"case {case} L_L [ft]")
        check(share, 100 * float(la.L_L) / scenario.system.riser_length, f"case {case} L_L/L")
        check(period, float(la.period), f"case {case} period [s]")
        assert regime == la.regime
    (l_l, r_l), = grab(text, r"case a: L_L = (\S+) m, R_L = (\S+) m")
    la = chutedyn.analyze(chutedyn.preset("a"))
    check(l_l, float(la.L_L), "case a L_L [m]")
    check(r_l, float(la.R_L), "case a R_L [m]")
    response = closed_form_response(chutedyn.preset("b"), np.linspace(0.0, 60.0, 1201))
    accelerations = grab(text, r"(\w+) +max \|a·b3\| = (\S+) ft/s²")
    assert [a[0] for a in accelerations] == ["PL", "PC", "Bstar", "Q"]
    for point, shown in accelerations:
        check(shown, float(np.abs(response[f"a_{point}_b3"]).max()) / FT, f"a_{point}_b3")
    landing = dict(grab(text, r"'(\w)': (\S+?)[,}]"))
    runs = {}
    for case in "ab":
        scenario = chutedyn.preset(case)
        paper = chutedyn.ModelOptions(aero="linear")  # the tutorial's Sec. IV.B runs
        mb = chutedyn.simulate(scenario, "multibody", options=paper).series
        until = float(int(mb.t[-1]))
        runs[case] = {"multibody": mb, **{m: chutedyn.simulate(scenario, m, until=until,
                                                               options=paper).series
                                          for m in ("reduced", "dumbbell")}}
        check(landing[case], float(mb.t[-1]), f"case {case} time to the ground")
    for case, amplitude, reduced, dumbbell in grab(
            text, r"case (\w): amplitude (\S+) ft/s; RMS difference from multibody: "
                  r"reduced (\S+), nonlinear dumbbell (\S+) ft/s"):
        mb = runs[case]["multibody"]
        east = -mb["v_PL_n1"] / FT
        check(amplitude, float(east.max() - east.min()) / 2, f"case {case} amplitude")
        for model, shown in (("reduced", reduced), ("dumbbell", dumbbell)):
            other = runs[case][model]
            common = mb.t <= other.t[-1]
            v = np.interp(mb.t[common], other.t, -other["v_PL_n1"] / FT)
            check(shown, float(np.sqrt(np.mean((v - east[common]) ** 2))),
                  f"case {case} RMS difference, {model}")


def check_your_own_cluster(text: str, tmp_path) -> None:
    import chutedyn
    from chutedyn.app.examples import write_example
    from chutedyn.model.options import InitialCondition, ModelOptions
    from chutedyn.montecarlo import load_study, run_montecarlo
    from chutedyn.montecarlo.summary import summarize
    from chutedyn.studies import design_map

    swings = grab(text, r"(\d) canopies: largest swing in 80-100 s = (\S+) deg")
    assert [n for n, _ in swings] == ["2", "3"]
    for n, shown in swings:
        start = InitialCondition(altitude="4500 ft", theta_dot="0.02 rad/s")
        series = chutedyn.simulate(chutedyn.preset(f"cpas-like-{n}"), "multibody", until=100.0,
                                   initial=start,
                                   options=ModelOptions(aero="linear", apparent_mass=True)
                                   ).series
        swing = series["swing"][series.t >= 80.0]  # SI: rad
        check(shown, math.degrees(float(swing.max())), f"{n} canopies, largest swing [deg]")
    (edge,), = grab(text, r"statically divergent below C_Nα = (\S+) 1/rad")
    check(edge, float(design_map(chutedyn.preset("e")).static_edge), "static edge [1/rad]")
    (computed,), = grab(text, r"(\d+) samples computed")
    (samples, failed), = grab(text, r"(\d+) samples, (\d+) failed")
    write_example("montecarlo", tmp_path / "study.toml")
    run_montecarlo(load_study(tmp_path / "study.toml"), tmp_path / "landing.parquet",
                   samples=100, seed=1, scheduler="serial")
    summary = summarize(tmp_path / "landing.parquet",
                        ["horizontal_speed>10ft/s", "max_swing_final>15deg"])
    assert (int(computed), int(samples), int(failed)) == (100, summary.samples, summary.failed)
    assert summary.failed == 0  # docs/montecarlo.md: none of the first 100 samples stops
    (p5, p50, p95), = grab(text, r"max_swing_final percentiles \[deg\]: \[ *(\S+) +(\S+) +"
                                 r"(\S+)\]")
    si = summary.percentiles.loc["max_swing_final"]  # SI: rad
    for name, shown in (("p5", p5), ("p50", p50), ("p95", p95)):
        check(shown, math.degrees(float(si[name])), f"max_swing_final {name} [deg]")
    exceed = {e["limit"]: e for e in summary.exceedance}
    shown = grab(text, r"P\((\S+)\) = (\S+) +\((\d+)/(\d+); 95 % interval (\S+)-(\S+)\)")
    assert [s[0] for s in shown] == list(exceed)
    for limit, p, k, n, low, high in shown:
        e = exceed[limit]
        assert (int(k), int(n)) == (e["k"], e["n"]), limit
        for what, value in (("p", p), ("low", low), ("high", high)):
            check(value, e[what], f"P({limit}) {what}")


def check_reconstruct_a_drop_test(text: str, tmp_path) -> None:
    import chutedyn
    from chutedyn.app.examples import write_example
    from chutedyn.flight.identify import identify_file

    write_example("drop-test", tmp_path / "drop_test.csv")
    write_example("drop-test-config", tmp_path / "drop_test.toml")
    scenario = chutedyn.load_scenario(tmp_path / "drop_test.toml")
    (slope, damping), = grab(text, r"nominal C_Nα = (\S+) 1/rad, \(C_Nα̇\)_tot = (\S+) s/rad")
    check(slope, scenario.aero.normal_force_slope, "nominal C_N_alpha")
    check(damping, scenario.aero.damping_total, "nominal damping")
    # the shipped file under its own column names: the tutorial's renaming changes nothing
    result = identify_file(tmp_path / "drop_test.csv", scenario=scenario)
    (samples, outliers, segments, canopies, fraction), = grab(
        text, r"(\d+) samples, (\d+) outliers dropped, (\d+) segments, (\d+) canopies, "
              r"in-plane fraction (\S+)")
    assert (int(samples), int(outliers), int(segments), int(canopies)) == (
        result.samples, result.outliers, result.segments, result.canopy_count)
    check(fraction, result.in_plane_fraction, "in-plane fraction")
    si = result.to_dict("si")
    per_ft = {"m": 1 / FT, "s": 1.0, "1/s": 1.0, "1/rad": 1.0, "s/rad": 1.0}
    expected_unit = {"m": "ft", "s": "s", "1/s": "1/s", "1/rad": "1/rad", "s/rad": "s/rad"}

    def compare(name, q, value, sigma, unit):
        assert unit == expected_unit[q["unit"]], f"{name}: printed in {unit}, not {q['unit']}"
        check(value, q["value"] * per_ft[q["unit"]], name)
        if sigma:
            check(sigma, q["sigma"] * per_ft[q["unit"]], f"{name} sigma")

    fitted = grab(text, r"(?m)^(period|b|L_L|L) += (\S+?)(?: ± (\S+))? (\S+)$")
    assert [f[0] for f in fitted] == ["period", "b", "L_L", "L"]
    for name, value, sigma, unit in fitted:
        compare(name, si[name], value, sigma, unit)
    model = si["model"]
    names = ("C_N_alpha", "nominal_C_N_alpha", "damping_total", "nominal_damping_total",
             "L_L_eq41", "L_L_inferred")
    rows = grab(text, r"(?m)^(" + "|".join(names) + r") +(\S+?)(?: ± (\S+))? (\S+)$")
    assert [r[0] for r in rows] == list(names)
    for name, value, sigma, unit in rows:
        compare(name, model[name], value, sigma, unit)
    (l_l, l_l_sigma), = grab(text, r"measured L_L +(\S+) ± (\S+) ft")
    compare("measured L_L", si["L_L"], l_l, l_l_sigma, "ft")
    (diff, errors), = grab(text, r"measured - Eq. 41: (\S+) ft \((\S+) standard errors\)")
    d = si["L_L"]["value"] - model["L_L_eq41"]["value"]
    check(diff, d / FT, "measured - Eq. 41 [ft]")
    check(errors, d / si["L_L"]["sigma"], "measured - Eq. 41 [standard errors]")
    for label, name in (("C_Nα", "C_N_alpha"), ("\\(C_Nα̇\\)_tot", "damping_total")):
        (shown,), = grab(text, rf"inverted - nominal {label}: (\S+) standard errors")
        q = model[name]
        check(shown, (q["value"] - model[f"nominal_{name}"]["value"]) / q["sigma"],
              f"inverted - nominal {name}")


#: The check of each tutorial's printed numbers: ``check(printed text, tmp_path)``.
CHECKS = {
    "reproduce-the-paper": check_reproduce_the_paper,
    "your-own-cluster": check_your_own_cluster,
    "reconstruct-a-drop-test": check_reconstruct_a_drop_test,
}


def test_every_tutorial_has_a_check_of_its_printed_numbers():
    assert sorted(CHECKS) == sorted(p.stem for p in TUTORIALS)


@pytest.mark.parametrize("shown, value, ok", [("16.7", 16.74, True), ("16.7", 16.76, False),
                                              ("9.16e-05", 9.155e-05, True),
                                              ("+1.1", 1.149, True), ("843.9", 14.73, False)])
def test_a_printed_number_agrees_to_its_printed_digits(shown, value, ok):
    assert agrees(shown, value) is ok


@pytest.mark.slow
@pytest.mark.parametrize("path", TUTORIALS, ids=lambda p: p.stem)
def test_tutorial_prints_the_numbers_the_api_computes(path, tmp_path_factory, tmp_path):
    notebook, _ = executed(path, tmp_path_factory)
    text = printed(notebook)
    # an angle in degrees is at most a turn: catches radians converted twice anywhere
    for shown in re.findall(r"(-?\d+(?:\.\d+)?)\s*(?:deg|°)", text):
        assert abs(float(shown)) <= 360, f"{path.name} prints {shown} deg"
    CHECKS[path.stem](text, tmp_path)
