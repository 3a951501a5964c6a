"""Summaries: intervals against closed forms, limits, percentiles, the summarize command."""

import json
import math

import numpy as np
import pytest

from chutedyn.errors import ChutedynError
from chutedyn.montecarlo import ResultStore, load_study, run_montecarlo
from chutedyn.montecarlo.summary import interval, parse_limit, summarize
from mc_helpers import write_config

OUTPUTS = {"horizontal_speed": {"kind": "velocity"}, "max_swing_final": {"kind": "angle"}}


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    d = tmp_path_factory.mktemp("mc")
    run_montecarlo(load_study(write_config(d)), d / "r.parquet", 120, 5, chunk_size=40,
                   scheduler="serial", progress=False)
    return d / "r.parquet"


def test_clopper_pearson_at_the_ends_is_closed_form():
    n, a = 50, 0.05
    lo, hi = interval(0, n, 1 - a)
    assert lo == 0 and hi == pytest.approx(1 - (a / 2) ** (1 / n))
    lo, hi = interval(n, n, 1 - a)
    assert hi == 1 and lo == pytest.approx((a / 2) ** (1 / n))


def test_wilson_matches_its_formula():
    k, n, z = 7, 40, 1.959963984540054
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    assert interval(k, n, 0.95, "wilson") == pytest.approx((centre - half, centre + half))


def test_intervals_cover_the_estimate_and_narrow_with_n():
    for method in ("clopper-pearson", "wilson"):
        lo1, hi1 = interval(10, 100, method=method)
        lo2, hi2 = interval(100, 1000, method=method)
        assert lo1 < 0.1 < hi1 and lo2 < 0.1 < hi2
        assert hi2 - lo2 < hi1 - lo1


def test_limits_parse_with_units():
    lim = parse_limit("horizontal_speed>10ft/s", OUTPUTS)
    assert (lim.name, lim.op) == ("horizontal_speed", ">")
    assert lim.value == pytest.approx(3.048)
    assert parse_limit(" max_swing_final >= 15 deg", OUTPUTS).value == pytest.approx(
        np.radians(15))


@pytest.mark.parametrize("text, match", [
    ("horizontal_speed~10ft/s", "expected NAME>VALUE"),
    ("tilt>5deg", "unknown output 'tilt'"),
    ("horizontal_speed>10deg", "not a unit of velocity"),
])
def test_bad_limits(text, match):
    with pytest.raises(ChutedynError, match=match):
        parse_limit(text, OUTPUTS)


def test_summary_counts_and_percentiles_match_the_data(results):
    s = summarize(results, ["horizontal_speed>10ft/s", "max_swing_final<=2deg"])
    df = ResultStore(results).read()
    v = df["horizontal_speed [m/s]"].to_numpy()
    e = s.exceedance[0]
    assert (e["k"], e["n"]) == (int(np.sum(v > 3.048)), 120)
    assert e["low"] <= e["p"] <= e["high"]
    assert s.percentiles.loc["horizontal_speed", "p50"] == pytest.approx(np.median(v))
    us = s.percentiles_in("us")
    assert us.loc["horizontal_speed", "unit"] == "ft/s"
    assert us.loc["horizontal_speed", "p50"] == pytest.approx(np.median(v) / 0.3048)


def test_summarize_command_writes_figures_and_tables(results, tmp_path, cli):
    code, out, _ = cli("montecarlo", "summarize", results, "--limit", "horizontal_speed>10ft/s",
                       "--limit", "max_swing_final>5deg", "--interval", "wilson", "--plots",
                       tmp_path / "s")
    assert code == 0
    assert "P(horizontal_speed>10ft/s)" in out and "wilson" in out
    for f in ("histograms.png", "swing_vs_horizontal_speed.png", "footprint.png",
              "percentiles.csv", "summary.json"):
        assert (tmp_path / "s" / f).stat().st_size > 0
    summary = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert summary["seed"] == 5 and len(summary["exceedance"]) == 2


def test_summarize_errors(results, tmp_path, cli):
    code, _, err = cli("montecarlo", "summarize", results, "--limit", "bogus>1")
    assert code == 2 and "unknown output 'bogus'" in err
    code, _, err = cli("montecarlo", "summarize", tmp_path)
    assert code == 2 and "not a chutedyn Monte Carlo result" in err
