"""Engine and store without Dask: determinism, resumption, failed samples, identity checks."""

import json

import numpy as np
import pandas as pd
import pytest

from chutedyn.base.errors import ChutedynError
from chutedyn.montecarlo import ResultStore, load_study, run_montecarlo
from chutedyn.montecarlo.sampling import draw_inputs, evaluate, sample_seed
from chutedyn.montecarlo.store import MANIFEST, pending_chunks
from mc_helpers import write_config


@pytest.fixture
def study(tmp_path):
    return load_study(write_config(tmp_path))


def _run(study, out, n=60, seed=11, **kw):
    kw.setdefault("chunk_size", 16)
    return run_montecarlo(study, out, n, seed, scheduler="serial", **kw)


def test_results_do_not_depend_on_the_chunk_size(tmp_path, study):
    _run(study, tmp_path / "a", chunk_size=7)
    _run(study, tmp_path / "b", chunk_size=60)
    a, b = ResultStore(tmp_path / "a").read(), ResultStore(tmp_path / "b").read()
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    assert a["sample"].tolist() == list(range(60))
    assert a["seed"].is_unique


def test_a_sample_is_recomputed_from_its_seed_alone(tmp_path, study):
    _run(study, tmp_path / "a")
    df = ResultStore(tmp_path / "a").read()
    row = df.iloc[37]
    assert int(row["seed"]) == sample_seed(11, 37)
    again = evaluate(study, 11, 37)
    for col in df.columns:
        assert again[col] == row[col], col
    values = draw_inputs(study, int(row["seed"]))
    assert values["aero.normal_force_slope"] == row["aero.normal_force_slope [1/rad]"]


def test_another_seed_gives_other_samples(tmp_path, study):
    _run(study, tmp_path / "a", seed=1)
    _run(study, tmp_path / "b", seed=2)
    a, b = ResultStore(tmp_path / "a").read(), ResultStore(tmp_path / "b").read()
    assert not np.any(a["wind_speed [m/s]"].to_numpy() == b["wind_speed [m/s]"].to_numpy())


def test_interrupted_run_resumes_without_recomputing(tmp_path, study):
    out = tmp_path / "r"

    def stop_after_two(start, stop):
        if start >= 16:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        _run(study, out, on_chunk=stop_after_two)
    store = ResultStore(out)
    assert store.done_ranges() == [(0, 16), (16, 32)]
    before = {p.name: p.stat().st_mtime_ns for p in out.glob("part-*")}
    report = _run(study, out, chunk_size=5)  # another chunk size continues the same run
    assert (report.done_before, report.computed) == (32, 28)
    assert {p.name: p.stat().st_mtime_ns for p in out.glob("part-*")
            if p.name in before} == before  # finished parts are never rewritten
    _run(study, tmp_path / "whole")
    pd.testing.assert_frame_equal(store.read(), ResultStore(tmp_path / "whole").read(),
                                  check_exact=True)
    assert _run(study, out).computed == 0  # nothing left to do
    assert _run(study, out, n=70).computed == 10  # more samples extend the run


def test_the_store_records_config_seed_and_version(tmp_path, study):
    import pyarrow.parquet as pq

    from chutedyn import __version__

    _run(study, tmp_path / "a")
    manifest = json.loads((tmp_path / "a" / MANIFEST).read_text())
    assert manifest["seed"] == 11 and manifest["version"] == __version__
    assert "[montecarlo]" in manifest["config"]["mc.toml"]
    part = next((tmp_path / "a").glob("part-*.parquet"))
    assert json.loads(pq.read_schema(part).metadata[b"chutedyn"]) == manifest


def test_a_store_of_another_run_is_refused(tmp_path, study):
    _run(study, tmp_path / "a", seed=1)
    with pytest.raises(ChutedynError, match="seed"):
        _run(study, tmp_path / "a", seed=2)
    other = load_study(write_config(tmp_path, extra='"aero.trim_angle" = "12 deg"\n',
                                    name="other.toml"))
    with pytest.raises(ChutedynError, match="digest"):
        _run(other, tmp_path / "a", seed=1)
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "x.txt").write_text("x")
    with pytest.raises(ChutedynError, match="not empty"):
        _run(study, tmp_path / "junk")


def test_stale_temporary_parts_are_ignored_and_removed(tmp_path, study):
    out = tmp_path / "a"
    _run(study, out, n=16)
    (out / ".part-0000000016-0000000032.123.tmp").write_bytes(b"half a file")
    assert ResultStore(out).done_count() == 16
    _run(study, out, n=32)
    assert not list(out.glob(".*.tmp"))
    assert ResultStore(out).read()["sample"].tolist() == list(range(32))


@pytest.mark.parametrize("key, column, line, allowed", [
    ("aero.axial_force_coefficient", "aero.axial_force_coefficient [-]",
     'aero.axial_force_coefficient = { distribution = "normal", mean = 0.1, std = 0.2 }',
     "> 0"),
    ("wind_speed", "wind_speed [m/s]",  # a runner input (its Quantity's check)
     'wind_speed = { distribution = "normal", mean = "0 ft/s", std = "10 ft/s" }', ">= 0"),
])
def test_samples_with_forbidden_values_are_recorded_not_dropped(tmp_path, key, column, line,
                                                                 allowed):
    cfg = write_config(tmp_path)
    kept = [ln for ln in cfg.read_text().splitlines() if not ln.startswith(f"{key} =")]
    cfg.write_text("\n".join(kept) + f"\n{line}\n")
    _run(load_study(cfg), tmp_path / "a", n=40)
    df = ResultStore(tmp_path / "a").read()
    bad = df[column] < 0 if allowed == ">= 0" else df[column] <= 0
    assert bad.any() and (~bad).any()
    assert (df.loc[bad, "status"].str.contains(f"{key} = .* is not allowed: must be a finite "
                                               f"number {allowed}")).all()
    assert df.loc[bad, "horizontal_speed [m/s]"].isna().all()
    assert (df.loc[~bad, "status"] == "ok").all()


