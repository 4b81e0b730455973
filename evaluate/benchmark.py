"""``shiplanding-benchmark``: the named controllers on the benchmark tiers' report episodes, and the leaderboard.

Each tier (:mod:`shiplanding_env.tiers`) is one evaluation cell (:class:`shiplanding.evaluate.plan.Cell`: the
tier's suite under the tier's condition), run into ``DIR/<tier>/`` with ``shiplanding-evaluate``'s files and
checks; then ``DIR/leaderboard.json`` (:data:`SCHEMA` ``v1``, ``docs/benchmark.md``) and ``DIR/leaderboard.md`` are
computed from those folders' ``episodes.csv`` alone, so they are never edited by hand and can be rewritten at any
time (``--report-only``).
"""

from __future__ import annotations

import argparse
import json
import math
import shlex
import sys
from collections import Counter
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from shiplanding import controllers
from shiplanding.evaluate import plan, run_folder
from shiplanding.evaluate.files import WriteError, write_atomically
from shiplanding.evaluate.flags import MAX_EPISODES, MAX_JOBS, MAX_SEED, Refused, bounded_int
from shiplanding.evaluate.runner import read_rows
from shiplanding.evaluate.stats import wilson_interval
from shiplanding_env.tiers import DEV_SEED, REPORT_SEED, TIER_BY_NAME, TIER_EPISODE_STEPS, TIER_LIST, TIERS

SCHEMA = "shiplanding-leaderboard"
VERSION = "v1"
TIME_LIMIT = TIER_EPISODE_STEPS * 0.1
"""A tier episode's time limit, s (600 control periods of 0.1 s)."""
QUIESCENT_HEAVE_RATE = 0.25
"""Most deck heave rate (m/s, either sign) at which a touchdown counts as quiescent."""
QUIESCENT_TILT_RATE = 0.1
"""Most deck tilt rate (rad/s, 5.7 deg/s) at which a touchdown counts as quiescent."""
SCORE_FORMULA = "100 * mean over episodes of success * (1 - 0.5 * time_to_land / time_limit)"
"""The tier score: a landing that holds scores 1 at once and 0.5 at the time limit, anything else 0."""
DEFAULT_CONTROLLERS = "robust-nmpc,ppo-sensors"
EXAMPLES = f"""examples:
  shiplanding-benchmark --out results/benchmark        # every tier, {DEFAULT_CONTROLLERS}, 200 episodes
  shiplanding-benchmark --tiers calm,rough --controllers robust-nmpc --episodes 50 --jobs 2 --out results/b
  shiplanding-benchmark --seed {DEV_SEED} --out results/dev                   # the dev episodes: tune and select here
  shiplanding-benchmark --backend ray --address HEAD:6379 --out results/b     # on a Ray cluster (docs/cluster.md)
  shiplanding-benchmark --out results/benchmark --resume                 # finish an interrupted run
  shiplanding-benchmark --out results/benchmark --report-only            # rewrite the leaderboard from the rows

Seeds: the report episodes are suite seed {REPORT_SEED} of each tier (the default); the dev episodes are seed
{DEV_SEED}; any other --seed is a held-out check, and the leaderboard says which it is.
Exit status: as shiplanding-evaluate's, the worst of the tiers'.
"""


def seed_role(seed: int) -> str:
    """``report``, ``dev`` or ``held-out``: what the episodes of suite seed ``seed`` are for."""
    return "report" if seed == REPORT_SEED else "dev" if seed == DEV_SEED else "held-out"


def tier_cell(name: str, controller_names: tuple[str, ...], episodes: int, seed: int) -> plan.Cell:
    """Tier ``name``'s evaluation cell: its suite under its condition (both ``tier-<name>``)."""
    tier = TIER_BY_NAME[name]
    return plan.Cell(controller_names, tier.sampler_name, episodes, seed, tier.sampler_name)


def _quiescent(row: dict) -> bool:
    return abs(row["deck_heave_rate"]) <= QUIESCENT_HEAVE_RATE and abs(row["deck_tilt_rate"]) <= QUIESCENT_TILT_RATE


def _finite_median(values) -> float | None:
    values = [v for v in values if math.isfinite(v)]
    return float(np.median(values)) if values else None


def controller_entry(name: str, rows: list[dict]) -> dict:
    """One controller's figures on one tier, from its ``episodes.csv`` rows."""
    n = len(rows)
    successes = sum(bool(r["success"]) for r in rows)
    low, high = wilson_interval(successes, n)
    touched = [r for r in rows if r["touched_deck"]]
    score = 100.0 * float(np.mean([(1.0 - 0.5 * r["time_to_land"] / TIME_LIMIT) if r["success"] else 0.0
                                   for r in rows])) if n else None
    outcomes = Counter(r["outcome"] or r["termination_reason"] for r in rows)
    return {
        "controller": name, "episodes": n, "successes": successes,
        "success_rate": successes / n if n else None, "success_ci95": [low, high] if n else None,
        "score": score,
        "touchdowns": len(touched),
        "quiescent_touchdown_rate": (sum(_quiescent(r) for r in touched) / len(touched)) if touched else None,
        "median_impact_speed": _finite_median([abs(r["impact_velocity"]) for r in touched]),
        "median_time_to_land": _finite_median([r["time_to_land"] for r in rows if r["success"]]),
        "outcomes": dict(sorted(outcomes.items())),
    }


