"""The multibody runner from line stretch: drawn deployments, opening loads, bad inputs."""

from importlib import resources

import numpy as np
import pytest

from chutedyn.base.errors import ChutedynError, ConfigError
from chutedyn.montecarlo import load_study, resolve_runner
from chutedyn.montecarlo.distributions import Categorical, parse_distribution
from chutedyn.montecarlo.multibody_landing import (
    MULTIBODY_DEPLOYMENT,
    MULTIBODY_LANDING,
    OPTIONS,
    multibody_runner,
)
from chutedyn.montecarlo.opening import DRAWN_CANOPIES, sample_deployment
from chutedyn.montecarlo.sampling import draw_inputs, evaluate_chunk, evaluate_values, sample_seed
from chutedyn.montecarlo.spec import MonteCarloSpec, Study

EXAMPLE = resources.files("chutedyn") / "data" / "montecarlo_deployment.toml"
LBF = 4.4482216152605

#: A calm, unswung start from line stretch at 150 ft/s, 1,000 m up (n1 to the north).
INPUTS = dict(altitude=1000.0, initial_swing_angle=0.0, initial_swing_rate=0.0,
              initial_cross_rate=0.0, wind_speed=0.0, wind_direction=0.0, swing_azimuth=0.0,
              final_window=8.0, line_stretch_speed=150 * 0.3048)


@pytest.fixture(scope="module")
def study():
    return load_study(EXAMPLE)


@pytest.fixture(scope="module")
def nominal(study):
    """The shipped study's three mains opened together, as the section gives them."""
    return MULTIBODY_DEPLOYMENT(study.scenario, INPUTS, 0)


def _descent(study, n: int, scenario=None):
    """Samples 0 to ``n - 1`` of ``study`` (seed 1) with the same draws flown from the trim
    (the trimmed runner, ``scenario`` or the study's)."""
    inputs = {k: d for k, d in study.spec.inputs.items() if k in MULTIBODY_LANDING.inputs}
    trimmed = Study(scenario or study.scenario, MonteCarloSpec(MULTIBODY_LANDING, inputs),
                    study.texts)
    seeds = [sample_seed(1, i) for i in range(n)]
    return evaluate_values(trimmed, [draw_inputs(study, s) for s in seeds], seeds,
                           0).to_pandas()


def test_the_runner_from_line_stretch_and_its_record():
    assert resolve_runner("multibody-deployment") is MULTIBODY_DEPLOYMENT
    outputs = list(MULTIBODY_DEPLOYMENT.outputs)
    assert outputs == [*MULTIBODY_LANDING.outputs, "opening_load_factor", "opening_imbalance",
                       "peak_tension_canopy"]
    assert "opening included" in MULTIBODY_DEPLOYMENT.outputs["peak_riser_tension"].doc
    assert "opening not included" in MULTIBODY_LANDING.outputs["peak_riser_tension"].doc
    assert MULTIBODY_DEPLOYMENT.settings["start"] == "line-stretch"
    assert "start" not in MULTIBODY_LANDING.settings  # the trimmed start's digest as it is
    assert "deployment" in MULTIBODY_DEPLOYMENT.sections
    assert "deployment" not in MULTIBODY_LANDING.sections
    assert {f"canopy_lag_{DRAWN_CANOPIES}", "missed_stages_1", "line_stretch_speed"} <= set(
        MULTIBODY_DEPLOYMENT.inputs)
    assert "line_stretch_speed" not in MULTIBODY_LANDING.inputs
    with pytest.raises(ChutedynError, match="start = 'ground' is not allowed: must be one of "
                                            "'trim', 'line-stretch'"):
        multibody_runner("x", OPTIONS, start="ground")


def test_a_seeded_run_from_line_stretch_loads_the_risers_above_the_trimmed_descent(study):
    """Three samples of the shipped study (seed 1) flown from line stretch and, with the
    same draws, from the trim: every opening peaks above its descent's largest tension,
    and the trimmed start flies the open canopies (the [deployment] section left out)."""
    opening = evaluate_chunk(study, 1, 0, 3).to_pandas()
    descent = _descent(study, 3)
    assert (opening["status"] == "ok").all() and (descent["status"] == "ok").all()
    peak = "peak_riser_tension [N]"
    assert (opening[peak] > 1.4 * descent[peak]).all()
    assert (opening["opening_load_factor [-]"] > 1.4).all()
    assert opening["wind_speed [m/s]"].equals(descent["wind_speed [m/s]"])  # the same draws
    open_only = _descent(study, 1, study.scenario.replace(deployment=None))
    assert open_only[peak][0] == descent[peak][0]


