"""Irregular directional seas from a wave spectrum, and WMO sea-state presets.

A real sea is not one wave: its elevation is a Gaussian process whose variance is spread over
frequency by a spectrum ``S(omega)`` and over direction by a spreading function ``D(theta)``.
This module turns such a description into the ``M`` deep-water components that
:class:`shiplanding_env.sea.Sea` is made of, so everything downstream (the packed world, the
compiled simulator, the deck motion) stays a sum of cosines.

Conventions (those of the project): SI units, one-sided spectra in m^2 s/rad, deep-water
dispersion ``omega^2 = g |k|`` with ``g = shiplanding_env.params.GRAVITY``, component ``j``
contributes ``a_j cos(kx_j x + ky_j y - omega_j t + phi_j)``, a direction is where the wave
travels *to* (rad from +x) and ``Hs = 4 sqrt(m0)``. Every random draw goes through the
``numpy.random.Generator`` given. The formulas, defaults and sources are in ``docs/seas.md``.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from functools import lru_cache
from types import MappingProxyType

import numpy as np
from scipy.special import gammaln

from shiplanding_env.params import GRAVITY
from shiplanding_env.sea import MonochromaticWave, Sea

TWO_PI = 2.0 * math.pi

BREAKING_STEEPNESS = 1.0 / 7.0
"""Largest height-to-wavelength ratio ``H / lambda`` a regular deep-water wave can have (Michell 1893)."""
DEFAULT_COMPONENTS = 64
"""Components per drawn sea (the issue asks for at least 32)."""
DEFAULT_GAMMA = 3.3
"""JONSWAP peak enhancement of the mean JONSWAP spectrum (Hasselmann et al. 1973)."""
GAMMA_RANGE = (1.0, 7.0)
"""Peak enhancements accepted: DNV-RP-C205's range, where ``A_gamma`` keeps ``m0`` within 2 % of ``Hs^2/16``."""
DEFAULT_SPREADING = 10.0
"""cos-2s exponent of a wind sea (Goda's s_max = 10 for wind waves; 25 and 75 are swells)."""
MAX_SPREADING = 1000.0
"""Largest cos-2s exponent (spread ~2.6 deg); beyond it the numerical inverse CDF grid is too coarse."""
DEFAULT_BAND = (0.5, 4.0)
"""Frequency band of the synthesis in multiples of the peak frequency ``omega_p``.

It loses 0.46 % of ``m0`` for Pierson-Moskowitz and 0.30 % for JONSWAP (gamma 3.3), almost all
above ``4 omega_p`` (below ``0.5 omega_p`` less than 1e-8); the amplitudes are rescaled to the
full ``m0`` (see :meth:`SeaSpectrum.draw_components`)."""
HS_RANGE = (0.0, 20.0)
"""Significant wave heights a :class:`SeaSpectrum` takes, m: (0, 20]. The highest measured is 19 m (WMO's
record, a North Atlantic buoy in 2013), so every real sea fits."""
TP_RANGE = (1.0, 30.0)
"""Peak periods a :class:`SeaSpectrum` takes, s: [1, 30], from a young wind sea to the longest swell (about
25 s). Far outside, the arithmetic breaks: Tp = 1e308 overflows the wavelength, 1e-300 divides by zero."""
KINDS = ("jonswap", "pierson-moskowitz")
_DIRECTION_GRID = 4097


def _finite(name: str, value, expected: str) -> float:
    """``value`` as a float if it is a finite real number; a bool or a numeric string ("1") is refused."""
    if not isinstance(value, numbers.Real) or isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be {expected}, got {value!r}")
    out = float(value)
    if not math.isfinite(out):
        raise ValueError(f"{name} must be {expected}, got {value!r}")
    return out


def _positive(name: str, value, unit: str) -> float:
    out = _finite(name, value, f"a finite number > 0 {unit}")
    if out <= 0.0:
        raise ValueError(f"{name} must be a finite number > 0 {unit}, got {value!r}")
    return out


def _omega_array(omega) -> np.ndarray:
    try:
        w = np.asarray(omega, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"omega must be numbers >= 0 rad/s, got {omega!r}") from None
    if not np.all(np.isfinite(w)) or np.any(w < 0.0):
        raise ValueError(f"omega must be finite numbers >= 0 rad/s (a one-sided spectrum), got {omega!r}")
    return w


def _generator(rng) -> np.random.Generator:
    if isinstance(rng, np.random.Generator):
        return rng
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, bool) and rng >= 0:
        return np.random.default_rng(int(rng))
    raise ValueError(f"rng must be a numpy.random.Generator or a seed (int >= 0), got {rng!r}")


def wrap_angle(angle):
    """``angle`` wrapped to [-pi, pi)."""
    return (np.asarray(angle) + math.pi) % TWO_PI - math.pi


