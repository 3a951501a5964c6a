"""A script that would start processes from its unguarded top level: found before any process
starts (:mod:`chutedyn.base.spawning`), refused in one line or run in this process."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from chutedyn.base.spawning import _guarded_lines, unguarded_script
from mc_helpers import config_text, env


def _run(tmp_path, body: str, name: str = "script.py"):
    """Run ``body`` as the script ``tmp_path/name``; (exit code, stdout, stderr)."""
    script = tmp_path / name
    script.write_text(textwrap.dedent(body))
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          env=env(), cwd=tmp_path, timeout=300)
    return done.returncode, done.stdout, done.stderr


def test_the_guard_is_found_either_way_round_and_only_at_the_top_level():
    source = textwrap.dedent('''\
        import os
        if __name__ == "__main__":
            print(1)
        if "__main__" == __name__:
            print(2)
        def f():
            if __name__ == "__main__":
                pass
        if __name__ != "__main__":
            pass
        ''')
    assert _guarded_lines(source) == [(2, 3), (4, 5)]


@pytest.mark.parametrize(("body", "unguarded"), [
    ("print(unguarded_script())", True),
    ("if __name__ == '__main__':\n    print(unguarded_script())", False),
    ("def main():\n    print(unguarded_script())\nif __name__ == '__main__':\n    main()", False),
    ("def main():\n    print(unguarded_script())\nmain()", True),
])
def test_a_call_from_the_top_level_outside_the_guard_is_found(tmp_path, body, unguarded):
    code, out, err = _run(tmp_path, "from chutedyn.base.spawning import unguarded_script\n"
                          + body + "\n")
    assert code == 0, err
    assert out.strip() == (str(tmp_path / "script.py") if unguarded else "None")


@pytest.mark.parametrize(("module", "unguarded"), [("pkg", False), ("mod", True)])
def test_python_m(tmp_path, module, unguarded):
    """``python -m PKG`` runs ``PKG/__main__.py``, which ``spawn`` does not run again;
    ``python -m MODULE`` runs ``MODULE.py``, which it does."""
    body = "from chutedyn.base.spawning import unguarded_script\nprint(unguarded_script())\n"
    (tmp_path / "pkg").mkdir()
    (tmp_path / "pkg" / "__main__.py").write_text(body)
    (tmp_path / "mod.py").write_text(body)
    done = subprocess.run([sys.executable, "-m", module], capture_output=True, text=True,
                          env=env(), cwd=tmp_path, timeout=120)
    assert done.stdout.strip() == (str(tmp_path / "mod.py") if unguarded else "None"), \
        done.stderr


def test_without_a_script_nothing_is_found():
    """``python -c`` and this test process (pytest's guarded entry point) run no script
    again in a spawned process."""
    done = subprocess.run([sys.executable, "-c", "from chutedyn.base.spawning import "
                           "unguarded_script; print(unguarded_script())"],
                          capture_output=True, text=True, env=env(), timeout=120)
    assert done.stdout.strip() == "None", done.stderr
    assert unguarded_script() is None


MONTE_CARLO = '''\
import warnings
from pathlib import Path
import chutedyn.montecarlo.engine as engine
from chutedyn.montecarlo import load_study, run_montecarlo
engine.AUTO_CLUSTER_SECONDS = 0.0  # auto would start a cluster for any run
engine.can_fork = lambda: False  # where auto starts one: it forks no process here
Path("mc.toml").write_text({config!r})
study = load_study("mc.toml")
with warnings.catch_warnings(record=True) as seen:
    warnings.simplefilter("always")
    report = run_montecarlo(study, "auto.parquet", 30, 1, chunk_size=10)
print(report.scheduler, report.computed)
print(*[f"{{w.filename}}: {{w.message}}" for w in seen], sep="\\n")
run_montecarlo(study, "local.parquet", 30, 1, chunk_size=10, scheduler="local")
'''


def test_monte_carlo_from_an_unguarded_script(tmp_path):
    """From a script's unguarded top level, ``auto`` stays in this process and says why,
    and ``local`` is refused in one line: no process starts, so none prints Python's
    "bootstrapping phase" traceback."""
    code, out, err = _run(tmp_path, MONTE_CARLO.format(config=config_text()))
    lines = out.splitlines()
    assert lines[0] == "auto (serial) 30", err
    assert lines[1].startswith(f"{tmp_path / 'script.py'}: the chunks run in this process")
    assert "call run_montecarlo under 'if __name__ == \"__main__\":'" in lines[1]
    assert code == 1 and "ChutedynError: run_montecarlo(scheduler='local') starts" in err
    assert "use scheduler='serial'" in err and "bootstrapping" not in err


def test_reproduce_from_an_unguarded_script_is_refused(tmp_path):
    code, _, err = _run(tmp_path, "from chutedyn.app.reproduce import reproduce\n"
                        "reproduce('report')\n")
    assert code == 1 and "bootstrapping" not in err
    last = err.strip().splitlines()[-1]
    assert last.startswith("chutedyn.base.errors.ChutedynError: chutedyn.app.reproduce."
                           "reproduce (computing Sec. IV.A (Figs. 4-10) in a second "
                           "process)"), err
    assert str(tmp_path / "script.py") in last
