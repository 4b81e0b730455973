"""Run controllers over a suite, in parallel, writing results episode by episode.

``episodes.csv`` gets one row per finished episode as soon as it finishes (so an
interrupted run keeps them); ``--resume`` skips the rows already there. When all are done
the file is rewritten sorted by (controller, episode), so the same flags give the same
file. Wall-clock figures (solve times) go to ``timings.csv``, which naturally differs
from run to run.

``episodes.csv`` columns (SI units; landing figures empty when the deck was not touched):

* ``controller``, ``suite``, ``condition`` (:mod:`shiplanding.evaluate.conditions`), ``seed`` (suite
  seed), ``episode`` (index in the suite);
* ``termination_reason`` (touchdown, water, arena, speed, tilt, spin, non_finite, time_limit; ``error``: the
  episode could not be run, see below),
  ``success``, ``touched_deck``, ``on_pad``;
* ``peak_time_error`` [s], ``peak_height_error`` [m], ``impact_velocity`` [m/s, signed,
  negative = closing], ``horizontal_speed`` [m/s], ``offset`` [m], ``tilt`` [rad]: the
  env's ``info["landing"]``;
* ``time_to_land`` [s], ``control_effort`` [s] (see :func:`evaluate.metrics.control_effort`),
  ``steps``, ``qp_failures``, ``ipopt_failures`` (NMPC solver fallbacks in the episode);
* ``forecast_rmse_0.5s`` .. ``forecast_rmse_3s`` [m]: the RMSE of the controller's own deck-heave
  forecasts at that horizon over the episode's samples, against the true sea (controllers that
  forecast from sensors, e.g. the robust NMPC in sensor mode; empty for the others);
* the scenario (:meth:`shiplanding_env.Scenario.describe`): ``components`` (wave components),
  ``amplitude`` [m], ``wavenumber`` [rad/m], ``wave_direction_deg``, ``phase`` [rad] (of the
  dominant component), ``crest_height`` [m], ``vessel_speed`` [m/s], ``vessel_heading_deg``,
  ``encounter_period`` [s], ``peak_deck_speed`` [m/s], ``dominant_wave_speed`` [m/s], ``deck_model``.

:func:`read_rows` gives the rows back typed (bools, ints, floats; empty cells as nan).

``timings.csv``: ``episode_wall_s`` and, for the NMPC, the median and max per-sample solve
time (feedback + preparation) and feedback time in ms, cold-start sample excluded.

Both files end each row with ``checksum``, the CRC-32 of the row's other cells: a row cut
anywhere by a hard kill (even inside its last number) fails it and is dropped on ``--resume``.

An interrupt (SIGINT, Ctrl-C) stops the run even where a solver catches it (see
:mod:`shiplanding.evaluate.worker`, which runs each episode on either backend); an episode that ran while it
arrived is never recorded.

The tasks of a run are usually a :class:`shiplanding.evaluate.plan.Cell`, which draws each scenario when its
episode is submitted: a list of a million scenarios (2 kB to 30 kB each, 0.2 to 5 ms to draw) took gigabytes
and minutes before the first episode started. Only about two tasks per worker are submitted at a time.

A file that lists an episode twice (written by two runs at once, before ``--out`` was locked) is refused
(:class:`DuplicateEpisodes`) by :func:`run` before it rewrites anything, and by the summary. A file that
cannot be written (a full disk) raises :class:`~shiplanding.evaluate.files.WriteError` naming it; no temporary
file is left behind, and the rows already written are safe.

Backends (``run(..., backend=)``): ``"process"`` runs the episodes in a local process pool (or in
this process with ``jobs=1``); ``"ray"`` runs them as Ray tasks on a cluster
(:mod:`shiplanding.evaluate.ray_backend`, an optional extra), with the same ``episodes.csv``. Rows
are written here, by this process, whichever backend ran them. An episode the Ray backend could
not run (its worker died on both tries) gets an error row (:func:`~shiplanding.evaluate.worker.error_row`:
termination_reason ``error``, no landing figures, no timing row); ``--resume`` runs such episodes again.
"""

from __future__ import annotations

import contextlib
import csv
import math
import os
import signal
import threading
import zlib
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Protocol, runtime_checkable

from shiplanding.evaluate import ray_backend
from shiplanding.evaluate.files import WriteError, replacing, writing
from shiplanding.evaluate.job_runner import InThisProcess, ProcessPool, as_finished
from shiplanding.evaluate.metrics import FORECAST_COLUMNS, LANDING_FIGURES
from shiplanding.evaluate.suites import WEATHER_COLUMNS
from shiplanding.evaluate.worker import (
    ERROR,
    BackendError,
    Task,
    catch_interrupts,
    error_row,
    run_task,
)
from shiplanding_env import Scenario

