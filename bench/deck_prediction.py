"""Deck-heave prediction error of :class:`~shiplanding.controllers.deck_predictor.DeckPredictor` per sea state.

Seas: the paper's (the ``paper`` sampler: its wave and vessel, the phase varied) and WMO sea states 2, 3 and 4
(the ``sea-state-2`` .. ``sea-state-4`` samplers: 32 components, the box-barge RAO deck); episode ``i`` of a
sea is its sampler's draw from ``numpy.random.default_rng(30_000 + i)``, its sensor noise from
``default_rng(40_000 + i)``. The broadcast is the env's: every 0.1 s heave, heave rate, roll and pitch,
0.1 s old, with the ``SensorModel`` default noise (2 cm, 5 cm/s, 0.2 deg). The forecast heave ``h`` after
now is compared with the true heave then, at every sample of two spans:

* ``log``: origins 0-30 s into the episode, the predictor started from the vessel's 300 s log that the
  sensor briefing hands over (``Briefing.deck_history``, made by the env itself): what the robust NMPC has;
* ``episode``: origins 10-40 s into an episode with no log (the warm-up model until 40 s).

Prints the RMSE in cm at 0.5, 1, 2 and 3 s per sea and span, the persistence forecast's (the latest sample
held) at 1 s for scale, the median |error| of the next-peak time (first maximum at least 1 s ahead, against
the deck's true next maximum), and the median time of one update + a 21-point forecast + a peak search per
stage; writes the figure (RMSE against horizon per sea and span).

    python -m bench.deck_prediction [--episodes 8] [--out docs/figures/deck_prediction.png]

Measured (``--episodes 20``; RMSE in cm; next-peak |dt| in s; 2-core VM, 2026-12-14):

    sea          origins                 0.5 s   1 s    2 s    3 s   persistence 1 s   next-peak |dt|
    paper        0-30 s after a log       0.23   0.22   0.22   0.22       69.3             0.001
    paper        10-40 s, no log          1.03   0.99   1.02   1.01       69.3             0.003
    sea-state-2  0-30 s after a log       1.56   2.11   2.79   3.38        8.1             0.51
    sea-state-2  10-40 s, no log          2.21   3.68   5.45   6.07        7.6             1.02
    sea-state-3  0-30 s after a log       2.42   4.27   6.32   8.41       19.6             0.61
    sea-state-3  10-40 s, no log          3.26   7.15  13.93  17.44       18.0             1.34
    sea-state-4  0-30 s after a log       3.28   7.08  11.85  16.25       39.2             0.60
    sea-state-4  10-40 s, no log          4.38  11.42  26.83  35.29       36.7             1.21

    median update + forecast(21 horizons) + next_peak: 0.29 ms (direct fit), 0.45 ms (warm-up model)

The issue's floor (5 cm at 1 s, sea state 3) holds after the vessel's log, not inside the first 40 s of an
episode without one. The next-peak error on the irregular seas is against the deck's *first* local maximum,
often a ripple of the high-frequency tail that no forecast 1 s ahead resolves; on the paper's sea it is the
peak-time accuracy.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

from shiplanding.controllers.deck_predictor import DeckPredictor
from shiplanding_env import world_kwargs
from shiplanding_env.samplers import make_sampler
from shiplanding_env.sensors import SensorModel

HORIZONS = (0.5, 1.0, 2.0, 3.0)
SEAS = ("paper", "sea-state-2", "sea-state-3", "sea-state-4")
SAMPLE_TIME = 0.1
LOG_SPAN = (0.0, 30.0)
EPISODE_SPAN = (10.0, 40.0)
SEA_SEED, NOISE_SEED = 30_000, 40_000
PEAK_LEAD = 1.0
CURVE = SAMPLE_TIME * np.arange(1, 31)  # 0.1 .. 3 s, for the figure
FIGURE = Path(__file__).resolve().parents[1] / "docs" / "figures" / "deck_prediction.png"


def vessel_log(scenario, seed: int, sensors: SensorModel) -> np.ndarray:
    """The log the env's public briefing hands a controller at reset (``Briefing.deck_history``)."""
    env = gym.make("ShipLanding-v0", **{**world_kwargs(scenario), "observation": "sensors", "sensors": sensors})
    env.reset(seed=seed, options={"scenario": scenario})
    return env.unwrapped.briefing().deck_history


def episode(sea: str, i: int, spans: dict, sensors: SensorModel, factory=DeckPredictor) -> dict:
    """Errors of one episode: per span, the forecast errors on ``CURVE`` (origins x horizons), persistence
    errors at 1 s and next-peak time errors; and the call times per stage. Span ``log`` starts from the
    vessel's log (``extend``), span ``episode`` from nothing."""
    scenario = make_sampler(sea).sample(np.random.default_rng(SEA_SEED + i))
    deck, latency = scenario.deck, sensors.deck_latency
    end = max(stop for _, stop in spans.values())
    steps = int(round(end / SAMPLE_TIME)) + 1
    grid = SAMPLE_TIME * np.arange(steps)
    late = np.array([deck.motion(t - latency) for t in grid])[:, [0, 1, 3, 4]]
    truth = np.array([deck.motion(t)[0] for t in SAMPLE_TIME * np.arange(steps + len(CURVE) + 1)])
    noise = np.random.default_rng(NOISE_SEED + i).standard_normal((steps, 4)) * [
        sensors.deck_heave, sensors.deck_heave_rate, sensors.deck_attitude, sensors.deck_attitude]
    predictors = {"log": factory(SAMPLE_TIME, latency), "episode": factory(SAMPLE_TIME, latency)}
    predictors["log"].extend(vessel_log(scenario, NOISE_SEED + i, sensors))
    nmpc_horizons = SAMPLE_TIME * np.arange(21)
    out = {name: {"errors": [], "held": [], "peak": []} for name in spans}
    times: dict[str, list] = {}
    one = int(round(1.0 / SAMPLE_TIME))
    for k, t in enumerate(grid):
        sample = late[k] + noise[k]
        for name, (first, stop) in spans.items():
            predictor = predictors[name]
            start = time.perf_counter()
            predictor.update(*sample)
            predictor.forecast(nmpc_horizons)
            lead, _ = predictor.next_peak(PEAK_LEAD, 10.0)
            times.setdefault(predictor.stage, []).append(time.perf_counter() - start)
            if first <= t + 1e-9 < stop:
                record = out[name]
                record["errors"].append(predictor.forecast(CURVE)[:, 0] - truth[k + 1:k + 1 + len(CURVE)])
                record["held"].append(sample[0] - truth[k + one])
                if np.isfinite(lead):
                    record["peak"].append(lead - (deck.next_peak_time(t + PEAK_LEAD) - t))
    return {"spans": out, "times": times}


