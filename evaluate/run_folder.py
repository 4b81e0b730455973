"""An evaluation's output folder: refused untouched unless it is new, empty or an earlier run's, then locked.

A run writes only into a new or empty folder, or (with ``resume`` and the same flags) into the folder of an
earlier run (its ``run.json``); anything else is refused before the lock is taken, so a run never writes into a
user's files (``--out /``). The rest is checked under the lock, where no other run can change the folder.
Every refusal is a :class:`~shiplanding.evaluate.flags.Refused` naming the flag and the folder.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

from shiplanding.evaluate import output_lock
from shiplanding.evaluate.flags import Refused
from shiplanding.evaluate.runner import DuplicateEpisodes, read_rows, refuse_duplicates


def claim(out: Path, resume: bool, flags: dict) -> output_lock.FolderLock:
    """The lock of ``out`` (:func:`shiplanding.evaluate.output_lock.claim`), held until the run ends so that no
    other run writes there; :class:`Refused` where the folder is not one to write this run into."""

    def check() -> None:
        try:
            with tempfile.NamedTemporaryFile(dir=out):
                pass
        except OSError as err:
            raise Refused(f"--out {str(out)!r} is not a writable folder ({err.strerror})") from None
        _check_run_file(out, resume, flags)

    return output_lock.claim(out, "run.json", "shiplanding-evaluate", "run", resume, check, Refused)


def precheck(out: Path, resume: bool, flags: dict) -> None:
    """:class:`Refused` now, before any work, where ``out`` holds another run or a run that needs ``resume``
    (a command that runs several cells checks each folder before the first starts; :func:`claim` checks again
    under the lock)."""
    if out.is_dir():
        _check_run_file(out, resume, flags)


def _check_run_file(out: Path, resume: bool, flags: dict) -> None:
    """Under the lock: an earlier run's folder only with ``resume`` and its flags; its episodes.csv lists each
    episode once (a file that two unlocked runs wrote into would be counted twice)."""
    run_file = out / "run.json"
    if not run_file.is_file():
        return
    try:
        previous = json.loads(run_file.read_text())
        previous = {"condition": "privileged", **previous}  # runs from before conditions existed
        previous_flags = {k: previous[k] for k in flags}
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise Refused(f"{run_file} is not a run.json of shiplanding-evaluate ({err}); choose another --out") from None
    if not resume:
        raise Refused(f"{out} already holds results of {previous_flags}; pass --resume to finish that "
                      "run or choose another --out (nothing was overwritten)")
    if previous_flags != flags:
        raise Refused(f"--resume with different flags: {out} holds {previous_flags}, asked for {flags}")
    try:
        refuse_duplicates(read_rows(out / "episodes.csv", typed=False), out / "episodes.csv")
    except DuplicateEpisodes as err:
        raise Refused(f"--resume: {err} (nothing was changed)") from None
    except ValueError as err:  # not a file of this version
        raise Refused(f"--resume: {err}") from None