__all__ = [  # with what a caller of run() meets: its tasks, the error rows, the errors it raises
    "BACKENDS", "CHECKSUM", "EPISODE_COLUMNS", "ERROR", "IN_FLIGHT_PER_JOB", "SCENARIO_COLUMNS", "TIMING_COLUMNS",
    "BackendError", "DuplicateEpisodes", "LazyTasks", "Task", "WriteError", "catch_interrupts", "duplicated_episodes",
    "error_row", "read_rows", "refuse_duplicates", "row_checksum", "run", "run_task",
]

SCENARIO_COLUMNS = tuple(Scenario().describe())
EPISODE_COLUMNS = (
    "controller", "suite", "condition", "seed", "episode", "termination_reason", "success", "touched_deck", "on_pad",
    "outcome", *LANDING_FIGURES, "time_to_land", "control_effort", "steps", "qp_failures", "ipopt_failures",
    *FORECAST_COLUMNS, *SCENARIO_COLUMNS, *WEATHER_COLUMNS,
)
_TEXT_COLUMNS = {"controller", "suite", "condition", "termination_reason", "outcome", "deck_model"}
_BOOL_COLUMNS = {"success", "touched_deck", "on_pad"}
_INT_COLUMNS = {"seed", "episode", "steps", "qp_failures", "ipopt_failures", "components"}
TIMING_COLUMNS = ("controller", "episode", "episode_wall_s", "solve_median_ms", "solve_max_ms",
                  "feedback_median_ms", "feedback_max_ms")
CHECKSUM = "checksum"
"""Last column of both files: CRC-32 of the row's other cells (see :func:`row_checksum`)."""
BACKENDS = ("process", "ray")


class DuplicateEpisodes(ValueError):
    """A results file lists a (controller, episode) more than once: counting it would double those episodes."""


def duplicated_episodes(rows: Iterable[dict]) -> list[tuple[str, int]]:
    """The (controller, episode) keys that more than one row holds, sorted."""
    seen, twice = set(), set()
    for r in rows:
        key = (r["controller"], int(r["episode"]))
        (twice if key in seen else seen).add(key)
    return sorted(twice)


def refuse_duplicates(rows: Iterable[dict], source) -> None:
    """:class:`DuplicateEpisodes` naming ``source`` and the keys where a (controller, episode) has two rows."""
    twice = duplicated_episodes(rows)
    if twice:
        shown = ", ".join(f"({c!r}, {i})" for c, i in twice[:5]) + (f" and {len(twice) - 5} more" if len(twice) > 5
                                                                      else "")
        raise DuplicateEpisodes(
            f"{source}: {len(twice)} (controller, episode) key(s) have more than one row: {shown}. Two runs wrote "
            "into this folder at once; counting them would double those episodes. Keep one row of each key (the "
            "same flags give the same row) or start a new --out")


@runtime_checkable
class LazyTasks(Protocol):
    """Tasks drawn as they are iterated (:class:`shiplanding.evaluate.plan.Cell`): their number, controllers and
    whether a (controller, episode) is one of them are known without drawing a scenario."""

    controllers: tuple[str, ...]

    def __len__(self) -> int: ...

    def __iter__(self) -> Iterator[Task]: ...

    def holds(self, key: tuple[str, int]) -> bool: ...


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


def row_checksum(cells: dict, columns) -> str:
    """CRC-32 (8 hex digits) of the row's cells as written, in column order."""
    text = "\x1f".join("" if cells[c] is None else str(cells[c]) for c in columns if c != CHECKSUM)
    return f"{zlib.crc32(text.encode()):08x}"


def read_rows(path: Path, typed: bool = True) -> list[dict]:
    """The complete rows of a results CSV, typed by column (without ``checksum``).

    A row whose checksum does not match its cells (cut short by a hard kill) is dropped. A file
    without the checksum column was not written by this version: ``ValueError``.
    """
    if not path.exists():
        return []
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        columns = reader.fieldnames or []
        if columns and columns[-1] != CHECKSUM:
            raise ValueError(f"{path}: its last column is {columns[-1]!r}, expected {CHECKSUM!r}; it was not "
                             "written by this version of shiplanding-evaluate (start a new --out)")
        rows = [r for r in reader
                if None not in r.values() and None not in r and r[CHECKSUM] == row_checksum(r, columns)]
    for r in rows:
        del r[CHECKSUM]
    if not typed:
        return rows
    try:
        return [{k: _typed(k, v) for k, v in r.items()} for r in rows]
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from None


def _with_checksum(row: dict, columns) -> dict:
    return {**row, CHECKSUM: row_checksum(row, columns)}