def run(episodes: int = 8, factory=DeckPredictor) -> dict:
    """RMSE (cm) per sea, span and horizon, persistence at 1 s, median next-peak time error (s), call times (ms)
    per predictor stage; ``factory(sample_time, latency)`` builds the predictor (another one, to compare)."""
    sensors = SensorModel()
    spans = {"log": LOG_SPAN, "episode": EPISODE_SPAN}
    results = {}
    for sea in SEAS:
        runs = [episode(sea, i, spans, sensors, factory) for i in range(episodes)]
        entry = {}
        for name in spans:
            errors = np.concatenate([np.array(r["spans"][name]["errors"]) for r in runs])
            rmse = 100.0 * np.sqrt(np.mean(np.square(errors), axis=0))
            held = np.concatenate([r["spans"][name]["held"] for r in runs])
            peak = np.concatenate([r["spans"][name]["peak"] for r in runs])
            entry[name] = {"rmse_cm": {f"{h:g}": float(rmse[int(round(h / SAMPLE_TIME)) - 1]) for h in HORIZONS},
                           "curve_cm": rmse.tolist(),
                           "persistence_1s_cm": float(100.0 * np.sqrt(np.mean(np.square(held)))),
                           "peak_time_error_median_s": float(np.median(np.abs(peak))) if len(peak) else None}
        stages = sorted({s for r in runs for s in r["times"]})
        entry["median_ms"] = {s: 1e3 * float(np.median(np.concatenate([r["times"].get(s, []) for r in runs])))
                              for s in stages}
        results[sea] = entry
    return {"episodes": episodes, "log_s": sensors.deck_history, "seas": results}


def plot(results: dict, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for sea, entry in results["seas"].items():
        line, = ax.plot(CURVE, entry["log"]["curve_cm"], label=f"{sea}")
        ax.plot(CURVE, entry["episode"]["curve_cm"], ls="--", color=line.get_color(), lw=1)
    ax.plot([], [], color="k", label=f"{LOG_SPAN[0]:g}-{LOG_SPAN[1]:g} s into an episode, after the "
                                     f"vessel's {results['log_s']:g} s log")
    ax.plot([], [], color="k", ls="--", lw=1, label=f"{EPISODE_SPAN[0]:g}-{EPISODE_SPAN[1]:g} s, no log")
    ax.plot([1.0], [5.0], marker="v", color="grey", ls="none", label="floor: 5 cm at 1 s, sea state 3")
    ax.axhline(3.2, color="grey", ls=":", lw=1, label="SpecFuse: 3.2 cm")
    ax.set_xlabel("forecast horizon after now [s] (samples 0.1 s old)")
    ax.set_ylabel("deck heave RMSE [cm]")
    ax.set_title(f"DeckPredictor, {results['episodes']} episodes per sea, 2 cm / 5 cm/s noise", fontsize=10)
    ax.set_xlim(0.0, CURVE[-1])
    ax.set_ylim(0.0, None)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=8, help="episodes per sea (1-1000)")
    parser.add_argument("--out", type=Path, default=FIGURE, help="figure path (PNG)")
    args = parser.parse_args()
    if not 1 <= args.episodes <= 1000:
        parser.error(f"--episodes must be in [1, 1000], got {args.episodes}")
    results = run(args.episodes)
    print(f"deck heave prediction RMSE [cm], {args.episodes} episodes per sea; origins every 0.1 s")
    print(f"{'sea':<13} {'origins':<22}" + "".join(f"{h:>7.1f} s" for h in HORIZONS)
          + "  persist. 1 s  peak |dt| [s]")
    for sea, entry in results["seas"].items():
        for name, label in (("log", f"{LOG_SPAN[0]:g}-{LOG_SPAN[1]:g} s after a log"),
                            ("episode", f"{EPISODE_SPAN[0]:g}-{EPISODE_SPAN[1]:g} s, no log")):
            r = entry[name]
            peak = r["peak_time_error_median_s"]
            print(f"{sea:<13} {label:<22}" + "".join(f"{r['rmse_cm'][f'{h:g}']:>9.2f}" for h in HORIZONS)
                  + f"{r['persistence_1s_cm']:>14.2f}" + (f"{peak:>15.3f}" if peak is not None else f"{'-':>15}"))
    stages = {}
    for entry in results["seas"].values():
        for stage, ms in entry["median_ms"].items():
            stages.setdefault(stage, []).append(ms)
    print("median update + forecast(21 horizons) + next_peak per call [ms]: "
          + ", ".join(f"{stage} {max(v):.3f} (worst sea)" for stage, v in sorted(stages.items())))
    print(f"figure: {plot(results, args.out)}")


if __name__ == "__main__":
    main()
