"""The speed floors of the realistic worlds, each measured against the paper world in the same run, and whether
each is met.

    python -m bench.floors [--rounds 3] [--seconds 0.3] [--steps 20000] [--ppo]

The floors are issue 29's ("the realistic worlds at the paper world's speed"), as ratios in one run, since this
shared machine's speed drifts by tens of percent within minutes:

* the sensor worlds, on the paper's sea and on sea states (``ShipLanding-Sensors-Attitude-v0``,
  ``ShipLanding-SeaState-Sensors-Attitude-v0``), native vector env at N = 256 and 1024: at least 0.5 x the paper
  world, and N = 1024 at least 2 x N = 16;
* the sea-state world (``ShipLanding-SeaState-Attitude-v0``): at least 0.6 x at N = 1024;
  ``ShipLanding-SeaState-v0``'s single env ``step()`` at least 0.8 x ``ShipLanding-v0``'s (random actions, resets
  apart) and its ``reset()`` at least 2,000 per second;
* the benchmark tiers (their attitude-mode ids): at least 0.5 x at N = 256 and 1024;
* with ``--ppo``: PPO training with the default config in the sea-state sensor world at least 0.8 x its speed in
  the default config's own world (:func:`bench.ppo_train.per_world`; about 3 minutes more).

The vector ratios are :func:`bench.every_id.measure`'s (small random actions about the middle of the action
space, autoresets inside, alternated blocks with ``ShipLanding-Attitude-v0``); the single env's ``step()`` ratio
alternates ``--steps`` steps of each, timing the calls to ``step()`` only. The paper world against an older
checkout (the last floor, >= 0.95 x of 5c12038) is ``python -m bench.ab``'s.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

import shiplanding_env
from bench import every_id
from bench.env_step import time_steps
from shiplanding.evaluate.flags import bounded_int

SENSOR_WORLDS = ("ShipLanding-Sensors-Attitude-v0", "ShipLanding-SeaState-Sensors-Attitude-v0")
SEA_STATE_WORLD = "ShipLanding-SeaState-Attitude-v0"
TIER_WORLDS = tuple(env_id for env_id in shiplanding_env.TIER_IDS if env_id.endswith("-Attitude-v1"))


def single_step_ratio(env_id: str, baseline: str, rounds: int, steps: int) -> float:
    """Median over alternated rounds of ``env_id``'s single-env ``step()`` rate over ``baseline``'s, random
    actions of each one's action space (256 drawn with seed 0), resets apart."""
    envs = []
    for name in (env_id, baseline):
        env = gym.make(name)
        env.reset(seed=0)
        env.action_space.seed(0)
        envs.append((env, np.stack([env.action_space.sample() for _ in range(256)])))
    for env, actions in envs:
        time_steps(env, actions, 500)  # load the kernels
    ratios = []
    for r in range(rounds):
        order = envs if r % 2 == 0 else envs[::-1]
        rates = [time_steps(env, actions, steps)[0] for env, actions in order]
        ratios.append(rates[0] / rates[1] if r % 2 == 0 else rates[1] / rates[0])
    for env, _ in envs:
        env.close()
    return statistics.median(ratios)


def resets_per_s(env_id: str, resets: int = 300) -> float:
    """``reset()`` calls per second of the single env, drawing each episode from its generator."""
    env = gym.make(env_id)
    env.reset(seed=0)
    for _ in range(20):
        env.reset()
    start = time.perf_counter()
    for _ in range(resets):
        env.reset()
    rate = resets / (time.perf_counter() - start)
    env.close()
    return rate


def run(rounds: int = 3, seconds: float = 0.3, steps: int = 20_000, ppo: bool = False) -> list[tuple[str, str, bool]]:
    """``(floor, measured, met)`` for each floor."""
    rows = []
    measured = {env_id: {n: every_id.measure(env_id, n, rounds, seconds) for n in (16, 256, 1024)}
                for env_id in (*SENSOR_WORLDS, SEA_STATE_WORLD, *TIER_WORLDS)}
    vector = {env_id: {n: m["ratio"] for n, m in sizes.items()} for env_id, sizes in measured.items()}
    for env_id in SENSOR_WORLDS:
        r = vector[env_id]
        rows.append((f"{env_id}, N = 256 and 1024: >= 0.5 x", f"{r[256]:.2f} x and {r[1024]:.2f} x",
                     min(r[256], r[1024]) >= 0.5))
        scaling = measured[env_id][1024]["steps_per_s"] / measured[env_id][16]["steps_per_s"]
        rows.append((f"{env_id}, env-steps/s at N = 1024 >= 2 x N = 16", f"{scaling:.2f} x", scaling >= 2.0))
    r = vector[SEA_STATE_WORLD]
    rows.append((f"{SEA_STATE_WORLD}, N = 1024: >= 0.6 x", f"{r[1024]:.2f} x", r[1024] >= 0.6))
    step = single_step_ratio("ShipLanding-SeaState-v0", "ShipLanding-v0", rounds + 1, steps)
    rows.append(("ShipLanding-SeaState-v0 single env step() (random actions, resets apart): >= 0.8 x",
                 f"{step:.2f} x", step >= 0.8))
    resets = resets_per_s("ShipLanding-SeaState-v0")
    rows.append(("ShipLanding-SeaState-v0 single env reset(): >= 2,000 /s", f"{resets:,.0f} /s", resets >= 2000))
    for env_id in TIER_WORLDS:
        r = vector[env_id]
        rows.append((f"{env_id}, N = 256 and 1024: >= 0.5 x", f"{r[256]:.2f} x and {r[1024]:.2f} x",
                     min(r[256], r[1024]) >= 0.5))
    if ppo:
        from bench.ppo_train import per_world

        row = per_world([SENSOR_WORLDS[1]], 20_480, rounds)[0]
        rows.append((f"PPO training (default config) in {SENSOR_WORLDS[1]}: >= 0.8 x the default world",
                     f"{row['ratio']:.2f} x", row["ratio"] >= 0.8))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rounds", type=bounded_int(1, 100), default=3)
    parser.add_argument("--seconds", type=float, default=0.3,
                        help="length of a timed vector block (default: %(default)s)")
    parser.add_argument("--steps", type=bounded_int(100, 10_000_000), default=20_000,
                        help="single-env steps per timed round (default: %(default)s)")
    parser.add_argument("--ppo", action="store_true", help="also the PPO floor (about 3 minutes more)")
    args = parser.parse_args()
    if not args.seconds > 0.0:
        parser.error(f"--seconds must be > 0, got {args.seconds}")
    print(f"speed floors against the paper world in this run ({args.rounds} alternated rounds)")
    print("| floor | measured | met |\n|---|---|---|")
    for floor, measured, met in run(args.rounds, args.seconds, args.steps, args.ppo):
        print(f"| {floor} | {measured} | {'yes' if met else 'no'} |")


if __name__ == "__main__":
    main()