def pierson_moskowitz(omega, hs: float, tp: float):
    """Pierson-Moskowitz spectrum ``S(omega)`` of a fully developed sea, in m^2 s/rad.

    The Hs/Tp form of DNV-RP-C205 section 3.5.5,
    ``S = 5/16 Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega / omega_p)^-4)``, ``omega_p = 2 pi / Tp``:
    its ``m0`` is exactly ``Hs^2 / 16`` and its maximum is at ``omega_p``. ``S(0) = 0``; it is
    evaluated in log form (and as 0 below ``omega_p / 100``) so nothing over- or underflows.
    Returns a float for a scalar ``omega``, else an array of its shape.
    """
    hs, tp, w = _positive("hs", hs, "m"), _positive("tp", tp, "s"), _omega_array(omega)
    out = density_rows(w.reshape(1, -1), [(hs, tp, 0.0)], "pierson-moskowitz", 1.0).reshape(w.shape)
    return out if out.ndim else float(out)


def jonswap(omega, hs: float, tp: float, gamma: float = DEFAULT_GAMMA):
    """JONSWAP spectrum ``S(omega)`` of a fetch-limited wind sea, in m^2 s/rad.

    DNV-RP-C205 section 3.5.5: ``A_gamma S_PM(omega) gamma^r`` with
    ``r = exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2))``, ``sigma = 0.07`` for
    ``omega <= omega_p`` and ``0.09`` above, and ``A_gamma = 1 - 0.287 ln(gamma)``, which keeps
    ``m0`` close to ``Hs^2 / 16``: within 0.25 % for gamma in [1, 5], 1.8 % at 7 (measured by
    quadrature; the synthesis rescales to the exact ``m0`` anyway). ``gamma = 1`` is
    :func:`pierson_moskowitz`.
    """
    gamma = _finite("gamma", gamma, f"a finite number in [{GAMMA_RANGE[0]:g}, {GAMMA_RANGE[1]:g}]")
    if not GAMMA_RANGE[0] <= gamma <= GAMMA_RANGE[1]:
        raise ValueError(f"gamma must be in [{GAMMA_RANGE[0]:g}, {GAMMA_RANGE[1]:g}] (DNV-RP-C205), got {gamma!r}")
    hs, tp, w = _positive("hs", hs, "m"), _positive("tp", tp, "s"), _omega_array(omega)
    out = density_rows(w.reshape(1, -1), [(hs, tp, 0.0)], "jonswap", gamma).reshape(w.shape)
    return out if out.ndim else float(out)


def dnv_gamma(hs: float, tp: float) -> float:
    """JONSWAP gamma from Hs and Tp, DNV-RP-C205 3.5.5.5 (when no better value is known).

    With ``phi = Tp / sqrt(Hs)`` (s, m): 5 for ``phi <= 3.6``, ``exp(5.75 - 1.15 phi)`` up to 5,
    1 (Pierson-Moskowitz) from 5 on; open-ocean sea states, with their long modal periods, are
    mostly 1.
    """
    phi = _positive("tp", tp, "s") / math.sqrt(_positive("hs", hs, "m"))
    if phi <= 3.6:
        return 5.0
    if phi < 5.0:
        return math.exp(5.75 - 1.15 * phi)
    return 1.0


def cos2s_normalisation(s: float) -> float:
    """``C(s) = Gamma(s+1)^2 2^(2s-1) / (pi Gamma(2s+1))``, which makes :func:`cos2s_spreading` integrate to 1.

    Evaluated through log-gamma so that large exponents do not overflow.
    """
    s = _positive("spreading", s, "(cos-2s exponent)")
    return math.exp(2.0 * gammaln(s + 1.0) + (2.0 * s - 1.0) * math.log(2.0) - gammaln(2.0 * s + 1.0)) / math.pi


def cos2s_spreading(theta, mean_direction: float, s: float):
    """Directional spreading ``D(theta) = C(s) cos^(2s)((theta - theta_mean) / 2)``, in 1/rad.

    Longuet-Higgins et al. (1963) / Mitsuyasu et al. (1975): one-sided in direction (zero
    opposite the mean), integrates to 1 over any 2 pi interval; its first circular moment is
    ``E[cos(theta - theta_mean)] = s / (s + 1)`` (directional spread ``sqrt(2 / (s + 1))`` rad).
    """
    c = cos2s_normalisation(s)
    mean = _finite("mean_direction", mean_direction, "a finite angle in rad")
    half = np.abs(np.cos(0.5 * wrap_angle(np.asarray(theta, dtype=np.float64) - mean)))
    with np.errstate(divide="ignore"):
        out = c * np.exp(2.0 * float(s) * np.log(half))
    return out if out.ndim else float(out)


