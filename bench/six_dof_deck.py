"""What the six-degree-of-freedom deck costs the native vector env: env-steps per second of the sea-state world
on the three-dof RAO deck (heave, roll, pitch: ``ShipLanding-SeaState-Attitude-v0`` as registered) and on the
six-dof one (``RaoDeck(dofs=6)``: also surge, sway and yaw), measured in one run.

Both envs of a size are built once, on the same seeds (the same seas, vessels and starts: only the deck
differs), and hover (attitude action 0); each round times a block of steps on each, the order alternating
from round to round, and the figures are the medians over rounds, with the median of the per-round ratios
six / three. Every env's autoreset falls inside the blocks (an episode is 300 steps), so the resets' cost (the
compiled RAO lookup of three or six dofs, the crest search) is in the rates.

    python -m bench.six_dof_deck [--sizes 16,256,1024] [--rounds 7] [--steps 300]
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

import shiplanding_env  # noqa: F401
from bench import integers
from shiplanding.evaluate.flags import bounded_int
from shiplanding_env import sea_state_reset as fast
from shiplanding_env.samplers import SeaStateSampler
from shiplanding_env.sea import RaoDeck

ENV_ID = "ShipLanding-SeaState-Attitude-v0"


class SixDofSeaStateSampler(SeaStateSampler):
    """``SeaStateSampler`` on the six-dof RAO deck (the same draws and compiled fill; the deck model and RAO tables
    of six dofs), until the sampler takes a six-dof deck itself."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self._deck_model = RaoDeck(dofs=6)
        self._rao_tables = fast.response_tables(self._deck_model.rao_table(), dofs=6)


def _env(dofs: int, num_envs: int, seed: int):
    sampler = SixDofSeaStateSampler() if dofs == 6 else SeaStateSampler()
    env = gym.make_vec(ENV_ID, num_envs=num_envs, vectorization_mode="vector_entry_point", scenario_sampler=sampler)
    env.reset(seed=seed)
    return env


def _block(env, actions: np.ndarray, steps: int) -> float:
    start = time.perf_counter()
    for _ in range(steps):
        env.step(actions)
    return steps * actions.shape[0] / (time.perf_counter() - start)


def measure(num_envs: int, rounds: int = 7, steps: int = 300, seed: int = 0) -> dict:
    """Median env-steps per second of the three- and the six-dof deck at ``num_envs``, alternating blocks of
    ``steps`` vector steps (at least 6000 env-steps a block at small sizes), and the median per-round ratio."""
    steps = max(steps, -(-6000 // num_envs))
    envs = {3: _env(3, num_envs, seed), 6: _env(6, num_envs, seed)}
    hover = np.zeros((num_envs, 4))
    for env in envs.values():  # warm-up: compile or load the kernels, first autoresets
        _block(env, hover, 20)
    rates: dict[int, list[float]] = {3: [], 6: []}
    for r in range(rounds):
        for dofs in ((3, 6) if r % 2 == 0 else (6, 3)):
            rates[dofs].append(_block(envs[dofs], hover, steps))
    for env in envs.values():
        env.close()
    return {"three_dof_steps_per_s": statistics.median(rates[3]), "six_dof_steps_per_s": statistics.median(rates[6]),
            "ratio": statistics.median(six / three for three, six in zip(rates[3], rates[6])),
            "rounds": rounds, "steps": steps}


def run(sizes=(16, 256, 1024), rounds: int = 7, steps: int = 300) -> dict:
    return {n: measure(n, rounds, steps) for n in sizes}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", default="16,256,1024")
    parser.add_argument("--rounds", type=bounded_int(1, 100), default=7)
    parser.add_argument("--steps", type=bounded_int(10, 10**6), default=300)
    args = parser.parse_args()
    sizes = integers(parser, "--sizes", args.sizes, 1, 65536)
    print(f"{ENV_ID}, hovering, native vector env (median of {args.rounds} alternating rounds)")
    for n, r in run(sizes, args.rounds, args.steps).items():
        print(f"  N={n:<5} three-dof deck {r['three_dof_steps_per_s']:>10,.0f}   six-dof deck "
              f"{r['six_dof_steps_per_s']:>10,.0f} env-steps/s   six / three {r['ratio']:.3f}")


if __name__ == "__main__":
    main()
