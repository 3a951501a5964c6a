"""What the documentation says about the package matches the package.

- every test file the pages, the README, the configuration and the docstrings cite
  (``tests/simulation/test_dumbbell.py``, a glob such as ``tests/simulation/test_multibody*.py``, a
  folder, or a bare ``test_x.py``) exists;
- the listing of ``chutedyn examples`` on the command-line page is what the command prints,
  and every shipped example is named there;
- the command table of the command-line page has one row per subcommand of the parser, and
  each subcommand has its own section;
- the table of units in docs/model.md (the one place that says what each unit system
  gives) is :data:`chutedyn.base.units.DISPLAY_UNITS`, and what it says of angles holds.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pytest

from chutedyn.app.cli import build_parser
from chutedyn.app.examples import EXAMPLES

ROOT = Path(__file__).resolve().parents[2]
CLI_PAGE = ROOT / "docs" / "cli.md"

#: Text that may cite tests: the pages, the README, the build configuration and the source
#: (its docstrings and comments).
CITING = [ROOT / "README.md", ROOT / "mkdocs.yml", ROOT / "pyproject.toml",
          *sorted((ROOT / "docs").rglob("*.md")), *sorted((ROOT / "src").rglob("*.py"))]

_TEST_PATH = re.compile(r"tests/[A-Za-z0-9_./*-]*[A-Za-z0-9_*]")
_TEST_FILE = re.compile(r"(?<![/\w])test_\w+\.py\b")


def cited_tests() -> list[tuple[str, str]]:
    """``(file:line, cited path)`` of every ``tests/...`` path and bare ``test_*.py``."""
    out = []
    for path in CITING:
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            where = f"{path.relative_to(ROOT).as_posix()}:{n}"
            out += [(where, m) for m in _TEST_PATH.findall(line)]
            out += [(where, m) for m in _TEST_FILE.findall(line)]
    return out


def test_every_cited_test_path_exists():
    cited = cited_tests()
    assert len(cited) > 20, cited
    files = {p.name for p in (ROOT / "tests").rglob("test_*.py")}
    missing = []
    for where, text in cited:
        if text.startswith("tests/"):
            found = any(ROOT.glob(text)) if "*" in text else (ROOT / text).exists()
        else:
            found = text in files
        if not found:
            missing.append(f"{where}: {text}")
    assert not missing, "cited tests that do not exist:\n" + "\n".join(missing)


def _console_block(page: Path, first: str) -> list[str]:
    """The lines of the fenced block whose first line is ``first``."""
    blocks = re.findall(r"```\w*\n(.*?)```", page.read_text(encoding="utf-8"), flags=re.S)
    block = next(b for b in blocks if b.startswith(first + "\n"))
    return block.splitlines()[1:]


def test_the_examples_listing_on_the_cli_page_is_what_the_command_prints(cli):
    code, out, err = cli("examples")
    assert code == 0, err
    printed = out.splitlines()
    assert [line.split()[0] for line in printed] == list(EXAMPLES)
    shown = _console_block(CLI_PAGE, "$ chutedyn examples")
    listing = shown[:next(i for i, line in enumerate(shown) if line.startswith("$ "))]
    assert [line.rstrip() for line in listing] == [line.rstrip() for line in printed]


def subcommands() -> list[str]:
    parser = build_parser()
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return list(action.choices)


def test_the_cli_page_has_a_table_row_and_a_section_for_every_subcommand():
    text = CLI_PAGE.read_text(encoding="utf-8")
    rows = re.findall(r"^\| `chutedyn (\w+)` \|", text, flags=re.M)
    sections = re.findall(r"^## chutedyn (\w+)\s*$", text, flags=re.M)
    commands = subcommands()
    assert len(commands) >= 10, commands
    for name, listed in (("command table", rows), ("sections", sections)):
        lacking, extra = sorted(set(commands) - set(listed)), sorted(set(listed) - set(commands))
        assert not lacking and not extra, (
            f"docs/cli.md's {name}: lacks {lacking}, has unknown {extra}")
        assert len(listed) == len(set(listed)), f"docs/cli.md's {name} repeats a command"


def _unit(text: str) -> str:
    return text.replace("**", "^")


def test_the_units_table_of_the_model_page_is_the_package_s():
    from chutedyn.base.units import DISPLAY_UNITS, SI_UNITS, pretty_unit

    text = (ROOT / "docs" / "model.md").read_text(encoding="utf-8")
    section = text.split("\n## Units\n", 1)[1].split("\n## ", 1)[0]
    rows = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[0] in SI_UNITS:
            rows[cells[0]] = tuple(cells[1:])
    expected = {kind: tuple(_unit(pretty_unit(u)) for u in
                            (SI_UNITS[kind], DISPLAY_UNITS["si"][kind], DISPLAY_UNITS["us"][kind]))
                for kind in SI_UNITS}
    assert rows == expected


def test_si_output_gives_angles_in_degrees_and_objects_hold_radians():
    """docs/model.md#units: ``value(name, "si")`` of an angle is degrees; the column itself
    (and a summary's SI data) radians."""
    import numpy as np

    import chutedyn
    from chutedyn.base.units import from_si

    series = chutedyn.simulate(chutedyn.preset("a"), "dumbbell", until=2.0).series
    assert series.kind("swing") == "angle"
    np.testing.assert_allclose(series.value("swing", "si"), np.degrees(series["swing"]))
    np.testing.assert_allclose(series.value("swing", "us"), np.degrees(series["swing"]))
    assert from_si(1.0, "frequency", "si") == 1.0  # rad/s stays rad/s
    assert from_si(1.0, "angular_rate", "si") == pytest.approx(np.degrees(1.0))