@lru_cache(maxsize=32)
def _cos2s_cdf(s: float) -> tuple[np.ndarray, np.ndarray]:
    """Offset grid on [-pi, pi] and the cos-2s CDF on it (trapezoids, scaled to end at exactly 1); cached
    per exponent, since every reset of a sea state draws from the same one."""
    grid = np.linspace(-math.pi, math.pi, _DIRECTION_GRID)
    pdf = cos2s_spreading(grid, 0.0, s)
    cdf = np.concatenate(([0.0], np.cumsum(0.5 * (pdf[1:] + pdf[:-1]) * np.diff(grid))))
    cdf /= cdf[-1]
    grid.setflags(write=False)
    cdf.setflags(write=False)
    return grid, cdf


def _cos2s_inverse_cdf(u: np.ndarray, s: float) -> np.ndarray:
    """Offsets from the mean direction with density cos-2s, from U(0, 1) variates ``u`` (numerical inverse CDF)."""
    grid, cdf = _cos2s_cdf(float(s))
    return np.interp(u, cdf, grid)


@dataclass(frozen=True, eq=False)
class SpectralComponents:
    """The drawn components of a sea, as arrays (what :class:`SpectralSea` is built from).

    ``omega`` follows from the dispersion ``omega = sqrt(g |k|)`` (the world array recomputes it
    the same way), so it cannot disagree with the wave vectors. The arrays are read-only copies.
    """

    kx: np.ndarray
    ky: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    omega: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        arrays = {}
        for name in ("kx", "ky", "amplitude", "phase"):
            try:
                a = np.array(getattr(self, name), dtype=np.float64).reshape(-1)
            except (TypeError, ValueError):
                raise ValueError(f"SpectralComponents.{name} must be numbers, got {getattr(self, name)!r}") from None
            if not np.all(np.isfinite(a)):
                raise ValueError(f"SpectralComponents.{name} must be finite, got {a!r}")
            arrays[name] = a
        sizes = {name: a.size for name, a in arrays.items()}
        if len(set(sizes.values())) != 1 or sizes["kx"] < 1:
            raise ValueError(f"SpectralComponents arrays must be non-empty and of one length, got sizes {sizes}")
        if np.any(arrays["amplitude"] <= 0.0):
            raise ValueError(f"SpectralComponents.amplitude must be > 0 m, got {arrays['amplitude']!r}")
        k = np.hypot(arrays["kx"], arrays["ky"])
        if np.any(k <= 0.0):
            raise ValueError(f"wave vectors must be non-zero, got |k| = {k!r}")
        arrays["omega"] = np.sqrt(GRAVITY * k)
        for name, a in arrays.items():
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    def __len__(self) -> int:
        return int(self.kx.size)

    @property
    def wavenumber(self) -> np.ndarray:
        """``|k_j|`` in rad/m."""
        return np.hypot(self.kx, self.ky)

    @property
    def direction(self) -> np.ndarray:
        """Direction each component travels to, rad from +x, in [-pi, pi]."""
        return np.arctan2(self.ky, self.kx)

    @property
    def steepness(self) -> np.ndarray:
        """``H_j / lambda_j = a_j |k_j| / pi`` of each component (breaks above 1/7)."""
        return self.amplitude * self.wavenumber / math.pi

    @property
    def variance(self) -> float:
        """``m0 = sum_j a_j^2 / 2``: the elevation variance of a long record."""
        return float(0.5 * np.sum(self.amplitude**2))

    @property
    def hs(self) -> float:
        """``4 sqrt(m0)`` of these components."""
        return 4.0 * math.sqrt(self.variance)

    def elevation(self, t, x: float = 0.0, y: float = 0.0) -> np.ndarray:
        """Elevation at (x, y) for the times ``t`` (vectorised over ``t``; the record of a wave staff)."""
        t = np.asarray(t, dtype=np.float64)
        phase0 = self.kx * x + self.ky * y + self.phase
        return np.cos(np.multiply.outer(t, -self.omega) + phase0) @ self.amplitude

    def as_dict(self) -> dict[str, np.ndarray]:
        """``kx, ky, amplitude, omega, phase`` as a dict of arrays."""
        return {"kx": self.kx, "ky": self.ky, "amplitude": self.amplitude, "omega": self.omega, "phase": self.phase}


