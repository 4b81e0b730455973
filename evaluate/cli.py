"""``shiplanding-evaluate``: compare controllers on identical seeded scenarios."""

from __future__ import annotations

import argparse
import json
import os
import shlex
import sys
import tempfile
from pathlib import Path

EXAMPLES = """examples:
  shiplanding-evaluate                                   # nmpc, ppo, naive on 50 paper-suite episodes
  shiplanding-evaluate --controllers nmpc,ppo --suite random --episodes 200 --jobs 2
  shiplanding-evaluate --out results/paper --save-trajectories
  shiplanding-evaluate --out results/paper --resume      # finish an interrupted run

Writes DIR/episodes.csv (one row per episode), DIR/timings.csv, DIR/summary.json,
DIR/report.md and PNG figures. Every controller sees the same list of scenarios.
"""

DEFAULT_CONTROLLERS = "nmpc,ppo,naive"


def build_parser() -> argparse.ArgumentParser:
    from evaluate.suites import SUITES

    parser = argparse.ArgumentParser(prog="shiplanding-evaluate", description=__doc__, epilog=EXAMPLES,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--controllers", default=DEFAULT_CONTROLLERS,
                        help="comma-separated controller names (default: %(default)s)")
    parser.add_argument("--episodes", type=int, default=50, help="episodes per controller (default: %(default)s)")
    parser.add_argument("--seed", type=int, default=0, help="suite seed (default: %(default)s)")
    parser.add_argument("--suite", default="paper", help=f"one of {', '.join(sorted(SUITES))} (default: %(default)s)")
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1),
                        help="worker processes (default: %(default)s)")
    parser.add_argument("--out", type=Path, default=Path("results"), help="output folder (default: %(default)s)")
    parser.add_argument("--save-trajectories", action="store_true", help="write one .npz per episode")
    parser.add_argument("--resume", action="store_true", help="continue the run already in --out")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


def validate(args, parser) -> list[str]:
    """Check every flag before any work starts; returns the controller names."""
    import controllers
    from evaluate.suites import SUITES

    names = [n.strip() for n in args.controllers.split(",") if n.strip()]
    if not names:
        parser.error("--controllers is empty; expected names such as " + DEFAULT_CONTROLLERS)
    unknown = [n for n in names if n not in controllers.available()]
    if unknown:
        parser.error(f"unknown controller(s) {unknown}; expected names from {controllers.available()}")
    if len(set(names)) != len(names):
        parser.error(f"--controllers lists a name twice: {args.controllers!r}")
    if args.suite not in SUITES:
        parser.error(f"unknown suite {args.suite!r}; expected one of {sorted(SUITES)}")
    if args.episodes <= 0:
        parser.error(f"--episodes must be a positive integer, got {args.episodes}")
    if args.jobs <= 0:
        parser.error(f"--jobs must be a positive integer, got {args.jobs}")
    if args.seed < 0:
        parser.error(f"--seed must be >= 0, got {args.seed}")
    try:
        args.out.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=args.out):
            pass
    except OSError as err:
        parser.error(f"--out {str(args.out)!r} is not a writable folder ({err.strerror})")
    run_file = args.out / "run.json"
    flags = {"controllers": names, "suite": args.suite, "episodes": args.episodes, "seed": args.seed}
    if run_file.exists():
        previous = json.loads(run_file.read_text())
        previous_flags = {k: previous.get(k) for k in flags}
        if not args.resume:
            parser.error(f"{args.out} already holds results of {previous_flags}; pass --resume to finish that "
                         "run or choose another --out (nothing was overwritten)")
        if previous_flags != flags:
            parser.error(f"--resume with different flags: {args.out} holds {previous_flags}, asked for {flags}")
    elif args.resume and (args.out / "episodes.csv").exists():
        parser.error(f"{args.out} has episodes.csv but no run.json; cannot check the flags to resume")
    return names


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    names = validate(args, parser)

    import controllers
    from controllers.rollout import run_episode
    from evaluate import report
    from evaluate.runner import Task, read_rows, run
    from evaluate.suites import make_suite

    command = "shiplanding-evaluate " + " ".join(shlex.quote(a) for a in (sys.argv[1:] if argv is None else argv))
    run_info = {"controllers": names, "suite": args.suite, "episodes": args.episodes, "seed": args.seed,
                "command": command.strip()}
    (args.out / "run.json").write_text(json.dumps(run_info, indent=2))
    scenarios = make_suite(args.suite, args.episodes, args.seed)
    trajectory_dir = None
    if args.save_trajectories:
        trajectory_dir = args.out / "trajectories"
        trajectory_dir.mkdir(exist_ok=True)
    tasks = [Task(name, args.suite, args.seed, i, s, str(trajectory_dir) if trajectory_dir else None)
             for name in names for i, s in enumerate(scenarios)]
    try:
        run(tasks, args.out, args.jobs, progress=not args.no_progress)
    except KeyboardInterrupt:
        print(f"\ninterrupted; finished episodes are in {args.out / 'episodes.csv'}; "
              "rerun with --resume to finish", file=sys.stderr)
        return 130

    rows = read_rows(args.out / "episodes.csv")
    summary = report.summarise(rows, names)
    figures = [report.plot_distributions(rows, names, args.out)]
    examples = {name: run_episode(controllers.make(name), scenarios[0]) for name in names}
    figures.append(report.plot_example_trajectories(examples, scenarios[0], args.out))
    if args.suite == "random":
        figures.append(report.plot_success_by_parameter(rows, names, args.out))
    path = report.write_report(args.out, summary, run_info, figures)
    print(f"suite {args.suite!r}, {args.episodes} episodes per controller, seed {args.seed}")
    print(report.format_table(summary))
    print(f"report: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
