"""Documentation rules: every public object has a docstring; the numeric core cites the
paper (an equation, table, figure or section) or another publication (its name and year in
parentheses) in each function's docstring."""

import importlib
import inspect
import pkgutil
import re

import chutedyn
import chutedyn.core


def _modules(pkg):
    yield pkg
    for info in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + "."):
        if info.name.endswith("__main__"):
            continue
        yield importlib.import_module(info.name)


def _public(mod):
    for name, obj in vars(mod).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
            continue
        if inspect.isfunction(obj) or inspect.isclass(obj):
            yield name, obj


#: Plumbing of each CLI module, described by the module's docstring.
CLI_PLUMBING = {"register", "run"}


def test_every_public_object_has_a_docstring():
    missing = [f"{m.__name__}.{n}" for m in _modules(chutedyn) for n, o in _public(m)
               if not (o.__doc__ or "").strip()
               and not (m.__name__.startswith("chutedyn.app.cli.") and n in CLI_PLUMBING)]
    missing += [m.__name__ for m in _modules(chutedyn) if not (m.__doc__ or "").strip()]
    assert not missing, missing


#: A citation of the paper: an equation, table, section or figure.
PAPER_WORDS = ("Eq.", "Eqs.", "Table", "Sec.", "Fig.", "Standard Atmosphere")

#: A citation of another publication: its year inside the parentheses that name it.
PUBLICATION = re.compile(r"\([^()]*\b(?:19|20)\d\d\b[^()]*\)")


def test_core_functions_cite_the_paper_or_a_publication():
    uncited = [f"{m.__name__}.{n}" for m in _modules(chutedyn.core) for n, o in _public(m)
               if inspect.isfunction(o) and not any(w in (o.__doc__ or "") for w in PAPER_WORDS)
               and not PUBLICATION.search(o.__doc__ or "")]
    assert not uncited, uncited


def test_a_citation_is_recognised_and_a_bare_year_is_not():
    assert PUBLICATION.search("(Lomb, 1976; Scargle, 1982)")
    assert not PUBLICATION.search("a step of 1976 s")
    assert not any(w in "a central difference" for w in PAPER_WORDS)


def test_numpydoc_parameters_sections_name_real_arguments():
    """Where a docstring has a numpydoc Parameters section, it names real arguments."""
    wrong = []
    for m in _modules(chutedyn):
        for n, o in _public(m):
            doc = inspect.getdoc(o) or ""
            if not inspect.isfunction(o) or "Parameters\n----------" not in doc:
                continue
            section = doc.split("Parameters\n----------")[1].split("\n\n")[0]
            names = set(inspect.signature(o).parameters)
            for line in section.splitlines():
                if line and not line.startswith(" ") and " : " in line:
                    for p in line.split(" : ")[0].split(","):
                        if p.strip() not in names:
                            wrong.append(f"{m.__name__}.{n}: {p.strip()}")
    assert not wrong, wrong


def test_model_doc_lists_every_config_key():
    """docs/model.md carries the key table generated from the parameter dataclasses."""
    from pathlib import Path

    from chutedyn.model.config import describe_keys

    doc = (Path(__file__).parents[2] / "docs" / "model.md").read_text(encoding="utf-8")
    assert describe_keys() in doc, "regenerate the table with chutedyn.model.config.describe_keys()"
