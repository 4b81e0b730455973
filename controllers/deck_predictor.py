"""Deck-motion predictor: forecasts heave, roll and pitch from the vessel's broadcast measurements only.

It sees one broadcast sample per control period (heave, heave rate, roll, pitch; noisy, ``latency`` s old on
arrival) and forecasts heave, heave rate, roll and pitch over the NMPC horizon, and the time and height of
the next heave maximum.

Method: a direct multi-horizon linear predictor fitted by least squares
-----------------------------------------------------------------------
For every lead ``L`` (in samples, up to ``max_lead + latency``) the heave ``L`` samples after the newest
sample is predicted as ``w_L . phi``, where ``phi`` summarises the last ``window`` seconds of heave *and*
heave rate: the ``recent`` newest samples as they are, the older ones as means over ``block``-second blocks
(they average the sensor noise down with 20 regressors per channel instead of 200 lags), and a constant.
All leads share one Gram matrix ``G = sum phi phi^T``: each new sample completes one training pair, the
regressor ``leads`` samples back and the samples after it as the targets of every lead. A Gaussian sea is
time-reversible, so each pair is also added read backwards in time (heave rate negated), which doubles the
data. The forecast is ``C (G + ridge diag G)^-1 phi`` (``C`` sums target times regressor; the factor is
refreshed every ``REFIT`` samples, the solve is each call); heave rate is a second target of the same fit;
between the sample grid the forecast heave is the cubic Hermite curve through the heave and heave-rate
forecasts, and :meth:`DeckPredictor.next_peak` is its first down-crossing of zero slope. Roll and pitch share a
second such fit on their own windows (their rates are not broadcast).

Until that fit has ``window + max_lead + latency + fit_time`` seconds of samples (40 s by default) the
forecast comes from a warm-up model that needs 4.8 s (the project's first predictor, kept for that): AR(16)
per channel by least squares on the samples so far (at most 30 s), iterated forward, fed for heave with a
complementary filter of heave and integrated heave rate (``blend``); before that, persistence (the last
sample, zeros before any). :attr:`DeckPredictor.stage` says which is in use.

Why (heave RMSE at now + 1 s, the sensor defaults, 0.1 s latency: ``bench/deck_prediction.py`` for the
chosen one; the others on 6 episodes of the same samplers and seeds, origins after 30-60 s). Tried:

* AR(p) by RLS with a forgetting factor on the heave samples, iterated: 0.7-0.8 cm on the paper's sinusoid,
  9.5-12 cm at sea state 3 (p = 10-40 at 0.1 s lags, lambda 0.995-0.999; lags 0.3-1 s apart 10-12 cm, heave
  rate as a second channel 9.9 cm). The one-step fit is biased by the noise in its regressors and the bias
  compounds over 11 iterated steps; even noise-free it stays at 6.2 cm, short of the sea's broadband tail.
* A Kalman filter over harmonic oscillators on a fixed grid (0.2-5 rad/s every 0.05, random-walk amplitudes,
  per-line power by online EM, heave and heave rate measured): 18 cm on the sinusoid, 21 cm at sea state 3.
  A line between grid frequencies drifts in phase faster than the amplitudes can follow; estimating the 32
  line frequencies of an irregular sea (0.1 rad/s apart) would need minutes of data per line.
* Wiener predictors from an online auto-covariance (a Toeplitz Gram from the estimated heave / heave-rate
  covariances, or from one non-negative spectrum fitted to both): 7-9 cm. The covariance estimate is least
  accurate in the near-null directions of a smooth signal, where the noise floor sits, and the weights
  follow its errors.
* This direct fit: 0.26 cm on the sinusoid, 2.8 / 5.0 / 7.5 cm at sea states 2 / 3 / 4 (8 episodes, origins
  120-240 s after the first sample). It is the least-squares predictor *from the noisy samples* for each
  lead, so the noise neither biases it nor compounds over leads. The heave rate in the regressors takes sea
  state 3 from 6.2 to 4.9 cm; the time reversal from 13.1 to 7.5 cm with 40-80 s of history, 5.9 to 5.6 cm
  with 80-160 s. With known covariances the same regressors give 4.5 cm: the rest is estimation error,
  which falls with history. Roll and pitch as heave regressors made it worse (5.6 cm), a 30 s window too
  (5.1 cm with 2-3 min of history).

Limits: at sea state 3 the 5 cm floor needs about two minutes of history; inside the first 40 s the warm-up
model gives 7-8 cm (origins 10-40 s). So a controller starts it from the vessel's log of the broadcast before
the episode (:meth:`DeckPredictor.extend` with ``Briefing.deck_history``, 300 s by default): 4.3 cm at 1 s
over the first 30 s of an episode (``python -m bench.deck_prediction``). The sea is taken as stationary
unless ``forgetting < 1``.
"""