@dataclass(frozen=True)
class SeaSpectrum:
    """A directional sea state: ``S(omega) D(theta)``, and the draw of its components.

    Parameters
    ----------
    hs : significant wave height ``4 sqrt(m0)`` in m, in (0, 20] (:data:`HS_RANGE`).
    tp : peak period in s (``omega_p = 2 pi / tp``), in [1, 30] (:data:`TP_RANGE`).
    gamma : JONSWAP peak enhancement in [1, 7]; ``None`` is 3.3 for JONSWAP and 1 for
        Pierson-Moskowitz (which only takes 1: it is JONSWAP with gamma = 1).
    kind : ``"jonswap"`` or ``"pierson-moskowitz"``.
    mean_direction : mean direction the waves travel to, rad from +x (stored wrapped to [-pi, pi)).
    spreading : cos-2s exponent ``s`` in (0, 1000] (10: wind sea); ``None`` is a long-crested sea,
        every component travelling along ``mean_direction``.

    The peak wave must not be steeper than breaking: ``Hs / lambda_p < 1/7`` with
    ``lambda_p = g Tp^2 / (2 pi)`` (real seas stay below ~1/15, DNV-RP-C205 section 3.5).
    """

    hs: float
    tp: float
    gamma: float | None = None
    kind: str = "jonswap"
    mean_direction: float = 0.0
    spreading: float | None = DEFAULT_SPREADING

    def __post_init__(self) -> None:
        hs, tp = _positive("SeaSpectrum.hs", self.hs, "m"), _positive("SeaSpectrum.tp", self.tp, "s")
        if not hs <= HS_RANGE[1]:
            raise ValueError(f"SeaSpectrum.hs must be in (0, {HS_RANGE[1]:g}] m (no sea is higher), got {self.hs!r}")
        if not TP_RANGE[0] <= tp <= TP_RANGE[1]:
            raise ValueError(f"SeaSpectrum.tp must be in [{TP_RANGE[0]:g}, {TP_RANGE[1]:g}] s (wind seas and swell), "
                             f"got {self.tp!r}")
        if self.kind not in KINDS:
            raise ValueError(f"SeaSpectrum.kind must be one of {KINDS}, got {self.kind!r}")
        if self.gamma is None:
            gamma = DEFAULT_GAMMA if self.kind == "jonswap" else 1.0
        else:
            expected = f"a finite number in [{GAMMA_RANGE[0]:g}, {GAMMA_RANGE[1]:g}]"
            gamma = _finite("SeaSpectrum.gamma", self.gamma, expected)
            if not GAMMA_RANGE[0] <= gamma <= GAMMA_RANGE[1]:
                raise ValueError(f"SeaSpectrum.gamma must be in [{GAMMA_RANGE[0]:g}, {GAMMA_RANGE[1]:g}] "
                                 f"(DNV-RP-C205), got {self.gamma!r}")
            if self.kind == "pierson-moskowitz" and gamma != 1.0:
                raise ValueError(f"SeaSpectrum.gamma must be 1 (or None) for kind 'pierson-moskowitz', "
                                 f"got {self.gamma!r}; use kind 'jonswap' for a peak enhancement")
        direction = float(wrap_angle(_finite("SeaSpectrum.mean_direction", self.mean_direction,
                                             "a finite angle in rad")))
        spreading = self.spreading
        if spreading is not None:
            spreading = _finite("SeaSpectrum.spreading", spreading, f"a finite number in (0, {MAX_SPREADING:g}]")
            if not 0.0 < spreading <= MAX_SPREADING:
                raise ValueError(f"SeaSpectrum.spreading (cos-2s exponent s) must be in (0, {MAX_SPREADING:g}] "
                                 f"or None (long-crested), got {self.spreading!r}")
        for name, value in (("hs", hs), ("tp", tp), ("gamma", gamma), ("mean_direction", direction),
                            ("spreading", spreading)):
            object.__setattr__(self, name, value)
        if not self.steepness < BREAKING_STEEPNESS:
            raise ValueError(
                f"SeaSpectrum peak steepness Hs/lambda_p = {self.steepness:.3g} (hs={hs!r} m, tp={tp!r} s, "
                f"lambda_p={self.peak_wavelength:.3g} m) must be < 1/7 (breaking); need tp > "
                f"{math.sqrt(TWO_PI * hs / (GRAVITY * BREAKING_STEEPNESS)):.3g} s for this hs")

    def to_dict(self) -> dict:
        """Plain-JSON fields (``SeaSpectrum(**d)`` rebuilds it)."""
        return {"hs": self.hs, "tp": self.tp, "gamma": self.gamma, "kind": self.kind,
                "mean_direction": self.mean_direction, "spreading": self.spreading}

    @property
    def peak_frequency(self) -> float:
        """``omega_p = 2 pi / Tp`` in rad/s."""
        return TWO_PI / self.tp

    @property
    def peak_wavelength(self) -> float:
        """Deep-water wavelength at the peak, ``g Tp^2 / (2 pi)``, in m."""
        return GRAVITY * self.tp**2 / TWO_PI

    @property
    def steepness(self) -> float:
        """``Hs / lambda_p`` (DNV's average steepness ``S_p = 2 pi Hs / (g Tp^2)``)."""
        return self.hs / self.peak_wavelength

    @property
    def m0(self) -> float:
        """Elevation variance ``Hs^2 / 16`` in m^2."""
        return self.hs**2 / 16.0

    def density(self, omega):
        """``S(omega)`` in m^2 s/rad (:func:`jonswap` or :func:`pierson_moskowitz`)."""
        if self.kind == "pierson-moskowitz":
            return pierson_moskowitz(omega, self.hs, self.tp)
        return jonswap(omega, self.hs, self.tp, self.gamma)

    def spreading_density(self, theta):
        """``D(theta)`` in 1/rad (:func:`cos2s_spreading`); undefined (ValueError) for a long-crested sea."""
        if self.spreading is None:
            raise ValueError("a long-crested SeaSpectrum (spreading=None) has no spreading density")
        return cos2s_spreading(theta, self.mean_direction, self.spreading)

    def draw_components(self, m: int = DEFAULT_COMPONENTS, rng=None, band: tuple[float, float] = DEFAULT_BAND,
                        rescale: bool = True) -> SpectralComponents:
        """Draw ``m`` components of this sea by the single-summation method.

        The band ``[band[0], band[1]] omega_p`` is cut into ``m`` equal bins of width ``d_omega``;
        component ``j`` takes a frequency drawn uniformly inside bin ``j`` (so the record does not
        repeat with the period ``2 pi / d_omega`` that bin centres would give), a direction drawn
        from ``D`` by inverse CDF (single summation: one direction per frequency, so no two
        components share a frequency and the sea is ergodic), a phase U(0, 2 pi) and the
        amplitude ``a_j = sqrt(2 S(omega_j) d_omega)``. With ``rescale`` (the default) the
        amplitudes are then scaled so that ``sum_j a_j^2 / 2 = Hs^2 / 16`` exactly: the long-time
        ``4 std`` of every realisation's elevation is Hs, whatever the band truncation (0.46 %
        of m0 for PM, 0.30 % for JONSWAP 3.3 with the default band) or the draw of the
        frequencies lost.

        Draw order from ``rng`` (a Generator, or a seed): ``m`` frequency variates, ``m``
        direction variates (drawn for a long-crested sea too, so the stream does not depend on
        it), ``m`` phases.

        Raises ValueError for ``m < 1``, a bad band or ``rng``, and for a drawn component steeper
        than breaking (``H_j / lambda_j = a_j |k_j| / pi > 1/7``, possible with very few
        components on a steep sea).
        """
        if isinstance(m, bool) or not isinstance(m, (int, np.integer)) or m < 1:
            raise ValueError(f"number of components m must be an int >= 1, got {m!r}")
        m = int(m)
        if rng is None:
            raise ValueError("draw_components needs rng: a numpy.random.Generator or a seed (int >= 0)")
        rng = _generator(rng)
        expected = f"band must be (low, high) finite multiples of omega_p with 0 < low < high, got {band!r}"
        try:
            lo, hi = (float(b) for b in band)
        except (TypeError, ValueError):
            raise ValueError(expected) from None
        if not (math.isfinite(hi) and 0.0 < lo < hi):
            raise ValueError(expected)
        u_frequency = rng.random(m)
        u_direction = rng.random(m)
        phase = rng.uniform(0.0, TWO_PI, m)
        return SpectralComponents(*self.components_from_uniforms(u_frequency, u_direction, phase, (lo, hi), rescale))

    def components_from_uniforms(self, u_frequency: np.ndarray, u_direction: np.ndarray, phase: np.ndarray,
                                 band: tuple[float, float] = DEFAULT_BAND, rescale: bool = True):
        """``(kx, ky, amplitude, phase)`` arrays of the components :meth:`draw_components` makes from its draws
        (``m`` U(0, 1) frequency and direction variates and ``m`` phases): the method's arithmetic, without the
        validation of its arguments (:func:`components_from_uniform_rows` for one row)."""
        rows = components_from_uniform_rows([(self.hs, self.tp, self.mean_direction)], self.kind, self.gamma,
                                            self.spreading, u_frequency[None], u_direction[None], phase[None], band,
                                            rescale)
        return tuple(array[0] for array in rows)


