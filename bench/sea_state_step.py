"""Step throughput of the irregular-sea world (ShipLanding-SeaState-Attitude-v0) against the number of
wave components M, single env and native vector env.

The quadrotor is commanded to hover (attitude action 0: thrust m g, level; in the torque-mode id
ShipLanding-SeaState-v0 the thrust m g, which drifts), so episodes last until the time limit or until
the vessel has sailed out of the arena, close above the waves; random actions would end them within a
few steps and time resets instead. Printed, as medians over
repeats: single-env ``step()`` calls per s (resets timed apart), resets per s (``SeaStateSampler.sample``:
spectrum draw, RAO evaluation, the episode's crest, the Scenario's objects), the native vector env's
env-steps per s over 300 steps (one episode: every env's autoreset, by ``SeaStateSampler.prepare``, falls
inside the window) in both action modes, and the cost per component (the slope of step time over M).

The same hovering run of the paper's world (``ShipLanding-Attitude-v0`` and ``ShipLanding-v0``: the same
quadrotor, RK4 and attitude loop, one wave on a point float) is timed in the same session, as the
reference this machine gives: a shared machine's speed varies 2-3x from day to day, while the ratio of
the two worlds does not.

    python -m bench.sea_state_step [--components 16,32,64] [--steps 20000] [--repeats 3] [--vector 1024]
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

import shiplanding_env  # noqa: F401
from bench import integers
from bench.env_step import time_steps
from shiplanding.evaluate.flags import bounded_int
from shiplanding_env.params import GRAVITY, QuadrotorParams
from shiplanding_env.samplers import SeaStateSampler

ENV_ID = "ShipLanding-SeaState-Attitude-v0"
TORQUES_ID = "ShipLanding-SeaState-v0"
PAPER_IDS = {ENV_ID: "ShipLanding-Attitude-v0", TORQUES_ID: "ShipLanding-v0"}
"""The paper world's id in each action mode (the machine's reference)."""
_THRUST = np.array([QuadrotorParams().mass * GRAVITY, 0.0, 0.0, 0.0])
HOVER = {ENV_ID: np.zeros(4), TORQUES_ID: _THRUST, "ShipLanding-Attitude-v0": np.zeros(4), "ShipLanding-v0": _THRUST}
"""The hovering action of each id: attitude 0 (thrust m g, level), or the torque mode's thrust m g."""


def measure_single(components: int, steps: int, seed: int) -> tuple[float, float]:
    """(step() calls per s, resets per s) of a single env hovering in sea states 2-4."""
    env = gym.make(ENV_ID, scenario_sampler=SeaStateSampler(components=components))
    env.reset(seed=seed)
    step_rate, _, reset_rate = time_steps(env, np.zeros((1, 4)), steps)
    env.close()
    return step_rate, reset_rate


def measure_vector(env_id: str, components: int | None, num_envs: int, steps: int, seed: int) -> float:
    """Env-steps per second of the native vector env, hovering, over ``steps`` vector steps (at least one
    episode, 300 steps: every env's reset falls inside the window, so the rate is the steady state's,
    resets included). ``components`` None: the id's own sampler (the paper world's)."""
    kwargs = {} if components is None else {"scenario_sampler": SeaStateSampler(components=components)}
    env = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", **kwargs)
    env.reset(seed=seed)
    hover = np.tile(HOVER[env_id], (num_envs, 1))
    env.step(hover)
    start = time.perf_counter()
    for _ in range(steps):
        env.step(hover)
    rate = steps * num_envs / (time.perf_counter() - start)
    env.close()
    return rate


def run(components=(16, 32, 64), steps: int = 20_000, repeats: int = 3, vector: int = 1024) -> dict:
    measure_single(components[0], 300, seed=0)  # warm-up: compile or load the kernels
    results = {}
    for m in components:
        singles = [measure_single(m, steps, seed=r) for r in range(repeats)]
        results[m] = {"step_per_s": statistics.median(s[0] for s in singles),
                      "reset_per_s": statistics.median(s[1] for s in singles)}
        if vector:
            for key, env_id in (("vector_steps_per_s", ENV_ID), ("vector_torques_steps_per_s", TORQUES_ID)):
                results[m][key] = statistics.median(
                    measure_vector(env_id, m, vector, steps=300, seed=r) for r in range(repeats))
    if vector:
        for key, env_id in (("paper_vector_steps_per_s", ENV_ID), ("paper_vector_torques_steps_per_s", TORQUES_ID)):
            results[key] = statistics.median(
                measure_vector(PAPER_IDS[env_id], None, vector, steps=300, seed=r) for r in range(repeats))
    if len(components) > 1:
        ms = np.array(components, dtype=float)
        micros = np.array([1e6 / results[m]["step_per_s"] for m in components])
        slope, intercept = np.polyfit(ms, micros, 1)
        results["per_component_us"], results["fixed_us"] = float(slope), float(intercept)
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--components", default="16,32,64")
    parser.add_argument("--steps", type=bounded_int(100, 10**8), default=20_000)
    parser.add_argument("--repeats", type=bounded_int(1, 100), default=3)
    parser.add_argument("--vector", type=bounded_int(0, 65536), default=1024, help="vector env size (0: skip)")
    args = parser.parse_args()
    components = integers(parser, "--components", args.components, 1, 1024)
    results = run(components, args.steps, args.repeats, args.vector)
    print(f"{ENV_ID}, hovering (median of {args.repeats} runs)")
    for m in components:
        r = results[m]
        line = f"  M={m:<4} step() {r['step_per_s']:>10,.0f} steps/s   reset() {r['reset_per_s']:>7,.0f} resets/s"
        if "vector_steps_per_s" in r:
            line += (f"   vector N={args.vector}: attitude {r['vector_steps_per_s']:>9,.0f}, torques "
                     f"{r['vector_torques_steps_per_s']:>9,.0f} env-steps/s")
        print(line)
    if "paper_vector_steps_per_s" in results:
        paper, paper_torques = results["paper_vector_steps_per_s"], results["paper_vector_torques_steps_per_s"]
        print(f"  paper world ({PAPER_IDS[ENV_ID]}, {PAPER_IDS[TORQUES_ID]}), hovering, vector N={args.vector}: "
              f"attitude {paper:>9,.0f}, torques {paper_torques:>9,.0f} env-steps/s")
        for m in components:
            r = results[m]
            print(f"  M={m:<4} sea-state / paper world: attitude {r['vector_steps_per_s'] / paper:.2f}, torques "
                  f"{r['vector_torques_steps_per_s'] / paper_torques:.2f}")
    if "per_component_us" in results:
        print(f"  step time = {results['fixed_us']:.2f} us + {results['per_component_us']:.3f} us per component")


if __name__ == "__main__":
    main()
