"""``chutedyn observations``: the table, the comparison, the figures, and bad input."""

from __future__ import annotations

import json

import pytest

from chutedyn.flight.comparison import load_observations
from chutedyn.flight.comparison.plots import FIGURES


def test_list_prints_every_observation_and_marks_the_second_hand_ones(cli):
    code, out, err = cli("observations", "--list")
    assert code == 0, err
    for row in load_observations():
        line = next(x for x in out.splitlines() if x.startswith(row.id + " "))
        assert ("*" in line.split()[1]) == row.second_hand, line
        assert (row.source_id or row.source.split(",")[0]) in line


def test_list_as_json_in_si(cli):
    code, out, err = cli("observations", "--list", "--format", "json", "--units", "si")
    assert code == 0, err
    records = json.loads(out)["observations"]
    assert [r["id"] for r in records] == [r.id for r in load_observations()]
    period = next(r for r in records if r["id"] == "cpas-2main-swing-period")
    assert period["value"] == pytest.approx(14.0) and period["unit"] == "s"


def test_the_comparison_with_figures(cli, tmp_path):
    code, out, err = cli("observations", "--models", "dumbbell", "--figures", tmp_path / "f",
                         "--format", "json", "-q")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["scenario"] == "b" and doc["start_amplitude"]["value"] == pytest.approx(24.5)
    assert {r["by"] for r in doc["comparison"]} >= {"dumbbell", "cpas-2main-swing-period"}
    assert sorted(p.name for p in (tmp_path / "f").iterdir()) == sorted(FIGURES)
    code, out, err = cli("observations", "--case", "a", "--models", "none",
                         "--amplitude", "10")
    assert code == 0, err
    assert "runs released at rest from 10 deg" in out and "linear, Eq. 34 (case a)" in out


@pytest.mark.parametrize(("argv", "words"), [
    (["--amplitude", "95"], ["--amplitude 95", "(0, 90) deg"]),
    (["--amplitude", "nan"], ["--amplitude nan"]),
    (["--models", "dumbbell,sledge"], ["--models", "'sledge'"]),
    (["--figures", "{a_file}"], ["--figures", "not a folder"]),
    (["--observations", "{bad}"], ["bad.toml", "quantity = 'period'"]),
    (["--observations", "{missing}"], ["missing.toml", "cannot read"]),
    (["--list", "--case", "a"], ["--list"]),
    (["--case", "a", "{scenario}"], ["either CONFIG or --case"]),
])
def test_bad_input_exits_2_with_one_line(cli, tmp_path, argv, words):
    (tmp_path / "a_file").write_text("not a folder\n")
    (tmp_path / "bad.toml").write_text(
        '[[observation]]\nid = "x"\nquantity = "period"\nvalue = "1 s"\ncanopies = 2\n'
        'vehicle = "v"\nsource = "s"\nsecond_hand = false\n')
    (tmp_path / "scenario").write_text("")
    argv = [a.format(a_file=tmp_path / "a_file", bad=tmp_path / "bad.toml",
                     missing=tmp_path / "missing.toml", scenario=tmp_path / "scenario")
            for a in argv]
    code, out, err = cli("observations", *argv)
    assert code == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    for w in words:
        assert w in err


@pytest.mark.slow
def test_a_limit_cycle_is_added_as_a_predicted_amplitude(cli, tmp_path):
    config = tmp_path / "lc.toml"
    assert cli("examples", "limitcycle", "--out", config)[0] == 0
    code, out, err = cli("observations", "--models", "none", "--limit-cycle", config,
                         "--limit-cycle-aero", "unstable", "--limit-cycle-unsteady-form",
                         "additive", "--format", "json", "-q")
    assert code == 0, err
    doc = json.loads(out)
    predicted = [r for r in doc["comparison"] if "limit cycle" in r["by"]]
    assert predicted, doc["comparison"]