def components_from_uniform_rows(seas, kind: str, gamma, spreading: float | None, u_frequency: np.ndarray,
                                 u_direction: np.ndarray, phase: np.ndarray, band=DEFAULT_BAND,
                                 rescale: bool = True):
    """:meth:`SeaSpectrum.components_from_uniforms` for many spectra of one kind at once: row ``i`` of the
    ``(n, m)`` draws with ``seas[i] = (hs, tp, mean_direction)``; returns ``(kx, ky, amplitude, phase)``, each
    ``(n, m)``. ``gamma`` is one JONSWAP gamma for every row or a sequence of one per row, ``band`` one
    ``(low, high)`` or a sequence of one per row (a weather's seas differ in both).

    The native vector env's sea-state and weather resets call it for every env that restarts in a step, so its
    numpy work is one call per operation, not one per env. Every row gets the operations of a one-row call in
    the same order (the scalars of a row in Python floats, the arrays elementwise), so a row is the one-row
    call's bit for bit (``tests/test_spectra.py``).
    """
    n, m = u_frequency.shape
    bands = [band] * n if _is_pair(band) else list(band)
    if len(bands) != n or (not isinstance(gamma, numbers.Real) and len(gamma) != n):
        raise ValueError(f"band and gamma must be one for all {n} rows or one per row, got {len(bands)} bands and "
                         f"gamma {gamma!r}")
    wp = np.array([[TWO_PI / tp] for _, tp, _ in seas])  # SeaSpectrum.peak_frequency
    d_omega = np.array([[(hi - lo) * w[0] / m] for w, (lo, hi) in zip(wp, bands)])
    omega = np.array([[lo] for lo, _ in bands]) * wp + (np.arange(m) + u_frequency) * d_omega
    if spreading is None:
        direction = np.repeat(np.array([[d] for _, _, d in seas]), m, axis=1)
    else:
        direction = wrap_angle(np.array([[d] for _, _, d in seas]) + _cos2s_inverse_cdf(u_direction, spreading))
    density = density_rows(omega, seas, kind, gamma)
    amplitude = np.sqrt(2.0 * density * d_omega)
    underflows = np.flatnonzero(~(amplitude > 0.0).all(axis=1))
    if len(underflows):
        i = underflows[0]
        raise ValueError(f"band {tuple(bands[i])!r} (multiples of omega_p) reaches frequencies where S(omega) "
                         f"underflows to 0 (omega = {omega[i][amplitude[i] <= 0.0][0]:.4g} rad/s); use a band "
                         f"nearer the peak")
    if rescale:  # to SeaSpectrum.m0 = Hs^2 / 16; the sum over axis 1 is np.sum of each (contiguous) row alone
        power = 0.5 * np.sum(amplitude**2, axis=1)
        amplitude *= np.array([[math.sqrt(hs**2 / 16.0 / total)] for (hs, _, _), total in zip(seas, power)])
    k = omega**2 / GRAVITY
    kx, ky = k * np.cos(direction), k * np.sin(direction)
    steep = amplitude * np.hypot(kx, ky) / math.pi  # SpectralComponents.steepness
    steepest = np.argmax(steep, axis=1)
    breaking = np.flatnonzero(steep[np.arange(n), steepest] > BREAKING_STEEPNESS)
    if len(breaking):
        i = breaking[0]
        (hs, tp, _), j = seas[i], steepest[i]
        raise ValueError(
            f"drawn component {j} is steeper than breaking: H/lambda = {steep[i, j]:.3g} > 1/7 "
            f"(a={amplitude[i, j]:.3g} m, |k|={k[i, j]:.3g} rad/m) for hs={hs!r} m, tp={tp!r} s "
            f"with m={m} components; use more components or a less steep sea")
    return kx, ky, amplitude, phase


