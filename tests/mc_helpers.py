"""Helpers of the Monte Carlo tests: configs, a slowed runner, a Dask cluster of processes."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

from chutedyn.montecarlo.linear_landing import LINEAR_LANDING, landing
from chutedyn.montecarlo.runners import Quantity, Runner

ROOT = Path(__file__).resolve().parents[1]

#: Seconds the slowed runner sleeps per sample, so that a kill or SIGINT lands mid-run.
DELAY = 0.01

#: Environment variable naming a folder where each process that runs the slowed runner
#: signs in (a file named by its pid, holding the time it started its first sample).
STARTED = "CHUTEDYN_TEST_STARTED"


def _slow_landing(scenario, inputs, seed):
    _sign_in()
    time.sleep(DELAY)
    return landing(scenario, inputs, seed)


def _sign_in():
    folder = os.environ.get(STARTED)
    if folder and not (Path(folder) / str(os.getpid())).exists():
        tmp = Path(folder) / f".{os.getpid()}"
        tmp.write_text(str(time.monotonic_ns()))
        os.replace(tmp, tmp.with_name(str(os.getpid())))


def started(folder) -> list[int]:
    """Pids of the processes that started a sample of :data:`SLOW`, the first first."""
    marks = [(int(p.read_text()), int(p.name)) for p in Path(folder).iterdir()
             if not p.name.startswith(".")]
    return [pid for _, pid in sorted(marks)]


def kill_started(folder, rank, timeout=60.0) -> int:
    """SIGKILL the ``rank``-th process to start a sample of :data:`SLOW` (waiting for it to
    start); returns its pid."""
    deadline = time.monotonic() + timeout
    while len(pids := started(folder)) <= rank:
        if time.monotonic() > deadline:
            raise TimeoutError(f"only {len(pids)} processes started a sample")
        time.sleep(0.005)
    os.kill(pids[rank], signal.SIGKILL)
    return pids[rank]


#: The linear-landing runner slowed by DELAY per sample (same results).
SLOW = Runner("slow-linear-landing", _slow_landing, LINEAR_LANDING.inputs, LINEAR_LANDING.outputs)


def _probe(scenario, inputs, seed):
    import dask

    return {"trim_threshold_set": float("MALLOC_TRIM_THRESHOLD_" in os.environ),
            "profiler": float(dask.config.get("distributed.worker.profile.enabled"))}


#: Reports the settings of the process it runs in (1.0 = set) instead of landing.
PROBE = Runner("probe", _probe, LINEAR_LANDING.inputs,
               {"trim_threshold_set": Quantity("dimensionless", "MALLOC_TRIM_THRESHOLD_ set"),
                "profiler": Quantity("dimensionless", "Dask's worker profiler enabled")})

SCENARIO = """
[system]
parachute_count = 2
reference_area = "10563 ft^2"
riser_length = "235 ft"
capsule_weight = "20814 lbf"
parachute_dry_weight = "656 lbf"
parachute_mass = "614 slug"
gravity = "32.17 ft/s^2"

[aero]
axial_force_coefficient = 0.85
normal_force_slope = "0.85 1/rad"
damping_total = "0.1 s/rad"
trim_angle = "10 deg"

[flight]
airspeed = "34.19 ft/s"
"""

FIXED = """
[montecarlo.inputs]
air_density = "0.002036 slug/ft^3"
height = "1000 ft"
final_window = "5 s"
swing_azimuth = { distribution = "uniform", low = "0 deg", high = "360 deg" }
initial_swing_angle = { distribution = "truncated_normal", mean = "0 deg", std = "3 deg", \
low = "-10 deg", high = "10 deg" }
initial_swing_rate = { distribution = "normal", mean = "0 deg/s", std = "3 deg/s" }
wind_speed = { distribution = "triangular", low = "0 ft/s", mode = "10 ft/s", high = "30 ft/s" }
wind_direction = { distribution = "uniform", low = "0 deg", high = "360 deg" }
"aero.normal_force_slope" = { distribution = "normal", mean = "0.85 1/rad", std = "0.1 1/rad" }
aero.damping_total = { distribution = "uniform", low = "-0.05 s/rad", high = "0.3 s/rad" }
system.capsule_weight = { distribution = "normal", mean = "20814 lbf", std = "500 lbf" }
"""


def config_text(runner="linear-landing", extra=""):
    """A complete Monte Carlo config (scenario + [montecarlo]) as TOML text."""
    return f'{SCENARIO}\n[montecarlo]\nrunner = "{runner}"\n{FIXED}{extra}'


def write_config(tmp_path, runner="linear-landing", extra="", name="mc.toml"):
    p = Path(tmp_path) / name
    p.write_text(config_text(runner, extra))
    return p


def env():
    """Environment for subprocesses: chutedyn and this folder importable."""
    e = dict(os.environ)
    e["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), str(ROOT / "tests"),
                                       e.get("PYTHONPATH", "")])
    return e


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def dask_command(*args):
    """``dask ...`` through this interpreter (no reliance on PATH)."""
    code = "import sys; from dask.__main__ import main; sys.argv[0] = 'dask'; sys.exit(main())"
    return [sys.executable, "-c", code, *args]


class DaskProcesses:
    """A ``dask scheduler`` and ``n`` ``dask worker`` processes (no nanny) on 127.0.0.1.

    Use as a context manager; every process is killed on exit.
    """

    def __init__(self, n_workers=2, timeout=60.0):
        self.n_workers, self.timeout = n_workers, timeout
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.workers: list[subprocess.Popen] = []
        self.scheduler: subprocess.Popen | None = None

    def __enter__(self):
        try:
            self.scheduler = subprocess.Popen(dask_command(
                "scheduler", "--host", "127.0.0.1", "--port", str(self.port),
                "--no-dashboard"), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                env=env())
            for _ in range(self.n_workers):
                self._start_worker()
            self._wait_for_workers(self.n_workers)
        except BaseException:
            self.close()
            raise
        return self

    def _start_worker(self):
        i = len(self.workers)
        self.workers.append(subprocess.Popen(dask_command(
            "worker", self.address, "--nthreads", "1", "--no-nanny", "--host", "127.0.0.1",
            "--no-dashboard", "--name", f"w{i}", "--death-timeout", str(int(self.timeout))),
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env()))

    def _wait_for_workers(self, n):
        from distributed import Client

        with Client(self.address, timeout=self.timeout) as c:
            c.wait_for_workers(n, timeout=self.timeout)

    def add_worker(self):
        """Start one more worker; return once it has joined the scheduler."""
        self._start_worker()
        self._wait_for_workers(len(self.workers))

    def close(self):
        for p in [*self.workers, self.scheduler]:
            if p is not None and p.poll() is None:
                p.kill()
                p.wait(timeout=10)

    def __exit__(self, *exc):
        self.close()
