"""Executors: worker processes never forked, a Dask cluster gives the same table."""

from __future__ import annotations

import json
import os

import pytest

from racketopt import batch
from racketopt.cli import main


def test_worker_start_method_is_not_fork():
    assert batch.mp_context().get_start_method() in ("forkserver", "spawn")


# ---------------------------------------------------------------------------------- Dask

def test_dask_local_cluster(tmp_path, capsys, write_study, read_csv, small_sweep):
    distributed = pytest.importorskip("dask.distributed", reason="dask[distributed] is not installed "
                                      "(pip install 'racketopt[dask]')")
    path = write_study(tmp_path, small_sweep)
    study = batch.load_study(path)
    batch.run_study(study, tmp_path / "inline", workers=0, progress=False, plot=False, log=lambda *a: None)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                  silence_logs=40) as cluster:
        # the command line: --scheduler ADDRESS
        assert main(["batch", str(path), "--out", str(tmp_path / "cli"), "--scheduler",
                     cluster.scheduler_address]) == 0, capsys.readouterr()
        assert "Dask scheduler" in capsys.readouterr().out
        # the Python API: any concurrent.futures executor, here Dask's
        with distributed.Client(cluster) as client:
            result = batch.run_study(study, tmp_path / "api", executor=client.get_executor(), progress=False,
                                     log=lambda *a: None)
            workers = {json.loads(x)["worker"] for x in (tmp_path / "api" / "results.jsonl").read_text().splitlines()}
    assert result.complete and not result.failed
    assert all(str(os.getpid()) not in w for w in workers)  # the cases ran in the cluster's processes
    expected = read_csv(tmp_path / "inline" / "results.csv")
    assert read_csv(tmp_path / "cli" / "results.csv") == expected
    assert read_csv(tmp_path / "api" / "results.csv") == expected


