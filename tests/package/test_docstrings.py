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


#: A numpydoc Parameters section: from its underlined header to the next header or the end.
PARAMETERS = re.compile(r"^Parameters\n-{3,}\n(.*?)(?=^\S[^\n]*\n-{3,}\n|\Z)", re.M | re.S)


def parameters_section(doc: str) -> set[str] | None:
    """The names a docstring's whole Parameters section documents (``a, b : float`` names
    two; ``**kwargs`` names ``kwargs``), or None without a section."""
    m = PARAMETERS.search(doc)
    if not m:
        return None
    names = set()
    for line in m.group(1).splitlines():
        if line and not line.startswith(" "):
            names.update(p.strip().lstrip("*") for p in line.split(" : ")[0].split(","))
    return names


def _documented_callables():
    """``(path, function)`` of every public function, and every public method (and
    ``__init__``) of every public class, of the package."""
    seen = set()
    for m in _modules(chutedyn):
        for n, o in _public(m):
            found = [(f"{m.__name__}.{n}", o)] if inspect.isfunction(o) else []
            if inspect.isclass(o):
                for name, member in vars(o).items():
                    f = getattr(member, "__func__", member)
                    if inspect.isfunction(f) and (not name.startswith("_")
                                                  or name == "__init__"):
                        found.append((f"{m.__name__}.{n}.{name}", f))
            for path, f in found:
                if path not in seen:
                    seen.add(path)
                    yield path, f


def test_numpydoc_parameters_sections_document_every_argument():
    """Where a function or method has a numpydoc Parameters section, the whole section
    names real arguments only, and every argument (less ``self``, ``cls``, ``*args``,
    ``**kwargs`` and names with a leading underscore)."""
    wrong, missing = [], []
    for path, f in _documented_callables():
        names = parameters_section(inspect.getdoc(f) or "")
        if names is None:
            continue
        params = [p for p in inspect.signature(f).parameters.values()
                  if p.name not in ("self", "cls")]
        wrong += [f"{path}: {x}" for x in sorted(names - {p.name for p in params})]
        missing += [f"{path}: {p.name}" for p in params
                    if p.name not in names and not p.name.startswith("_")
                    and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
    assert not wrong, f"documented but not arguments: {wrong}"
    assert not missing, f"arguments missing from the Parameters section: {missing}"


def test_the_section_reader_reads_past_blank_lines_and_stops_at_the_next_header():
    doc = ("Summary.\n\nParameters\n----------\na, b : float\n    Two.\n\n"
           "**kwargs\n    More.\n\nReturns\n-------\nc : float\n    Not a parameter.\n")
    assert parameters_section(doc) == {"a", "b", "kwargs"}
    assert parameters_section("Summary only.") is None


def test_model_doc_lists_every_config_key():
    """docs/model.md carries the key table generated from the parameter dataclasses."""
    from pathlib import Path

    from chutedyn.model.config import describe_keys

    doc = (Path(__file__).parents[2] / "docs" / "model.md").read_text(encoding="utf-8")
    assert describe_keys() in doc, "regenerate the table with chutedyn.model.config.describe_keys()"