from __future__ import annotations

import math
import numbers

import numpy as np
from scipy import signal
from scipy.linalg import LinAlgError, cho_factor, cho_solve

CHANNELS = ("heave", "roll", "pitch")
HEAVE, HEAVE_RATE, ROLL, PITCH = range(4)
REFIT = 5
"""Training pairs between two solves of the direct fit's weights."""


def _number(name: str, value, low: float, high: float, *, low_open: bool = False) -> float:
    """``value`` as a float in [low, high] (``(low, high]`` with ``low_open``), else ValueError naming it."""
    expected = f"a finite number in {'(' if low_open else '['}{low:g}, {high:g}]"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ValueError(f"DeckPredictor.{name} must be {expected}, got {value!r}")
    out = float(value)
    if not (math.isfinite(out) and (low < out if low_open else low <= out) and out <= high):
        raise ValueError(f"DeckPredictor.{name} must be {expected}, got {value!r}")
    return out


def _integer(name: str, value, low: int, high: int) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or not low <= value <= high:
        raise ValueError(f"DeckPredictor.{name} must be an integer in [{low}, {high}], got {value!r}")
    return int(value)


class _DirectFit:
    """Least-squares weights of every lead for one group of channels, all leads sharing one Gram matrix.

    ``inputs`` and ``targets`` index the history rows; ``signs`` says how each row changes when time runs
    backwards (-1 for a rate).
    """

    def __init__(self, inputs, targets, signs, window: int, block: int, recent: int, leads: int,
                 forgetting: float, ridge: float, reversal: bool) -> None:
        self.inputs, self.targets = np.array(inputs), np.array(targets)
        self.input_signs, self.target_signs = signs[self.inputs][:, None], signs[self.targets][:, None]
        self.window, self.leads = window, leads
        self.forgetting, self.ridge, self.reversal = forgetting, ridge, reversal
        recent = min(recent, window)
        starts = list(range(recent)) + list(range(recent, window - block + 1, block))
        ends = [s + 1 for s in starts[:recent]] + [s + block for s in starts[recent:]]
        if ends[-1] < window:  # a shorter last block, so the whole window is read
            starts.append(ends[-1])
            ends.append(window)
        self.starts, self.ends = np.array(starts), np.array(ends)
        self.sizes = (self.ends - self.starts).astype(float)
        size = len(self.inputs) * len(starts) + 1  # + the constant
        self.gram = np.zeros((size, size))
        self.cross = np.zeros((len(self.targets) * (leads + 1), size))
        self.pairs, self.factor, self.fitted_cross, self.fitted_at = 0, None, None, -1

    def regressors(self, windows: np.ndarray) -> np.ndarray:
        """``(k, size)``: block means of ``k`` newest-first windows ``(k, channels, window)``, then the constant."""
        k, channels, n = windows.shape
        sums = np.zeros((k, channels, n + 1))
        np.cumsum(windows, axis=2, out=sums[:, :, 1:])
        out = np.ones((k, self.gram.shape[0]))
        out[:, :-1] = ((sums[:, :, self.ends] - sums[:, :, self.starts]) / self.sizes).reshape(k, -1)
        return out

    def add_pair(self, history: np.ndarray) -> None:
        """The training pair the newest sample of ``history`` (newest first, window + leads long) completes,
        and, with ``reversal``, the same samples read backwards in time (a pair of the time-reversed sea)."""
        n, leads = self.window, self.leads
        windows = [history[self.inputs, leads:leads + n]]
        targets = [history[self.targets, leads::-1].ravel()]  # 0, 1, ..., leads samples after the window
        if self.reversal:
            windows.append(history[self.inputs, n - 1::-1] * self.input_signs)
            targets.append((history[self.targets, n - 1:n + leads] * self.target_signs).ravel())
        phi = self.regressors(np.array(windows))
        self.pairs += 1
        if self.forgetting != 1.0:
            self.gram *= self.forgetting
            self.cross *= self.forgetting
        self.gram += phi.T @ phi
        self.cross += np.array(targets).T @ phi

    def add_pairs(self, series: np.ndarray) -> None:
        """Every training pair of ``series`` (channels x samples, oldest first), as :meth:`add_pair` would add
        them one sample at a time, in one product (a log of minutes at once)."""
        n, leads = self.window, self.leads
        span = n + leads
        histories = np.lib.stride_tricks.sliding_window_view(series, span, axis=1)[:, :, ::-1]  # newest first
        k = histories.shape[1]
        windows = histories[self.inputs, :, leads:leads + n].transpose(1, 0, 2)
        targets = histories[self.targets, :, leads::-1].transpose(1, 0, 2).reshape(k, -1)
        weights = self.forgetting ** np.arange(k - 1, -1, -1.0)  # the newest pair weighs 1
        phis, target_rows = [self.regressors(windows)], [targets]
        if self.reversal:
            phis.append(self.regressors(histories[self.inputs, :, n - 1::-1].transpose(1, 0, 2) * self.input_signs))
            target_rows.append((histories[self.targets, :, n - 1:span] * self.target_signs[:, None]).transpose(
                1, 0, 2).reshape(k, -1))
        decay = self.forgetting ** k
        self.gram *= decay
        self.cross *= decay
        for phi, target in zip(phis, target_rows):
            weighted = phi * weights[:, None]
            self.gram += weighted.T @ phi
            self.cross += target.T @ weighted
        self.pairs += k

    def forecast(self, history: np.ndarray) -> np.ndarray:
        """``(targets, leads + 1)``: the forecasts from the newest ``window`` samples of ``history``.

        The Cholesky factor of ``G + ridge diag G`` and a copy of ``C`` are refreshed together every ``REFIT``
        pairs (between them they change by a fraction of a per cent once the fit has taken over); each call
        is then one triangular solve and one product. (Solving for all the weights at once, a 200-column
        right-hand side, is BLAS-3 work that OpenBLAS threads, 3-30 times slower on a busy 2-core machine.)
        """
        if self.factor is None or self.pairs - self.fitted_at >= REFIT:
            diagonal = np.diag(self.gram)
            system = self.gram + np.diag(self.ridge * diagonal + 1e-12 * diagonal.mean() + 1e-300)
            try:
                self.factor = cho_factor(system, check_finite=False)
            except LinAlgError:  # lost definiteness to rounding: a larger ridge
                self.factor = cho_factor(system + np.diag(1e-6 * diagonal + 1e-300), check_finite=False)
            self.fitted_cross, self.fitted_at = self.cross.copy(), self.pairs
        phi = self.regressors(history[None, self.inputs, :self.window])[0]
        u = cho_solve(self.factor, phi, check_finite=False)
        return (self.fitted_cross @ u).reshape(len(self.targets), self.leads + 1)