@pytest.mark.filterwarnings("ignore::chutedyn.base.errors.ChutedynWarning")  # two turn
def test_a_canopy_that_never_opens_loads_the_others_more(study, nominal):
    failed = MULTIBODY_DEPLOYMENT(study.scenario, {**INPUTS, "missed_stages_3": 3.0}, 0)
    assert failed["peak_riser_tension"] > 1.3 * nominal["peak_riser_tension"]
    assert failed["opening_load_factor"] > 1.3 * nominal["opening_load_factor"]
    assert failed["peak_tension_canopy"] in (1.0, 2.0)
    assert failed["vertical_speed"] > 1.1 * nominal["vertical_speed"]  # two canopies land
    # kept in its second stage it lands faster than three open ones, slower than two
    reefed = MULTIBODY_DEPLOYMENT(study.scenario, {**INPUTS, "missed_stages_3": 1.0}, 0)
    assert nominal["vertical_speed"] < reefed["vertical_speed"] < failed["vertical_speed"]


def test_a_drawn_lag_raises_the_imbalance(study, nominal):
    """Opened together the three mains share the load equally; canopy 3 half a second late
    leaves the first two to take it."""
    assert nominal["opening_imbalance"] == pytest.approx(1.0, abs=0.01)
    late = MULTIBODY_DEPLOYMENT(study.scenario, {**INPUTS, "canopy_lag_3": 0.5}, 0)
    assert late["opening_imbalance"] > nominal["opening_imbalance"] + 0.05
    assert late["peak_tension_canopy"] in (1.0, 2.0)
    assert late["peak_riser_tension"] > nominal["peak_riser_tension"]


def test_a_drawn_skip_loads_the_skipping_canopy(study, nominal):
    """Canopy 2 skips the first reefed stage: it fills straight on to the second stage's
    drag area while the others hold the first, and carries the peak."""
    skip = MULTIBODY_DEPLOYMENT(study.scenario, {**INPUTS, "skipped_stage_2": 1.0}, 0)
    assert skip["peak_tension_canopy"] == 2.0
    assert skip["opening_imbalance"] > 1.5
    assert skip["opening_load_factor"] > 2.0 * nominal["opening_load_factor"]


def test_the_sample_changes_the_deployment_section(study):
    scenario = study.scenario
    got = sample_deployment(scenario, {"trigger_offset": 0.5, "fill_constant_scale": 1.2,
                                       "canopy_lag_2": 0.25, "missed_stages_3": 1.0,
                                       "skipped_stage_1": 2.0}).deployment
    stages = scenario.deployment.stages
    assert [s.trigger_time for s in got.stages] == [stages[0].trigger_time, 6.5, 12.5]
    assert [s.fill_constant for s in got.stages] == pytest.approx(
        [1.2 * s.fill_constant for s in stages])
    assert all(s.delays == (0.0, 0.25, 0.0) for s in got.stages)
    assert got.opened_stages == (3, 3, 2) and got.skipped_stages == ((2,), (), ())
    assert sample_deployment(scenario, {"skipped_stage_3": 1.0}).deployment.skipped_stages \
        == ((), (), (1,))
    assert sample_deployment(scenario, {"canopy_lag_1": 0.0}) is scenario


def test_the_trigger_offset_shifts_the_times_after_the_first_stage_not_the_altitudes(study):
    from chutedyn.model.params import DeploymentParameters

    stages = [{"drag_area": 0.1, "trigger_altitude": 3000.0, "fill_constant": 4.0},
              {"drag_area": 0.3, "trigger_after": 4.0, "fill_constant": 2.0},
              {"drag_area": 0.6, "trigger_altitude": 2000.0, "fill_constant": 2.0},
              {"drag_area": 1.0, "trigger_time": 30.0, "fill_constant": 2.0}]
    scenario = study.scenario.replace(deployment=DeploymentParameters.si(stages))
    got = sample_deployment(scenario, {"trigger_offset": 0.5}).deployment.stages
    assert [s.trigger_altitude for s in got] == [3000.0, None, 2000.0, None]
    assert [s.trigger_after for s in got] == [None, 4.5, None, None]
    assert got[3].trigger_time == 30.5
    with pytest.raises(ChutedynError, match=r"trigger_offset = -4 s is not allowed: it makes "
                                            r"deployment.stages\[1\].trigger_after = 0.0, "
                                            r"which must be a finite number > 0"):
        sample_deployment(scenario, {"trigger_offset": -4.0})


