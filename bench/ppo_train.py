"""PPO training throughput with the default config (env steps per second, no evaluation).

    python -m bench.ppo_train [--steps 40960] [--repeats 3]

Also prints, as the in-run baseline, the same training with torch's default thread
count instead of the config's ``torch_threads`` (1).
"""

from __future__ import annotations

import argparse
import statistics
import time

from train.config import load_config
from train.ppo import build_model, make_training_env


def measure(steps: int, threads: int | None) -> float:
    import torch

    config = load_config()
    if threads is not None:
        torch.set_num_threads(threads)
    venv = make_training_env(config, config.seed)
    model = build_model(config, venv)
    model.learn(config.n_envs * config.n_steps)  # warm-up: first rollout and update
    start = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    elapsed = time.perf_counter() - start
    venv.close()
    return steps / elapsed


def main() -> None:
    import torch

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=40960)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    if args.steps <= 0 or args.repeats <= 0:
        parser.error("--steps and --repeats must be positive")
    default_threads = torch.get_num_threads()
    config = load_config()
    ours = statistics.median(measure(args.steps, config.torch_threads) for _ in range(args.repeats))
    theirs = statistics.median(measure(args.steps, default_threads) for _ in range(args.repeats))
    print(f"PPO default config ({config.n_envs} envs, {config.env_kwargs}), "
          f"median of {args.repeats} x {args.steps} steps")
    print(f"  torch_threads={config.torch_threads}: {ours:,.0f} env-steps/s")
    print(f"  torch default ({default_threads} threads): {theirs:,.0f} env-steps/s  (ratio {ours / theirs:.2f})")


if __name__ == "__main__":
    main()
