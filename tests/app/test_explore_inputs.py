"""The explorer's fields without a browser: an invalid or empty field shows its error and
clears the results (nothing stale), warnings show beside their field, the start altitude
follows the unit system, the wind from due west runs, and no deprecated Panel API is used.
"""

from __future__ import annotations

import importlib.util
import warnings

import pytest

import chutedyn
from chutedyn.app.explorer import COLORS, FIELDS, Explorer

#: Panel is imported by the first test that builds a page, not when the tests are collected:
#: the tests of both explorer files run in one worker process (pytest-xdist's group).
pytestmark = [pytest.mark.skipif(importlib.util.find_spec("panel") is None,
                                 reason="needs the explore extra (Panel)"),
              pytest.mark.xdist_group("explorer")]


def field(page, key):
    return page.widgets[[k for _, k, _ in FIELDS].index(key)]


def results_shown(page) -> bool:
    return ("value-L_L" in page.analysis.object and len(page.src_theta.data["t"]) > 0
            and len(page.src_acc.data["t"]) > 0 and not page.download_csv.disabled
            and not page.mb_button.disabled)


def results_cleared(page) -> bool:
    return ("No results" in page.analysis.object and "value-L_L" not in page.analysis.object
            and len(page.src_theta.data["t"]) == 0 and len(page.src_acc.data["t"]) == 0
            and len(page.src_traj.data["PL_x"]) == 0 and len(page.src_points.data["x"]) == 0
            and page.download_csv.disabled and page.download_toml.disabled
            and page.mb_button.disabled)


@pytest.mark.parametrize(("key", "typed", "words"), [
    ("normal_force_slope", "0.51.0", ["aero.normal_force_slope = '0.51.0 1/rad'",
                                      "more than one number"]),
    ("riser_length", "", ["system.riser_length = ''", "L, riser length [ft]", "empty",
                          "enter a number in ft"]),
    ("riser_length", "2*3", ["system.riser_length = '2*3 ft'", "more than one number"]),
    ("axial_force_coefficient", "", ["aero.axial_force_coefficient = ''", "empty"]),
    ("riser_length", "-5", ["system.riser_length = '-5 ft' is not allowed"]),
])
def test_an_invalid_field_clears_the_results_until_it_is_valid(key, typed, words):
    page = Explorer(chutedyn.preset("b"), "b")
    assert results_shown(page)
    before = page.scenario
    inp, _, err = field(page, key)
    good = inp.value
    inp.value = typed
    for w in words:
        assert w in err.object, err.object
    assert results_cleared(page)
    assert page.scenario is before  # the invalid value never became the scenario
    page.player.value = 50  # the sketch is not drawn from the cleared results
    assert len(page.src_points.data["x"]) == 0
    inp.value = good
    assert err.object == "" and results_shown(page)
    assert "value-L_L'>174.02<" in page.analysis.object


def test_a_suspicious_value_warns_beside_its_field_and_still_runs():
    page = Explorer(chutedyn.preset("b"), "b")
    inp, _, err = field(page, "trim_angle")
    inp.value = "40"
    assert "warning: aero.trim_angle = '40 deg' is above 30 deg" in err.object
    assert results_shown(page)
    assert page.scenario.aero.trim_angle == pytest.approx(0.6981317, rel=1e-6)


def test_the_start_altitude_is_in_the_unit_system():
    page = Explorer(chutedyn.preset("b"), "b", units="si")
    assert page.mb_altitude.value == "1371.6 m"
    page.units_switch.value = "us"
    assert page.mb_altitude.value == "4500 ft"
    page.mb_altitude.value = "1000 m"
    page.units_switch.value = "si"
    assert page.mb_altitude.value == "1000 m"
    assert Explorer(chutedyn.preset("b"), "b").mb_altitude.value == "4500 ft"


def test_a_bad_start_altitude_is_named_not_raised():
    import asyncio

    page = Explorer(chutedyn.preset("b"), "b")
    page.mb_altitude.value = "ft"
    asyncio.run(page._on_run(None))
    assert "start altitude = 'ft'" in page.mb_status.object
    assert "no number" in page.mb_status.object


def test_the_colours_are_all_different():
    assert len(set(COLORS)) == len(COLORS) == 6
    page = Explorer(chutedyn.preset("b"), "b")
    colors = [r.glyph.line_color for r in page.fig_acc.renderers]
    assert len(set(colors)) == len(colors) == 6


def test_no_deprecated_panel_api():
    with warnings.catch_warnings(record=True) as got:
        warnings.simplefilter("always")
        page = Explorer(chutedyn.preset("b"), "b")
        page.units_switch.value = "si"
    # Panel attributes its deprecation warnings to the caller: the explorer
    deprecated = [str(w.message) for w in got
                  if issubclass(w.category, DeprecationWarning | PendingDeprecationWarning)
                  and w.filename.endswith("explorer.py")]
    assert deprecated == []


def test_wind_from_due_west_runs_the_multibody_button(tmp_path):
    import asyncio

    path = tmp_path / "west.toml"
    path.write_text(chutedyn.scenario_to_toml(chutedyn.preset("b")) + "\n[environment]\n"
                    'wind_speed = "5 m/s"\nwind_from = "270 deg"\n')
    page = Explorer(chutedyn.load_scenario(path))
    page.mb_until.value = "2"
    asyncio.run(page._on_run(None))
    assert "done" in page.mb_status.object, page.mb_status.object
