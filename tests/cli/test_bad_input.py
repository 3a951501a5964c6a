"""Bad input at the front door: every subcommand that reads a file, a flag or a quantity.

Each row is one hostile but fair input. The command must exit with code 2 and one message
that names the offender (file, flag, key or column) and, where there is one, the value;
never a traceback, a hang, or an output file under the requested name.
"""

from __future__ import annotations

import faulthandler
import signal
from pathlib import Path

import pytest

from chutedyn.cli import main
from chutedyn.montecarlo import load_study, run_montecarlo
from mc_helpers import config_text

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "src" / "chutedyn" / "data"
DROP = DATA / "drop_test.csv"

#: No row may take longer [s] (an exponent bomb used to hang).
TIME_LIMIT = 30

LATIN1 = "# caps\u00fcle \u00b0\n".encode("latin-1")
BINARY = bytes(range(256)) * 4


@pytest.fixture
def files(tmp_path_factory):
    """The input files of the rows, in a fresh folder; ``files["x"]`` is a path."""
    d = tmp_path_factory.mktemp("bad")
    scenario = (ROOT / "src" / "chutedyn" / "data" / "drop_test.toml").read_text()
    made = {
        "latin1.toml": LATIN1 + scenario.encode(),
        "binary.toml": BINARY,
        "bomb.toml": scenario.replace('"235 ft"', '"9**9**9 ft"').encode(),
        "bomb_unit.toml": scenario.replace('"235 ft"', '"1 ft**9**9**9"').encode(),
        "wind_latin1.toml": (scenario + '\n[environment]\nwind_profile = "wind.csv"\n').encode(),
        "wind.csv": "altitude [ft],speed [kn],from [\u00b0]\n0,5,90\n1000,10,90\n"
        .encode("latin-1"),
        "wind_bomb.toml": (scenario + '\n[environment]\nwind_profile = "wind_bomb.csv"\n')
        .encode(),
        "wind_bomb.csv": b"altitude [ft**9**9**9],speed [kn],from [deg]\n0,5,90\n1000,10,90\n",
        "aero.csv": LATIN1 + b"alpha [deg],C_N,C_A\n0,0,0.8\n10,0.1,0.8\n",
        "mc.toml": config_text().encode(),
        "mc_latin1.toml": LATIN1 + config_text().encode(),
        "dist_latin1.toml": LATIN1 + b'[montecarlo]\nrunner = "linear-landing"\n',
        "columns.toml": LATIN1 + b'time = "t [s]"\n',
        "data_latin1.csv": LATIN1 + DROP.read_bytes(),
        "data_bomb.csv": DROP.read_bytes().replace(b"capsule_alt [m]", b"capsule_alt [m**9**9**9]"),
        "a_file": b"not a folder\n",
    }
    for name, data in made.items():
        (d / name).write_bytes(data)
    paths = {name: d / name for name in made}
    paths["dir"] = d
    return paths


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """A small finished Monte Carlo results folder (linear runner, serial)."""
    d = tmp_path_factory.mktemp("mc")
    cfg = d / "mc.toml"
    cfg.write_text(config_text())
    out = d / "r.parquet"
    run_montecarlo(load_study(cfg), out, 20, 1, chunk_size=10, scheduler="serial",
                   progress=False)
    return out


def _alarm(signum, frame):
    raise TimeoutError(f"no answer within {TIME_LIMIT} s")


def run_cli(argv):
    """(exit code, stderr) of ``chutedyn ARGV`` in this process, within TIME_LIMIT."""
    import contextlib
    import io

    err = io.StringIO()
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(TIME_LIMIT)
    # a hang inside one C call (a huge integer power) never returns to the alarm's handler
    faulthandler.dump_traceback_later(4 * TIME_LIMIT, exit=True)
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                code = main([str(a) for a in argv])
            except SystemExit as exc:  # argparse usage errors
                code = exc.code
    finally:
        faulthandler.cancel_dump_traceback_later()
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    return code, err.getvalue()


