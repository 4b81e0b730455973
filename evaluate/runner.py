"""Run controllers over a suite, in parallel, writing results episode by episode.

``episodes.csv`` gets one row per finished episode as soon as it finishes (so an
interrupted run keeps them); ``--resume`` skips the rows already there. When all are done
the file is rewritten sorted by (controller, episode), so the same flags give the same
file. Wall-clock figures (solve times) go to ``timings.csv``, which naturally differs
from run to run.

``episodes.csv`` columns (SI units; landing figures empty when the deck was not touched):

* ``controller``, ``suite``, ``seed`` (suite seed), ``episode`` (index in the suite);
* ``termination_reason`` (touchdown, water, arena, speed, tilt, spin, time_limit),
  ``success``, ``touched_deck``, ``on_pad``;
* ``peak_time_error`` [s], ``peak_height_error`` [m], ``impact_velocity`` [m/s, signed,
  negative = closing], ``horizontal_speed`` [m/s], ``offset`` [m], ``tilt`` [rad]: the
  env's ``info["landing"]``;
* ``time_to_land`` [s], ``control_effort`` [s] (see :func:`evaluate.metrics.control_effort`),
  ``steps``, ``qp_failures``, ``ipopt_failures`` (NMPC solver fallbacks in the episode);
* the scenario (:meth:`shiplanding_env.Scenario.describe`): ``components`` (wave components),
  ``amplitude`` [m], ``wavenumber`` [rad/m], ``wave_direction_deg``, ``phase`` [rad] (of the
  dominant component), ``crest_height`` [m], ``vessel_speed`` [m/s], ``vessel_heading_deg``,
  ``encounter_period`` [s], ``peak_deck_speed`` [m/s], ``dominant_wave_speed`` [m/s], ``deck_model``.

:func:`read_rows` gives the rows back typed (bools, ints, floats; empty cells as nan).

``timings.csv``: ``episode_wall_s`` and, for the NMPC, the median and max per-sample solve
time (feedback + preparation) and feedback time in ms, cold-start sample excluded.
"""

from __future__ import annotations

import csv
import json
import math
import os
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evaluate.metrics import LANDING_FIGURES, episode_figures
from evaluate.suites import scenario_parameters
from shiplanding_env import Scenario

SCENARIO_COLUMNS = tuple(Scenario().describe())
EPISODE_COLUMNS = (
    "controller", "suite", "seed", "episode", "termination_reason", "success", "touched_deck", "on_pad",
    *LANDING_FIGURES, "time_to_land", "control_effort", "steps", "qp_failures", "ipopt_failures",
    *SCENARIO_COLUMNS,
)
_TEXT_COLUMNS = {"controller", "suite", "termination_reason", "deck_model"}
_BOOL_COLUMNS = {"success", "touched_deck", "on_pad"}
_INT_COLUMNS = {"seed", "episode", "steps", "qp_failures", "ipopt_failures", "components"}
TIMING_COLUMNS = ("controller", "episode", "episode_wall_s", "solve_median_ms", "solve_max_ms",
                  "feedback_median_ms", "feedback_max_ms")


@dataclass(frozen=True)
class Task:
    controller: str
    suite: str
    seed: int
    episode: int
    scenario: Scenario
    trajectory_dir: str | None


_CONTROLLERS: dict = {}


def _worker_init() -> None:
    import torch

    torch.set_num_threads(1)