def leaderboard(out: Path, tiers: list[str], seed: int, episodes: int, command: str,
                run_commands: dict[str, str] | None = None) -> dict:
    """The ``leaderboard.json`` of the run in ``out`` (every tier's ``episodes.csv``), schema :data:`VERSION`:
    ``command`` wrote it, ``run_commands[tier]`` ran that tier's episodes (its ``run.json``)."""
    entries = []
    for name in tiers:
        rows = read_rows(out / name / "episodes.csv")
        by_controller: dict[str, list[dict]] = {}
        for r in rows:
            by_controller.setdefault(r["controller"], []).append(r)
        board = sorted((controller_entry(c, rs) for c, rs in by_controller.items()),
                       key=lambda e: (-(e["score"] or 0.0), e["controller"]))
        tier = TIER_BY_NAME[name]
        entries.append({"tier": name, "id": TIERS[name], "suite": tier.sampler_name, "condition": tier.sampler_name,
                        "run_command": (run_commands or {}).get(name, command), "why": tier.why,
                        "controllers": board})
    return {
        "schema": SCHEMA, "version": VERSION,
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"), "command": command,
        "seed": seed, "seed_role": seed_role(seed), "episodes_per_controller": episodes,
        "time_limit_s": TIME_LIMIT, "score_formula": SCORE_FORMULA,
        "quiescent": {"max_abs_deck_heave_rate_m_s": QUIESCENT_HEAVE_RATE,
                      "max_deck_tilt_rate_rad_s": QUIESCENT_TILT_RATE},
        "tiers": entries,
    }


SEED_NOTES = {
    "report": "Report episodes (suite seed {seed}): nothing the project ships was trained, tuned or selected on them.",
    "dev": "Dev episodes (suite seed {seed}): for tuning and selection; not a result to report.",
    "held-out": "Held-out episodes (suite seed {seed}, neither the report nor the dev seed): a check, not the "
                "leaderboard.",
}


def _pct(value) -> str:
    return "-" if value is None else f"{100.0 * value:.0f} %"


def _num(value, digits: int = 2) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def page(board: dict) -> str:
    """The leaderboard page (Markdown) of a ``leaderboard.json``."""
    lines = [f"# ShipLanding Benchmark {board['version']}: leaderboard", "",
             SEED_NOTES[board["seed_role"]].format(seed=board["seed"]),
             f"{board['episodes_per_controller']} episodes per tier and controller; written by "
             f"`{board['command']}` on {board['created']} from the tiers' `episodes.csv` files (never edited by "
             "hand), whose episodes the command under each tier's heading ran.",
             "", f"Score: {board['score_formula']} (time limit {board['time_limit_s']:g} s). Quiescent touchdown: "
             f"|deck heave rate| <= {QUIESCENT_HEAVE_RATE:g} m/s and deck tilt rate <= {QUIESCENT_TILT_RATE:g} rad/s "
             "at first contact. Success: the contact phase's outcome is `held` on the pad (docs/contact.md).", ""]
    for tier in board["tiers"]:
        lines += [f"## {tier['tier']} (`{tier['id']}`)", "", tier["why"], "",
                  f"Episodes run by `{tier['run_command']}`.", "",
                  "| controller | score | success [95 % CI] | quiescent touchdowns | median impact speed | "
                  "median time to land | outcomes |", "|---|---|---|---|---|---|---|"]
        for e in tier["controllers"]:
            ci = e["success_ci95"]
            success = f"{_pct(e['success_rate'])} [{100 * ci[0]:.0f}, {100 * ci[1]:.0f}]" if ci else "-"
            outcomes = ", ".join(f"{k} {v}" for k, v in e["outcomes"].items())
            lines.append(f"| {e['controller']} | {_num(e['score'], 1)} | {success} | "
                         f"{_pct(e['quiescent_touchdown_rate'])} | {_num(e['median_impact_speed'])} m/s | "
                         f"{_num(e['median_time_to_land'], 1)} s | {outcomes} |")
        lines.append("")
    return "\n".join(lines)


