"""The realistic presets from the command line: ``--preset cpas-like-2`` and ``-3``."""

from __future__ import annotations

import math

import pytest

from chutedyn import preset
from chutedyn.model.config import load_scenario
from chutedyn.model.params import check_plausibility
from chutedyn.model.presets import CASES, REALISTIC


@pytest.mark.parametrize("name, n", [("cpas-like-2", 2), ("cpas-like-3", 3)])
def test_config_preset_writes_a_file_that_reads_back(cli, tmp_path, name, n):
    code, text, err = cli("config", "--preset", name)
    assert code == 0, err
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    back, ref = load_scenario(path), preset(name)
    assert back.system.parachute_count == n
    assert back.capsule.drag_area == pytest.approx(ref.capsule.drag_area, rel=1e-9)
    # 116 ft nominal diameter: S_0 = pi D_0^2 / 4 (10568 ft^2); the capsule's 278 ft^2
    assert ref.system.reference_area == pytest.approx(math.pi / 4 * (116 * 0.3048) ** 2,
                                                      rel=1e-4)
    assert ref.capsule.drag_area == pytest.approx(278 * 0.3048**2, rel=1e-3)
    for section in ("flight", "riser", "cluster", "capsule", "apparent_mass"):
        assert getattr(back, section) is not None, section
    assert check_plausibility(ref, warn=False) == []


def test_paper_presets_keep_capsule_aerodynamics_off():
    for case in CASES:
        assert preset(case).capsule.drag_area == 0.0


@pytest.mark.parametrize("name", list(REALISTIC))
def test_preset_runs_analyze_modes_and_a_short_multibody_simulation(cli, tmp_path, name):
    code, out, err = cli("analyze", "--preset", name)
    assert code == 0, err
    assert f"scenario: {name}" in out
    code, out, err = cli("modes", "--preset", name)
    assert code == 0, err
    assert "pendulum" in out
    csv = tmp_path / "run.csv"
    code, out, err = cli("simulate", "--preset", name, "--model", "multibody", "--capsule",
                         "rigid", "--until", "5", "--out", csv)
    assert code == 0, err
    assert csv.exists() and "rows: 51" in out


def test_preset_and_case_together_are_refused(cli):
    code, _, err = cli("analyze", "--case", "a", "--preset", "cpas-like-2")
    assert code == 2 and "either --case or --preset, not both" in err
