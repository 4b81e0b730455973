"""The paper's switching law, eqs. (14), (15), (18)-(20), as small pure functions."""

from __future__ import annotations

import math


def steps_to_peak(time_to_peak: float, sample_time: float) -> int:
    """``N_max = floor(T_to_peak / Ts)``, eq. (14)."""
    if not (time_to_peak >= 0 and sample_time > 0):
        raise ValueError(f"need time_to_peak >= 0 and sample_time > 0, got {time_to_peak!r}, {sample_time!r}")
    # The small tolerance keeps e.g. 0.3 / 0.1 = 2.9999999999999996 at 3.
    return int(math.floor(time_to_peak / sample_time + 1e-9))


def gamma(horizon: int, n_max: int) -> int:
    """``gamma = N - N_max``, eq. (15): >= 0 when the peak lies inside the horizon."""
    return horizon - n_max


def sign(value: float) -> int:
    return (value > 0) - (value < 0)


def xi(gamma_value: int) -> float:
    """``xi = |sgn(gamma)| (1 - sgn(gamma)) / 2``, eq. (20): 1 if gamma < 0, else 0."""
    s = sign(gamma_value)
    return abs(s) * (1 - s) / 2