@pytest.mark.parametrize("args, match", [
    ({"samples": 0}, "samples"), ({"seed": -1}, "seed"), ({"chunk_size": 0}, "chunk_size = 0"),
    ({"workers": 0}, "workers")])
def test_bad_run_arguments(tmp_path, study, args, match):
    kw = {"samples": 10, "seed": 1, "chunk_size": 5, **args}
    with pytest.raises(ChutedynError, match=match):
        run_montecarlo(study, tmp_path / "a", kw.pop("samples"), kw.pop("seed"),
                       scheduler="serial", **kw)


def test_unknown_scheduler(tmp_path, study):
    with pytest.raises(ChutedynError, match="scheduler"):
        run_montecarlo(study, tmp_path / "a", 10, 1, scheduler="nowhere")


def test_pending_chunks_cover_the_gaps_exactly():
    assert pending_chunks([], 10, 4) == [(0, 4), (4, 8), (8, 10)]
    assert pending_chunks([(0, 4), (8, 10)], 10, 3) == [(4, 7), (7, 8)]
    assert pending_chunks([(2, 4)], 12, 5) == [(0, 2), (4, 9), (9, 12)]
    assert pending_chunks([(0, 4)], 3, 3) == []


def test_auto_runs_a_small_study_in_this_process(tmp_path, study):
    """Chunks that take less than the cluster's start here are not sent to one: the run
    is serial, with the serial run's samples."""
    auto = run_montecarlo(study, tmp_path / "auto.parquet", 40, 3, chunk_size=10)
    run_montecarlo(study, tmp_path / "serial.parquet", 40, 3, chunk_size=10,
                   scheduler="serial")
    assert (auto.scheduler, auto.workers, auto.computed) == ("auto (serial)", 1, 40)
    pd.testing.assert_frame_equal(ResultStore(tmp_path / "auto.parquet").read(),
                                  ResultStore(tmp_path / "serial.parquet").read())


def test_auto_does_not_count_the_first_samples_loading_as_the_cost_of_a_sample(
        tmp_path, study, monkeypatch):
    """A process's first sample pays once for loading the compiled model: auto measures a
    sample's cost after it, so a run whose chunks take far less than the cluster's start
    stays in this process however long that load took."""
    import time

    import chutedyn.montecarlo.engine as engine
    from chutedyn.montecarlo.runners import Runner
    from chutedyn.montecarlo.spec import MonteCarloSpec, Study

    loaded = []

    def slow_first(scenario, inputs, seed):
        if not loaded:
            loaded.append(True)
            time.sleep(1.0)
        return study.spec.runner.function(scenario, inputs, seed)

    runner = study.spec.runner
    loading = Runner(runner.name, slow_first, runner.inputs, runner.outputs,
                     runner.settings, runner.sections)
    slow = Study(study.scenario, MonteCarloSpec(loading, study.spec.inputs), study.texts)
    # Counted in the first chunk's 10 samples, the load would make the 30 left worth
    # 30 x 0.1 s / 2 = 1.5 s on a cluster of two.
    monkeypatch.setattr(engine, "AUTO_CLUSTER_SECONDS", 0.5)
    report = run_montecarlo(slow, tmp_path / "r.parquet", 40, 3, chunk_size=10, workers=2)
    assert loaded and (report.scheduler, report.computed) == ("auto (serial)", 40)


def test_auto_without_dask_stays_in_this_process(tmp_path, study, monkeypatch):
    """Without the montecarlo extra (no distributed), auto never starts a cluster, however
    long the run."""
    import importlib.util

    import chutedyn.montecarlo.engine as engine

    real = importlib.util.find_spec
    monkeypatch.setattr(engine, "AUTO_CLUSTER_SECONDS", 0.0)
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "distributed" else real(name, *a))
    report = run_montecarlo(study, tmp_path / "r.parquet", 30, 3, chunk_size=10)
    assert report.scheduler == "auto (serial)" and report.computed == 30


def test_a_samples_model_warnings_are_not_shown(tmp_path, study, recwarn):
    """A model warning about one sample (a cluster that turns, ...) is not printed: the row
    is the same quiet row in this process as in a worker."""
    from chutedyn.base.errors import ChutedynWarning
    from chutedyn.montecarlo.runners import Runner
    from chutedyn.montecarlo.spec import MonteCarloSpec, Study

    def noisy(scenario, inputs, seed):
        import warnings

        warnings.warn("about this sample", ChutedynWarning, stacklevel=2)
        return study.spec.runner.function(scenario, inputs, seed)

    runner = study.spec.runner
    loud = Runner(runner.name, noisy, runner.inputs, runner.outputs, runner.settings,
                  runner.sections)
    quiet = Study(study.scenario, MonteCarloSpec(loud, study.spec.inputs), study.texts)
    run_montecarlo(quiet, tmp_path / "r.parquet", 5, 1, scheduler="serial")
    assert not [w for w in recwarn if issubclass(w.category, ChutedynWarning)]
    assert ResultStore(tmp_path / "r.parquet").read()["status"].eq("ok").all()
