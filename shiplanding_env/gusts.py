"""The Dryden gusts' discrete forming filters, written once as plain scalar code (numba compiles them into the
step, :mod:`shiplanding_env.wind` calls them from Python), and the constants the compiled wind shares."""

from __future__ import annotations

import math

AIR_DENSITY = 1.225
"""Sea-level air density, kg/m^3 (ISA)."""
GUST_STEP = 0.05
"""Sample period (s) of the turbulence records; the wind is interpolated linearly between samples."""


def gust_filter(sigma, scale, airspeed, longitudinal, step):
    """The Dryden forming filter of one gust axis, discretised, and the covariance of its stationary state.

    Plain scalar code (numba compiles it into the step; :func:`shiplanding_env.wind.forming_filter` calls it from
    Python).
    Returns ``(b0, b1, b2, a1, a2, p11, p12, p22)``: the filter ``y_n = b0 e_n + b1 e_{n-1} + b2 e_{n-2}
    - a1 y_{n-1} - a2 y_{n-2}`` of unit white noise ``e`` (``b2 = a2 = 0`` for the first-order ``u`` filter), and
    the stationary covariance of the two entries of its transposed-direct-form state (``scipy.signal.lfilter``'s
    ``zi``): started from a draw of it, the output is stationary from its first sample.

    The bilinear transform ``s = 2 (z - 1) / (step (z + 1))`` of ``H_u = 1 / (1 + T s)`` and ``H_v = H_w =
    (1 + sqrt(3) T s) / (1 + T s)^2`` (``T = L / V``, ``c = 2 T / step``) has, for unit gain, the output variance
    ``1 / (c + 1)`` (u) and ``(2 c + 1) / (c + 1)^2`` (v, w): the sums of the squared impulse responses in closed
    form (from the discrete Lyapunov equation, solved symbolically; a test checks them against the sums). The gain
    is set so that the output's variance is exactly ``sigma^2``: the bilinear map warps frequencies near Nyquist
    and would otherwise lose up to 15 % of the vertical gusts' standard deviation in a 30 m/s wind.
    """
    c = 2.0 * scale / airspeed / step
    if longitudinal:  # (z + 1) / ((c + 1) z + (1 - c))
        gain = sigma / math.sqrt(c + 1.0)
        return gain, gain, 0.0, (1.0 - c) / (c + 1.0), 0.0, sigma * sigma * c / (c + 1.0), 0.0, 0.0
    # (z + 1)((sqrt3 c + 1) z + (1 - sqrt3 c)) / ((c + 1) z + (1 - c))^2
    root3 = math.sqrt(3.0)
    gain = sigma / math.sqrt(2.0 * c + 1.0) / (c + 1.0)  # sigma (c + 1) / sqrt(2 c + 1), over a0 = (c + 1)^2
    d = (c + 1.0) * (c + 1.0)
    state = sigma * sigma * 2.0 * c / ((2.0 * c + 1.0) * d)  # the covariance's 2 c / (c + 1)^4, times the gain^2
    return (gain * (root3 * c + 1.0), gain * 2.0, gain * (1.0 - root3 * c), 2.0 * (1.0 - c) / (c + 1.0),
            (1.0 - c) * (1.0 - c) / d, state * (c * c + c + 2.0 - root3), -state * (c * c - 2.0 + root3),
            state * (c * c - c + 2.0 - root3))


__all__ = ["AIR_DENSITY", "GUST_STEP", "gust_filter"]