def _is_pair(band) -> bool:
    """Whether ``band`` is one ``(low, high)`` rather than a sequence of them."""
    return len(band) == 2 and all(isinstance(b, numbers.Real) for b in band)


def density_rows(omega: np.ndarray, seas, kind: str, gamma) -> np.ndarray:
    """``S(omega)`` of each row of ``omega`` (n, m) for its sea ``seas[i] = (hs, tp, ...)`` and JONSWAP ``gamma``
    (one for all rows or one per row): the formulas of :func:`pierson_moskowitz` and :func:`jonswap` (which call
    it for one row), without their validation."""
    wp = np.array([[TWO_PI / tp] for _, tp, *_ in seas])
    out = np.zeros_like(omega)
    pos = omega > 0.0
    pos &= omega > 0.01 * wp  # below, S / S(omega_p) < exp(-1e7): zero in float64
    with np.errstate(all="ignore"):  # the entries outside pos are computed, then dropped
        x = wp / omega  # omega_p^4 omega^-5 = x^5 / omega_p
        scale = np.array([[5.0 / 16.0 * hs**2 / (TWO_PI / tp)] for hs, tp, *_ in seas])
        pm = scale * np.exp(5.0 * np.log(x) - 1.25 * x**4)
    out[pos] = pm[pos]
    if kind == "pierson-moskowitz":
        return out
    gammas = [gamma] * len(seas) if isinstance(gamma, numbers.Real) else list(gamma)
    sigma = np.where(omega <= wp, 0.07, 0.09)
    r = np.exp(-0.5 * ((omega - wp) / (sigma * wp)) ** 2)
    # A row's gamma as a (1, 1) array: gamma ** r is then the scalar's, element for element (tests/test_spectra.py).
    return (np.array([[1.0 - 0.287 * math.log(g)] for g in gammas]) * out) * np.array([[g] for g in gammas]) ** r


