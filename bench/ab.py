"""A/B speed comparison with another checkout, run alternately on this machine.

    python -m bench.ab /path/to/other/checkout [--rounds 6] [--sizes 1,64,1024]

This machine is shared and its speed drifts by tens of percent within minutes, so figures
of two versions measured minutes apart say little. Here each round measures this tree
and the other one right after each other (each in a fresh interpreter, with the other
tree first on ``sys.path``) and the report is the median, over rounds, of the ratio
this / other, next to the median rates. Measured: the single env's ``step()`` and ``reset()`` calls
and the native vector env at each size (``bench.env_step`` and ``bench.vector_step``); with
``--sea-state``, the same for the sea-state ids (``bench.sea_state_step``).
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
_SEA_STATE_PROBE = """
import json, time
import gymnasium as gym
import numpy as np
import shiplanding_env
from shiplanding_env.params import GRAVITY, QuadrotorParams
env = gym.make("ShipLanding-SeaState-Attitude-v0")
env.reset(seed=0)
def run(steps):  # hovering single env: step() calls per s, reset() calls per s
    step_time = reset_time = 0.0
    resets = 0
    for _ in range(steps):
        t0 = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(np.zeros(4))
        t1 = time.perf_counter()
        step_time += t1 - t0
        if terminated or truncated:
            env.reset()
            reset_time += time.perf_counter() - t1
            resets += 1
    return steps / step_time, resets / reset_time
run(300)  # warm-up (numba cache load)
out = dict(zip(("sea step", "sea reset"), run(20_000)))
for key, env_id, hover in (("sea vec att.", "ShipLanding-SeaState-Attitude-v0", [0.0, 0.0, 0.0, 0.0]),
                           ("sea vec torq.", "ShipLanding-SeaState-v0", [QuadrotorParams().mass * GRAVITY, 0, 0, 0])):
    vec = gym.make_vec(env_id, num_envs=1024, vectorization_mode="vector_entry_point")
    vec.reset(seed=0)
    actions = np.tile(hover, (1024, 1))
    vec.step(actions)
    start = time.perf_counter()
    for _ in range(300):  # one episode: every env's autoreset falls inside
        vec.step(actions)
    out[key] = 300 * 1024 / (time.perf_counter() - start)
print(json.dumps(out))
"""


def measure(tree: Path, sizes: str, sea_state: bool = False) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree))
    probe = _SEA_STATE_PROBE if sea_state else _PROBE
    done = subprocess.run([sys.executable, "-c", probe, sizes], cwd=tree, env=env, check=True,
                          capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("other", type=Path, help="the other checkout (e.g. a git worktree of an older commit)")
    parser.add_argument("--rounds", type=int, default=6)
    parser.add_argument("--sizes", default="1,64,1024")
    parser.add_argument("--sea-state", action="store_true",
                        help="measure the sea-state ids instead (32 components): the single env hovering, and the "
                             "vector env at N = 1024 over one episode in both action modes")
    args = parser.parse_args(argv)
    if not (args.other / "shiplanding_env" / "__init__.py").is_file():
        parser.error(f"{args.other} is not a shiplanding checkout (no shiplanding_env/__init__.py)")
    if args.rounds <= 0:
        parser.error(f"--rounds must be positive, got {args.rounds}")
    this, other = [], []
    for k in range(args.rounds):
        if k % 2 == 0:  # alternate which goes first
            mine = measure(HERE, args.sizes, args.sea_state)
            theirs = measure(args.other.resolve(), args.sizes, args.sea_state)
        else:
            theirs = measure(args.other.resolve(), args.sizes, args.sea_state)
            mine = measure(HERE, args.sizes, args.sea_state)
        this.append(mine)
        other.append(theirs)
    print(f"{'figure':<16}{'this [1/s]':>16}{'other [1/s]':>17}{'median ratio':>14}  ({args.rounds} rounds)")
    for key in this[0]:
        ratio = statistics.median(a[key] / b[key] for a, b in zip(this, other))
        print(f"{key:<16}{statistics.median(a[key] for a in this):>16,.0f}"
              f"{statistics.median(b[key] for b in other):>17,.0f}{ratio:>14.2f}")


if __name__ == "__main__":
    main()
