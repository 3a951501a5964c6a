"""The [montecarlo] section and its distributions: good input draws right, bad input exits 2."""

import numpy as np
import pytest

from chutedyn.base.errors import ChutedynError
from chutedyn.montecarlo import Runner, load_study
from chutedyn.montecarlo.distributions import Fixed, Normal, Triangular, TruncatedNormal, Uniform
from mc_helpers import write_config

FT = 0.3048


def test_inputs_are_parsed_with_units(tmp_path):
    study = load_study(write_config(tmp_path))
    inputs = study.spec.inputs
    assert inputs["height"] == Fixed(pytest.approx(1000 * FT))
    assert isinstance(inputs["aero.normal_force_slope"], Normal)  # quoted key
    assert isinstance(inputs["aero.damping_total"], Uniform)  # dotted TOML key
    w = inputs["wind_speed"]
    assert isinstance(w, Triangular) and w.high == pytest.approx(30 * FT)
    s = inputs["initial_swing_angle"]
    assert isinstance(s, TruncatedNormal) and s.high == pytest.approx(np.radians(10))
    assert study.spec.varied == sorted(study.spec.varied)
    assert "height" not in study.spec.varied


def test_a_separate_distributions_file(tmp_path):
    cfg = write_config(tmp_path)
    text = cfg.read_text()
    scenario, mc = text.split("[montecarlo]")
    (tmp_path / "scenario.toml").write_text(scenario)
    (tmp_path / "dist.toml").write_text("[montecarlo]" + mc)
    a = load_study(tmp_path / "scenario.toml", tmp_path / "dist.toml")
    b = load_study(cfg)
    assert a.digest() == b.digest()


@pytest.mark.parametrize("dist", [
    Normal(2.0, 0.5), Uniform(-1.0, 3.0), Triangular(0.0, 1.0, 4.0),
    TruncatedNormal(0.0, 1.0, -0.5, 2.0), TruncatedNormal(0.0, 1.0, 3.0, 4.0),
    TruncatedNormal(0.0, 1.0, -40.0, -39.0)])
def test_draws_follow_their_distribution(dist):
    from scipy import stats

    rng = np.random.default_rng(5)
    x = np.array([dist.draw(rng) for _ in range(4000)])
    d = dist.describe()
    frozen = {
        "normal": lambda: stats.norm(d["mean"], d["std"]),
        "uniform": lambda: stats.uniform(d["low"], d["high"] - d["low"]),
        "triangular": lambda: stats.triang((d["mode"] - d["low"]) / (d["high"] - d["low"]),
                                           d["low"], d["high"] - d["low"]),
        "truncated_normal": lambda: stats.truncnorm((d["low"] - d["mean"]) / d["std"],
                                                    (d["high"] - d["mean"]) / d["std"],
                                                    d["mean"], d["std"]),
    }[d["distribution"]]()
    assert stats.kstest(x, frozen.cdf).pvalue > 1e-3
    if "low" in d:
        assert x.min() >= d["low"] and x.max() <= d["high"]


BAD = [
    ('wind_speed = { distribution = "normal", mean = "10 ft/s", std = "-1 ft/s" }',
     "montecarlo.inputs.wind_speed.std must be > 0"),
    ('"aero.normal_force_slope" = { distribution = "uniform", low = "1 1/rad", '
     'high = "0.5 1/rad" }', "montecarlo.inputs.aero.normal_force_slope: low must be < high"),
    ('wind_speed = { distribution = "truncated_normal", mean = "1 ft/s", std = "1 ft/s", '
     'low = "5 ft/s", high = "2 ft/s" }', "montecarlo.inputs.wind_speed: low must be < high"),
    ('wind_speed = { distribution = "triangular", low = "0 ft/s", mode = "9 ft/s", '
     'high = "5 ft/s" }', "montecarlo.inputs.wind_speed.mode must lie within"),
    ('"aero.bogus" = "1 1/rad"', "unknown input montecarlo.inputs.aero.bogus"),
    ('gust = "1 ft/s"', "unknown input montecarlo.inputs.gust"),
    ('wind_speed = { distribution = "lognormal", mean = "1 ft/s" }',
     "montecarlo.inputs.wind_speed.distribution = 'lognormal' is not known"),
    ('wind_speed = { distribution = "normal", mean = "1 ft/s" }',
     "montecarlo.inputs.wind_speed: a normal distribution needs mean, std; std is missing"),
    ('wind_speed = { distribution = "normal", mean = "1 ft/s", std = "1 ft/s", sigma = 2 }',
     "unknown key montecarlo.inputs.wind_speed.sigma"),
    ('wind_speed = { distribution = "normal", mean = "1 deg", std = "1 ft/s" }',
     "montecarlo.inputs.wind_speed.mean = '1 deg'"),
    ('"system.parachute_count" = { distribution = "uniform", low = 1, high = 3 }',
     "montecarlo.inputs.system.parachute_count is a count"),
]


