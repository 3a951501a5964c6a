"""Start-up of the command line (issue 3, section 6): what is imported, and the writers and
caches that keep ``chutedyn simulate`` fast."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import chutedyn
from chutedyn.base.results import TimeSeries, write_csv

SRC = str(Path(chutedyn.__file__).parents[1])
HEAVY = ("numpy", "scipy", "pandas", "matplotlib", "numba", "pint", "sympy", "pyarrow")


def python(code: str, **env) -> str:
    """Run ``code`` in a fresh interpreter with chutedyn on the path; return its stdout."""
    environ = {**os.environ, "PYTHONPATH": SRC, **env}
    return subprocess.run([sys.executable, "-c", code], env=environ, check=True,
                          capture_output=True, text=True).stdout


def test_building_the_parser_imports_no_heavy_library():
    out = python("import sys, chutedyn.app.cli as c; c.build_parser(); "
                 f"print(','.join(m for m in {HEAVY!r} if m in sys.modules))")
    assert out.strip() == ""


def test_every_commands_help_imports_no_heavy_library():
    # `chutedyn COMMAND --help` shows the library's defaults from its light modules; each
    # help is formatted in a fork of one interpreter that has built the parser
    code = ("import argparse, os, sys, chutedyn.app.cli as c\n"
            "def walk(parser, name):\n"
            "    for a in parser._actions:\n"
            "        if isinstance(a, argparse._SubParsersAction):\n"
            "            for word, sub in a.choices.items():\n"
            "                yield f'{name} {word}', sub\n"
            "                yield from walk(sub, f'{name} {word}')\n"
            "for name, parser in walk(c.build_parser(), 'chutedyn'):\n"
            "    pid = os.fork()\n"
            "    if pid == 0:\n"
            "        parser.format_help()\n"
            f"        print(name, *(m for m in {HEAVY!r} if m in sys.modules), sep=',')\n"
            "        sys.stdout.flush()\n"
            "        os._exit(0)\n"
            "    os.waitpid(pid, 0)\n")
    lines = python(code).splitlines()
    commands = [line.split(",")[0] for line in lines]
    assert len(commands) >= 15 and {"chutedyn montecarlo", "chutedyn study sweep",
                                    "chutedyn study clusters"} <= set(commands)
    assert [line for line in lines if "," in line] == []


def test_package_names_are_imported_on_first_use():
    out = python("import sys, chutedyn; print('chutedyn.simulation.dumbbell' in sys.modules); "
                 "print(chutedyn.preset('a').name, chutedyn.__version__ == chutedyn._version())")
    assert out.split() == ["False", "a", "True"]
    for name in chutedyn.__all__:
        assert getattr(chutedyn, name) is not None
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        chutedyn.nothing  # noqa: B018


def test_units_import_no_dask_and_leave_it_importable():
    """pint's optional Dask support is not imported with the units (0.1 to 0.2 s of every
    start); Dask imports afterwards as usual, and a process that imported it first keeps
    pint's support."""
    out = python("import sys; from chutedyn.base.units import parse_quantity, pint; "
                 "print('dask' in sys.modules, pint.compat.HAS_DASK, "
                 "parse_quantity('1 lbf', 'force')); "
                 "import dask.array; print(dask.array.ones(3).sum().compute())")
    assert out.split() == ["False", "False", "4.4482216152605005", "3.0"]
    out = python("import dask, sys; from chutedyn.base.units import pint; "
                 "print(pint.compat.HAS_DASK)")
    assert out.split() == ["True"]


def test_unit_registry_works_where_its_cache_cannot_be_written(tmp_path):
    blocker = tmp_path / "not_a_folder"
    blocker.write_text("")  # pint's cache folder would have to be created inside a file
    out = python("from chutedyn.base.units import ureg, parse_quantity; "
                 "print(ureg.cache_folder, parse_quantity('3 ft', 'length'))",
                 XDG_CACHE_HOME=str(blocker))
    folder, value = out.split()
    assert folder == "None" and float(value) == pytest.approx(0.9144, rel=1e-15)


def test_csv_is_what_pandas_writes(tmp_path):
    values = np.array([np.nan, np.inf, -np.inf, -0.0, 1e16, 1e-300, 1.2345678901234567e17,
                       0.1 + 0.2, 5e-324, 1.0])
    data = {"a [m]": values, "quoted, name": np.arange(values.size, dtype=float)}
    write_csv(tmp_path / "ours.csv", data)
    pd.DataFrame(data).to_csv(tmp_path / "pandas.csv", index=False)
    assert (tmp_path / "ours.csv").read_bytes() == (tmp_path / "pandas.csv").read_bytes()
    series = TimeSeries(np.arange(3.0), {"x": ("length", np.array([0.0, 1.0, 2.0]), "x")})
    series.write(tmp_path / "s.csv")
    series.to_pandas("us").to_csv(tmp_path / "s_pandas.csv", index=False)
    assert (tmp_path / "s.csv").read_bytes() == (tmp_path / "s_pandas.csv").read_bytes()


