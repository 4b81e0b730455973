"""What judging touchdowns by their contact phase costs the native vector env: env-steps and touchdowns per second
of the sea-state world on the six-dof deck with ``touchdown="thresholds"`` (today's rule) and with
``touchdown="contact"`` (:class:`~shiplanding_env.contact.ContactJudge`'s defaults: the compiled contact phase
of every touchdown of a step in one batched call, the early stop on), measured in one run.

The world: ``ShipLanding-SeaState-Attitude-v0`` (WMO sea states 2-4, the deck observation, the rolling-deck
thresholds) with ``scenario_sampler=SeaStateSampler(deck="rao6")``. Both envs of a size are built on the same
seeds and flown by the same small feedback law on the observation (towards the pad, then down at a speed drawn
per env between 0.3 and 1.5 m/s), so their episodes are the same and most end in a touchdown on the deck after
a few seconds; only the judgement differs. Each round times a block of steps on each, the order alternating
from round to round; only the ``env.step`` calls are timed (the feedback law's numpy is left out of both). The
figures are the medians over rounds, with the median of the per-round ratios contact / thresholds.

    python -m bench.contact_phase [--sizes 16,256,1024] [--rounds 7] [--steps 300]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import Counter

import gymnasium as gym
import numpy as np

import shiplanding_env  # noqa: F401
from bench import integers
from shiplanding_env.env import MAX_TILT_COMMAND
from shiplanding_env.params import GRAVITY
from shiplanding_env.samplers import SeaStateSampler

ENV_ID = "ShipLanding-SeaState-Attitude-v0"
JUDGEMENTS = ("thresholds", "contact")


def descent(obs: np.ndarray, sink: np.ndarray) -> np.ndarray:
    """Attitude commands that fly each env to the pad and down onto it: a PD law on the position relative to the
    pad (deck observation: x, y, z relative, their rates, roll, pitch, yaw), descending at ``sink`` m/s once
    within 0.4 m of the pad centre horizontally, holding 1.2 m above the deck before that."""
    x, y, z, vx, vy, vz, yaw = obs[:, 0], obs[:, 1], obs[:, 2], obs[:, 3], obs[:, 4], obs[:, 5], obs[:, 8]
    ax, ay = -1.2 * x - 1.8 * vx, -1.2 * y - 1.8 * vy
    c, s = np.cos(yaw), np.sin(yaw)
    pitch = (c * ax + s * ay) / GRAVITY
    roll = (s * ax - c * ay) / GRAVITY
    close = np.hypot(x, y) < 0.4
    vz_target = np.where(close, -sink, np.clip(1.5 * (1.2 - z), -1.0, 1.0))
    actions = np.zeros((obs.shape[0], 4))
    actions[:, 0] = np.clip(0.4 * (vz_target - vz), -0.5, 0.5)
    actions[:, 1] = np.clip(roll / MAX_TILT_COMMAND, -1.0, 1.0)
    actions[:, 2] = np.clip(pitch / MAX_TILT_COMMAND, -1.0, 1.0)
    return actions


def _env(touchdown: str, num_envs: int, seed: int):
    env = gym.make_vec(ENV_ID, num_envs=num_envs, vectorization_mode="vector_entry_point",
                       scenario_sampler=SeaStateSampler(deck="rao6"), touchdown=touchdown)
    obs, _ = env.reset(seed=seed)
    return env, obs


def _block(env, obs, sink, steps: int, outcomes: Counter) -> tuple:
    """``steps`` vector steps: (the last observation, seconds inside ``env.step``, touchdowns)."""
    elapsed, touchdowns = 0.0, 0
    for _ in range(steps):
        actions = descent(obs, sink)
        start = time.perf_counter()
        obs, _, _, _, infos = env.step(actions)
        elapsed += time.perf_counter() - start
        if "landing" in infos:
            mask = infos["_landing"]
            touchdowns += int(mask.sum())
            if "outcome" in infos["landing"]:
                outcomes.update(infos["landing"]["outcome"][mask].tolist())
    return obs, elapsed, touchdowns


def measure(num_envs: int, rounds: int = 7, steps: int = 300, seed: int = 0) -> dict:
    """Median env-steps and touchdowns per second of each judgement at ``num_envs``, alternating blocks of
    ``steps`` vector steps (at least 6000 env-steps a block at small sizes), the median per-round ratio and the
    contact judgement's outcome counts."""
    steps = max(steps, -(-6000 // num_envs))
    sink = np.random.default_rng(seed).uniform(0.3, 1.5, num_envs)
    envs = {name: _env(name, num_envs, seed) for name in JUDGEMENTS}
    outcomes: Counter = Counter()
    for name, (env, obs) in envs.items():  # warm-up: load the kernels, first touchdowns
        envs[name] = (env, _block(env, obs, sink, 30, Counter())[0])
    rates: dict[str, list[float]] = {name: [] for name in JUDGEMENTS}
    landings: dict[str, list[float]] = {name: [] for name in JUDGEMENTS}
    for r in range(rounds):
        for name in (JUDGEMENTS if r % 2 == 0 else JUDGEMENTS[::-1]):
            env, obs = envs[name]
            obs, elapsed, touchdowns = _block(env, obs, sink, steps, outcomes if name == "contact" else Counter())
            envs[name] = (env, obs)
            rates[name].append(steps * num_envs / elapsed)
            landings[name].append(touchdowns / elapsed)
    for env, _ in envs.values():
        env.close()
    return {"thresholds_steps_per_s": statistics.median(rates["thresholds"]),
            "contact_steps_per_s": statistics.median(rates["contact"]),
            "thresholds_touchdowns_per_s": statistics.median(landings["thresholds"]),
            "contact_touchdowns_per_s": statistics.median(landings["contact"]),
            "touchdowns_per_env_step": sum(landings["contact"]) / sum(rates["contact"]),
            "ratio": statistics.median(c / t for t, c in zip(rates["thresholds"], rates["contact"])),
            "outcomes": dict(outcomes.most_common()), "rounds": rounds, "steps": steps}


def run(sizes=(16, 256, 1024), rounds: int = 7, steps: int = 300) -> dict:
    return {n: measure(n, rounds, steps) for n in sizes}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", default="16,256,1024")
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--steps", type=int, default=300)
    args = parser.parse_args()
    sizes = integers(parser, "--sizes", args.sizes, 1, 65536)
    if not 1 <= args.rounds <= 100 or not 10 <= args.steps <= 10**6:
        parser.error(f"--rounds must be in [1, 100] and --steps in [10, 1e6], got {args.rounds}, {args.steps}")
    print(f"{ENV_ID}, SeaStateSampler(deck='rao6'), descending onto the pad, native vector env "
          f"(median of {args.rounds} alternating rounds)")
    for n, r in run(sizes, args.rounds, args.steps).items():
        print(f"  N={n:<5} thresholds {r['thresholds_steps_per_s']:>10,.0f} env-steps/s "
              f"{r['thresholds_touchdowns_per_s']:>8,.0f} touchdowns/s   contact {r['contact_steps_per_s']:>10,.0f} "
              f"env-steps/s {r['contact_touchdowns_per_s']:>8,.0f} touchdowns/s   contact / thresholds "
              f"{r['ratio']:.3f}   ({r['touchdowns_per_env_step']:.4f} touchdowns per env-step)")
        print(f"         outcomes: {r['outcomes']}")


if __name__ == "__main__":
    main()