@dataclass(frozen=True, repr=False)
class SpectralSea(Sea):
    """A sea made of components drawn from a spectrum (or given as arrays).

    ``components()`` returns the :class:`MonochromaticWave` of each drawn component, built once;
    :attr:`arrays` keeps the drawn arrays and :attr:`spectrum` the sea state they came from
    (``None`` for a sea built from arrays). Two seas are equal when their components are.
    """

    arrays: SpectralComponents = field(compare=False)
    spectrum: SeaSpectrum | None = None
    waves: tuple[MonochromaticWave, ...] = field(init=False)

    def __post_init__(self) -> None:
        if not isinstance(self.arrays, SpectralComponents):
            raise ValueError(f"SpectralSea.arrays must be SpectralComponents, got {type(self.arrays).__name__}")
        if self.spectrum is not None and not isinstance(self.spectrum, SeaSpectrum):
            raise ValueError(f"SpectralSea.spectrum must be a SeaSpectrum or None, got {type(self.spectrum).__name__}")
        a = self.arrays
        waves = []
        for j in range(len(a)):
            try:
                waves.append(MonochromaticWave((float(a.kx[j]), float(a.ky[j])), float(a.amplitude[j]),
                                               float(a.phase[j])))
            except ValueError as err:
                raise ValueError(f"component {j} of the sea (omega={a.omega[j]:.4g} rad/s, "
                                 f"spectrum {self.spectrum!r}) is not a valid MonochromaticWave: {err}") from err
        object.__setattr__(self, "waves", tuple(waves))

    @classmethod
    def draw(cls, spectrum: SeaSpectrum, m: int = DEFAULT_COMPONENTS, rng=None,
             band: tuple[float, float] = DEFAULT_BAND, rescale: bool = True) -> SpectralSea:
        """A realisation of ``spectrum`` with ``m`` components (:meth:`SeaSpectrum.draw_components`)."""
        if not isinstance(spectrum, SeaSpectrum):
            raise ValueError(f"SpectralSea.draw needs a SeaSpectrum, got {type(spectrum).__name__}")
        return cls(spectrum.draw_components(m, rng, band, rescale), spectrum)

    @classmethod
    def from_arrays(cls, kx, ky, amplitude, phase) -> SpectralSea:
        """A sea from component arrays (``omega`` from the dispersion); no breaking check, so the
        paper's over-steep wave can be built this way too."""
        return cls(SpectralComponents(kx, ky, amplitude, phase))

    def components(self) -> tuple[MonochromaticWave, ...]:
        return self.waves

    @property
    def sea_state(self) -> tuple[float, float]:
        """``(Hs, Tp)`` of the spectrum the sea was drawn from (``(0, 0)`` for one built from arrays)."""
        return (0.0, 0.0) if self.spectrum is None else (self.spectrum.hs, self.spectrum.tp)

    def __repr__(self) -> str:
        return f"SpectralSea(spectrum={self.spectrum!r}, components={len(self.arrays)})"


