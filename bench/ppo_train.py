"""PPO training throughput with the default config (env steps per second, no evaluation).

    python -m bench.ppo_train [--steps 20480] [--repeats 3]
    python -m bench.ppo_train --ids ShipLanding-SeaState-Sensors-Attitude-v0,ShipLanding-Calm-Attitude-v1

In the same run, two baselines: the default config on SB3's DummyVecEnv of single envs
instead of the native vector env, and on torch's default thread count instead of the
config's ``torch_threads`` (1). With ``--ids``, instead, the default config in each of those
worlds (its ``env_id`` replaced, no ``env_kwargs``: give attitude-mode ids, as the default's
world is) against the default config's own world, alternately, ``--repeats`` rounds: the median
rates and the median of the per-round ratios.
"""

from __future__ import annotations

import argparse
import statistics
import time
from dataclasses import replace

from shiplanding.train.config import load_config
from shiplanding.train.ppo import build_model, make_training_env


def measure(steps: int, vec_env: str | None = None, threads: int | None = None, env_id: str | None = None) -> float:
    import torch

    config = load_config()
    if vec_env is not None:
        config = replace(config, vec_env=vec_env)
    if env_id is not None:
        config = replace(config, env_id=env_id, env_kwargs={})
    torch.set_num_threads(threads or config.torch_threads)
    venv = make_training_env(config, config.seed)
    model = build_model(config, venv)
    model.learn(config.n_envs * config.n_steps)  # warm-up: first rollout and update
    start = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    elapsed = time.perf_counter() - start
    venv.close()
    return steps / elapsed


def run(steps: int = 20480, repeats: int = 3) -> dict:
    import torch

    default_threads = torch.get_num_threads()
    config = load_config()
    median = lambda **kw: statistics.median(measure(steps, **kw) for _ in range(repeats))  # noqa: E731
    ours = median()
    dummy = median(vec_env="dummy")
    threads = median(threads=default_threads)
    torch.set_num_threads(config.torch_threads)
    return {"steps_per_s": ours, "dummy_vec_env_steps_per_s": dummy, "default_threads": default_threads,
            "default_threads_steps_per_s": threads, "vec_env": config.vec_env, "n_envs": config.n_envs}


def per_world(ids: list[str], steps: int, repeats: int) -> list[dict]:
    """For each id, the default config's env-steps/s there and in the default world, alternating, and the ratio."""
    out = []
    for env_id in ids:
        rates: dict[str, list[float]] = {"id": [], "default": []}
        for r in range(repeats):
            for key in (("id", "default") if r % 2 == 0 else ("default", "id")):
                rates[key].append(measure(steps, env_id=env_id if key == "id" else None))
        out.append({"id": env_id, "steps_per_s": statistics.median(rates["id"]),
                    "default_steps_per_s": statistics.median(rates["default"]),
                    "ratio": statistics.median(a / b for a, b in zip(rates["id"], rates["default"]))})
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=20480)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--ids", default=None, help="comma-separated registered ids (attitude mode) to compare with "
                                                    "the default config's world")
    args = parser.parse_args()
    if args.steps <= 0 or args.repeats <= 0:
        parser.error("--steps and --repeats must be positive")
    if args.ids is not None:
        import gymnasium as gym

        import shiplanding_env  # noqa: F401  (registers the ids)

        ids = [i for i in args.ids.split(",") if i]
        unknown = [i for i in ids if i not in gym.registry]
        if not ids or unknown:
            parser.error(f"--ids must be registered ids, got {args.ids!r} (unknown: {unknown})")
        default = load_config()
        print(f"PPO default config ({default.n_envs} envs, {default.vec_env} vec env, 1 torch thread), median of "
              f"{args.repeats} alternated rounds of {args.steps} steps, against {default.env_id} "
              f"{default.env_kwargs}:")
        print("| id | env-steps/s | default world | ratio |\n|---|---|---|---|")
        for row in per_world(ids, args.steps, args.repeats):
            print(f"| {row['id']} | {row['steps_per_s']:,.0f} | {row['default_steps_per_s']:,.0f} | "
                  f"{row['ratio']:.2f} |")
        return
    r = run(args.steps, args.repeats)
    print(f"PPO default config ({r['n_envs']} envs, {r['vec_env']} vec env, 1 torch thread), median of "
          f"{args.repeats} x {args.steps} steps: {r['steps_per_s']:,.0f} env-steps/s")
    print(f"  on DummyVecEnv: {r['dummy_vec_env_steps_per_s']:,.0f} env-steps/s "
          f"(native x{r['steps_per_s'] / r['dummy_vec_env_steps_per_s']:.2f})")
    print(f"  with {r['default_threads']} torch threads: {r['default_threads_steps_per_s']:,.0f} env-steps/s")


if __name__ == "__main__":
    main()