@pytest.mark.parametrize("inputs, message", [
    ({"missed_stages_1": 4.0}, "montecarlo.inputs.missed_stages_1 = 4 is not allowed: canopy "
                               "1 reaches 3 stages (0 ... 3)"),
    ({"canopy_lag_4": 0.1}, "montecarlo.inputs.canopy_lag_4 = 0.1 is not allowed: the cluster "
                            "has 3 canopies (system.parachute_count)"),
    ({"trigger_offset": -6.0}, "montecarlo.inputs.trigger_offset = -6 s is not allowed: it "
                               "puts the second stage's trigger (6 s) at or before the "
                               "first's (0 s)"),
    ({f"missed_stages_{i}": 3.0 for i in (1, 2, 3)}, "no canopy opens"),
    ({"skipped_stage_2": 3.0}, "montecarlo.inputs.skipped_stage_2 = 3 is not allowed: canopy "
                               "2 reaches 3 stages and skips a stage before the last it "
                               "reaches, one of 1 ... 2 (0: none)"),
    ({"skipped_stage_3": 1.0, "missed_stages_3": 2.0},
     "montecarlo.inputs.skipped_stage_3 = 1 is not allowed: canopy 3 reaches 1 stages and "
     "skips a stage before the last it reaches, none (0: none)"),
    ({"skipped_stage_4": 1.0}, "montecarlo.inputs.skipped_stage_4 = 1 is not allowed: the "
                               "cluster has 3 canopies"),
])
def test_a_sample_with_inputs_the_deployment_cannot_take_fails_naming_them(study, inputs,
                                                                          message):
    with pytest.raises(ChutedynError) as info:
        sample_deployment(study.scenario, inputs)
    assert message in str(info.value)


@pytest.mark.parametrize("name, value, allowed", [
    ("canopy_lag_2", -0.1, "a finite number >= 0"),
    ("missed_stages_3", 1.5, "a whole number >= 0"),
    ("skipped_stage_1", 0.5, "a whole number >= 0"),
    ("line_stretch_speed", 0.0, "a finite number > 0"),
    ("fill_constant_scale", -0.5, "a finite number >= 0"),
])
def test_a_drawn_value_out_of_range_fails_its_sample(study, name, value, allowed):
    with pytest.raises(ChutedynError, match=f"montecarlo.inputs.{name} = {value} is not "
                                            f"allowed: must be {allowed}"):
        MULTIBODY_DEPLOYMENT(study.scenario, {**INPUTS, name: value}, 0)


