"""Statistics per controller: success rate with a Wilson interval, and for each figure the
median, interquartile mean, p90 and a 95 % bootstrap CI of the median (Agarwal et al. 2021)."""

from __future__ import annotations

import math

import numpy as np
from scipy import stats


def wilson_interval(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion."""
    if trials == 0:
        return (math.nan, math.nan)
    z = stats.norm.ppf(0.5 + confidence / 2)
    p = successes / trials
    centre = (p + z * z / (2 * trials)) / (1 + z * z / trials)
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / (1 + z * z / trials)
    return (float(max(0.0, centre - half)), float(min(1.0, centre + half)))


def interquartile_mean(values: np.ndarray) -> float:
    """Mean of the middle 50 % (scipy's ``trim_mean`` with 25 % cut at each end)."""
    return float(stats.trim_mean(values, 0.25))


def bootstrap_median_ci(values: np.ndarray, confidence: float = 0.95, resamples: int = 2000,
                        seed: int = 0) -> tuple[float, float]:
    """Percentile bootstrap CI of the median (scipy.stats.bootstrap), seeded."""
    values = np.asarray(values, dtype=float)
    if values.size < 2 or np.all(values == values[0]):
        return (float(values[0]), float(values[0])) if values.size else (math.nan, math.nan)
    result = stats.bootstrap((values,), np.median, confidence_level=confidence, n_resamples=resamples,
                             method="percentile", rng=np.random.default_rng(seed))
    return (float(result.confidence_interval.low), float(result.confidence_interval.high))


def describe(values) -> dict:
    """n, median, IQM, p90 and the 95 % bootstrap CI of the median of the finite values."""
    values = np.asarray([v for v in values if np.isfinite(v)], dtype=float)
    if values.size == 0:
        return {"n": 0, "median": math.nan, "iqm": math.nan, "p90": math.nan, "ci95": [math.nan, math.nan]}
    return {
        "n": int(values.size),
        "median": float(np.median(values)),
        "iqm": interquartile_mean(values),
        "p90": float(np.percentile(values, 90)),
        "ci95": list(bootstrap_median_ci(values)),
    }