# (id, argv, words the message must hold, output path that must not exist afterwards).
# "{name}" is a file of the ``files`` fixture, "{out}" a fresh path in its folder,
# "{results}" the finished results folder.
CASES = [
    # text that is not UTF-8, in every reader of text
    ("latin1-scenario", ["analyze", "{latin1.toml}"], ["latin1.toml", "not UTF-8", "line 1"],
     None),
    ("binary-scenario", ["analyze", "{binary.toml}"], ["binary.toml", "not UTF-8"], None),
    ("latin1-wind-profile", ["analyze", "{wind_latin1.toml}"],
     ["environment.wind_profile", "wind.csv", "not UTF-8"], None),
    ("latin1-aero-table", ["simulate", "--case", "a", "--model", "multibody", "--aero",
                           "{aero.csv}", "--until", "1", "--out", "{out}.csv"],
     ["aero.csv", "not UTF-8"], "{out}.csv"),
    ("latin1-montecarlo", ["montecarlo", "{mc_latin1.toml}", "--samples", "2", "--seed", "1",
                           "--out", "{out}.parquet", "--scheduler", "serial"],
     ["mc_latin1.toml", "not UTF-8"], "{out}.parquet"),
    ("latin1-distributions", ["montecarlo", "{mc.toml}", "--distributions",
                              "{dist_latin1.toml}", "--samples", "2", "--seed", "1", "--out",
                              "{out}.parquet", "--scheduler", "serial"],
     ["--distributions", "dist_latin1.toml", "not UTF-8"], "{out}.parquet"),
    ("latin1-column-map", ["identify", DROP, "--columns", "{columns.toml}"],
     ["columns.toml", "not UTF-8"], None),
    ("latin1-identify-config", ["identify", DROP, "--config", "{latin1.toml}"],
     ["latin1.toml", "not UTF-8"], None),
    ("latin1-trajectory", ["identify", "{data_latin1.csv}"], ["data_latin1.csv", "UTF-8"],
     None),
    # requests too large for the machine, or not a time
    ("until-huge-dumbbell", ["simulate", "--case", "a", "--model", "dumbbell", "--until",
                             "1e9", "--out", "{out}.csv"], ["--until", "1e+09", "at most 86400 s"],
     "{out}.csv"),
    ("until-huge-multibody", ["simulate", "--case", "a", "--model", "multibody", "--until",
                              "1e9", "--out", "{out}.csv"], ["--until", "at most"], "{out}.csv"),
    ("until-inf", ["simulate", "--case", "a", "--model", "dumbbell", "--until", "inf",
                   "--out", "{out}.csv"], ["--until", "inf"], "{out}.csv"),
    ("until-nan", ["simulate", "--case", "a", "--model", "dumbbell", "--until", "nan",
                   "--out", "{out}.csv"], ["--until", "nan"], "{out}.csv"),
    ("dt-out-tiny-dumbbell", ["simulate", "--case", "a", "--model", "dumbbell", "--until",
                              "100", "--dt-out", "1e-9", "--out", "{out}.csv"],
     ["--until 100 s at --dt-out 1e-09 s", "would store", "GiB", "at most"], "{out}.csv"),
    ("dt-out-tiny-multibody", ["simulate", "--case", "a", "--model", "multibody", "--dt-out",
                               "1e-9", "--out", "{out}.csv"],
     ["--dt-out 1e-09 s", "would store", "at most"], "{out}.csv"),
    ("dt-out-zero", ["simulate", "--case", "a", "--model", "dumbbell", "--until", "10",
                     "--dt-out", "0", "--out", "{out}.csv"], ["--dt-out", "'0'"], "{out}.csv"),
    ("dt-out-negative", ["simulate", "--case", "a", "--model", "dumbbell", "--until", "10",
                         "--dt-out=-1", "--out", "{out}.csv"], ["--dt-out", "'-1'"],
     "{out}.csv"),
    ("rtol-nan", ["simulate", "--case", "a", "--model", "dumbbell", "--until", "10", "--rtol",
                  "nan", "--out", "{out}.csv"], ["--rtol", "'nan'"], "{out}.csv"),
    ("atol-zero", ["simulate", "--case", "a", "--model", "multibody", "--until", "10",
                   "--atol", "0", "--out", "{out}.csv"], ["--atol", "'0'"], "{out}.csv"),
    ("t-end-inf", ["reproduce", "--t-end", "inf", "--out", "{out}"], ["--t-end", "inf"],
     "{out}"),
    ("t-end-huge", ["reproduce", "--t-end", "1e7", "--out", "{out}"], ["--t-end", "at most"],
     "{out}"),
    ("sweep-huge-axis", ["study", "sweep", "--case", "a", "--sweep",
                         "aero.normal_force_slope=0:1:1000000000000", "--out", "{out}.csv"],
     ["--sweep aero.normal_force_slope=0:1:1000000000000", "1e+12", "at most"], "{out}.csv"),
    ("sweep-huge-grid", ["study", "sweep", "--case", "a",
                         "--sweep", "aero.normal_force_slope=0:1:1000000",
                         "--sweep", "aero.axial_force_coefficient=0.3:1:1000000",
                         "--out", "{out}.csv"],
     ["aero.normal_force_slope (1000000) x aero.axial_force_coefficient (1000000)",
      "1e+12 grid points", "at most"], "{out}.csv"),
    ("map-huge-grid", ["study", "map", "--case", "a",
                       "--x", "aero.normal_force_slope=0:1.2:100000",
                       "--y", "aero.axial_force_coefficient=0.3:1.2:100000", "--out", "{out}"],
     ["1e+10 grid points", "at most"], None),
    ("map-huge-stability-panel", ["study", "map", "--case", "a", "--unsteady"
                                  "=-8:8:100000", "--slope=-1:1.5:100000", "--out",
                                  "{out}"], ["C_N_alpha_dot (100000) x C_N_alpha (100000)",
                                             "at most"],
     None),
    ("pivot-huge-range", ["study", "pivot", "--case", "a", "--range",
                          "aero.normal_force_slope=0:1:1000000000000", "--out", "{out}"],
     ["--range aero.normal_force_slope=0:1:1000000000000", "at most"], "{out}"),
    ("samples-huge", ["montecarlo", "{mc.toml}", "--samples", "100000000000000", "--seed", "1",
                      "--out", "{out}.parquet", "--scheduler", "serial"],
     ["--samples 100000000000000", "would store", "at most"], "{out}.parquet"),
    ("samples-zero", ["montecarlo", "{mc.toml}", "--samples", "0", "--seed", "1", "--out",
                      "{out}.parquet"], ["--samples", "'0'"], "{out}.parquet"),
    ("seed-negative", ["montecarlo", "{mc.toml}", "--samples", "2", "--seed=-1", "--out",
                       "{out}.parquet"], ["--seed", "'-1'"], "{out}.parquet"),
    ("seed-too-large", ["montecarlo", "{mc.toml}", "--samples", "2", "--seed", str(2**130),
                        "--out", "{out}.parquet", "--scheduler", "serial"],
     ["seed", "2**128"], "{out}.parquet"),
    ("chunk-size-zero", ["montecarlo", "{mc.toml}", "--samples", "2", "--seed", "1",
                         "--chunk-size", "0", "--out", "{out}.parquet"],
     ["--chunk-size", "'0'"], "{out}.parquet"),
    # exponent bombs: pint would compute a number of 370 million digits
    ("bomb-scenario", ["analyze", "{bomb.toml}"],
     ["bomb.toml", "system.riser_length", "9**9**9 ft", "too large"], None),
    ("bomb-in-unit", ["analyze", "{bomb_unit.toml}"], ["system.riser_length", "too large"],
     None),
    ("bomb-wind-profile-unit", ["analyze", "{wind_bomb.toml}"], ["altitude [ft**9**9**9]"],
     None),
    ("bomb-flag", ["simulate", "--case", "a", "--model", "dumbbell", "--until", "10",
                   "--theta0", "9**9**9 deg", "--out", "{out}.csv"], ["--theta0", "too large"],
     "{out}.csv"),
    ("bomb-sweep", ["study", "sweep", "--case", "a", "--sweep",
                    "system.riser_length=9**9**9ft:1ft:3", "--out", "{out}.csv"],
     ["system.riser_length", "too large"], "{out}.csv"),
    ("bomb-limit", ["montecarlo", "summarize", "{results}", "--limit",
                    "horizontal_speed>9**9**9 ft/s", "--plots", "{out}"],
     ["horizontal_speed>9**9**9 ft/s", "too large"], None),
    ("bomb-trajectory-header", ["identify", "{data_bomb.csv}"],
     ["capsule_alt [m**9**9**9]", "too large"], None),
    # output paths: a file where a folder is wanted, a folder under a file
    ("pivot-out-is-a-file", ["study", "pivot", "--case", "a", "--out", "{a_file}"],
     ["--out", "a_file", "not a folder"], None),
    ("map-out-is-a-file", ["study", "map", "--case", "a", "--out", "{a_file}"],
     ["--out", "a_file", "not a folder"], None),
    ("summarize-plots-is-a-file", ["montecarlo", "summarize", "{results}", "--plots",
                                   "{a_file}"], ["--plots", "a_file", "not a folder"], None),
    ("identify-plot-is-a-file", ["identify", DROP, "--plot", "{a_file}"],
     ["--plot", "a_file", "not a folder"], None),
    ("reproduce-out-is-a-file", ["reproduce", "--out", "{a_file}"],
     ["--out", "a_file", "not a folder"], None),
    ("reproduce-out-under-a-file", ["reproduce", "--out", "{a_file}/report"],
     ["--out", "a_file/report", "cannot create"], None),
    ("simulate-out-under-a-file", ["simulate", "--case", "a", "--model", "dumbbell",
                                   "--until", "1", "--out", "{a_file}/x.csv"],
     ["--out", "a_file", "not a folder"], None),
    ("simulate-out-is-a-folder", ["simulate", "--case", "a", "--model", "dumbbell",
                                  "--until", "1", "--out", "{dir}/sub.csv/"],
     ["--out"], None),
    ("simulate-plot-under-a-file", ["simulate", "--case", "a", "--model", "dumbbell",
                                    "--until", "1", "--out", "{out}.csv", "--plot",
                                    "{a_file}/x.png"], ["--plot", "a_file", "not a folder"],
     "{out}.csv"),
    ("sweep-out-under-a-file", ["study", "sweep", "--case", "a", "--sweep",
                                "aero.normal_force_slope=0:1:3", "--out", "{a_file}/s.csv"],
     ["--out", "a_file", "not a folder"], None),
    ("montecarlo-out-is-a-file", ["montecarlo", "{mc.toml}", "--samples", "2", "--seed", "1",
                                  "--out", "{a_file}", "--scheduler", "serial"],
     ["a_file", "not a results folder"], None),
]


def _fill(text, files, results, out):
    text = str(text)
    for name, path in files.items():
        text = text.replace(f"{{{name}}}", str(path))
    return text.replace("{results}", str(results)).replace("{out}", str(out))


@pytest.mark.parametrize(("argv", "words", "absent"), [c[1:] for c in CASES],
                         ids=[c[0] for c in CASES])
def test_bad_input_exits_2_naming_the_offender(argv, words, absent, files, results):
    out = files["dir"] / "output"
    argv = [_fill(a, files, results, out) for a in argv]
    code, err = run_cli(argv)
    assert code == 2, err
    assert "Traceback" not in err
    for w in words:
        assert _fill(w, files, results, out) in err, err
    assert len([ln for ln in err.splitlines() if "error:" in ln]) == 1, err  # one message
    if absent is not None:
        assert not Path(_fill(absent, files, results, out)).exists()
    leftovers = [p.name for p in files["dir"].rglob(".*.tmp*")]
    assert not leftovers