@pytest.mark.parametrize("edit, message", [
    (('line_stretch_speed = { distribution = "uniform", low = "130 ft/s", high = "170 ft/s" }',
      ""), "missing input montecarlo.inputs.line_stretch_speed"),
    (('canopy_lag_1 = { distribution = "uniform", low = "0 s", high = "0.5 s" }',
      'canopy_lag_1 = "-0.1 s"'), "montecarlo.inputs.canopy_lag_1 = '-0.1 s' is not allowed: "
                                  "must be a finite number >= 0"),
    (('missed_stages_3 = { distribution = "categorical", values = [0, 1, 3], probabilities = '
      '[0.9, 0.05, 0.05] }', "missed_stages_3 = 0.5"), "montecarlo.inputs.missed_stages_3 = 0.5 "
                                                       "is not allowed: must be a whole number "
                                                       ">= 0"),
    (("[deployment]", "[unused]"), "missing section [deployment]: runner multibody-deployment"),
    (("values = [0, 1, 3], probabilities = [0.9, 0.05, 0.05]",
      "values = [0, 1, 3], probabilities = [0.9, 0.05, 0.04]"),
     "montecarlo.inputs.missed_stages_3.probabilities = [0.9, 0.05, 0.04] sum to 0.99: they "
     "must sum to 1"),
])
def test_bad_inputs_are_refused_when_the_study_is_loaded(tmp_path, edit, message):
    text = EXAMPLE.read_text(encoding="utf-8")
    if edit[0] == "[deployment]":  # the section and its stages gone
        text = text[:text.index("[deployment]")] + text[text.index("[montecarlo]"):]
    else:
        assert edit[0] in text
        text = text.replace(*edit)
    cfg = tmp_path / "study.toml"
    cfg.write_text(text, encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load_study(cfg)
    assert message in str(info.value)


def test_a_categorical_draw_inverts_its_cdf():
    dist = parse_distribution("k", {"distribution": "categorical", "values": [0, 1, 3],
                                    "probabilities": [0.5, 0.0, 0.5]}, "dimensionless", "f")
    assert dist == Categorical((0.0, 1.0, 3.0), (0.5, 0.0, 0.5))
    assert dist.ppf([0.0, 0.4999, 0.5, 0.9999]).tolist() == [0.0, 0.0, 3.0, 3.0]
    rng = np.random.default_rng(3)
    draws = [dist.draw(rng) for _ in range(2000)]
    assert set(draws) == {0.0, 3.0}  # probability 0: never drawn
    assert np.mean(np.array(draws) == 3.0) == pytest.approx(0.5, abs=0.04)
    lags = parse_distribution("k", {"distribution": "categorical", "values": ["0 s", "500 ms"],
                                    "probabilities": [0.25, 0.75]}, "time", "f")
    assert lags.values == (0.0, 0.5) and lags.describe()["probabilities"] == [0.25, 0.75]


@pytest.mark.parametrize("raw, message", [
    ({"values": [0, 1], "probabilities": [1.0]}, "a list of values and a list of as many "
                                                  "probabilities"),
    ({"values": [], "probabilities": []}, "a list of values"),
    ({"values": [0, 1], "probabilities": [1.2, -0.2]}, "k.probabilities[0] = 1.2 is not "
                                                        "allowed: must be a number in [0, 1]"),
    ({"values": [0, 1], "probabilities": [0.5, True]}, "k.probabilities[1] = True"),
    ({"values": [1, 1], "probabilities": [0.5, 0.5]}, "each value must be given once"),
    ({"values": ["1 ft", "2 s"], "probabilities": [0.5, 0.5]}, "k.values[0]"),
    ({"values": [0, 1]}, "a categorical distribution needs values, probabilities"),
])
def test_a_bad_categorical_distribution_is_refused(raw, message):
    with pytest.raises(ConfigError) as info:
        parse_distribution("k", {"distribution": "categorical", **raw}, "time"
                           if "ft" in str(raw) else "dimensionless", "f")
    assert message in str(info.value)


def test_the_opening_loads_docs_montecarlo_quotes(study):
    """docs/montecarlo.md, "Opening loads": 50 samples of the shipped study (seed 1), and
    their draws flown from the trim."""
    rows = evaluate_chunk(study, 1, 0, 50).to_pandas()
    descent = _descent(study, 50)["peak_riser_tension [N]"] / LBF
    assert (rows["status"] == "ok").all()
    peak = rows["peak_riser_tension [N]"] / LBF
    factor, imbalance = rows["opening_load_factor [-]"], rows["opening_imbalance [-]"]
    missed = rows["missed_stages_3 [-]"]
    failed, opened = missed == 3, missed == 0
    assert rows.index[failed].tolist() == [7, 22, 33, 34] and not (missed == 1).any()
    assert [round(v, -1) for v in (peak.min(), peak.median(), peak.max())] == [
        11720, 12990, 21720]
    assert [round(v, -1) for v in (descent.min(), descent.max())] == [7190, 8730]
    assert [round(v, 2) for v in (factor[opened].min(), factor[opened].median(),
                                  factor[opened].max())] == [1.65, 1.82, 2.11]
    assert [round(v, 2) for v in (factor[failed].min(), factor[failed].max())] == [2.85, 3.06]
    assert [round(v, 2) for v in (imbalance[opened].min(), imbalance[opened].max())] == [
        1.02, 1.16]
    lags = rows[[f"canopy_lag_{i} [s]" for i in (1, 2, 3)]]
    spread = (lags.max(axis=1) - lags.min(axis=1))[opened]
    assert round(np.corrcoef(spread, imbalance[opened])[0, 1], 2) == 0.81
    speed = rows["vertical_speed [m/s]"] / 0.3048
    assert [round(speed[m].median(), 1) for m in (opened, failed)] == [27.5, 33.7]
