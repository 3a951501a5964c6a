"""The [deployment] section: its dataclasses, the scenario file's reader and writer."""

from __future__ import annotations

import copy
import tomllib

import pytest

from chutedyn.base.errors import ChutedynError, ConfigError
from chutedyn.model.config import scenario_from_dict, scenario_to_toml
from chutedyn.model.params import DeploymentParameters, DeploymentStage, ParameterError
from chutedyn.model.presets import preset_dict

SECTION = {"nominal_diameter": "60 ft", "opened_stages": [2, 1], "skipped_stages": [[1], []],
           "stages": [{"drag_area": 0.1, "trigger_time": "0 s", "fill_constant": 4},
                      {"drag_area": 1.0, "trigger_time": "3 s", "fill_constant": 2,
                       "exponent": 2, "delays": ["0 s", "500 ms"]}]}


def _read(section):
    doc = preset_dict("a")
    doc["deployment"] = section
    return scenario_from_dict(doc, source="s.toml")


def test_the_section_reads_in_si_and_writes_back():
    dep = _read(SECTION).deployment
    assert dep.nominal_diameter == pytest.approx(60 * 0.3048)
    assert dep.opened_stages == (2, 1) and dep.skipped_stages == ((1,), ())
    assert dep.stages[1].delays == (0.0, 0.5) and dep.stages[1].trigger_time == 3.0
    assert dep.stages[0].exponent == 1.0  # the default
    again = scenario_from_dict(tomllib.loads(scenario_to_toml(_read(SECTION), "si")))
    assert again.deployment.stages[1].delays == (0.0, 0.5)
    assert again.deployment.nominal_diameter == pytest.approx(dep.nominal_diameter)
    assert [s.drag_area for s in again.deployment.stages] == [0.1, 1.0]
    assert again.deployment.skipped_stages == ((1,), ())


@pytest.mark.parametrize(("change", "message"), [
    (lambda d: d["stages"][1].update(drag_area=0.05),
     r"stages\[1\].drag_area = 0.05 is not allowed: must be more than"),
    (lambda d: d["stages"][1].update(drag_area=0.9), r"must be 1 \(the last stage"),
    (lambda d: d["stages"][1].update(trigger_time="0 s"), r"stages\[1\].trigger_time"),
    (lambda d: d["stages"][0].update(fill_constant=-1), r"fill_constant = -1"),
    (lambda d: d["stages"][0].update(exponent=0.5), r"exponent = 0.5 .* >= 1"),
    (lambda d: d["stages"][0].update(trigger_time=2), r"trigger_time = 2: a bare number"),
    (lambda d: d["stages"][1].update(delays=["0 s", 3]), r"delays\[1\] = 3"),
    (lambda d: d["stages"][1].update(delays=["-1 s", "0 s"]), r"delays\[0\]"),
    (lambda d: d["stages"][0].update(size=1), r"unknown key deployment.stages\[0\].size"),
    (lambda d: d["stages"][0].pop("fill_constant"), r"missing key .*fill_constant"),
    (lambda d: d.update(opened_stages=[3, 1]), r"opened_stages = \[3, 1\]"),
    (lambda d: d.update(stages=[]), r"deployment.stages = \[\] is not allowed"),
    (lambda d: d.update(skipped_stages=[[2], []]),
     r"skipped_stages = \[\[2\], \[\]\] is not allowed: .* 1 \.\.\. 1 \(the full-open stage 2 "
     r"cannot be skipped\)"),
    (lambda d: d.update(skipped_stages=[[], [1]]),
     r"skipped_stages\[1\] = \[1\] is not allowed: .*canopy 2 reaches \(opened_stages\[1\] = "
     r"1\): none"),
    (lambda d: d.update(skipped_stages=[1, []]), r"skipped_stages = \[1, \[\]\]"),
    (lambda d: d.update(colour=1), r"unknown key deployment.colour"),
])
def test_a_bad_section_is_refused_naming_the_key(change, message):
    section = copy.deepcopy(SECTION)
    change(section)
    with pytest.raises(ConfigError, match=message):
        _read(section)


