"""One episode on a worker: what every backend runs, and the one set-up of its worker processes.

Both backends (:mod:`shiplanding.evaluate.runner`'s process pool and :mod:`shiplanding.evaluate.ray_backend`)
hand a :class:`Task` to :func:`run_task` in a process prepared by :func:`worker_init`, so an episode gives the
same row wherever it ran. Its env is the episode's env (:func:`shiplanding.controllers.rollout.episode_env_kwargs`:
the scenario's world, the condition, the controller's action mode), built by the rollout.

An interrupt (SIGINT, Ctrl-C) stops the run even where a solver catches it (CasADi turns it into a failed
solve and goes on): the handler also raises a flag (:func:`interrupted`), and an episode that ran while it was
raised is never returned. Worker processes exit when the process that started them dies.
"""

from __future__ import annotations

import json
import math
import os
import signal
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shiplanding import controllers
from shiplanding.controllers.rollout import run_episode
from shiplanding.evaluate.conditions import condition, episode_seed
from shiplanding.evaluate.metrics import FORECAST_COLUMNS, LANDING_FIGURES, episode_figures, forecast_errors
from shiplanding.evaluate.suites import scenario_parameters
from shiplanding_env import QuadrotorParams, Scenario

ERROR = "error"
"""``termination_reason`` of an episode that could not be run (see :func:`error_row`)."""


class BackendError(RuntimeError):
    """A backend could not run the episodes at all (no cluster at the address, ...): a message for the user."""


@dataclass(frozen=True)
class Task:
    """One episode: a controller on the suite's scenario ``episode`` under a condition (picklable: it travels)."""

    controller: str
    suite: str
    seed: int
    episode: int
    scenario: Scenario
    trajectory_dir: str | None
    condition: str = "privileged"


_controllers: dict = {}
"""Controller name -> the controller this process built (built once per process, reset per episode)."""
_interrupt = threading.Event()


def forget_controllers(*names: str) -> None:
    """Build these controllers (all, without names) afresh at their next episode: their factory changed."""
    for name in names or list(_controllers):
        _controllers.pop(name, None)


def interrupted() -> bool:
    """Whether an interrupt arrived since :func:`catch_interrupts`, even one that a solver swallowed."""
    return _interrupt.is_set()


def _on_interrupt(signum, frame) -> None:
    # The flag survives a solver that catches the KeyboardInterrupt raised here.
    _interrupt.set()
    raise KeyboardInterrupt


def catch_interrupts() -> None:
    """Route SIGINT through a handler that also raises the :func:`interrupted` flag (main thread only)."""
    _interrupt.clear()
    signal.signal(signal.SIGINT, _on_interrupt)


def _exit_with_parent(parent_pid: int) -> None:
    """End this worker as soon as ``parent_pid`` is gone (a SIGKILLed evaluator leaves no orphans)."""
    try:  # Linux: the kernel signals us when the process that forked us dies
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass

    def watch() -> None:  # any platform, and a worker started by a fork server: poll the evaluator
        while True:
            time.sleep(0.5)
            try:
                os.kill(parent_pid, 0)
            except ProcessLookupError:
                os._exit(1)
            except PermissionError:
                pass

    threading.Thread(target=watch, daemon=True, name="exit-with-parent").start()
    if os.getppid() != parent_pid and not _alive(parent_pid):  # died before prctl took effect
        os._exit(1)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass
    return True


def worker_init(parent_pid: int | None = None) -> None:
    """Prepare a worker process, of any backend or of a training sweep: one torch thread and one BLAS thread;
    with ``parent_pid`` (a process of our own), gone when that process dies and with interrupts caught.

    One BLAS thread (threadpoolctl) because OpenBLAS sums a product in another order on more threads: the robust
    NMPC's episodes came out 1e-9 apart between the process backend (two BLAS threads) and Ray's workers (whose
    OMP_NUM_THREADS is 1), so that the same seed did not give the same row on both."""
    import torch  # here, not at import: the driver of a Ray run never needs it
    from threadpoolctl import threadpool_limits

    torch.set_num_threads(1)
    threadpool_limits(limits=1, user_api="blas")
    if parent_pid is not None:
        _exit_with_parent(parent_pid)
        catch_interrupts()


def run_task(task: Task) -> tuple[dict, dict]:
    """Run one episode; returns (episode row, timing row). Controllers are built once per process.

    Raises ``KeyboardInterrupt`` instead of returning an episode during which an interrupt
    arrived, even one a solver swallowed.
    """
    if task.controller not in _controllers:
        _controllers[task.controller] = controllers.make(task.controller)
    controller = _controllers[task.controller]
    scenario = task.scenario
    start = time.perf_counter()
    episode = run_episode(controller, scenario, env_kwargs=condition(task.condition),
                          seed=episode_seed(task.seed, task.episode))
    if _interrupt.is_set():
        raise KeyboardInterrupt
    wall = time.perf_counter() - start
    diagnostics = episode.diagnostics
    row = {"controller": task.controller, "suite": task.suite, "condition": task.condition, "seed": task.seed,
           "episode": task.episode,
           **episode_figures(episode, QuadrotorParams()),
           "qp_failures": int(diagnostics.get("qp_failures", 0)),
           "ipopt_failures": int(diagnostics.get("ipopt_failures", 0)),
           **forecast_errors(diagnostics.get("deck_forecasts"), scenario),
           **scenario_parameters(scenario)}
    solve = np.asarray(diagnostics.get("solve_times_ms", []), dtype=float)
    feedback = np.asarray(diagnostics.get("feedback_times_ms", []), dtype=float)
    timing = {"controller": task.controller, "episode": task.episode, "episode_wall_s": round(wall, 4),
              "solve_median_ms": float(np.median(solve)) if solve.size else math.nan,
              "solve_max_ms": float(solve.max()) if solve.size else math.nan,
              "feedback_median_ms": float(np.median(feedback)) if feedback.size else math.nan,
              "feedback_max_ms": float(feedback.max()) if feedback.size else math.nan}
    if task.trajectory_dir is not None:
        path = trajectory_path(task.trajectory_dir, task)
        np.savez_compressed(
            path, time=episode.times, quad_state=episode.states, deck_height=episode.deck_heights,
            deck_heave_rate=np.array([scenario.deck.heave_rate(t) for t in episode.times]),
            action=episode.actions, scenario_json=np.array(json.dumps(scenario.to_dict())),
        )
    return row, timing


def trajectory_path(directory, task: Task) -> Path:
    """Where ``--save-trajectories`` puts the episode of ``task`` in ``directory``."""
    return Path(directory) / f"{task.controller}_{task.episode:05d}.npz"


def error_row(task: Task) -> dict:
    """The ``episodes.csv`` row of an episode that could not be run: termination_reason ``error``, not a
    success, no touchdown, landing figures, time to land and control effort nan, counts 0; the scenario
    columns describe the episode's scenario as in any row."""
    return {"controller": task.controller, "suite": task.suite, "condition": task.condition, "seed": task.seed,
            "episode": task.episode, "termination_reason": ERROR, "success": False, "touched_deck": False,
            "on_pad": False, "outcome": "", **dict.fromkeys(LANDING_FIGURES, math.nan),
            **dict.fromkeys(FORECAST_COLUMNS, math.nan), "time_to_land": math.nan,
            "control_effort": math.nan, "steps": 0, "qp_failures": 0, "ipopt_failures": 0,
            **scenario_parameters(task.scenario)}