def _append(path: Path, columns, row: dict) -> None:
    new = not path.exists() or path.stat().st_size == 0
    columns = (*columns, CHECKSUM)
    with writing(path), open(path, "a", newline="") as f:  # a row cut by a full disk fails its checksum
        writer = csv.DictWriter(f, fieldnames=columns)
        if new:
            writer.writeheader()
        writer.writerow(_with_checksum(row, columns))
        f.flush()
        os.fsync(f.fileno())


def _format(row: dict) -> dict:
    return {k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()}


def _sort_file(path: Path, columns, rows: list[dict] | None = None) -> None:
    """Rewrite ``path`` with ``rows`` (default: its complete rows) sorted by (controller, episode)."""
    rows = read_rows(path, typed=False) if rows is None else rows
    rows.sort(key=lambda r: (r["controller"], int(r["episode"])))
    columns = (*columns, CHECKSUM)
    with replacing(path, newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        writer.writeheader()
        writer.writerows(_with_checksum(r, columns) for r in rows)


IN_FLIGHT_PER_JOB = 2
"""Tasks submitted per worker process at a time: enough to keep each busy, never the whole plan."""


def _process_results(todo: Iterable[Task], jobs: int) -> Iterator[tuple[dict, dict]]:
    """(row, timing) of each task as it finishes: in this process (``jobs == 1``) or a process pool."""
    if jobs == 1:
        with contextlib.closing(as_finished(InThisProcess(run_task), todo, 1)) as finished:
            for _, done in finished:
                yield done.result()
        return
    with ProcessPool(run_task, jobs) as pool, contextlib.closing(
            as_finished(pool, todo, IN_FLIGHT_PER_JOB * jobs)) as finished:
        for _, future in finished:  # closing it (an interrupt, an error) cancels the tasks not started
            yield future.result()


def run(tasks: LazyTasks | Sequence[Task], out: Path, jobs: int | None, progress: bool = True,
        backend: str = "process", address: str | None = None) -> int:
    """Run the tasks not yet in ``out/episodes.csv``; rows are appended as episodes finish.

    ``backend`` is ``"process"`` (``jobs`` worker processes) or ``"ray"`` (Ray tasks: a local cluster of
    ``jobs`` CPUs, or the running cluster at ``address``; see :mod:`shiplanding.evaluate.ray_backend`).
    Error rows already in the file are dropped first, so their episodes run again; a file that lists an
    episode twice is refused (:class:`DuplicateEpisodes`) before anything is rewritten. Returns the number of
    episodes recorded as errors by this call (0 with the process backend, whose errors stop the run).
    """
    from tqdm import tqdm

    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; expected one of {BACKENDS}")
    if backend == "process" and (address is not None or jobs is None):
        raise ValueError("the process backend takes a number of jobs and no address")
    episodes_csv, timings_csv = out / "episodes.csv", out / "timings.csv"
    kept = read_rows(episodes_csv, typed=False)
    refuse_duplicates(kept, episodes_csv)
    kept = [r for r in kept if r["termination_reason"] != ERROR]  # error rows are run again
    for path, columns, rows in ((episodes_csv, EPISODE_COLUMNS, kept), (timings_csv, TIMING_COLUMNS, None)):
        if path.exists():  # keep only complete rows before appending
            _sort_file(path, columns, rows)
    done = {(r["controller"], int(r["episode"])) for r in kept}
    del kept
    if isinstance(tasks, LazyTasks):
        initial = sum(map(tasks.holds, done))
    else:
        initial = sum((t.controller, t.episode) in done for t in tasks)
    todo = (t for t in tasks if (t.controller, t.episode) not in done)
    bar = tqdm(total=len(tasks), initial=initial, disable=not progress, unit="episode")
    previous_handler = signal.getsignal(signal.SIGINT)
    in_main_thread = threading.current_thread() is threading.main_thread()
    errors = 0
    try:
        if in_main_thread:
            catch_interrupts()
        if backend == "ray":
            names = tasks.controllers if isinstance(tasks, LazyTasks) else sorted({t.controller for t in tasks})
            results = ray_backend.results(todo, jobs, address, controllers=names)
        else:
            results = _process_results(todo, jobs)
        with contextlib.closing(results):  # an interrupt here stops the workers before we go on
            for row, timing in results:
                _append(episodes_csv, EPISODE_COLUMNS, _format(row))
                if timing is not None:
                    _append(timings_csv, TIMING_COLUMNS, _format(timing))
                errors += row["termination_reason"] == ERROR
                bar.update()
    finally:
        bar.close()
        if in_main_thread:
            signal.signal(signal.SIGINT, previous_handler)
    _sort_file(episodes_csv, EPISODE_COLUMNS)
    _sort_file(timings_csv, TIMING_COLUMNS)
    return errors