def test_the_constructor_takes_quantities_and_si_takes_numbers():
    stage = DeploymentStage(drag_area=1.0, trigger_time="2 s", fill_constant=3.0,
                            delays=("0 s", "100 ms"))
    assert stage.trigger_time == 2.0 and stage.delays == (0.0, 0.1)
    assert DeploymentStage.si(drag_area=1.0, trigger_time=2.0, fill_constant=3.0) \
        .trigger_time == 2.0
    with pytest.raises(ChutedynError, match="bare number"):
        DeploymentStage(drag_area=1.0, trigger_time=2.0, fill_constant=3.0)
    dep = DeploymentParameters(stages=(stage,), nominal_diameter="10 m")
    assert dep.nominal_diameter == 10.0
    assert DeploymentParameters.si([{"drag_area": 1.0, "trigger_time": 0.0,
                                     "fill_constant": 1.0}]).stages[0].drag_area == 1.0
    with pytest.raises(ParameterError, match="one entry per canopy"):
        dep.check_canopies(3)


def test_the_skipped_stages_map_to_the_stage_each_fills_to():
    stages = [{"drag_area": a, "trigger_time": t, "fill_constant": 1.0}
              for a, t in ((0.1, 0.0), (0.2, 2.0), (0.5, 4.0), (1.0, 6.0))]
    dep = DeploymentParameters.si(stages, skipped_stages=((1, 2), (2,), ()))
    assert dep.skip_targets(0) == {0: 2, 1: 2} and dep.skip_targets(1) == {1: 2}
    assert dep.skip_targets(2) == {}
    assert DeploymentParameters.si(stages).skip_targets(0) == {}
    with pytest.raises(ParameterError, match=r"skipped_stages = \(\(2, 1\),\) is not allowed"):
        DeploymentParameters.si(stages, skipped_stages=((2, 1),))
    with pytest.raises(ParameterError, match="full-open stage 4 cannot be skipped"):
        DeploymentParameters.si(stages, skipped_stages=((4,),))


TRIGGERED = {"stages": [{"drag_area": 0.1, "trigger_altitude": "7000 ft", "fill_constant": 4},
                        {"drag_area": 0.3, "trigger_after": "4 s", "fill_constant": 2},
                        {"drag_area": 1.0, "trigger_altitude": "5000 ft", "fill_constant": 2,
                         "delays": ["0 s", "1 s"]}]}


def test_the_triggers_read_in_si_and_write_back():
    dep = _read(TRIGGERED).deployment
    assert dep.stages[0].trigger_altitude == pytest.approx(7000 * 0.3048)
    assert dep.stages[1].trigger_after == 4.0 and dep.stages[1].trigger_time is None
    assert dep.nominal_starts() == [None, None, None]
    for units in ("si", "us"):
        again = scenario_from_dict(tomllib.loads(scenario_to_toml(_read(TRIGGERED), units)))
        for a, b in zip(again.deployment.stages, dep.stages, strict=True):
            for name in DeploymentStage.TRIGGERS:
                assert getattr(a, name) == pytest.approx(getattr(b, name)), name
    timed = DeploymentParameters.si([{"drag_area": 0.1, "trigger_time": 1.0, "fill_constant": 1},
                                     {"drag_area": 1.0, "trigger_after": 2.5, "fill_constant": 1}])
    assert timed.nominal_starts() == [1.0, 3.5]


