"""Deck-heave prediction error of the robust NMPC's predictor, per sea, against the forecast horizon.

For each sea (the paper's, and WMO sea states 2, 3 and 4 on the RAO deck: the sea-state suites,
suite seed 30,000) the vessel's broadcast is simulated as the ``ShipLanding-*-Sensors`` ids make it:
every 0.1 s the pad's heave, heave rate, roll and pitch ``SensorModel().deck_latency`` (0.1 s) old
with the default noise (2 cm, 5 cm/s, 0.2 deg). After a 10 s warm-up, every sample is a forecast
origin; the forecast heave ``h`` ahead of now is compared with the true heave then. Prints the RMSE
in cm at 0.5, 1, 2 and 3 s, the persistence forecast's (the latest sample held) for scale, and the
median time of one update + a 20-point forecast + a peak search; writes the figure.

    python -m bench.deck_prediction [--episodes 20] [--out docs/figures/deck_prediction.png]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from shiplanding.controllers.deck_predictor import DeckPredictor
from shiplanding.evaluate.suites import make_suite
from shiplanding_env.sensors import SensorModel

HORIZONS = (0.5, 1.0, 2.0, 3.0)
SEAS = ("paper", "sea-state-2", "sea-state-3", "sea-state-4")
SAMPLE_TIME, WARM_UP, DURATION = 0.1, 10.0, 40.0
FIGURE = Path(__file__).resolve().parents[1] / "docs" / "figures" / "deck_prediction.png"


def sea_errors(suite: str, episodes: int, seed: int = 30_000) -> dict:
    sensors = SensorModel()
    rng = np.random.default_rng(seed)
    errors = {h: [] for h in HORIZONS}
    persistence = {h: [] for h in HORIZONS}
    times = []
    for scenario in make_suite(suite, episodes, seed):
        deck = scenario.deck
        predictor = DeckPredictor(SAMPLE_TIME, sensors.deck_latency)
        steps = int(DURATION / SAMPLE_TIME)
        grid = SAMPLE_TIME * np.arange(steps + 1)
        late = np.array([deck.motion(t - sensors.deck_latency) for t in grid])
        truth = deck.heights(np.concatenate([grid, grid[-1] + SAMPLE_TIME * np.arange(1, 40)])) - \
            scenario.vessel.deck_offset
        noise = rng.standard_normal((steps + 1, 4)) * [sensors.deck_heave, sensors.deck_heave_rate,
                                                       sensors.deck_attitude, sensors.deck_attitude]
        for k, t in enumerate(grid):
            heave, rate, roll, pitch = late[k, [0, 1, 3, 4]] + noise[k]
            start = time.perf_counter()
            predictor.update(heave, rate, roll, pitch)
            forecast = predictor.forecast(HORIZONS)[:, 0]
            predictor.forecast(SAMPLE_TIME * np.arange(21))
            predictor.next_peak(0.0, 10.0)
            times.append(time.perf_counter() - start)
            if t < WARM_UP or k + 30 >= len(truth):
                continue
            for h, value in zip(HORIZONS, forecast):
                target = truth[k + int(round(h / SAMPLE_TIME))]
                errors[h].append(value - target)
                persistence[h].append(heave - target)
    rmse = {h: 100.0 * float(np.sqrt(np.mean(np.square(errors[h])))) for h in HORIZONS}
    held = {h: 100.0 * float(np.sqrt(np.mean(np.square(persistence[h])))) for h in HORIZONS}
    return {"rmse_cm": rmse, "persistence_cm": held, "median_ms": 1e3 * float(np.median(times))}


def run(episodes: int = 20) -> dict:
    return {suite: sea_errors(suite, episodes) for suite in SEAS}


def plot(results: dict, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.0, 3.6))
    for suite, r in results.items():
        ax.plot(HORIZONS, [r["rmse_cm"][h] for h in HORIZONS], marker="o", label=suite)
    ax.axhline(5.0, color="grey", ls=":", lw=1, label="floor at 1 s, sea state 3")
    ax.axhline(3.2, color="grey", ls="--", lw=1, label="SpecFuse (2026): 3.2 cm")
    ax.set_xlabel("forecast horizon [s]")
    ax.set_ylabel("deck heave RMSE [cm]")
    ax.set_title("AR deck-motion predictor, broadcast 0.1 s late, 2 cm noise")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--out", type=Path, default=FIGURE)
    args = parser.parse_args()
    if args.episodes <= 0:
        parser.error(f"--episodes must be positive, got {args.episodes}")
    results = run(args.episodes)
    print(f"deck heave prediction RMSE [cm], {args.episodes} episodes per sea, origins after {WARM_UP:.0f} s")
    print(f"{'sea':<14}" + "".join(f"{h:>8.1f} s" for h in HORIZONS) + "   persistence at 1 s   update+forecast+peak")
    for suite, r in results.items():
        print(f"{suite:<14}" + "".join(f"{r['rmse_cm'][h]:>10.2f}" for h in HORIZONS)
              + f"{r['persistence_cm'][1.0]:>21.2f}{r['median_ms']:>20.3f} ms")
    print(f"figure: {plot(results, args.out)}")


if __name__ == "__main__":
    main()
