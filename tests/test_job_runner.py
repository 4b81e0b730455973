"""The one job runner (evaluate/job_runner.py) under the episodes and the trainings: a window of jobs in flight,
each handed back as it finishes, the jobs drawn only as they are submitted, and those in flight cancelled when
the caller stops."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from shiplanding.evaluate.job_runner import FreshProcesses, InThisProcess, ProcessPool, as_finished


class _OneAtATime:
    """A pool whose jobs finish one per wait, oldest first; it records what it was asked."""

    def __init__(self) -> None:
        self.submitted, self.cancelled, self.in_flight = [], [], []

    def submit(self, job):
        self.submitted.append(job)
        return job

    def finished(self, handles):
        self.in_flight.append(len(handles))
        return handles[:1]

    def cancel(self, handles):
        self.cancelled.extend(handles)


def test_jobs_are_drawn_only_as_they_are_submitted_and_the_window_holds():
    drawn = []

    def jobs():
        for i in range(10):
            drawn.append(i)
            yield i

    pool = _OneAtATime()
    finished = as_finished(pool, jobs(), 3)
    first = next(finished)
    assert first == (0, 0) and drawn == [0, 1, 2]  # a million-episode cell is not drawn up front
    assert [job for job, _ in finished] == list(range(1, 10))
    assert max(pool.in_flight) == 3 and pool.cancelled == []


def test_a_window_that_grows_is_asked_each_round():
    sizes = iter([1, 1, 4, 4, 4, 4, 4, 4, 4, 4, 4])
    pool = _OneAtATime()
    assert [job for job, _ in as_finished(pool, range(8), lambda: next(sizes))] == list(range(8))
    assert pool.in_flight[:3] == [1, 1, 4]


def test_stopping_cancels_the_jobs_in_flight_and_draws_no_more():
    pool = _OneAtATime()
    finished = as_finished(pool, range(100), 4)
    next(finished)
    finished.close()  # an interrupt or an error in the caller
    assert pool.cancelled == [1, 2, 3] and pool.submitted == [0, 1, 2, 3]


def test_in_this_process_runs_each_job_when_submitted_with_one_torch_thread():
    import torch

    def threads_and_square(job):
        return torch.get_num_threads(), job * job

    results = [done.result() for _, done in as_finished(InThisProcess(threads_and_square), range(4), 1)]
    assert results == [(1, 0), (1, 1), (1, 4), (1, 9)]

    def fails(job):
        raise ValueError(f"job {job} failed")

    with pytest.raises(ValueError, match="job 0 failed"):
        list(as_finished(InThisProcess(fails), range(3), 1))


def _threads(job: int) -> tuple[int, int, list[int]]:
    import numpy as np
    import torch
    from threadpoolctl import threadpool_info

    np.ones((64, 64)) @ np.ones((64, 64))  # BLAS loaded and used
    return job, torch.get_num_threads(), [p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"]


def test_a_process_pool_returns_every_result_from_workers_with_one_torch_and_one_blas_thread():
    """One BLAS thread in every worker: with two, OpenBLAS's sums come out in another order and the robust NMPC's
    episodes differed at 1e-9 from Ray's workers, whose OMP_NUM_THREADS is 1."""
    with ProcessPool(_threads, 2) as pool:
        results = sorted(future.result() for _, future in as_finished(pool, range(6), 4))
    assert [r[:2] for r in results] == [(i, 1) for i in range(6)]
    assert all(r[2] and set(r[2]) == {1} for r in results), results


def _write_or_fail(job: tuple[str, str], parent_pid: int) -> None:
    path, what = job
    if what == "fail":
        raise RuntimeError("this training failed")
    if what == "sleep":
        time.sleep(60)
    Path(path).write_text(f"{os.getpid()} {parent_pid}")


def test_fresh_processes_run_each_job_in_a_new_process_and_report_failures(tmp_path):
    pool = FreshProcesses(_write_or_fail)
    jobs = [(str(tmp_path / "a"), "write"), (str(tmp_path / "b"), "fail"), (str(tmp_path / "c"), "write")]
    codes = {job[0]: pool.exit_code(handle) for job, handle in as_finished(pool, jobs, 2)}
    assert codes == {jobs[0][0]: 0, jobs[1][0]: 1, jobs[2][0]: 0}
    pids = [(tmp_path / name).read_text().split() for name in "ac"]
    assert pids[0][0] != pids[1][0] and {p[1] for p in pids} == {str(os.getpid())}


def test_stopping_terminates_fresh_processes_still_running(tmp_path):
    pool = FreshProcesses(_write_or_fail)
    finished = as_finished(pool, [(str(tmp_path / "a"), "write"), (str(tmp_path / "z"), "sleep")], 2)
    start = time.monotonic()
    job, handle = next(finished)
    assert job[1] == "write" and pool.exit_code(handle) == 0
    finished.close()
    assert time.monotonic() - start < 30.0 and pool.processes == {}
    assert not (tmp_path / "z").exists()
