"""Plot a training run's learning curve (the landing metric of each evaluation).

    python -m shiplanding.train.plot runs/ppo/learning_curve.csv --out docs/figures/ppo_learning_curve.png
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def _world(csv_path: Path) -> str:
    """The run's env id and arguments, from the ``config.json`` beside its curve."""
    config = csv_path.with_name("config.json")
    if not config.is_file():
        return "ShipLanding"
    data = json.loads(config.read_text())
    kwargs = ", ".join(f"{k}={v}" for k, v in data.get("env_kwargs", {}).items() if k != "reward_weights")
    return data.get("env_id", "ShipLanding") + (f" ({kwargs})" if kwargs else "")


def plot_curve(csv_path: Path, out: Path) -> Path:
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{csv_path}: no evaluations recorded")
    steps = [int(r["timesteps"]) / 1e6 for r in rows]
    success = [100 * float(r["success_rate"]) for r in rows]
    speed = [float(r["median_abs_impact_velocity"]) for r in rows]
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(steps, success, color="tab:green", marker=".", label="success rate (held-out seeds)")
    ax.set_xlabel("environment steps [millions]")
    ax.set_ylabel("success [%]", color="tab:green")
    ax.set_ylim(0, 100)
    ax.grid(alpha=0.3)
    ax2 = ax.twinx()
    ax2.plot(steps, speed, color="tab:red", marker=".", label="median |impact velocity|")
    ax2.set_ylabel("median |v_imp| [m/s]", color="tab:red")
    ax2.set_ylim(bottom=0)
    wall = float(rows[-1]["wall_time_s"])
    ax.set_title(f"PPO on {_world(csv_path)}, {wall / 60:.1f} min wall time", fontsize=10)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", type=Path)
    parser.add_argument("--out", type=Path, default=Path("docs/figures/ppo_learning_curve.png"))
    args = parser.parse_args(argv)
    if not args.csv.is_file():
        parser.error(f"{args.csv} does not exist")
    print(plot_curve(args.csv, args.out))


if __name__ == "__main__":
    main()