def _cli(*args, stdout=subprocess.PIPE):
    environ = {**os.environ, "PYTHONPATH": SRC}
    return subprocess.Popen([sys.executable, "-m", "chutedyn", *args], env=environ,
                            stdout=stdout, stderr=subprocess.PIPE, text=True)


def test_fast_exit_keeps_output_exit_code_and_exit_handlers(tmp_path):
    # run(): flushed output, main()'s exit code, atexit handlers run, no interpreter teardown
    marker = tmp_path / "atexit.txt"
    code = (f"import atexit, pathlib, sys; atexit.register(pathlib.Path({str(marker)!r})"
            ".write_text, 'ran'); sys.argv = ['chutedyn', 'simulate', '--case', 'a', "
            "'--model', 'multibody', '--out', 'x.txt']; "
            "import chutedyn.app.cli as c; print('before', flush=False); c.run()")
    proc = subprocess.run([sys.executable, "-c", code], env={**os.environ, "PYTHONPATH": SRC},
                          capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stdout == "before\n"
    assert "--out x.txt: unknown table format" in proc.stderr and marker.read_text() == "ran"
    proc = _cli("analyze", "--case", "a", "--format", "json")
    out, err = proc.communicate()
    assert proc.returncode == 0 and out.lstrip().startswith("{") and err == ""


def test_closed_pipe_is_a_quiet_exit_not_a_traceback():
    proc = _cli("derive")
    proc.stdout.close()  # the reader goes away before the command writes (``| head``)
    err = proc.stderr.read()
    assert proc.wait() == 1 and "Traceback" not in err


def test_parquet_is_written_without_pandas_and_reads_back(tmp_path):
    path = tmp_path / "s.parquet"
    out = python("import sys, numpy as np; from chutedyn.base.results import TimeSeries; "
                 "s = TimeSeries(np.arange(3.0), {'x': ('length', np.array([0.0, 1.0, np.nan]),"
                 " 'x')}, {'model': 'test'}); "
                 f"s.write({str(path)!r}); print('pandas' in sys.modules)")
    assert out.strip() == "False"
    import json

    import pyarrow.parquet as pq

    frame = pd.read_parquet(path)
    expected = pd.DataFrame({"t [s]": [0.0, 1.0, 2.0], "x [ft]": [0.0, 1.0 / 0.3048, np.nan]})
    pd.testing.assert_frame_equal(frame, expected, rtol=1e-15)
    assert json.loads(pq.read_schema(path).metadata[b"chutedyn"]) == {"model": "test"}


def test_a_monte_carlo_chunk_and_its_part_are_written_without_pandas(tmp_path):
    """A worker builds its chunk's table, and the client writes it, without importing
    pandas (0.5 s of every process); the part reads back as the rows."""
    from chutedyn.montecarlo import ResultStore
    from mc_helpers import write_config

    config, out = write_config(tmp_path), tmp_path / "r.parquet"
    code = ("import sys\n"
            "from chutedyn.montecarlo import load_study, run_montecarlo\n"
            f"run_montecarlo(load_study({str(config)!r}), {str(out)!r}, 30, 1, chunk_size=10, "
            "scheduler='serial')\n"
            "print('pandas' in sys.modules)\n")
    assert python(code).strip() == "False"
    rows = ResultStore(out).read()
    assert list(rows["sample"]) == list(range(30)) and (rows["status"] == "ok").all()


def test_a_particle_run_compiles_no_rigid_body_code():
    # the capsule kind is resolved at compile time (J is None): docs/multibody.md
    out = python("from chutedyn import InitialCondition, preset, simulate; "
                 "from chutedyn.simulation.multibody import physics; "
                 "simulate(preset('a'), 'multibody', initial=InitialCondition.sec4b('a'), "
                 "until=1.0); print(len(physics.evaluate.signatures), "
                 "len(physics.rotation.signatures))")
    assert out.split() == ["1", "0"]


def test_modes_loads_no_numba():
    """``chutedyn modes`` (the dumbbell's modes and the linearised multibody model beside
    them) runs its few evaluations interpreted: numba is neither imported nor started
    (about 0.5 s of the command, :mod:`chutedyn.base.compiled`)."""
    out = python("import sys, io, contextlib\n"
                 "from chutedyn.app.cli import main\n"
                 "with contextlib.redirect_stdout(io.StringIO()) as text:\n"
                 "    main(['modes', '--case', 'a'])\n"
                 "print('numba' in sys.modules, 'multibody model' in text.getvalue())\n")
    assert out.split() == ["False", "True"]
