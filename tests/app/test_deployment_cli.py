"""``chutedyn simulate --from line-stretch`` with a scenario file's [deployment] section."""

from __future__ import annotations

import json

import pytest

from chutedyn.model.config import scenario_to_toml
from chutedyn.model.params import DeploymentParameters, DeploymentStage
from chutedyn.model.presets import preset


def _config(tmp_path):
    """Case a's two mains reefed at 10 %, full open from 4 s: the scenario file."""
    scenario = preset("a")
    scenario = scenario.replace(
        aero=scenario.aero.replace(damping_total="3.0 s/rad"),
        deployment=DeploymentParameters(stages=(
            DeploymentStage(drag_area=0.1, trigger_time="0 s", fill_constant=4.0),
            DeploymentStage(drag_area=1.0, trigger_time="4 s", fill_constant=2.0))))
    config = tmp_path / "deploy.toml"
    config.write_text(scenario_to_toml(scenario))
    return config


def test_a_deployment_from_line_stretch_prints_its_loads(cli, tmp_path):
    config = _config(tmp_path)
    out = tmp_path / "run.csv"
    code, text, err = cli("simulate", str(config), "--model", "multibody", "--until", "8",
                          "--from", "line-stretch", "--speed0", "150 ft/s", "--out", str(out),
                          "--format", "json")
    assert code == 0, err
    loads = json.loads(text)["loads"]
    assert loads["peak"]["unit"] == "lbf" and len(loads["peak"]["value"]) == 2
    assert len(loads["pflanz_x1"]["value"]) == 2 and loads["x1"]["unit"] == "-"
    # docs/deployment.md: the weight keeps up the speed of the reefed stage flown straight
    # down, so the run's X1 is above Pflanz's (who neglects gravity)
    assert loads["x1"]["value"][0][0] > 1.5 * loads["pflanz_x1"]["value"][0][0]
    assert "CDS_frac_1" in out.read_text().splitlines()[0]
    code, text, err = cli("simulate", str(config), "--model", "multibody", "--until", "8",
                          "--from", "line-stretch", "--speed0", "150 ft/s", "--out", str(out))
    assert code == 0 and "riser loads per canopy and stage" in text, err
    header = next(line for line in text.splitlines() if "pflanz_x1" in line)
    assert header.index("x1 [-]") < header.index("pflanz_x1 [-]")  # side by side
    code, _, err = cli("simulate", str(config), "--model", "dumbbell", "--out", str(out))
    assert code == 2 and "dumbbell model" in err


def test_a_deployment_flies_with_the_apparent_mass(cli, tmp_path):
    """--apparent-mass with a [deployment] section: the filling canopies' apparent mass
    raises the full-open peak (docs/deployment.md, "The model")."""
    config, out = _config(tmp_path), tmp_path / "run.csv"
    peaks = []
    for flags in ((), ("--apparent-mass",)):
        code, text, err = cli("simulate", str(config), "--model", "multibody", "--until", "8",
                              "--from", "line-stretch", "--speed0", "150 ft/s", "--out",
                              str(out), "--format", "json", *flags)
        assert code == 0, err
        peaks.append(json.loads(text)["loads"]["peak"]["value"][0][1])
    assert peaks[1] > 1.03 * peaks[0]


def test_an_altitude_trigger_and_a_run_from_a_stage(cli, tmp_path):
    """Case a's mains reefed at 10 %, 30 % 3 s after, full open where the capsule falls to
    5,000 ft (canopy 2 0.5 s late); then the same from the full-open stage (--from stage)."""
    scenario = preset("a")
    dep = DeploymentParameters(stages=(
        DeploymentStage(drag_area=0.1, trigger_time="0 s", fill_constant=4.0),
        DeploymentStage(drag_area=0.3, trigger_after="3 s", fill_constant=2.0),
        DeploymentStage(drag_area=1.0, trigger_altitude="5000 ft", fill_constant=2.0,
                        exponent=2.0, delays=("0 s", "0.5 s"))))
    scenario = scenario.replace(aero=scenario.aero.replace(damping_total="3.0 s/rad"),
                                deployment=dep)
    config, out = tmp_path / "alt.toml", tmp_path / "run.csv"
    config.write_text(scenario_to_toml(scenario))
    code, text, err = cli("simulate", str(config), "--model", "multibody", "--until", "12",
                          "--from", "line-stretch", "--speed0", "150 ft/s", "--altitude",
                          "6000 ft", "--out", str(out), "--format", "json")
    assert code == 0, err
    start = json.loads(text)["loads"]["start"]["value"]
    assert start[0][1] == 3.0 and 3.0 < start[0][2] < 12.0
    assert start[1][2] == start[0][2] + 0.5
    config.write_text(scenario_to_toml(scenario.replace(
        deployment=DeploymentParameters(stages=dep.stages, first_stage=3))))
    code, text, err = cli("simulate", str(config), "--model", "multibody", "--until", "6",
                          "--from", "stage", "--altitude", "5000 ft", "--out", str(out),
                          "--format", "json")
    assert code == 0, err
    assert json.loads(text)["loads"]["start"]["value"] == [[0.0, 0.0, 0.0], [0.0, 0.0, 0.5]]
    code, _, err = cli("simulate", str(config), "--model", "multibody", "--until", "6",
                       "--from", "line-stretch", "--out", str(out))
    assert code == 2 and "first_stage = 3 is not allowed with start = 'line-stretch'" in err


def test_a_deployment_run_plots_its_stages(cli, tmp_path, monkeypatch):
    """``--plot`` of a run with a [deployment] section draws the deployment's figure (drag
    areas, riser tensions, swing) with each stage's start marked, and beside the whole run
    the first three times the last fill's end; a run without the section draws the run's
    figure."""
    import chutedyn.simulation.plots as plots

    drawn = {}
    real = plots.plot_deployment

    def recording(series, path, units, title="", stage_starts=(), window=None):
        drawn.update(stage_starts=stage_starts, window=window, t_end=series.t[-1])
        return real(series, path, units, title, stage_starts, window)

    monkeypatch.setattr(plots, "plot_deployment", recording)
    config, out, png = _config(tmp_path), tmp_path / "run.csv", tmp_path / "run.png"
    code, text, err = cli("simulate", str(config), "--model", "multibody", "--until", "40",
                          "--from", "line-stretch", "--speed0", "150 ft/s", "--out", str(out),
                          "--plot", str(png), "--format", "json")
    assert code == 0, err
    loads = json.loads(text)["loads"]
    assert loads["start"]["unit"] == "s"
    ends = [s + f for row_s, row_f in zip(loads["start"]["value"], loads["fill_time"]["value"],
                                          strict=True) for s, f in zip(row_s, row_f, strict=True)]
    assert drawn["stage_starts"] == [(1, 0.0), (2, 4.0)]
    assert drawn["window"] == pytest.approx(3.0 * max(ends))
    assert drawn["window"] < drawn["t_end"]  # so the figure has two columns
    wide = _width(png)
    code, _, err = cli("simulate", "--case", "a", "--model", "multibody", "--until", "40",
                       "--out", str(out), "--plot", str(png))  # no [deployment] section
    assert code == 0, err
    assert _width(png) < wide


def _width(path) -> int:
    """Width of the PNG at ``path`` [pixels]."""
    import matplotlib.image

    return matplotlib.image.imread(path).shape[1]