def run_task(task: Task) -> tuple[dict, dict]:
    """Run one episode; returns (episode row, timing row). Controllers are built once per process."""
    import controllers
    from controllers.rollout import run_episode

    if task.controller not in _CONTROLLERS:
        _CONTROLLERS[task.controller] = controllers.make(task.controller)
    controller = _CONTROLLERS[task.controller]
    scenario = task.scenario
    start = time.perf_counter()
    episode = run_episode(controller, scenario)
    wall = time.perf_counter() - start
    from shiplanding_env import QuadrotorParams

    diagnostics = episode.diagnostics
    row = {"controller": task.controller, "suite": task.suite, "seed": task.seed, "episode": task.episode,
           **episode_figures(episode, QuadrotorParams()),
           "qp_failures": int(diagnostics.get("qp_failures", 0)),
           "ipopt_failures": int(diagnostics.get("ipopt_failures", 0)),
           **scenario_parameters(scenario)}
    solve = np.asarray(diagnostics.get("solve_times_ms", []), dtype=float)
    feedback = np.asarray(diagnostics.get("feedback_times_ms", []), dtype=float)
    timing = {"controller": task.controller, "episode": task.episode, "episode_wall_s": round(wall, 4),
              "solve_median_ms": float(np.median(solve)) if solve.size else math.nan,
              "solve_max_ms": float(solve.max()) if solve.size else math.nan,
              "feedback_median_ms": float(np.median(feedback)) if feedback.size else math.nan,
              "feedback_max_ms": float(feedback.max()) if feedback.size else math.nan}
    if task.trajectory_dir is not None:
        path = Path(task.trajectory_dir) / f"{task.controller}_{task.episode:05d}.npz"
        np.savez_compressed(
            path, time=episode.times, quad_state=episode.states, deck_height=episode.deck_heights,
            deck_heave_rate=np.array([scenario.deck.heave_rate(t) for t in episode.times]),
            action=episode.actions, scenario_json=np.array(json.dumps(scenario.to_dict())),
        )
    return row, timing


def _typed(key: str, value: str):
    if key in _TEXT_COLUMNS:
        return value
    if key in _BOOL_COLUMNS:
        if value not in ("True", "False"):
            raise ValueError(f"column {key!r} holds {value!r}, expected True or False")
        return value == "True"
    if key in _INT_COLUMNS:
        return int(value)
    return float(value) if value != "" else math.nan


def read_rows(path: Path, typed: bool = True) -> list[dict]:
    """The complete rows of a results CSV (a row cut short by a hard kill is dropped), typed by column."""
    if not path.exists():
        return []
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if None not in r.values() and None not in r]
    if not typed:
        return rows
    try:
        return [{k: _typed(k, v) for k, v in r.items()} for r in rows]
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from None


def _append(path: Path, columns, row: dict) -> None:
    new = not path.exists() or path.stat().st_size == 0
    with open(path, "a", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        if new:
            writer.writeheader()
        writer.writerow(row)
        f.flush()
        os.fsync(f.fileno())


def _format(row: dict) -> dict:
    return {k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()}


def _sort_file(path: Path, columns) -> None:
    rows = read_rows(path, typed=False)
    rows.sort(key=lambda r: (r["controller"], int(r["episode"])))
    tmp = path.with_suffix(".tmp")
    with open(tmp, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(tmp, path)


def run(tasks: list[Task], out: Path, jobs: int, progress: bool = True) -> None:
    """Run the tasks not yet in ``out/episodes.csv``; rows are appended as episodes finish."""
    from tqdm import tqdm

    episodes_csv, timings_csv = out / "episodes.csv", out / "timings.csv"
    for path, columns in ((episodes_csv, EPISODE_COLUMNS), (timings_csv, TIMING_COLUMNS)):
        if path.exists():
            _sort_file(path, columns)  # keep only complete rows before appending
    done = {(r["controller"], int(r["episode"])) for r in read_rows(episodes_csv)}
    todo = [t for t in tasks if (t.controller, t.episode) not in done]
    bar = tqdm(total=len(tasks), initial=len(tasks) - len(todo), disable=not progress, unit="episode")
    try:
        if jobs == 1:
            _worker_init()
            for task in todo:
                row, timing = run_task(task)
                _append(episodes_csv, EPISODE_COLUMNS, _format(row))
                _append(timings_csv, TIMING_COLUMNS, _format(timing))
                bar.update()
        else:
            with ProcessPoolExecutor(max_workers=jobs, initializer=_worker_init) as pool:
                pending = {pool.submit(run_task, t) for t in todo}
                try:
                    while pending:
                        finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                        for future in finished:
                            row, timing = future.result()
                            _append(episodes_csv, EPISODE_COLUMNS, _format(row))
                            _append(timings_csv, TIMING_COLUMNS, _format(timing))
                            bar.update()
                except BaseException:
                    for future in pending:
                        future.cancel()
                    raise
    finally:
        bar.close()
    _sort_file(episodes_csv, EPISODE_COLUMNS)
    _sort_file(timings_csv, TIMING_COLUMNS)
