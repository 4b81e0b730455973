"""Deck-motion prediction from the vessel's broadcast alone: an autoregressive model refitted on line.

The predictor sees what the vessel's motion reference unit broadcasts once per control period
(heave, heave rate, roll, pitch, each ``latency`` seconds old, with noise) and forecasts heave,
roll and pitch over the NMPC's horizon, and the time and height of the next heave maximum.

Method: per channel an AR(p) model ``y_k = sum_i a_i y_{k-i}`` (p = 16 samples, 1.6 s) fitted by
least squares over a sliding window of the last 30 s of samples, refitted every 5 samples, and
iterated forward for the forecast (``scipy.signal.lfilter`` with the history as its initial state).
Why AR by least squares: a sum of narrow-band oscillations (the sea seen through a hull's response)
is exactly what an AR model of modest order represents, the fit is one small linear solve, it
needs no frequency grid or sea-state prior, and it reduces to the exact two-term recursion on the
paper's sinusoid. A Kalman filter over a bank of harmonic oscillators is the alternative; it needs
the oscillators' frequencies, which an irregular sea spreads over a band that changes with the sea
state. The window's mean is removed before the fit (the heave's mean is zero by construction, the
attitude's is the hull's trim).

Latency: a sample arrives ``latency`` old, so a forecast ``h`` ahead of now is the model's
``h + latency`` ahead of the latest sample. Before the first fit (``ready`` False: fewer than
``3 p`` samples, 4.8 s) the forecast is the latest sample held (persistence).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import signal

CHANNELS = ("heave", "roll", "pitch")


def _positive(name: str, value, upper: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) or not (
            math.isfinite(value) and 0 < value <= upper):
        raise ValueError(f"DeckPredictor.{name} must be a number in (0, {upper}], got {value!r}")
    return float(value)


class DeckPredictor:
    """AR forecasts of the broadcast deck heave, roll and pitch (see the module docstring).

    Parameters
    ----------
    sample_time : seconds between broadcast samples (the control period).
    latency : age of each sample when it arrives, s.
    order : AR order p (samples).
    window : samples the model is fitted on.
    refit_every : samples between refits.
    horizon : longest forecast kept, s (the trajectory the next peak is searched in).
    blend : weight of the heave reading in the complementary filter that feeds the model (see below).

    The heave fed to the model is a complementary filter of the two heave readings:
    ``s_k = blend heave_k + (1 - blend) (s_{k-1} + Ts (rate_k + rate_{k-1}) / 2)``: the rate's
    integral carries the short-term motion, the heave reading pins the level. With the default noise
    (2 cm, 5 cm/s) it lowers the 1 s forecast error at sea state 3 from 11.0 to 7.7 cm and on the
    paper's sea from 1.1 to 0.9 cm (``python -m bench.deck_prediction``; 6 episodes each in the test).
    """

    def __init__(self, sample_time: float = 0.1, latency: float = 0.1, order: int = 16, window: int = 300,
                 refit_every: int = 5, horizon: float = 16.0, blend: float = 0.1) -> None:
        self.sample_time = _positive("sample_time", sample_time, 1.0)
        if isinstance(latency, bool) or not (isinstance(latency, (int, float)) and math.isfinite(latency)
                                             and 0.0 <= latency <= 1.0):
            raise ValueError(f"DeckPredictor.latency must be a number in [0, 1] s, got {latency!r}")
        for name, value, low in (("order", order, 2), ("window", window, 10), ("refit_every", refit_every, 1)):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
                raise ValueError(f"DeckPredictor.{name} must be an integer >= {low}, got {value!r}")
        if window < 3 * order:
            raise ValueError(f"DeckPredictor.window must be at least 3 x order = {3 * order}, got {window!r}")
        self.latency, self.order, self.window, self.refit_every = float(latency), int(order), int(window), int(
            refit_every)
        self.horizon = _positive("horizon", horizon, 120.0)
        self.blend = _positive("blend", blend, 1.0)
        self._steps = int(math.ceil((self.horizon + self.latency) / self.sample_time)) + 2
        self.reset()

    def reset(self) -> None:
        """Forget the episode's samples and model."""
        self._samples = np.zeros((0, 3))
        self._models: list[tuple[np.ndarray, float]] | None = None
        self._count = 0
        self._trajectory: np.ndarray | None = None
        self._smoothed: float | None = None
        self._last_rate = 0.0

    def update(self, heave: float, heave_rate: float, roll: float, pitch: float) -> None:
        """One broadcast sample (``latency`` old when it arrives), once per sample time."""
        values = (heave, heave_rate, roll, pitch)
        if not all(isinstance(v, (int, float, np.floating)) and math.isfinite(v) for v in values):
            raise ValueError(f"DeckPredictor.update needs finite heave, heave_rate, roll, pitch; got {values!r}")
        if self._smoothed is None:
            self._smoothed = float(heave)
        else:
            integrated = self._smoothed + 0.5 * self.sample_time * (heave_rate + self._last_rate)
            self._smoothed = self.blend * float(heave) + (1.0 - self.blend) * integrated
        self._last_rate = float(heave_rate)
        keep = self.window + self.order
        self._samples = np.vstack([self._samples[-(keep - 1):], [[self._smoothed, roll, pitch]]])
        self._count += 1
        self._trajectory = None
        if len(self._samples) >= 3 * self.order and (self._models is None or self._count % self.refit_every == 0):
            self._fit()

    @property
    def ready(self) -> bool:
        """Whether a model has been fitted (else forecasts hold the latest sample)."""
        return self._models is not None

    def _fit(self) -> None:
        p = self.order
        models = []
        for channel in range(3):
            y = self._samples[-self.window:, channel]
            mean = float(y.mean())
            y = y - mean
            lagged = np.lib.stride_tricks.sliding_window_view(y[:-1], p)[:, ::-1]  # rows: y_{k-1} .. y_{k-p}
            coefficients, *_ = np.linalg.lstsq(lagged, y[p:], rcond=None)
            models.append((coefficients, mean))
        self._models = models

    def _forecast_samples(self) -> np.ndarray:
        """(steps + 1, 3): the latest sample and the model's next ``steps`` samples."""
        if self._trajectory is None:
            out = np.empty((self._steps + 1, 3))
            out[0] = self._samples[-1]
            for channel, (coefficients, mean) in enumerate(self._models):
                history = self._samples[-self.order:, channel][::-1] - mean  # y_k, y_{k-1}, ...
                a = np.concatenate([[1.0], -coefficients])
                state = signal.lfiltic([1.0], a, history)
                out[1:, channel] = signal.lfilter([1.0], a, np.zeros(self._steps), zi=state)[0] + mean
            self._trajectory = out
        return self._trajectory

    def _check_horizons(self, horizons) -> np.ndarray:
        h = np.atleast_1d(np.asarray(horizons, dtype=float))
        if not (np.isfinite(h).all() and (h >= -self.latency).all() and (h <= self.horizon).all()):
            raise ValueError(f"DeckPredictor horizons must lie in [-latency, {self.horizon}] s, got {horizons!r}")
        return h

    def forecast(self, horizons) -> np.ndarray:
        """Heave, roll and pitch ``horizons`` seconds from now (now = the latest sample's arrival); (n, 3)."""
        h = self._check_horizons(horizons)
        if self._samples.shape[0] == 0:
            return np.zeros((len(h), 3))
        if not self.ready:
            return np.tile(self._samples[-1], (len(h), 1))
        trajectory = self._forecast_samples()
        grid = self.sample_time * np.arange(trajectory.shape[0]) - self.latency
        return np.stack([np.interp(h, grid, trajectory[:, c]) for c in range(3)], axis=1)

    def heave_rate_forecast(self, horizons) -> np.ndarray:
        """d heave / dt ``horizons`` seconds from now (central differences of the forecast)."""
        h = self._check_horizons(horizons)
        step = 0.5 * self.sample_time
        upper = self.forecast(np.minimum(h + step, self.horizon))[:, 0]
        lower = self.forecast(np.maximum(h - step, -self.latency))[:, 0]
        return (upper - lower) / (np.minimum(h + step, self.horizon) - np.maximum(h - step, -self.latency))

    def next_peak(self, min_lead: float = 0.0, max_lead: float = 10.0) -> tuple[float, float]:
        """(time from now, heave) of the first local maximum of the forecast heave in [min_lead, max_lead];
        (nan, nan) if there is none or no model yet. Refined by a parabola through the three samples."""
        if not (math.isfinite(min_lead) and math.isfinite(max_lead) and min_lead <= max_lead):
            raise ValueError(f"DeckPredictor.next_peak needs min_lead <= max_lead, got {min_lead!r}, {max_lead!r}")
        if not self.ready:
            return math.nan, math.nan
        heave = self._forecast_samples()[:, 0]
        grid = self.sample_time * np.arange(len(heave)) - self.latency
        inner = np.flatnonzero((heave[1:-1] >= heave[:-2]) & (heave[1:-1] > heave[2:])) + 1
        for k in inner:
            y0, y1, y2 = heave[k - 1], heave[k], heave[k + 1]
            curvature = y0 - 2.0 * y1 + y2
            offset = 0.5 * (y0 - y2) / curvature if curvature != 0.0 else 0.0
            lead = grid[k] + offset * self.sample_time
            if lead > max_lead:
                break
            if lead >= min_lead:
                return float(lead), float(y1 - 0.25 * (y0 - y2) * offset)
        return math.nan, math.nan


__all__ = ["CHANNELS", "DeckPredictor"]