@dataclass(frozen=True)
class SeaStatePreset:
    """A WMO sea-state code with the Hs and modal-period ranges of a source table.

    Parameters
    ----------
    code : WMO sea state code (WMO code table 3700).
    description : the WMO wording ("slight", "moderate", ...).
    hs_range : (low, high) significant wave height in m (WMO code table 3700).
    tp_range : (low, high) modal (peak) period in s; Bales (1983), 5th to 95th percentile.
    hs_mean : mean Hs of the code in the source table, m.
    tp_most_probable : most probable modal period in the source table, s.
    """

    code: int
    description: str
    hs_range: tuple[float, float]
    tp_range: tuple[float, float]
    hs_mean: float
    tp_most_probable: float

    def __post_init__(self) -> None:
        for name in ("hs_range", "tp_range"):
            low, high = (_positive(f"SeaStatePreset.{name}", v, "") for v in getattr(self, name))
            if not low < high:
                raise ValueError(f"SeaStatePreset.{name} must be (low, high) with low < high, got "
                                 f"{getattr(self, name)!r}")
            object.__setattr__(self, name, (low, high))
        worst = self.hs_range[1] / (GRAVITY * self.tp_range[0] ** 2 / TWO_PI)
        if not worst < BREAKING_STEEPNESS:
            raise ValueError(f"sea state {self.code}: Hs {self.hs_range[1]} m at Tp {self.tp_range[0]} s is "
                             f"steeper than breaking (Hs/lambda_p = {worst:.3g} >= 1/7)")

    def spectrum(self, hs: float | None = None, tp: float | None = None, *, kind: str = "jonswap",
                 gamma: float | str | None = None, mean_direction: float = 0.0,
                 spreading: float | None = DEFAULT_SPREADING) -> SeaSpectrum:
        """The spectrum at ``hs`` and ``tp`` (defaults: the table's mean Hs and most probable Tp).

        ``gamma="dnv"`` takes :func:`dnv_gamma` (JONSWAP only). Raises ValueError for an ``hs`` or
        ``tp`` outside this code's ranges.
        """
        (h0, h1), (t0, t1) = self.hs_range, self.tp_range
        hs = self.hs_mean if hs is None else _finite("hs", hs, f"a finite number in [{h0:g}, {h1:g}] m")
        tp = self.tp_most_probable if tp is None else _finite("tp", tp, f"a finite number in [{t0:g}, {t1:g}] s")
        for name, value, (low, high), unit in (("hs", hs, self.hs_range, "m"), ("tp", tp, self.tp_range, "s")):
            if not low <= value <= high:
                raise ValueError(f"{name} = {value!r} {unit} is outside sea state {self.code}'s range "
                                 f"[{low:g}, {high:g}] {unit}")
        if isinstance(gamma, str):
            if gamma != "dnv":
                raise ValueError(f"gamma must be a number in [1, 7], None or 'dnv', got {gamma!r}")
            gamma = dnv_gamma(hs, tp)
        return SeaSpectrum(hs, tp, gamma, kind, mean_direction, spreading)

    def sample_spectrum(self, rng, *, mean_direction: float | None = None, kind: str = "jonswap",
                        gamma: float | str | None = None,
                        spreading: float | None = DEFAULT_SPREADING) -> SeaSpectrum:
        """A spectrum with Hs ~ U(hs_range), Tp ~ U(tp_range) and, unless given, a mean direction
        ~ U(-pi, pi).

        Three variates are always drawn from ``rng`` (Hs, Tp, direction), so the stream after the
        call does not depend on ``mean_direction``. Hs and Tp are drawn independently: the
        source gives ranges, not their joint distribution.
        """
        u = _generator(rng).random(3)
        hs = self.hs_range[0] + u[0] * (self.hs_range[1] - self.hs_range[0])
        tp = self.tp_range[0] + u[1] * (self.tp_range[1] - self.tp_range[0])
        direction = -math.pi + TWO_PI * u[2] if mean_direction is None else mean_direction
        return self.spectrum(float(hs), float(tp), kind=kind, gamma=gamma, mean_direction=direction,
                             spreading=spreading)


SEA_STATES = MappingProxyType({p.code: p for p in (
    # WMO code table 3700 (Hs); Bales (1983) open-ocean North Atlantic modal periods (Tp)
    SeaStatePreset(2, "smooth (wavelets)", (0.1, 0.5), (3.3, 12.8), 0.3, 7.5),
    SeaStatePreset(3, "slight", (0.5, 1.25), (5.0, 14.8), 0.88, 7.5),
    SeaStatePreset(4, "moderate", (1.25, 2.5), (6.1, 15.2), 1.88, 8.8),
    SeaStatePreset(5, "rough", (2.5, 4.0), (8.3, 15.5), 3.25, 9.7),
    SeaStatePreset(6, "very rough", (4.0, 6.0), (9.8, 16.2), 5.0, 12.4),
)})
"""WMO sea-state presets by code (2-6); see ``docs/seas.md`` for the sources."""


def sea_state(code: int) -> SeaStatePreset:
    """The preset of WMO sea state ``code``; ValueError listing the valid codes for any other."""
    if isinstance(code, bool) or not isinstance(code, (int, np.integer)) or int(code) not in SEA_STATES:
        raise ValueError(f"no sea-state preset for code {code!r}; valid WMO codes: {sorted(SEA_STATES)}")
    return SEA_STATES[int(code)]


__all__ = ["BREAKING_STEEPNESS", "DEFAULT_BAND", "DEFAULT_COMPONENTS", "DEFAULT_GAMMA", "DEFAULT_SPREADING",
           "GAMMA_RANGE", "HS_RANGE", "KINDS", "MAX_SPREADING", "SEA_STATES", "TP_RANGE", "SeaSpectrum",
           "SeaStatePreset", "SpectralComponents", "SpectralSea", "components_from_uniform_rows",
           "cos2s_normalisation", "cos2s_spreading", "dnv_gamma", "jonswap", "pierson_moskowitz", "sea_state",
           "wrap_angle"]
