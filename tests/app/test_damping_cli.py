"""``chutedyn damping`` and the multibody comparison of ``analyze`` and ``modes``."""

import json

import pytest

from chutedyn.model.config import scenario_to_toml
from chutedyn.stability.damping import TERMS, damping_budget
from damping_example import three_canopy_example


@pytest.fixture
def example_toml(tmp_path):
    path = tmp_path / "three.toml"
    path.write_text(scenario_to_toml(three_canopy_example(), "si"))
    return path


def test_table_has_one_row_per_term_the_sum_and_the_full_eigenvalue(cli, example_toml):
    code, out, err = cli("damping", example_toml, "--model", "multibody")
    assert code == 0, err
    for label in ("undamped pendulum (Eq. 32)", "cluster geometry", "capsule aerodynamics",
                  "sum of the shares", "full multibody model"):
        assert label in out
    budget = damping_budget(three_canopy_example(), "multibody")
    full = next(line for line in out.splitlines() if line.startswith("full multibody"))
    assert f"{budget.b:.6g} 1/s" in full and f"{budget.omega_d:.6g} rad/s" in full
    assert "off: constant density" in out


def test_json_rows_and_png(cli, tmp_path):
    png = tmp_path / "out" / "budget.png"
    code, out, err = cli("damping", "--case", "a", "--model", "multibody", "--format", "json",
                         "--out", png, "--apparent-mass", "--density", "us1976")
    assert code == 0, err
    d = json.loads(out)
    assert [r["term"] for r in d["rows"]] == ["start", *TERMS, "sum", "full"]
    rows = {r["term"]: r for r in d["rows"]}
    assert rows["sum"]["b"]["value"] == pytest.approx(rows["full"]["b"]["value"], abs=1e-6)
    assert rows["apparent_mass"]["active"] and rows["density"]["active"]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_dumbbell_is_the_default_model(cli):
    code, out, _ = cli("damping", "--case", "b")
    assert code == 0 and "model: dumbbell" in out and "full dumbbell model" in out
    assert "off: multibody model only" in out


@pytest.mark.parametrize(("argv", "words"), [
    (["--case", "a", "--out", "x.txt"], ["--out x.txt", ".png"]),
    (["--case", "a", "--density", "us1976"], ["--density us1976", "--model multibody"]),
    ([], ["no scenario"]),
])
def test_bad_input_exits_2_with_a_message(cli, argv, words):
    code, out, err = cli("damping", *argv)
    assert code == 2 and out == ""
    for w in words:
        assert w in err


def test_unknown_model_is_a_usage_error(cli, capsys):
    with pytest.raises(SystemExit) as exc:
        cli("damping", "--case", "a", "--model", "reduced")
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "invalid choice: 'reduced'" in err and "'multibody'" in err


def test_missing_section_is_named(cli, tmp_path):
    text = scenario_to_toml(three_canopy_example(), "si")
    path = tmp_path / "noriser.toml"
    path.write_text(text.split("[riser]")[0])
    code, _, err = cli("damping", path, "--model", "multibody")
    assert code == 2 and "[riser]" in err


def test_analyze_and_modes_point_to_damping_when_far(cli, example_toml):
    for command in ("analyze", "modes"):
        code, out, err = cli(command, example_toml)
        assert code == 0, err
        assert "against the linearised multibody model (3 canopies, flyout 15 deg)" in out
        assert "chutedyn damping" in out


def test_analyze_of_one_canopy_has_no_comparison(cli, tmp_path):
    text = scenario_to_toml(three_canopy_example(), "si").replace(
        "parachute_count = 3", "parachute_count = 1")
    path = tmp_path / "one.toml"
    path.write_text(text)
    code, out, _ = cli("analyze", path)
    assert code == 0 and "multibody" not in out


def test_modes_of_case_f_prints_the_difference(cli):
    code, out, _ = cli("modes", "--case", "f", "--units", "si")
    assert code == 0 and "damping rate b:" in out and "period:" in out
