"""The explorer's page without a browser: its controls change what it shows."""

from __future__ import annotations

import importlib.util
import tomllib

import pytest

import chutedyn
from chutedyn.app.explorer import FIELDS, Explorer
from chutedyn.model.config import scenario_from_dict

#: Panel is imported by the first test that builds a page, not when the tests are collected:
#: the tests of both explorer files run in one worker process (pytest-xdist's group).
pytestmark = [pytest.mark.skipif(importlib.util.find_spec("panel") is None,
                                 reason="needs the explore extra (Panel)"),
              pytest.mark.xdist_group("explorer")]


def field(page, key):
    return page.widgets[[k for _, k, _ in FIELDS].index(key)]


def test_units_presets_reset_and_downloads():
    page = Explorer(chutedyn.preset("b"), "b")
    assert "value-L_L'>174.02<" in page.analysis.object
    assert "paper-L_L'>174.02<" in page.analysis.object
    page.units_switch.value = "si"
    inp, unit, _ = field(page, "riser_length")
    assert unit == "m" and float(inp.value) == pytest.approx(71.628)
    assert "value-L_L'>53.041<" in page.analysis.object  # 174.02 ft
    page.preset_select.value = "d"
    assert page.case == "d" and page.scenario.name == "d"
    field(page, "normal_force_slope")[0].value = "abc"
    message = field(page, "normal_force_slope")[2].object
    assert message.startswith("explore: aero.normal_force_slope = 'abc 1/rad': it does not "
                              "start with a number")
    page.reset_button.clicks += 1
    assert page.case == "b" and "value-L_L'>53.041<" in page.analysis.object
    assert field(page, "normal_force_slope")[2].object == ""
    toml = page._toml_file().read()
    assert scenario_from_dict(tomllib.loads(toml)).aero.normal_force_slope == pytest.approx(0.3)
    header = page._csv_file().read().splitlines()[0]
    assert header.startswith("t [s],theta [deg]") and "a_Q_b3 [m/s^2]" in header
    page.player.value = 100
    assert page.time_text.object.startswith("t = ")