#: Fixed values their key or runner input does not allow: refused when the study is loaded.
OUT_OF_RANGE = [
    ('height = "-100 ft"',
     "montecarlo.inputs.height = '-100 ft' is not allowed: must be a finite number > 0"),
    ('air_density = "0 slug/ft^3"',
     "montecarlo.inputs.air_density = '0 slug/ft^3' is not allowed: must be a finite number > 0"),
    ('final_window = "0 s"',
     "montecarlo.inputs.final_window = '0 s' is not allowed: must be a finite number > 0"),
    ('wind_speed = "-1 ft/s"',
     "montecarlo.inputs.wind_speed = '-1 ft/s' is not allowed: must be a finite number >= 0"),
    ('"aero.axial_force_coefficient" = -0.5', "montecarlo.inputs.aero.axial_force_coefficient "
     "= -0.5 is not allowed: must be a finite number > 0"),
    ('"system.parachute_count" = 2.5', "montecarlo.inputs.system.parachute_count = 2.5 is not "
     "allowed: must be a whole number >= 1"),
]


@pytest.mark.parametrize("line, message", BAD + OUT_OF_RANGE)
def test_bad_inputs_exit_2_naming_the_key(tmp_path, cli, line, message):
    cfg = write_config(tmp_path)
    text = cfg.read_text()
    key = line.split("=")[0].strip().strip('"')
    # replace the input's own line if it has one, else add the line
    lines = [ln for ln in text.splitlines() if ln.split("=")[0].strip().strip('"') != key]
    cfg.write_text("\n".join(lines) + "\n" + line + "\n")
    code, _, err = cli("montecarlo", cfg, "--samples", 5, "--seed", 1, "--out",
                       tmp_path / "o.parquet", "--scheduler", "serial", "--no-progress")
    assert code == 2
    assert message in err
    assert not (tmp_path / "o.parquet").exists()


@pytest.mark.parametrize("edit, message", [
    (lambda t: t.replace('height = "1000 ft"\n', ""),
     "missing input montecarlo.inputs.height"),
    (lambda t: t.replace('runner = "linear-landing"', 'runner = "nope"'),
     "montecarlo.runner: runner 'nope' is not known"),
    (lambda t: t.replace('runner = "linear-landing"', 'runner = "mc_helpers:DELAY"'),
     "is a float, not a chutedyn.montecarlo.Runner"),
    (lambda t: t.replace('runner = "linear-landing"', 'runner = "linear-landing"\nsamples = 3'),
     "unknown key montecarlo.samples"),
    (lambda t: t.split("[montecarlo]")[0], "missing section [montecarlo]"),
])
def test_bad_montecarlo_sections(tmp_path, cli, edit, message):
    cfg = write_config(tmp_path)
    cfg.write_text(edit(cfg.read_text()))
    code, _, err = cli("montecarlo", cfg, "--samples", 5, "--seed", 1, "--out",
                       tmp_path / "o.parquet", "--scheduler", "serial")
    assert code == 2
    assert message in err


def test_cli_usage_errors(tmp_path, cli):
    cfg = write_config(tmp_path)
    assert "--seed is required" in cli("montecarlo", cfg, "--samples", 5, "--out",
                                       tmp_path / "o")[2]
    assert "did you mean" in cli("montecarlo", cfg, "extra")[2]
    assert "needs a RESULTS folder" in cli("montecarlo", "summarize")[2]


def test_a_registered_runner_is_found_by_name(tmp_path):
    from chutedyn.montecarlo import register_runner, resolve_runner, runner_names
    from mc_helpers import SLOW

    assert resolve_runner("linear-landing").name == "linear-landing"
    mine = Runner("registered-slow-landing", SLOW.function, SLOW.inputs, SLOW.outputs)
    assert register_runner(mine) is mine
    assert resolve_runner("registered-slow-landing") is mine
    assert "registered-slow-landing" in runner_names()
    study = load_study(write_config(tmp_path, runner="registered-slow-landing"))
    assert study.spec.runner is mine
    other = Runner("registered-slow-landing", SLOW.function, SLOW.inputs, {})
    with pytest.raises(ChutedynError, match="registered already"):
        register_runner(other)
    assert register_runner(other, replace=True) is other
    with pytest.raises(ChutedynError, match="not a chutedyn.montecarlo.Runner"):
        register_runner(print)


def test_a_runner_is_found_by_an_installed_entry_point(monkeypatch):
    from importlib.metadata import EntryPoint

    from chutedyn.montecarlo import registry

    points = [EntryPoint("entry-slow", "mc_helpers:SLOW", registry.ENTRY_POINT_GROUP),
              EntryPoint("entry-broken", "mc_helpers:nothing", registry.ENTRY_POINT_GROUP)]

    def entry_points(group, name=None):
        return [p for p in points if p.group == group and name in (None, p.name)]

    monkeypatch.setattr(registry, "entry_points", entry_points)
    from mc_helpers import SLOW

    assert registry.resolve_runner("entry-slow") is SLOW
    assert "entry-slow" in registry.runner_names()
    with pytest.raises(ChutedynError, match="'entry-broken' cannot be loaded"):
        registry.resolve_runner("entry-broken")
