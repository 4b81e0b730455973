"""One table across evaluation runs: success and impact speed per controller and condition.

    python -m shiplanding.evaluate.condition_table RESULTS_DIR [RESULTS_DIR ...]

Each folder is a finished ``shiplanding-evaluate`` run (its ``episodes.csv``); rows are grouped by
(suite, condition, controller). Prints a Markdown table: success with its Wilson 95 % interval,
the median |impact velocity| over touchdowns and the termination reasons of the failures.
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np

from shiplanding.evaluate.runner import read_rows
from shiplanding.evaluate.stats import wilson_interval


def condition_rows(folders: list[Path]) -> list[dict]:
    """The table's rows: one per (suite, condition, controller), in the order first met."""
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for folder in folders:
        path = Path(folder) / "episodes.csv"
        if not path.is_file():
            raise ValueError(f"{folder} holds no episodes.csv of shiplanding-evaluate")
        for row in read_rows(path):
            groups[(row["suite"], row["condition"], row["controller"])].append(row)
    table = []
    for (suite, condition, controller), rows in groups.items():
        successes = sum(bool(r["success"]) for r in rows)
        low, high = wilson_interval(successes, len(rows))
        impacts = [abs(r["impact_velocity"]) for r in rows if r["touched_deck"]]
        failures = Counter(r["termination_reason"] if not r["touched_deck"] else "hard or off the pad"
                           for r in rows if not r["success"])
        table.append({"suite": suite, "condition": condition, "controller": controller, "episodes": len(rows),
                      "successes": successes, "ci": (low, high),
                      "median_impact": float(np.median(impacts)) if impacts else float("nan"),
                      "failures": dict(failures)})
    return table


def markdown(table: list[dict]) -> str:
    lines = ["| suite | condition | controller | success [95 % CI] | median \\|impact velocity\\| [m/s] | failures |",
             "|---|---|---|---|---|---|"]
    for r in table:
        low, high = r["ci"]
        failures = ", ".join(f"{n} {reason}" for reason, n in sorted(r["failures"].items())) or "none"
        impact = "n/a" if np.isnan(r["median_impact"]) else f"{r['median_impact']:.3f}"
        lines.append(f"| {r['suite']} | {r['condition']} | {r['controller']} | {r['successes']}/{r['episodes']} "
                     f"[{100 * low:.0f}, {100 * high:.0f}] | {impact} | {failures} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folders", nargs="+", type=Path, help="results folders of shiplanding-evaluate")
    args = parser.parse_args(argv)
    try:
        print(markdown(condition_rows(args.folders)))
    except ValueError as err:
        parser.error(str(err))
    return 0


if __name__ == "__main__":
    sys.exit(main())
