"""Env-steps per second of every registered id, each against the paper world in the same run.

For each id: the single env (``gym.make``) and the native vector env (``gym.make_vec(id, num_envs=N,
vectorization_mode="vector_entry_point")``) at each size, stepped with small random actions in the id's action
space (autoresets inside, so resets are in the rates), alternating blocks with the baseline
``ShipLanding-Attitude-v0`` built the same way; the figure is the median over rounds of each rate and of the
per-round ratio id / baseline. The paper world's own ids are in the table too (their ratio is the noise).

    python -m bench.every_id [--ids ID,ID] [--sizes 16,256,1024] [--rounds 3] [--seconds 0.5]
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

import shiplanding_env
from bench import integers
from shiplanding.evaluate.flags import bounded_int

BASELINE = "ShipLanding-Attitude-v0"


def _actions(space, rows: int | None, rng: np.random.Generator, count: int = 64) -> np.ndarray:
    """``count`` small actions about the middle of ``space`` (a tenth of its half range)."""
    low, high = space.low, space.high
    shape = (count, *((rows,) if rows else ()), low.shape[-1])
    centre, half = 0.5 * (low + high), 0.5 * (high - low)
    return (centre + 0.1 * half * rng.uniform(-1.0, 1.0, shape)).astype(space.dtype)


class _Stepper:
    """An env (single, or vector of ``num_envs``) that steps for about ``seconds`` and returns env-steps/s."""

    def __init__(self, env_id: str, num_envs: int | None, seed: int = 0) -> None:
        self.rows = num_envs
        if num_envs is None:
            self.env = gym.make(env_id)
            space = self.env.action_space
        else:
            self.env = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point")
            space = self.env.single_action_space
        self.env.reset(seed=seed)
        self.actions = _actions(space, num_envs, np.random.default_rng(seed))
        self.i = 0
        self.block(0.05)  # compile or load the kernels, the first autoresets

    def block(self, seconds: float) -> float:
        env, actions, single = self.env, self.actions, self.rows is None
        steps, start = 0, time.perf_counter()
        while True:
            for _ in range(16):
                _, _, terminated, truncated, _ = env.step(actions[self.i % len(actions)])
                self.i += 1
                if single and (terminated or truncated):
                    env.reset()
            steps += 16
            elapsed = time.perf_counter() - start
            if elapsed >= seconds:
                return steps * (self.rows or 1) / elapsed

    def close(self) -> None:
        self.env.close()


def measure(env_id: str, num_envs: int | None, rounds: int, seconds: float) -> dict:
    """Median env-steps/s of ``env_id`` and of the baseline at ``num_envs`` (None: the single env), alternating."""
    pair = {"id": _Stepper(env_id, num_envs), "baseline": _Stepper(BASELINE, num_envs)}
    rates: dict[str, list[float]] = {"id": [], "baseline": []}
    for r in range(rounds):
        for key in (("id", "baseline") if r % 2 == 0 else ("baseline", "id")):
            rates[key].append(pair[key].block(seconds))
    for stepper in pair.values():
        stepper.close()
    return {"steps_per_s": statistics.median(rates["id"]), "baseline_steps_per_s": statistics.median(rates["baseline"]),
            "ratio": statistics.median(a / b for a, b in zip(rates["id"], rates["baseline"]))}


def run(ids=None, sizes=(16, 256, 1024), rounds: int = 3, seconds: float = 0.5) -> dict:
    ids = ids or [*shiplanding_env.ENV_IDS, *shiplanding_env.TIER_IDS]
    return {env_id: {("single" if n is None else f"N={n}"): measure(env_id, n, rounds, seconds)
                     for n in (None, *sizes)} for env_id in ids}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--ids", default=None, help="comma-separated ids (default: every registered one)")
    parser.add_argument("--sizes", default="16,256,1024", help="vector env sizes (default: %(default)s)")
    parser.add_argument("--rounds", type=bounded_int(1, 100), default=3)
    parser.add_argument("--seconds", type=float, default=0.5, help="length of a timed block (default: %(default)s)")
    args = parser.parse_args()
    sizes = integers(parser, "--sizes", args.sizes, 1, 65536)
    ids = [i.strip() for i in args.ids.split(",")] if args.ids else None
    results = run(ids, sizes, args.rounds, args.seconds)
    columns = ["single", *(f"N={n}" for n in sizes)]
    print(f"env-steps/s and ratio to {BASELINE} in the same run (median of {args.rounds} alternated rounds)")
    print("| id | " + " | ".join(columns) + " |")
    print("|---|" + "---|" * len(columns))
    for env_id, row in results.items():
        cells = [f"{row[c]['steps_per_s']:,.0f} ({row[c]['ratio']:.3f})" for c in columns]
        print(f"| {env_id} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
