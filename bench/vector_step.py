"""Native vector env throughput over N, random actions, against SyncVectorEnv of N single envs.

    python -m bench.vector_step [--sizes 1,64,1024] [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

import shiplanding_env  # noqa: F401


def measure(num_envs: int, mode: str, seconds: float = 1.0, seed: int = 0) -> float:
    """Env-steps per second of ``make_vec(mode)`` with pre-drawn random actions."""
    env = gym.make_vec("ShipLanding-v0", num_envs=num_envs, vectorization_mode=mode)
    env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = np.stack([env.action_space.sample() for _ in range(16)]).astype(np.float64)
    for k in range(3):
        env.step(actions[k])
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        for k in range(16):
            env.step(actions[k])
        steps += 16
    rate = steps * num_envs / (time.perf_counter() - start)
    env.close()
    return rate


def run(sizes=(1, 64, 1024), repeats: int = 3) -> dict:
    results = {}
    for n in sizes:
        native = statistics.median(measure(n, "vector_entry_point") for _ in range(repeats))
        sync = statistics.median(measure(n, "sync", seconds=0.5) for _ in range(repeats))
        results[n] = {"native_steps_per_s": native, "sync_steps_per_s": sync, "speedup": native / sync}
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", default="1,64,1024")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    try:
        sizes = [int(s) for s in args.sizes.split(",")]
    except ValueError:
        parser.error(f"--sizes must be comma-separated integers, got {args.sizes!r}")
    if any(s <= 0 for s in sizes) or args.repeats <= 0:
        parser.error("--sizes and --repeats must be positive")
    for n, r in run(sizes, args.repeats).items():
        print(f"N={n:<6} native {r['native_steps_per_s']:>12,.0f} steps/s   SyncVectorEnv "
              f"{r['sync_steps_per_s']:>10,.0f} steps/s   x{r['speedup']:.1f}")


if __name__ == "__main__":
    main()
