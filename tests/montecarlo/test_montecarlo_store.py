"""Tampered results folders: every part is checked; damage is reported by name, set aside and
recomputed on resume, counted as missing by summarize; a damaged manifest exits with 2."""

import json
import shutil

import pandas as pd
import pyarrow.parquet as pq
import pytest

from chutedyn.montecarlo import ResultStore, load_study, run_montecarlo
from chutedyn.montecarlo.sampling import evaluate_chunk
from chutedyn.montecarlo.store import MANIFEST, part_name
from chutedyn.montecarlo.summary import summarize
from mc_helpers import write_config

N, SEED, CHUNK = 60, 11, 16
#: The part every tampering below damages, and its samples.
VICTIM = part_name(16, 32)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Clean serial runs: ``SEED``, another seed, another study (same N and chunks)."""
    d = tmp_path_factory.mktemp("runs")
    config = write_config(d)
    other = write_config(d, extra='"aero.trim_angle" = "12 deg"\n', name="other.toml")
    for name, cfg, seed in (("clean", config, SEED), ("seed", config, SEED + 1),
                            ("study", other, SEED)):
        run_montecarlo(load_study(cfg), d / name, N, seed, chunk_size=CHUNK,
                       scheduler="serial")
    return d


@pytest.fixture
def folder(runs, tmp_path):
    """A copy of the clean run, to tamper with."""
    return shutil.copytree(runs / "clean", tmp_path / "r.parquet")


def _resume(cli, runs, out):
    return cli("montecarlo", runs / "mc.toml", "--samples", N, "--seed", SEED, "--chunk-size",
               CHUNK, "--out", out, "--scheduler", "serial", "--no-progress")


def _truncate(part, runs):
    part.write_bytes(part.read_bytes()[: part.stat().st_size // 2])


def _flip_a_byte(part, runs):
    """Flip the last byte of the data page of the ``horizontal_speed`` column."""
    meta = pq.ParquetFile(part).metadata.row_group(0)
    col = next(meta.column(i) for i in range(meta.num_columns)
               if meta.column(i).path_in_schema.startswith("horizontal_speed"))
    data = bytearray(part.read_bytes())
    data[col.data_page_offset + col.total_compressed_size - 1] ^= 0xFF
    part.write_bytes(bytes(data))


def _without_manifest(part, runs):
    pq.write_table(pq.read_table(part).replace_schema_metadata(None), part)


def _overlapping(part, runs):
    """A sound part of this very run, samples 8..23: they are in parts 0-16 and 16-32."""
    study = load_study(runs / "mc.toml")
    ResultStore(part.parent).write_part(evaluate_chunk(study, SEED, 8, 24), 8, 24)


#: name: (tampering of the folder's VICTIM part, the damaged part, words of the reason,
#: samples then missing)
TAMPERINGS = {
    "part of another seed": (lambda p, r: shutil.copy(r / "seed" / VICTIM, p), VICTIM,
                             "from another run (seed = 12, this folder's run has 11)", 16),
    "part of another study": (lambda p, r: shutil.copy(r / "study" / VICTIM, p), VICTIM,
                              "from another run (digest = ", 16),
    "renamed part": (lambda p, r: shutil.copy(p.parent / part_name(0, 16), p), VICTIM,
                     "holds samples 0..15 in 16 rows, its name says 16..31", 16),
    "truncated part": (_truncate, VICTIM, "unreadable (", 16),
    "zero-byte part": (lambda p, r: p.write_bytes(b""), VICTIM, "unreadable (", 16),
    "garbage part": (lambda p, r: p.write_bytes(b"\x00garbage" * 999), VICTIM,
                     "unreadable (", 16),
    "a byte flipped": (_flip_a_byte, VICTIM, "unreadable (", 16),
    "part without manifest": (_without_manifest, VICTIM,
                              "carries no readable chutedyn manifest", 16),
    "overlapping part": (_overlapping, part_name(8, 24),
                         "overlaps part-0000000000-0000000016.parquet", 0),
}


@pytest.fixture(params=list(TAMPERINGS))
def tampered(request, runs, folder):
    """(folder, damaged part, words of the reason, samples missing) of each tampering."""
    tamper, damaged, reason, missing = TAMPERINGS[request.param]
    tamper(folder / VICTIM, runs)
    return folder, folder / damaged, reason, missing


def test_summarize_reports_a_damaged_part_and_never_counts_a_sample_twice(tampered, runs):
    out, part, reason, missing = tampered
    s = summarize(out)
    assert [(d.path, d.reason[:len(reason)]) for d in s.damaged] == [(part, reason)]
    assert s.missing == missing and s.samples == N - missing
    assert s.data["sample"].is_unique
    clean = ResultStore(runs / "clean").read()
    kept = clean[clean["sample"].isin(s.data["sample"])].reset_index(drop=True)
    pd.testing.assert_frame_equal(ResultStore(out).read(), kept, check_exact=True)


def test_resume_sets_a_damaged_part_aside_and_recomputes_it(tampered, runs, cli):
    out, part, reason, missing = tampered
    code, stdout, err = _resume(cli, runs, out)
    assert code == 0, err
    aside = out / f".damaged-{part.name}"
    [line] = err.splitlines()
    assert line.startswith(f"damaged part {part}: {reason}")
    assert line.endswith(f"; set aside as {aside.name}, its samples are computed again")
    assert aside.exists()
    assert f"{N - missing} already done, {missing} computed" in stdout
    pd.testing.assert_frame_equal(ResultStore(out).read(), ResultStore(runs / "clean").read(),
                                  check_exact=True)
    again = summarize(out)
    assert (again.missing, again.damaged, again.samples) == (0, [], N)


def test_a_part_damaged_twice_keeps_both_copies(runs, folder, cli):
    for _ in range(2):
        (folder / VICTIM).write_bytes(b"")
        assert _resume(cli, runs, folder)[0] == 0
    assert {p.name for p in folder.glob(".damaged-*")} == {f".damaged-{VICTIM}",
                                                           f".damaged-2-{VICTIM}"}


def test_summarize_command_names_damaged_parts_and_counts_missing_samples(runs, folder, cli,
                                                                          tmp_path):
    (folder / VICTIM).write_bytes(b"")
    (folder / part_name(48, 60)).unlink()  # a gap: never computed
    code, out, err = cli("montecarlo", "summarize", folder, "--plots", tmp_path / "s",
                         "--format", "json")
    [line] = err.splitlines()
    assert code == 0 and line.startswith(f"damaged part {folder / VICTIM}: unreadable (")
    assert line.endswith("; its samples are counted as missing")
    summary = json.loads(out)
    assert (summary["samples"], summary["missing"]) == (N - 16 - 12, 28)
    assert summary["damaged"][0]["part"] == str(folder / VICTIM)


def test_summarize_counts_the_samples_a_run_still_has_to_compute(runs, tmp_path):
    study = load_study(runs / "mc.toml")

    def stop(start, stop):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt, match=f"16 of {N} samples saved"):
        run_montecarlo(study, tmp_path / "r", N, SEED, chunk_size=CHUNK, scheduler="serial",
                       on_chunk=stop)
    assert summarize(tmp_path / "r").missing == N - 16


def _without_digest(m):
    del m["digest"]
    return json.dumps(m)


#: name: (manifest text from the good manifest, words of the error)
MANIFESTS = {
    "empty": (lambda m: "", "damaged manifest: not valid JSON (Expecting value"),
    "invalid JSON": (lambda m: json.dumps(m)[:-9], "damaged manifest: not valid JSON ("),
    "missing key": (_without_digest, "damaged manifest: entry 'digest' is missing"),
    "not an object": (lambda m: "[1, 2]", "damaged manifest: a JSON object is expected"),
    "wrong type": (lambda m: json.dumps({**m, "outputs": 3}),
                   "damaged manifest: entry 'outputs' is not a JSON dict"),
    "unknown kind": (lambda m: json.dumps({**m, "outputs": {"x": {"kind": "mood"}}}),
                     "damaged manifest: output 'x' has no known kind"),
    "not UTF-8": (lambda m: "\udcff", "not UTF-8 text"),
}


@pytest.mark.parametrize("command", ["summarize", "resume"])
@pytest.mark.parametrize("damage", list(MANIFESTS))
def test_a_damaged_manifest_exits_with_2_naming_it(runs, folder, cli, command, damage):
    path = folder / MANIFEST
    text, words = MANIFESTS[damage]
    path.write_bytes(text(json.loads(path.read_text())).encode("utf-8", "surrogateescape"))
    if command == "summarize":
        code, _, err = cli("montecarlo", "summarize", folder)
    else:
        code, _, err = _resume(cli, runs, folder)
    assert code == 2
    assert err.startswith(f"chutedyn montecarlo: error: {path}: {words}"), err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_no_sound_part_is_an_error_naming_the_damaged_ones(folder, cli):
    for p in folder.glob("part-*"):
        p.write_bytes(b"")
    code, _, err = cli("montecarlo", "summarize", folder)
    assert code == 2 and "no finished samples yet" in err and "and 1 more" in err
    assert f"{folder / part_name(0, 16)}: unreadable" in err and "Traceback" not in err


def test_parts_carry_page_checksums(folder):
    _flip_a_byte(folder / VICTIM, None)
    with pytest.raises(OSError, match="CRC checksum verification failed"):
        pq.ParquetFile(folder / VICTIM, page_checksum_verification=True).read()
