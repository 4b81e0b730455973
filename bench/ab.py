"""A/B speed comparison with another checkout, run alternately on this machine.

    python -m bench.ab /path/to/other/checkout [--rounds 6] [--sizes 1,64,1024]

This machine is shared and its speed drifts by tens of percent within minutes, so figures
of two versions measured minutes apart say little. Here each round measures this tree
and the other one right after each other (each in a fresh interpreter, with the other
tree first on ``sys.path``) and the report is the median, over rounds, of the ratio
this / other, next to the median rates. Measured: the single env's ``step()`` and ``reset()`` calls
and the native vector env at each size (``bench.env_step`` and ``bench.vector_step``).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]
_PROBE = """
import json, sys
from bench import env_step, vector_step
sizes = [int(s) for s in sys.argv[1].split(",")]
env_step.measure_env(2_000, seed=0)  # warm-up (numba cache load)
out = {"env step": env_step.measure_env(30_000, seed=0)[0], "env reset": env_step.measure_env(30_000, seed=0)[2]}
for n in sizes:
    out[f"vector N={n}"] = vector_step.measure(n, "vector_entry_point", seconds=0.5)
print(json.dumps(out))
"""


def measure(tree: Path, sizes: str) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree))
    done = subprocess.run([sys.executable, "-c", _PROBE, sizes], cwd=tree, env=env, check=True,
                          capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("other", type=Path, help="the other checkout (e.g. a git worktree of an older commit)")
    parser.add_argument("--rounds", type=int, default=6)
    parser.add_argument("--sizes", default="1,64,1024")
    args = parser.parse_args(argv)
    if not (args.other / "shiplanding_env" / "__init__.py").is_file():
        parser.error(f"{args.other} is not a shiplanding checkout (no shiplanding_env/__init__.py)")
    if args.rounds <= 0:
        parser.error(f"--rounds must be positive, got {args.rounds}")
    this, other = [], []
    for k in range(args.rounds):
        if k % 2 == 0:  # alternate which goes first
            mine = measure(HERE, args.sizes)
            theirs = measure(args.other.resolve(), args.sizes)
        else:
            theirs = measure(args.other.resolve(), args.sizes)
            mine = measure(HERE, args.sizes)
        this.append(mine)
        other.append(theirs)
    print(f"{'figure':<16}{'this [1/s]':>16}{'other [1/s]':>17}{'median ratio':>14}  ({args.rounds} rounds)")
    for key in this[0]:
        ratio = statistics.median(a[key] / b[key] for a, b in zip(this, other))
        print(f"{key:<16}{statistics.median(a[key] for a in this):>16,.0f}"
              f"{statistics.median(b[key] for b in other):>17,.0f}{ratio:>14.2f}")


if __name__ == "__main__":
    main()
