"""docs/montecarlo.md's dask-jobqueue example: the clusters it builds and what they submit.

The documented ``SLURMCluster(...)`` call is read from the page and built as a SLURM and
a PBS cluster ("same arguments"); nothing is submitted (no ``scale``).
"""

import ast
import re

import pytest

from mc_helpers import ROOT

jobqueue = pytest.importorskip("dask_jobqueue")


def documented_arguments() -> dict:
    """Keyword arguments of the ``SLURMCluster(...)`` call in docs/montecarlo.md."""
    page = (ROOT / "docs" / "montecarlo.md").read_text(encoding="utf-8")
    block = next(b for b in re.findall(r"```python\n(.*?)```", page, re.S) if "SLURMCluster(" in b)
    call = next(n for n in ast.walk(ast.parse(block))
                if isinstance(n, ast.Call) and getattr(n.func, "id", "") == "SLURMCluster")
    assert not call.args
    return {k.arg: ast.literal_eval(k.value) for k in call.keywords}


#: What each job script must hold for the documented arguments (dask-jobqueue >= 0.8).
EXPECTED = {
    "SLURMCluster": ["#SBATCH -p compute", "#SBATCH --cpus-per-task=32", "#SBATCH --mem=60G",
                     "#SBATCH -t 02:00:00", "#SBATCH -A myproject"],
    "PBSCluster": ["#PBS -q compute", "#PBS -A myproject",
                   "#PBS -l select=1:ncpus=32:mem=60GB", "#PBS -l walltime=02:00:00"],
}


@pytest.mark.parametrize("name", list(EXPECTED))
def test_documented_cluster_job_script_has_the_workers_and_the_resources(name):
    kwargs = documented_arguments()
    assert kwargs == dict(cores=32, processes=32, memory="64GB", walltime="02:00:00",
                          queue="compute", account="myproject")
    cluster = getattr(jobqueue, name)(**kwargs)
    try:
        script, address = cluster.job_script(), cluster.scheduler_address
    finally:
        cluster.close()
    assert address.startswith("tcp://")  # what run_montecarlo takes as its scheduler
    for line in EXPECTED[name]:
        assert line in script.splitlines(), (line, script)
    worker = next(ln for ln in script.splitlines() if "distributed.cli.dask_worker" in ln)
    assert address in worker
    for arg in ("--nthreads 1", "--nworkers 32", "--memory-limit 1.86GiB", "--nanny"):
        assert arg in worker, (arg, worker)