def _hermite(values: np.ndarray, slopes: np.ndarray, step: float, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The cubic Hermite curves through the rows of ``values`` with ``slopes`` on a grid of ``step`` s, and their
    slopes, at grid coordinates ``s`` (in steps, within [0, columns - 1]); each ``(rows, len(s))``."""
    i = np.minimum(s.astype(int), values.shape[-1] - 2)
    u = s - i
    y0, y1, m0, m1 = values[..., i], values[..., i + 1], slopes[..., i] * step, slopes[..., i + 1] * step
    u2, u3 = u * u, u * u * u
    y = (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * m0 + (3 * u2 - 2 * u3) * y1 + (u3 - u2) * m1
    dy = ((6 * u2 - 6 * u) * (y0 - y1) + (3 * u2 - 4 * u + 1) * m0 + (3 * u2 - 2 * u) * m1) / step
    return y, dy


def _first_down_crossing(y0: float, y1: float, m0: float, m1: float, lo: float, hi: float) -> float:
    """Where the slope of the unit Hermite cell ``(y0, y1, m0 = step y'(0), m1 = step y'(1))`` turns from positive
    to not within [lo, hi] (positive at lo, not at hi): the root there of a quadratic."""
    a, b, c = 6 * (y0 - y1) + 3 * (m0 + m1), -6 * (y0 - y1) - 4 * m0 - 2 * m1, m0  # step * slope = a u^2 + b u + c
    if abs(a) < 1e-14 * (abs(b) + abs(c)):
        roots = [-c / b] if b != 0.0 else []
    else:
        q = -0.5 * (b + math.copysign(math.sqrt(max(b * b - 4 * a * c, 0.0)), b))
        roots = [q / a] + ([c / q] if q != 0.0 else [])
    inside = [u for u in roots if lo - 1e-9 <= u <= hi + 1e-9]
    return min(max(min(inside), lo), hi) if inside else hi


def _cell(values: np.ndarray, slopes: np.ndarray, step: float, s: float) -> tuple[float, float, int, float]:
    """:func:`_hermite` of one row at one point, in plain floats (a peak search evaluates a few points, where
    numpy's per-call cost would dominate): ``(value, slope, cell, u)``."""
    i = min(int(s), len(values) - 2)
    u = s - i
    y0, y1, m0, m1 = float(values[i]), float(values[i + 1]), float(slopes[i]) * step, float(slopes[i + 1]) * step
    y = ((2 * u - 3) * u * u + 1) * y0 + ((u - 2) * u + 1) * u * m0 + (3 - 2 * u) * u * u * y1 + (u - 1) * u * u * m1
    dy = (6 * (u - 1) * u * (y0 - y1) + ((3 * u - 4) * u + 1) * m0 + (3 * u - 2) * u * m1) / step
    return y, dy, i, u


class DeckPredictor:
    """Forecasts deck heave, heave rate, roll and pitch from the broadcast (see the module docstring).

    Parameters
    ----------
    sample_time : s between broadcast samples (one :meth:`update` each), in (0, 10].
    latency : age of a sample when it arrives, s, in [0, 10]; forecasts are for the time of the last
        :meth:`update` plus the horizon, so the latency is compensated here.
    window : s of history the direct fit reads (default 20: 12 s is 0.3 cm worse at sea state 3, 30 s needs
        more history to pay off).
    block : s over which older samples are averaged in its regressors (default 1).
    recent : newest samples it takes one by one (default 3).
    max_lead : longest horizon of any forecast, s (default 10, the default :meth:`next_peak` window).
    forgetting : weight of the past per sample, in (0.9, 1] (default 1: a stationary sea; 0.999 forgets in
        about 100 s).
    ridge : regularisation relative to each regressor's power, in (0, 1] (default 1e-3).
    fit_time : s of training pairs before the direct fit takes over from the warm-up model (default 10).
    use_rate : the heave rate as a regressor (default True; False: heave only, 6.2 instead of 4.9 cm).
    time_reversal : also train on each pair read backwards in time (default True).
    order, blend : the warm-up model's AR order (default 16) and heave weight in its complementary filter
        ``s_k = blend heave_k + (1 - blend) (s_{k-1} + Ts (rate_k + rate_{k-1}) / 2)`` (default 0.1).
    """

    def __init__(self, sample_time: float = 0.1, latency: float = 0.1, *, window: float = 20.0,
                 block: float = 1.0, recent: int = 3, max_lead: float = 10.0, forgetting: float = 1.0,
                 ridge: float = 1e-3, fit_time: float = 10.0, use_rate: bool = True, time_reversal: bool = True,
                 order: int = 16, blend: float = 0.1) -> None:
        self.sample_time = _number("sample_time", sample_time, 0.0, 10.0, low_open=True)
        self.latency = _number("latency", latency, 0.0, 10.0)
        dt = self.sample_time
        self.window = _number("window", window, 2 * dt, 600.0)
        self.block = _number("block", block, dt, self.window)
        self.recent = _integer("recent", recent, 0, 1000)
        self.max_lead = _number("max_lead", max_lead, 0.0, 120.0, low_open=True)
        self.forgetting = _number("forgetting", forgetting, 0.9, 1.0, low_open=True)
        self.ridge = _number("ridge", ridge, 0.0, 1.0, low_open=True)
        self.fit_time = _number("fit_time", fit_time, 0.0, 3600.0)
        self.order = _integer("order", order, 2, 1000)
        self.blend = _number("blend", blend, 0.0, 1.0, low_open=True)
        for name, flag in (("use_rate", use_rate), ("time_reversal", time_reversal)):
            if not isinstance(flag, (bool, np.bool_)):
                raise ValueError(f"DeckPredictor.{name} must be True or False, got {flag!r}")
        self.use_rate, self.time_reversal = bool(use_rate), bool(time_reversal)
        self._window = int(round(self.window / dt))
        self._block = max(1, int(round(self.block / dt)))
        self._leads = int(math.ceil((self.max_lead + self.latency) / dt - 1e-9)) + 1  # one node past the last
        self._fit_pairs = max(1, int(math.ceil(self.fit_time / dt - 1e-9)))
        self._ar_window = max(3 * self.order, int(round(30.0 / dt)))
        self.reset()

    @property
    def horizon(self) -> float:
        """The longest horizon, s (``max_lead``)."""
        return self.max_lead

    def reset(self) -> None:
        """Forget every sample and fit (a new episode, a new sea)."""
        signs = np.array([1.0, -1.0, 1.0, 1.0])  # the heave rate changes sign when time runs backwards
        options = dict(window=self._window, block=self._block, recent=self.recent, leads=self._leads,
                       forgetting=self.forgetting, ridge=self.ridge, reversal=self.time_reversal)
        heave_inputs = (HEAVE, HEAVE_RATE) if self.use_rate else (HEAVE,)
        self._fits = (_DirectFit(heave_inputs, (HEAVE, HEAVE_RATE), signs, **options),
                      _DirectFit((ROLL, PITCH), (ROLL, PITCH), signs, **options))
        self._history = np.zeros((4, self._window + self._leads))  # newest first
        self._count = self._pairs = 0
        self._warm = np.zeros((3, self._ar_window + self.order))  # filtered heave, roll, pitch; newest first
        self._ar = None
        self._cache = None

    def update(self, heave: float, heave_rate: float, roll: float, pitch: float) -> None:
        """One broadcast sample per control period; the sample is ``latency`` seconds old when it arrives."""
        sample = [heave, heave_rate, roll, pitch]
        for j, name in enumerate(("heave", "heave_rate", "roll", "pitch")):
            value = sample[j]
            if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real) or not math.isfinite(value):
                raise ValueError(f"DeckPredictor.update: {name} must be a finite number, got {value!r}")
            sample[j] = float(value)
        last_rate = self._history[HEAVE_RATE, 0]
        self._history[:, 1:] = self._history[:, :-1]
        self._history[:, 0] = sample
        self._count += 1
        self._cache = None
        if self._count >= self._history.shape[1]:
            for fit in self._fits:
                fit.add_pair(self._history)
            self._pairs += 1
        if self.stage != "direct":
            smoothed = sample[HEAVE] if self._count == 1 else self.blend * sample[HEAVE] + (1.0 - self.blend) * (
                self._warm[0, 0] + 0.5 * self.sample_time * (sample[HEAVE_RATE] + last_rate))
            self._warm[:, 1:] = self._warm[:, :-1]
            self._warm[:, 0] = smoothed, sample[ROLL], sample[PITCH]
            if self._count >= 3 * self.order and (self._ar is None or self._count % 5 == 0):
                self._fit_ar()

    def extend(self, samples) -> None:
        """Many broadcast samples at once, oldest first (``(n, 4)``: heave, heave rate, roll, pitch per row): the
        vessel's motion log before the episode (``Briefing.deck_history``). The same fit as ``n`` calls of
        :meth:`update` (to rounding); a log long enough for the direct fit is folded in as one product."""
        try:
            log = np.array(samples, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"DeckPredictor.extend needs an (n, 4) array of numbers, got {samples!r}") from None
        if log.ndim != 2 or log.shape[1] != 4 or not np.all(np.isfinite(log)):
            raise ValueError("DeckPredictor.extend needs a finite (n, 4) array (heave, heave rate, roll, pitch per "
                             f"row), got shape {log.shape}")
        span = self._history.shape[1]
        if self._count or len(log) < span + self._fit_pairs:  # short, or joining samples already seen
            for row in log:
                self.update(*row)
            return
        series = log.T  # channels x samples, oldest first
        for fit in self._fits:
            fit.add_pairs(series)
        self._history[:] = series[:, ::-1][:, :span]
        self._count, self._pairs = len(log), len(log) - span + 1
        self._cache = None

    @property
    def stage(self) -> str:
        """Which forecast is in use: ``"persistence"``, ``"warm-up"`` (the AR model) or ``"direct"``."""
        if self._pairs >= self._fit_pairs:
            return "direct"
        return "persistence" if self._ar is None else "warm-up"

    @property
    def ready(self) -> bool:
        """A model forecasts (the warm-up model from 4.8 s of samples, the direct fit from 40 s by default)."""
        return self.stage != "persistence"

    def _fit_ar(self) -> None:
        """AR(order) per channel by least squares on the samples so far (at most 30 s), means removed."""
        p = self.order
        n = min(self._count, self._ar_window + p)
        models = []
        for y in self._warm[:, :n][:, ::-1]:  # oldest first
            mean = float(y.mean())
            lagged = np.lib.stride_tricks.sliding_window_view(y[:-1] - mean, p)[:, ::-1]  # y_{k-1} .. y_{k-p}
            models.append((np.linalg.lstsq(lagged, y[p:] - mean, rcond=None)[0], mean))
        self._ar = models

    def _forecasts(self) -> tuple[np.ndarray, np.ndarray]:
        """``(3, leads + 1)`` heave, roll and pitch 0 .. leads samples after the newest sample, and their slopes
        (the heave's: the heave-rate forecast)."""
        if self._cache is None:
            stage, n = self.stage, self._leads + 1
            if stage == "direct":
                out = np.concatenate([fit.forecast(self._history) for fit in self._fits])
            elif stage == "warm-up":
                out = np.empty((4, n))
                for row, channel, (coefficients, mean) in zip((HEAVE, ROLL, PITCH), range(3), self._ar):
                    a = np.concatenate([[1.0], -coefficients])
                    state = signal.lfiltic([1.0], a, self._warm[channel, :self.order] - mean)
                    out[row, 0] = self._warm[channel, 0]
                    out[row, 1:] = signal.lfilter([1.0], a, np.zeros(n - 1), zi=state)[0] + mean
                out[HEAVE_RATE] = np.gradient(out[HEAVE], self.sample_time)
            else:  # persistence: the last sample (zeros before any), heave not moving
                out = np.repeat(self._history[:, :1], n, axis=1)
                out[HEAVE_RATE] = 0.0
            values = out[[HEAVE, ROLL, PITCH]]
            slopes = np.empty_like(values)  # the heave's is its rate; roll's and pitch's central differences
            slopes[0] = out[HEAVE_RATE]
            slopes[1:, 1:-1] = (values[1:, 2:] - values[1:, :-2]) / (2 * self.sample_time)
            slopes[1:, 0], slopes[1:, -1] = slopes[1:, 1], slopes[1:, -2]
            self._cache = values, slopes
        return self._cache

    def _grid(self, horizons) -> np.ndarray:
        """Horizons from now (s) as coordinates on the forecast grid (steps after the newest sample)."""
        try:
            h = np.asarray(horizons, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise ValueError(f"DeckPredictor horizons must be numbers, got {horizons!r}") from None
        if not (h.size and h.min() >= -self.latency and h.max() <= self.max_lead + 1e-9):  # NaN fails too
            raise ValueError(f"DeckPredictor horizons must lie in [-latency, max_lead] = [{-self.latency:g}, "
                             f"{self.max_lead:g}] s, got {horizons!r}")
        return np.minimum((h + self.latency) / self.sample_time, float(self._leads))

    def forecast(self, horizons) -> np.ndarray:
        """``(len(horizons), 3)``: heave, roll, pitch ``h`` s after now, for h in [-latency, max_lead].

        ``now`` is the time of the latest :meth:`update` (whose sample is ``latency`` older). Before
        :attr:`ready`: persistence, the last sample (zeros before any).
        """
        values, slopes = self._forecasts()
        s = self._grid(horizons)
        nodes = np.rint(s)
        if np.all(np.abs(s - nodes) < 1e-9):  # on the sample grid (the NMPC's horizons): no interpolation
            return values[:, nodes.astype(int)].T.copy()
        return _hermite(values, slopes, self.sample_time, s)[0].T

    def heave_rate_forecast(self, horizons) -> np.ndarray:
        """d heave / dt ``h`` s after now: the slope of the :meth:`forecast` heave (0 before :attr:`ready`)."""
        values, slopes = self._forecasts()
        return _hermite(values[:1], slopes[:1], self.sample_time, self._grid(horizons))[1][0]

    def next_peak(self, min_lead: float = 0.0, max_lead: float = 10.0) -> tuple[float, float]:
        """(time from now, heave) of the first local maximum of the forecast heave in [min_lead, max_lead] s
        after now; ``(nan, nan)`` if there is none, or before :attr:`ready`. ``max_lead`` is capped at the
        predictor's ``max_lead``."""
        lo = _number("next_peak min_lead", min_lead, -self.latency, self.max_lead)
        hi = _number("next_peak max_lead", max_lead, -self.latency, math.inf)
        if not lo < hi:
            raise ValueError(f"DeckPredictor.next_peak needs min_lead < max_lead, got {min_lead!r}, {max_lead!r}")
        if not self.ready:
            return math.nan, math.nan
        (heave, *_), (rate, *_) = self._forecasts()
        dt = self.sample_time
        s0 = (lo + self.latency) / dt
        s1 = min((min(hi, self.max_lead) + self.latency) / dt, float(self._leads))
        first, last = math.floor(s0) + 1, math.ceil(s1)  # the grid nodes strictly inside (s0, s1)
        slope = np.concatenate(([_cell(heave, rate, dt, s0)[1]], rate[first:last], [_cell(heave, rate, dt, s1)[1]]))
        down = np.flatnonzero((slope[:-1] > 0.0) & (slope[1:] <= 0.0))
        if len(down) == 0:
            return math.nan, math.nan
        k = int(down[0])
        a = s0 if k == 0 else float(first + k - 1)
        b = s1 if k + 1 == len(slope) - 1 else float(first + k)
        i = min(int(a), len(heave) - 2)
        u = _first_down_crossing(float(heave[i]), float(heave[i + 1]), float(rate[i]) * dt, float(rate[i + 1]) * dt,
                                 a - i, b - i)
        peak = i + u
        return peak * dt - self.latency, _cell(heave, rate, dt, peak)[0]


__all__ = ["CHANNELS", "DeckPredictor"]