def write_leaderboard(out: Path, board: dict, page_path: Path | None = None) -> Path:
    """Write ``out/leaderboard.json`` and ``out/leaderboard.md`` (and the page at ``page_path``); the json's path."""
    write_atomically(out / "leaderboard.json", json.dumps(board, indent=2) + "\n")
    text = page(board) + "\n"
    write_atomically(out / "leaderboard.md", text)
    if page_path is not None:
        write_atomically(page_path, text)
    return out / "leaderboard.json"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="shiplanding-benchmark", description=__doc__.splitlines()[0],
                                     epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tiers", default=",".join(TIERS),
                        help=f"comma-separated tiers, of {', '.join(TIERS)} (default: all, easiest first)")
    parser.add_argument("--controllers", default=DEFAULT_CONTROLLERS,
                        help=f"comma-separated controller names, of {', '.join(controllers.available())} "
                             "(default: %(default)s)")
    parser.add_argument("--episodes", type=bounded_int(1, MAX_EPISODES), default=200,
                        help="episodes per tier and controller (default: %(default)s)")
    parser.add_argument("--seed", type=bounded_int(0, MAX_SEED), default=REPORT_SEED,
                        help=f"suite seed (default: {REPORT_SEED}, the report episodes; {DEV_SEED}: the dev ones)")
    parser.add_argument("--jobs", type=bounded_int(1, MAX_JOBS), default=None,
                        help=f"worker processes, or CPUs of the local Ray cluster (default: {plan.DEFAULT_JOBS})")
    parser.add_argument("--backend", choices=plan.BACKENDS, default="process",
                        help="process or ray, as shiplanding-evaluate's (default: %(default)s)")
    parser.add_argument("--address", metavar="ADDR", help="with --backend ray: the running Ray cluster to use")
    parser.add_argument("--out", type=Path, required=True,
                        help="output folder: one subfolder per tier, and the leaderboard")
    parser.add_argument("--page", type=Path, default=None,
                        help="also write the leaderboard page here (e.g. docs/leaderboard.md)")
    parser.add_argument("--resume", action="store_true", help="continue the run already in --out")
    parser.add_argument("--report-only", action="store_true",
                        help="run nothing: rewrite the leaderboard from the tiers' episodes.csv in --out")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


def _names(text: str, flag: str, known, parser) -> list[str]:
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        parser.error(f"{flag} is empty; expected names from {list(known)}")
    unknown = [n for n in names if n not in known]
    if unknown:
        parser.error(f"{flag}: unknown name(s) {unknown}; expected names from {list(known)}")
    if len(set(names)) != len(names):
        parser.error(f"{flag} lists a name twice: {text!r}")
    return names


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    tiers = _names(args.tiers, "--tiers", TIERS, parser)
    names = tuple(_names(args.controllers, "--controllers", controllers.available(), parser))
    tiers = [t.name for t in TIER_LIST if t.name in tiers]  # easiest first, whatever the order asked
    command = "shiplanding-benchmark " + " ".join(shlex.quote(a) for a in (sys.argv[1:] if argv is None else argv))
    status = 0
    if not args.report_only:
        try:
            backend = plan.check_backend(args.backend, args.jobs, args.address)
        except Refused as err:
            parser.error(str(err))
        for tier in tiers:  # before any work: a folder that holds another run, a tier a controller cannot fly
            try:
                run_folder.precheck(args.out / tier, args.resume, tier_cell(tier, names, args.episodes,
                                                                            args.seed).flags())
            except Refused as err:
                parser.error(str(err))
            for name in names:
                reason = plan.why_not(name, TIER_BY_NAME[tier].sampler_name, TIER_BY_NAME[tier].sampler_name)
                if reason is not None:
                    parser.error(reason)
        for tier in tiers:
            cell = tier_cell(tier, names, args.episodes, args.seed)
            try:
                code = plan.run_cell(cell, args.out / tier, backend, command=command, resume=args.resume,
                                     progress=not args.no_progress)
            except Refused as err:
                parser.error(str(err))
            if code in (2, 130):
                return code
            status = max(status, code)
    try:
        seed, episodes, run_commands = run_flags(args.out, tiers)
    except ValueError as err:
        parser.error(str(err))
    try:
        board = leaderboard(args.out, tiers, seed, episodes, command, run_commands)
        path = write_leaderboard(args.out, board, args.page)
    except WriteError as err:
        print(f"shiplanding-benchmark: error: cannot write {err.filename}: {err.strerror}", file=sys.stderr)
        return 2
    print(f"leaderboard: {path} ({seed_role(seed)} episodes, suite seed {seed})")
    return status


def run_flags(out: Path, tiers: list[str]) -> tuple[int, int, dict[str, str]]:
    """The suite seed and episodes of the tiers' runs in ``out`` (their ``run.json``), which must agree, and the
    command that ran each tier; a ValueError naming the folder where a tier has not run or the runs differ."""
    flags, commands = {}, {}
    for tier in tiers:
        path = out / tier / "run.json"
        if not (out / tier / "episodes.csv").exists() or not path.exists():
            raise ValueError(f"--out {out}: tier {tier!r} has not run there (no {path} and episodes.csv); run it "
                             "first (without --report-only)")
        run = json.loads(path.read_text())
        flags[tier] = (int(run["seed"]), int(run["episodes"]))
        commands[tier] = str(run.get("command", ""))
    if len(set(flags.values())) > 1:
        raise ValueError(f"--out {out}: the tiers ran with different seeds or episodes {flags}; a leaderboard "
                         "compares one protocol: rerun them alike")
    return (*next(iter(flags.values())), commands)


if __name__ == "__main__":
    sys.exit(main())
