"""Robust NMPC: time per act() in the sensor mode, estimation and deck prediction included.

Closed loop on the Sensors ids (the paper's sea, and sea state 3) with wind, mismatch and sensor
noise, and the paper NMPC on ShipLanding-v0 as the in-run baseline. act() time is the controller's
own feedback + preparation time per sample (observation to action, then the next linearisation),
which covers the velocity/force filter and the deck predictor; the cold first sample is excluded.

    python -m bench.robust_nmpc_act [--episodes 5]
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np

from shiplanding import controllers
from shiplanding.controllers.rollout import run_episode
from shiplanding.evaluate.suites import make_suite

CASES = (("robust-nmpc", "ShipLanding-Sensors-v0", "paper"),
         ("robust-nmpc", "ShipLanding-SeaState-Sensors-v0", "sea-state-3"),
         ("nmpc", "ShipLanding-v0", "paper"))


def run(episodes: int = 5) -> dict:
    results = {}
    for name, env_id, suite in CASES:
        controller = controllers.make(name)
        times = []
        for i, scenario in enumerate(make_suite(suite, episodes + 1, 20_000)):
            env = gym.make(env_id)
            episode = run_episode(controller, scenario, env=env, seed=i)
            env.close()
            if i > 0:  # the first episode warms up (code generation, caches)
                times += episode.diagnostics["solve_times_ms"]
        t = np.asarray(times)
        results[f"{name} on {env_id}"] = {"samples": int(t.size), "median_ms": float(np.median(t)),
                                          "p95_ms": float(np.percentile(t, 95)), "max_ms": float(t.max())}
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=5)
    args = parser.parse_args()
    if args.episodes <= 0:
        parser.error(f"--episodes must be positive, got {args.episodes}")
    results = run(args.episodes)
    print(f"act() per sample, {args.episodes} episodes each (suite seed 20000), first sample excluded")
    print(f"{'controller on env':<52}{'samples':>8}{'median ms':>11}{'p95 ms':>9}{'max ms':>9}")
    for label, r in results.items():
        print(f"{label:<52}{r['samples']:>8}{r['median_ms']:>11.2f}{r['p95_ms']:>9.2f}{r['max_ms']:>9.2f}")


if __name__ == "__main__":
    main()