@pytest.mark.parametrize(("change", "message"), [
    (lambda d: d["stages"][1].update(trigger_time="3 s"),
     r"deployment.stages\[1\].trigger = \{'trigger_time': 3.0, 'trigger_after': 4.0\} is not "
     r"allowed: must be exactly one of trigger_time, trigger_after, trigger_altitude"),
    (lambda d: d["stages"][1].pop("trigger_after"), r"stages\[1\].trigger = \{\} is not"),
    (lambda d: d["stages"][0].update(trigger_after="1 s", trigger_altitude=None)
     or d["stages"][0].pop("trigger_altitude"),
     r"stages\[0\].trigger_after = 1.0 is not allowed: must be left out of the first stage"),
    (lambda d: d["stages"][1].update(trigger_after="0 s"),
     r"stages\[1\].trigger_after = '0 s' is not allowed: must be a finite number > 0"),
    (lambda d: d["stages"][2].update(trigger_altitude=5000),
     r"stages\[2\].trigger_altitude = 5000: a bare number has no unit"),
    (lambda d: d["stages"][2].update(trigger_altitude="5 s"), r"s is not a unit of length"),
    (lambda d: d["stages"][2].update(trigger_altitude="7000 ft"),
     r"stages\[2\].trigger_altitude = 2133.6.* must be below the trigger altitude of stage 1"),
    (lambda d: d["stages"][0].update(trigger_time="2 s", trigger_altitude=None)
     or d["stages"][0].pop("trigger_altitude") or d["stages"][2].update(
         trigger_time="5 s", trigger_altitude=None) or d["stages"][2].pop("trigger_altitude"),
     r"stages\[2\].trigger_time = 5.0 is not allowed: must be after the start of stage 2 "
     r"\(6 s from line stretch\)"),
])
def test_a_bad_trigger_is_refused_naming_the_stage_and_the_field(change, message):
    section = copy.deepcopy(TRIGGERED)
    change(section)
    with pytest.raises(ConfigError, match=message):
        _read(section)


def test_a_stage_takes_exactly_one_trigger():
    with pytest.raises(ParameterError, match="exactly one of trigger_time, trigger_after"):
        DeploymentStage(drag_area=1.0, trigger_time="1 s", trigger_altitude="1 km",
                        fill_constant=1.0)
    with pytest.raises(ParameterError, match=r"deployment.trigger = \{\}"):
        DeploymentStage.si(drag_area=1.0, fill_constant=1.0)
    with pytest.raises(ParameterError, match=r"deployment.stages\[1\].trigger = "
                                             r"\{'trigger_time': 1.0, 'trigger_after': 2.0\}"):
        DeploymentParameters.si([{"drag_area": 0.5, "trigger_time": 0.0, "fill_constant": 1},
                                 {"drag_area": 1.0, "trigger_time": 1.0, "trigger_after": 2.0,
                                  "fill_constant": 1}])
    with pytest.raises(ChutedynError, match="bare number"):
        DeploymentStage(drag_area=1.0, trigger_after=2.0, fill_constant=1.0)
    assert DeploymentStage(drag_area=1.0, trigger_altitude="1 km",
                           fill_constant=1.0).trigger_altitude == 1000.0


def test_the_first_stage_reads_writes_back_and_is_checked():
    section = copy.deepcopy(SECTION)
    section.update(first_stage=2, skipped_stages=None)
    section.pop("skipped_stages")
    scenario = _read(section)
    assert scenario.deployment.first_stage == 2 and _read(SECTION).deployment.first_stage == 1
    again = scenario_from_dict(tomllib.loads(scenario_to_toml(scenario, "si")))
    assert again.deployment.first_stage == 2
    assert "first_stage" not in scenario_to_toml(_read(SECTION))
    with pytest.raises(ConfigError, match=r"first_stage = 3 is not allowed: must be a stage "
                                          r"number in 1 \.\.\. 2"):
        _read({**section, "first_stage": 3})
    with pytest.raises(ConfigError, match=r"skipped_stages\[0\] = \[1\] is not allowed: must "
                                          r"be without stage 1 in a run from stage 2"):
        _read({**section, "skipped_stages": [[1], []]})
    waits = copy.deepcopy(TRIGGERED)
    waits["stages"][2].update(trigger_time="20 s", trigger_altitude=None)
    waits["stages"][2].pop("trigger_altitude")
    assert _read(waits).deployment.first_stage == 1
    with pytest.raises(ConfigError, match=r"stages\[2\].trigger_time = 20.0 is not allowed: "
                                          r"must be trigger_after or trigger_altitude in a run "
                                          r"from stage 2"):
        _read({**waits, "first_stage": 2})
