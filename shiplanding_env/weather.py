"""Weather as one state: the mean wind of an episode, the wind sea it raises, a swell, and the gusts.

Until now the sea and the wind were drawn apart: a WMO sea state here, a Dryden wind of 0-5 m/s there, so a
glassy sea could come with a near gale. At sea they are one state. A :class:`Weather` fixes the mean wind
``U10`` (m/s at 10 m) and the direction it blows *towards*, the fetch or duration that limits the wind sea it
raises, and an optional swell from elsewhere; the wind sea, the wind at any height and the Dryden turbulence
all follow from it, so they cannot disagree.

Sources (``docs/weather.md`` has the formulas, the presets' numbers and what is not done yet):

* Wind-wave growth: US Army Corps of Engineers, *Coastal Engineering Manual* (CEM), EM 1110-2-1100 Part II,
  chapter 2 "Meteorology and wave climate" (Resio, Bratos and Thompson; Change 1, 31 July 2003), eqs II-2-36
  to II-2-38: deep-water fetch-limited growth, its fully developed limits and the duration-limited
  equivalent fetch, with ``C_D = 0.001 (1.1 + 0.035 U10)`` and ``u*^2 = C_D U10^2``.
* Wind profile: DNV-RP-C205 (2010), section 2.3.2, the Frøya profile
  ``U(z) = U10 (1 + C ln(z / 10))``, ``C = 5.73e-2 sqrt(1 + 0.148 U10)``.
* Wind forces: the WMO Beaufort scale (WMO-No. 558), wind speed at 10 m and the "probable height of waves".
* Turbulence: MIL-F-8785C low-altitude Dryden model (:func:`shiplanding_env.wind.dryden_parameters`), which
  takes ``W20``, the wind at 20 ft.

Conventions: those of :mod:`shiplanding_env.spectra` (SI units, directions in rad from +x, a wave direction
is where the waves travel to, ``Hs = 4 sqrt(m0)``) and of :class:`shiplanding_env.wind.DrydenWind` (the wind
direction is where it blows towards). The wind sea travels along the wind.

Run ``python -m shiplanding_env.weather`` to print the tables of the presets in ``docs/weather.md``.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from scipy.optimize import brentq

from shiplanding_env.params import GRAVITY
from shiplanding_env.spectra import (
    BREAKING_STEEPNESS,
    DEFAULT_BAND,
    DEFAULT_COMPONENTS,
    DEFAULT_SPREADING,
    GAMMA_RANGE,
    HS_RANGE,
    MAX_SPREADING,
    TP_RANGE,
    SeaSpectrum,
    SpectralComponents,
    SpectralSea,
    dnv_gamma,
    sea_state,
    wrap_angle,
)
from shiplanding_env.wind import FEET, MAX_WIND, PROFILE_HEIGHT_RANGE, dryden_parameters

TWO_PI = 2.0 * math.pi

# --- the wind-wave relation (CEM EM 1110-2-1100 Part II, chapter 2) ----------------------------------------

DRAG_BASE, DRAG_SLOPE = 1.1e-3, 3.5e-5
"""Sea-surface drag coefficient ``C_D = 0.001 (1.1 + 0.035 U10)`` (CEM Part II-2, with eq II-2-36); the
friction velocity is ``u* = sqrt(C_D) U10``."""
HEIGHT_GROWTH = 4.13e-2
"""``g Hm0 / u*^2 = 4.13e-2 (g X / u*^2)^(1/2)``: fetch-limited height, CEM eq II-2-36."""
PERIOD_GROWTH = 0.651
"""``g Tp / u* = 0.651 (g X / u*^2)^(1/3)``: fetch-limited peak period, CEM eq II-2-36 (the CEM's worked
Example II-2-9 uses 0.751; see ``docs/weather.md``)."""
FULLY_DEVELOPED_HEIGHT = 211.5
"""``g Hm0 / u*^2`` of a fully developed sea, 2.115e2 (CEM eq II-2-37)."""
FULLY_DEVELOPED_PERIOD = 239.8
"""``g Tp / u*`` of a fully developed sea, 2.398e2 (CEM eq II-2-37)."""
DURATION_FETCH = 5.23e-3
"""Equivalent fetch of a wind duration t: ``g X / u*^2 = 5.23e-3 (g t / u*)^(3/2)`` (CEM eq II-2-38)."""

# --- the wind --------------------------------------------------------------------------------------------

PROFILE_BASE, PROFILE_SLOPE = 5.73e-2, 0.148
"""Frøya profile coefficient ``C = 5.73e-2 sqrt(1 + 0.148 U10)`` (DNV-RP-C205 2.3.2; the issue rounded 0.148
to 0.15)."""
REFERENCE_HEIGHT = 10.0
"""Height of ``U10``, m (the WMO standard anemometer height, and the CEM's and DNV's reference)."""
W20_HEIGHT = 20.0 * FEET
"""20 ft = 6.096 m: the height of the wind speed ``W20`` that the MIL-F-8785C Dryden model takes."""
HEIGHT_RANGE = PROFILE_HEIGHT_RANGE
"""Heights :meth:`Weather.wind_at` takes, m (:data:`shiplanding_env.wind.PROFILE_HEIGHT_RANGE`, defined there so that
the wind, which this module imports, can check them too)."""

# --- the seas --------------------------------------------------------------------------------------------

WIND_SEA_SPREADING = DEFAULT_SPREADING
"""cos-2s exponent of the wind sea: 10, Goda's s_max for wind waves (``docs/seas.md``)."""
SWELL_SPREADING = 25.0
"""Default cos-2s exponent of a swell: 25, Goda's s_max for swell of short decay distance (75: long decay)."""
MIN_COMPONENTS_PER_SEA = 4
"""Fewest components a sea of a weather gets: the bound of
:data:`shiplanding_env.samplers.MIN_SEA_STATE_COMPONENTS` (with fewer, one component can be steeper than
breaking; the value is repeated here so that the samplers may import this module)."""

OPEN_OCEAN = None
"""Fetch of the open ocean: unlimited, so the wind sea is fully developed (CEM eq II-2-37)."""
COASTAL = 10_000.0
"""Fetch of coastal waters, m: 10 km, the fetch of the basin of the CEM's Example Problem II-2-2. It is a
representative choice, not a measurement: bays, harbour approaches and inshore waters where small USVs
work are a few km to a few tens of km from the windward shore."""


def _real(name: str, value, expected: str) -> float:
    """``value`` as a float if it is a finite real number (not a bool, not a string)."""
    if not isinstance(value, numbers.Real) or isinstance(value, (bool, np.bool_)) or not math.isfinite(value):
        raise ValueError(f"{name} must be {expected}, got {value!r}")
    return float(value)


def _wind_speed(name: str, value) -> float:
    expected = f"a finite wind speed in [0, {MAX_WIND:g}] m/s"
    u10 = _real(name, value, expected)
    if not 0.0 <= u10 <= MAX_WIND:
        raise ValueError(f"{name} must be {expected} (shiplanding_env.wind.MAX_WIND), got {value!r}")
    return u10


def _limit(name: str, value, unit: str) -> float | None:
    """A fetch or a duration: None (unlimited) or a finite number > 0."""
    if value is None:
        return None
    expected = f"None (unlimited) or a finite number > 0 {unit}"
    out = _real(name, value, expected)
    if out <= 0.0:
        raise ValueError(f"{name} must be {expected}, got {value!r}")
    return out


def friction_velocity(u10: float) -> float:
    """Friction velocity ``u* = sqrt(C_D) U10`` in m/s, ``C_D = 0.001 (1.1 + 0.035 U10)`` (CEM Part II-2)."""
    u10 = _wind_speed("u10", u10)
    return math.sqrt(DRAG_BASE + DRAG_SLOPE * u10) * u10


def cem_relation(u10: float, fetch: float | None, duration: float | None) -> tuple[float, float]:
    """``(Hm0, Tp)`` of the CEM relation, unchecked (arguments already validated, as a :class:`Weather`'s are);
    ``(0, 0)`` in a calm. :func:`wind_sea_height_period` is the checked form.

    The dimensionless fetch is the smaller of the fetch's and the duration's equivalent (the sea is limited
    by whichever runs out first); each of height and period is capped at its fully developed value."""
    ustar = math.sqrt(DRAG_BASE + DRAG_SLOPE * u10) * u10
    if ustar == 0.0:
        return 0.0, 0.0
    x = math.inf if fetch is None else GRAVITY * fetch / ustar**2
    if duration is not None:
        x = min(x, DURATION_FETCH * (GRAVITY * duration / ustar) ** 1.5)
    hs = min(HEIGHT_GROWTH * math.sqrt(x), FULLY_DEVELOPED_HEIGHT) * ustar**2 / GRAVITY
    tp = min(PERIOD_GROWTH * x ** (1.0 / 3.0), FULLY_DEVELOPED_PERIOD) * ustar / GRAVITY
    return hs, tp


def wind_sea_height_period(u10: float, fetch: float | None = None,
                           duration: float | None = None) -> tuple[float, float]:
    """``(Hs, Tp)`` in m and s of the deep-water wind sea a wind ``u10`` (m/s at 10 m) raises.

    CEM EM 1110-2-1100 Part II-2: ``u*^2 = 0.001 (1.1 + 0.035 U10) U10^2``;
    ``g Hm0 / u*^2 = 4.13e-2 (g X / u*^2)^(1/2)`` and ``g Tp / u* = 0.651 (g X / u*^2)^(1/3)`` (II-2-36),
    capped at the fully developed ``211.5`` and ``239.8`` (II-2-37); a duration t counts as the fetch
    ``g X / u*^2 = 5.23e-3 (g t / u*)^(3/2)`` (II-2-38), and with both the shorter one limits.
    ``fetch = duration = None`` is the open ocean: fully developed.

    ValueError for a ``u10`` outside [0, 30] m/s, a fetch or duration that is not None or a finite number
    > 0, for ``u10 = 0`` (no wind, no wind sea), and for a sea that :class:`SeaSpectrum` cannot represent:
    Tp below 1 s (a very short fetch or duration, or a wind under about 1.2 m/s: ripples, not a gravity
    sea), Hs above 20 m (a fully developed sea beyond about 22 m/s), or a peak steeper than breaking.
    """
    u10 = _wind_speed("u10", u10)
    fetch, duration = _limit("fetch", fetch, "m"), _limit("duration", duration, "s")
    where = f"u10={u10:g} m/s, fetch={fetch!r} m, duration={duration!r} s"
    if u10 == 0.0:
        raise ValueError(f"u10 = 0 m/s raises no wind sea (Hs = 0); {where}")
    hs, tp = cem_relation(u10, fetch, duration)
    if tp < TP_RANGE[0]:
        raise ValueError(f"the wind sea of {where} has tp = {tp:.3g} s < {TP_RANGE[0]:g} s (SeaSpectrum's "
                         f"least): too short a fetch or duration, or too light a wind, for a gravity-wave sea")
    if hs > HS_RANGE[1]:
        raise ValueError(f"the wind sea of {where} has hs = {hs:.3g} m > {HS_RANGE[1]:g} m (SeaSpectrum's "
                         f"most, above the highest sea measured); limit the fetch or duration")
    if tp > TP_RANGE[1]:
        raise ValueError(f"the wind sea of {where} has tp = {tp:.3g} s > {TP_RANGE[1]:g} s (SeaSpectrum's most)")
    steepness = hs / (GRAVITY * tp**2 / TWO_PI)
    if not steepness < BREAKING_STEEPNESS:
        raise ValueError(f"the wind sea of {where} (hs={hs:.3g} m, tp={tp:.3g} s) is steeper than breaking: "
                         f"Hs/lambda_p = {steepness:.3g} >= 1/7; use a longer fetch or duration")
    return hs, tp


def _max_wavenumber(value) -> float | None:
    """``max_wavenumber`` of :meth:`Weather.draw_components`: None or a finite wavenumber > 0 rad/m."""
    if value is None:
        return None
    out = _real("max_wavenumber", value, "None or a finite wavenumber > 0 rad/m")
    if out <= 0.0:
        raise ValueError(f"max_wavenumber must be None or a finite wavenumber > 0 rad/m, got {value!r}")
    return out


def _direction(name: str, value) -> float:
    return float(wrap_angle(_real(name, value, "a finite angle in rad")))


def synthesis_band(tp: float, max_wavenumber: float | None) -> tuple[float, float]:
    """:meth:`Weather.band` of a sea of peak period ``tp`` s: the default band (0.5-4 omega_p), its top lowered to
    ``sqrt(g k_max) / omega_p`` when ``max_wavenumber`` (rad/m, already checked) is given. ValueError if that
    would cut the band below the peak."""
    low, high = DEFAULT_BAND
    if max_wavenumber is None:
        return low, high
    top = math.sqrt(GRAVITY * max_wavenumber) / (TWO_PI / tp)
    if not top > 1.0:
        raise ValueError(f"max_wavenumber = {max_wavenumber!r} rad/m cuts the band of the sea of tp = "
                         f"{tp:.3g} s below its peak ({top:.3g} omega_p); no sea of this weather "
                         f"can be drawn with waves no shorter than that")
    return low, min(high, top)


def split_components(weights, m: int) -> tuple[int, ...]:
    """:meth:`Weather.component_counts` of seas of variances ``weights`` (m^2): ``m`` components in proportion
    to them, each at least :data:`MIN_COMPONENTS_PER_SEA`, the rounding by largest remainder, ties to the
    earlier sea (``m`` already checked)."""
    weights = np.asarray(weights, dtype=np.float64)
    counts = np.zeros(len(weights), dtype=int)
    free = np.ones(len(weights), dtype=bool)
    while True:  # seas whose share is below the least get the least; the rest share what is left
        left = m - MIN_COMPONENTS_PER_SEA * int((~free).sum())
        share = np.where(free, left * weights / weights[free].sum(), 0.0)
        low = free & (share < MIN_COMPONENTS_PER_SEA)
        if not low.any():
            break
        counts[low], free[low] = MIN_COMPONENTS_PER_SEA, False
    counts[free] = np.floor(share[free]).astype(int)
    remainder = np.where(free, share - np.floor(share), -1.0)
    for i in np.argsort(-remainder, kind="stable")[: m - int(counts.sum())]:
        counts[i] += 1
    return tuple(int(c) for c in counts)


@dataclass(frozen=True)
class Swell:
    """A swell: waves raised by a distant wind, arriving from their own direction.

    Parameters
    ----------
    hs : significant wave height, m, in (0, 20].
    tp : peak period, s, in [1, 30] (swells run about 8-25 s).
    direction : direction the swell travels to, rad from +x (stored wrapped to [-pi, pi)).
    spreading : cos-2s exponent in (0, 1000] (default 25, Goda's short-decay swell), or None: long-crested.
    gamma : JONSWAP peak enhancement in [1, 7]; None is 3.3, the mean JONSWAP spectrum, narrower than the
        Pierson-Moskowitz one as a swell is (no source gives a better general value; set it from data).
    """

    hs: float
    tp: float
    direction: float = 0.0
    spreading: float | None = SWELL_SPREADING
    gamma: float | None = None

    def __post_init__(self) -> None:
        hs = _real("Swell.hs", self.hs, f"a finite number in (0, {HS_RANGE[1]:g}] m")
        if not 0.0 < hs <= HS_RANGE[1]:
            raise ValueError(f"Swell.hs must be a finite number in (0, {HS_RANGE[1]:g}] m, got {self.hs!r}")
        tp = _real("Swell.tp", self.tp, f"a finite number in [{TP_RANGE[0]:g}, {TP_RANGE[1]:g}] s")
        if not TP_RANGE[0] <= tp <= TP_RANGE[1]:
            raise ValueError(f"Swell.tp must be a finite number in [{TP_RANGE[0]:g}, {TP_RANGE[1]:g}] s, "
                             f"got {self.tp!r}")
        direction = _direction("Swell.direction", self.direction)
        spreading = self.spreading
        if spreading is not None:
            spreading = _real("Swell.spreading", spreading, f"None or a finite number in (0, {MAX_SPREADING:g}]")
            if not 0.0 < spreading <= MAX_SPREADING:
                raise ValueError(f"Swell.spreading must be None (long-crested) or a finite number in "
                                 f"(0, {MAX_SPREADING:g}], got {self.spreading!r}")
        gamma = self.gamma
        if gamma is not None:
            gamma = _real("Swell.gamma", gamma, f"None or a finite number in [{GAMMA_RANGE[0]:g}, {GAMMA_RANGE[1]:g}]")
            if not GAMMA_RANGE[0] <= gamma <= GAMMA_RANGE[1]:
                raise ValueError(f"Swell.gamma must be None or a finite number in [{GAMMA_RANGE[0]:g}, "
                                 f"{GAMMA_RANGE[1]:g}], got {self.gamma!r}")
        for name, value in (("hs", hs), ("tp", tp), ("direction", direction), ("spreading", spreading),
                            ("gamma", gamma)):
            object.__setattr__(self, name, value)
        steepness = hs / (GRAVITY * tp**2 / TWO_PI)
        if not steepness < BREAKING_STEEPNESS:
            raise ValueError(f"Swell(hs={hs!r} m, tp={tp!r} s) is steeper than breaking: Hs/lambda_p = "
                             f"{steepness:.3g} >= 1/7")

    @property
    def spectrum(self) -> SeaSpectrum:
        """The swell's JONSWAP :class:`SeaSpectrum`."""
        return SeaSpectrum(self.hs, self.tp, self.gamma, "jonswap", self.direction, self.spreading)

    def to_dict(self) -> dict:
        """Plain-JSON fields (``Swell(**d)`` rebuilds it)."""
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class Weather:
    """One episode's weather: the mean wind, the wind sea it raises, a swell, and the turbulence.

    Parameters
    ----------
    u10 : mean wind speed at 10 m, m/s, in [0, 30] (:data:`shiplanding_env.wind.MAX_WIND`).
    direction : direction the wind blows towards, rad from +x (as :class:`~shiplanding_env.wind.DrydenWind`);
        stored wrapped to [-pi, pi). The wind sea travels this way.
    fetch : distance over water the wind has blown, m, or None (:data:`OPEN_OCEAN`: fully developed).
    duration : how long the wind has blown, s, or None (long enough). With a fetch too, the shorter limits.
    swell : a :class:`Swell`, or None.

    The wind sea is checked when the weather is made (:func:`wind_sea_height_period`), so a weather whose
    sea cannot be drawn fails where its arguments enter. ``u10 = 0`` has no wind sea: :attr:`wind_sea`
    raises ValueError, :meth:`spectra` holds only the swell, and with no swell either the weather is
    :attr:`calm`: :meth:`spectra` is empty and :meth:`draw_components` raises ValueError (there is no sea
    to draw; a flat sea is not a :class:`SpectralComponents`).
    """

    u10: float
    direction: float = 0.0
    fetch: float | None = OPEN_OCEAN
    duration: float | None = None
    swell: Swell | None = None

    def __post_init__(self) -> None:
        u10 = _wind_speed("Weather.u10", self.u10)
        direction = _direction("Weather.direction", self.direction)
        fetch = _limit("Weather.fetch", self.fetch, "m")
        duration = _limit("Weather.duration", self.duration, "s")
        if self.swell is not None and not isinstance(self.swell, Swell):
            raise ValueError(f"Weather.swell must be a Swell or None, got {self.swell!r}")
        for name, value in (("u10", u10), ("direction", direction), ("fetch", fetch), ("duration", duration)):
            object.__setattr__(self, name, value)
        if u10 > 0.0:
            wind_sea_height_period(u10, fetch, duration)

    @property
    def calm(self) -> bool:
        """No wind and no swell: no sea at all."""
        return self.u10 == 0.0 and self.swell is None

    def wind_at(self, height: float) -> float:
        """Mean wind speed at ``height`` m above the sea, m/s: the Frøya profile of DNV-RP-C205 2.3.2,
        ``U(z) = U10 (1 + C ln(z / 10))``, ``C = 5.73e-2 sqrt(1 + 0.148 U10)``; ``height`` in [0.01, 300] m.

        The profile is DNV's for the 1-hour mean wind over the sea; it is used here for the episode's mean
        wind whatever its averaging time (the few percent between 10-minute and 1-hour means are ignored).
        """
        low, high = HEIGHT_RANGE
        z = _real("height", height, f"a finite height in [{low:g}, {high:g}] m")
        if not low <= z <= high:
            raise ValueError(f"height must be a finite height in [{low:g}, {high:g}] m, got {height!r}")
        c = PROFILE_BASE * math.sqrt(1.0 + PROFILE_SLOPE * self.u10)
        return self.u10 * (1.0 + c * math.log(z / REFERENCE_HEIGHT))

    @property
    def w20(self) -> float:
        """Mean wind at 20 ft (6.096 m), m/s: the ``W20`` of the MIL-F-8785C Dryden model."""
        return self.wind_at(W20_HEIGHT)

    def dryden(self, altitude: float) -> tuple[np.ndarray, np.ndarray]:
        """``(sigma_uvw, L_uvw)`` in m/s and m of the Dryden turbulence at ``altitude`` m, from :attr:`w20`
        (:func:`shiplanding_env.wind.dryden_parameters`, MIL-F-8785C low altitude)."""
        altitude = _real("altitude", altitude, "a finite altitude > 0 m")
        if altitude <= 0.0:
            raise ValueError(f"altitude must be a finite altitude > 0 m, got {altitude!r}")
        return dryden_parameters(self.w20, altitude)

    @property
    def wind_sea(self) -> SeaSpectrum:
        """The wind sea: JONSWAP at the CEM relation's Hs and Tp, gamma from :func:`dnv_gamma` (DNV-RP-C205
        3.5.5.5: 1, i.e. Pierson-Moskowitz, when fully developed; up to 5 for young fetch-limited seas),
        travelling along the wind (``mean_direction = direction``), cos-2s spreading s = 10.
        ValueError for ``u10 = 0``."""
        if self.u10 == 0.0:
            raise ValueError("Weather.u10 = 0: no wind, no wind sea (the weather's seas are Weather.spectra())")
        hs, tp = wind_sea_height_period(self.u10, self.fetch, self.duration)
        return SeaSpectrum(hs, tp, dnv_gamma(hs, tp), "jonswap", self.direction, WIND_SEA_SPREADING)

    def spectra(self) -> tuple[SeaSpectrum, ...]:
        """The seas of this weather: the wind sea (when ``u10 > 0``), then the swell (when there is one);
        empty when :attr:`calm`."""
        seas = () if self.u10 == 0.0 else (self.wind_sea,)
        return seas + (() if self.swell is None else (self.swell.spectrum,))

    @property
    def hs(self) -> float:
        """``4 sqrt(m0)`` of all the seas together (the variances add), m; 0 when calm."""
        return 4.0 * math.sqrt(sum(s.m0 for s in self.spectra()))

    def component_counts(self, m: int = DEFAULT_COMPONENTS) -> tuple[int, ...]:
        """How :meth:`draw_components` splits ``m`` components between :meth:`spectra`: in proportion to
        each sea's variance (where the energy is, the resolution goes), each at least
        :data:`MIN_COMPONENTS_PER_SEA`; the rounding by largest remainder, ties to the earlier sea."""
        seas = self.spectra()
        if not seas:
            raise ValueError("calm weather (u10 = 0 and no swell) has no sea to split components between")
        least = MIN_COMPONENTS_PER_SEA * len(seas)
        if isinstance(m, bool) or not isinstance(m, (int, np.integer)) or m < least:
            raise ValueError(f"number of components m must be an int >= {least} ({MIN_COMPONENTS_PER_SEA} per "
                             f"sea, {len(seas)} seas), got {m!r}")
        return split_components([s.m0 for s in seas], int(m))

    @property
    def tp(self) -> float:
        """Peak period of all the seas together, s; 0 when calm.

        The summed density ``S(omega)`` of :meth:`spectra` is taken at each sea's peak frequency and the
        period of the highest is returned (the earlier sea on a tie): the wind sea's Tp without a swell, and
        the Tp of whichever sea dominates the combined spectrum with one."""
        seas = self.spectra()
        if not seas:
            return 0.0
        peaks = [sum(float(s.density(p.peak_frequency)) for s in seas) for p in seas]
        return seas[int(np.argmax(peaks))].tp

    def band(self, sea: SeaSpectrum, max_wavenumber: float | None = None) -> tuple[float, float]:
        """The synthesis band of one of :meth:`spectra`, in multiples of its ``omega_p``: the default
        (:data:`shiplanding_env.spectra.DEFAULT_BAND`, 0.5-4), its top lowered, when ``max_wavenumber``
        (rad/m) is given, to the frequency ``sqrt(g k_max)`` of the shortest wave wanted. ValueError if that
        would cut the band below the sea's peak."""
        return synthesis_band(sea.tp, _max_wavenumber(max_wavenumber))

    def component_bounds(self, m: int = DEFAULT_COMPONENTS,
                         max_wavenumber: float | None = None) -> tuple[tuple[float, float], ...]:
        """For each of :meth:`spectra`: upper bounds on the amplitude (m) and the steepness ``H / lambda`` of
        any one of its components, over every draw of :meth:`draw_components` ``(m, ..., max_wavenumber)``.

        A sea's ``n`` components (:meth:`component_counts`) take one frequency in each of ``n`` equal bins of
        its band and are rescaled to ``sum a^2 / 2 = m0``, so component ``j`` carries at most
        ``S_max,j / (S_max,j + sum_(i != j) S_min,i)`` of ``m0``, with ``S_max`` and ``S_min`` a bin's highest
        and lowest density (at its edges, or at the peak: the spectra are unimodal), and its wavenumber is at
        most its bin's top's. What a sampler checks its arguments with: a component higher than 3 m or steeper
        than breaking is refused when the sea is drawn."""
        bounds = []
        for sea, n in zip(self.spectra(), self.component_counts(m)):
            low, high = self.band(sea, max_wavenumber)
            edges = sea.peak_frequency * (low + (high - low) * np.arange(n + 1) / n)
            at_edges = np.asarray(sea.density(edges), dtype=np.float64)
            s_min = np.minimum(at_edges[:-1], at_edges[1:])
            s_max = np.maximum(at_edges[:-1], at_edges[1:])
            peak = (edges[:-1] <= sea.peak_frequency) & (sea.peak_frequency <= edges[1:])
            s_max[peak] = float(sea.density(sea.peak_frequency))
            share = s_max / (s_max + (s_min.sum() - s_min))
            amplitude = np.sqrt(2.0 * sea.m0 * share)
            steepness = amplitude * (edges[1:] ** 2 / GRAVITY) / math.pi
            bounds.append((float(amplitude.max()), float(steepness.max())))
        return tuple(bounds)

    def components_from_uniforms(self, u, m: int = DEFAULT_COMPONENTS,
                                 max_wavenumber: float | None = None) -> SpectralComponents:
        """The ``m`` components :meth:`draw_components` makes from its ``3 m`` U(0, 1) draws ``u``, in the
        order it takes them from its generator: for each of :meth:`spectra` in turn, its share's frequency,
        direction and phase variates (:meth:`SeaSpectrum.draw_components`; the phase is ``2 pi u``).

        What a :class:`~shiplanding_env.samplers.UniformScenarioSampler` calls with its draws, so that its
        sea is the one ``draw_components`` would draw from a generator whose stream is ``u``.
        ``max_wavenumber`` as in :meth:`draw_components`."""
        if self.calm:
            raise ValueError("calm weather (u10 = 0 and no swell) has no sea to draw")
        counts = self.component_counts(m)
        max_wavenumber = _max_wavenumber(max_wavenumber)
        try:
            u = np.asarray(u, dtype=np.float64).reshape(3 * int(m))
        except (TypeError, ValueError):
            raise ValueError(f"u must be 3 m = {3 * int(m)} U(0, 1) numbers, got {u!r}") from None
        parts, first = [], 0
        for sea, n in zip(self.spectra(), counts):
            draws = u[first:first + 3 * n]
            first += 3 * n
            parts.append(sea.components_from_uniforms(draws[:n], draws[n:2 * n], TWO_PI * draws[2 * n:],
                                                      self.band(sea, max_wavenumber)))
        return SpectralComponents(*(np.concatenate(arrays) for arrays in zip(*parts)))

    def draw_components(self, m: int = DEFAULT_COMPONENTS, rng=None,
                        max_wavenumber: float | None = None) -> SpectralComponents:
        """``m`` components of all the seas as one :class:`SpectralComponents`: each sea drawn by
        :meth:`SeaSpectrum.draw_components` with its :meth:`component_counts` share (rescaled to its own
        ``m0``, so the total variance is the sum), in the order of :meth:`spectra` (wind sea first), from
        the one ``rng`` (a Generator or a seed) in that order (``3 m`` variates: :meth:`components_from_uniforms`).
        ValueError when :attr:`calm`.

        ``max_wavenumber`` (rad/m, default None: the default band) lowers the top of each sea's band to the
        waves of that wavenumber (:meth:`band`), the amplitudes still rescaled to the sea's ``m0``: the
        env's waves are at most 10 rad/m (:class:`~shiplanding_env.sea.MonochromaticWave`), which the
        default band's ``4 omega_p`` passes for Tp under 2.5 s (young coastal seas)."""
        if self.calm:
            raise ValueError("calm weather (u10 = 0 and no swell) has no sea to draw")
        self.component_counts(m)
        _max_wavenumber(max_wavenumber)
        if rng is None:
            raise ValueError("draw_components needs rng: a numpy.random.Generator or a seed (int >= 0)")
        if not isinstance(rng, np.random.Generator):
            if isinstance(rng, bool) or not isinstance(rng, (int, np.integer)) or rng < 0:
                raise ValueError(f"rng must be a numpy.random.Generator or a seed (int >= 0), got {rng!r}")
            rng = np.random.default_rng(int(rng))
        return self.components_from_uniforms(rng.random(3 * int(m)), m, max_wavenumber)

    def to_dict(self) -> dict:
        """Plain-JSON fields (:meth:`from_dict` rebuilds the weather)."""
        return {"u10": self.u10, "direction": self.direction, "fetch": self.fetch, "duration": self.duration,
                "swell": None if self.swell is None else self.swell.to_dict()}

    @classmethod
    def from_dict(cls, data: dict) -> Weather:
        """Inverse of :meth:`to_dict`; ValueError naming what is missing or wrong."""
        try:
            fields = dict(data)
            swell = fields.pop("swell", None)
            return cls(**fields, swell=None if swell is None else Swell(**swell))
        except (KeyError, TypeError) as err:
            raise ValueError(f"not a Weather.to_dict() mapping ({type(err).__name__}: {err}): {data!r}") from None

    def describe(self) -> dict:
        """Flat figures of the weather for tables (SI units, angles in degrees; a limit that is None is
        written as inf). Not part of :meth:`Scenario.describe() <shiplanding_env.scenario.Scenario.describe>`,
        whose keys are the evaluation's CSV columns."""
        swell = self.swell
        return {"u10": self.u10, "wind_direction_deg": math.degrees(self.direction) % 360.0,
                "fetch": math.inf if self.fetch is None else self.fetch,
                "duration": math.inf if self.duration is None else self.duration,
                "weather_hs": self.hs, "weather_tp": self.tp,
                "swell_hs": 0.0 if swell is None else swell.hs, "swell_tp": 0.0 if swell is None else swell.tp,
                "swell_direction_deg": 0.0 if swell is None else math.degrees(swell.direction) % 360.0}


@dataclass(frozen=True, repr=False)
class WeatherSea(SpectralSea):
    """The sea of a :class:`Weather`: its drawn components (the wind sea's, then the swell's), the spectrum
    of the first of its seas (``spectrum``: the wind sea's, or the swell's when ``u10 = 0``), and the weather.

    It differs from a :class:`SpectralSea` in :attr:`sea_state` only: the weather's ``(hs, tp)`` of all
    its seas together, which is what the world's Hs and Tp slots, the deck observation and
    ``Scenario.describe()`` carry (with a swell, more than the one spectrum's).
    """

    weather: Weather | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.weather, Weather):
            raise ValueError(f"WeatherSea.weather must be a Weather, got {type(self.weather).__name__}")
        super().__post_init__()

    @property
    def sea_state(self) -> tuple[float, float]:
        return (self.weather.hs, self.weather.tp)

    def __repr__(self) -> str:
        return f"WeatherSea(weather={self.weather!r}, components={len(self.arrays)})"


def _u10_range(name: str, value) -> tuple[float, float]:
    try:
        low, high = value
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be (low, high) in [0, {MAX_WIND:g}] m/s, got {value!r}") from None
    low, high = _wind_speed(f"{name}[0]", low), _wind_speed(f"{name}[1]", high)
    if not low <= high:
        raise ValueError(f"{name} must be (low, high) with low <= high, got {value!r}")
    return low, high


@dataclass(frozen=True)
class WeatherPreset:
    """A range of mean winds over a given fetch: what a tier draws its weather from.

    Parameters
    ----------
    name : what the preset is ("Beaufort 5 (fresh breeze)", ...).
    u10_range : (low, high) mean wind at 10 m, m/s, inside [0, 30].
    fetch, duration : as :class:`Weather` (None: unlimited).
    probable_wave_height, probable_max_wave_height : the WMO Beaufort table's "probable height of waves"
        and its maximum, m, for reference only (the drawn sea follows the CEM relation; None if not given).

    Both ends of the range are made into a :class:`Weather` when the preset is, so a range whose wind sea
    cannot be drawn fails here (the relation is monotonic in ``U10``, so the ends bound every draw).
    """

    name: str
    u10_range: tuple[float, float]
    fetch: float | None = OPEN_OCEAN
    duration: float | None = None
    probable_wave_height: float | None = None
    probable_max_wave_height: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "u10_range", _u10_range("WeatherPreset.u10_range", self.u10_range))
        object.__setattr__(self, "fetch", _limit("WeatherPreset.fetch", self.fetch, "m"))
        object.__setattr__(self, "duration", _limit("WeatherPreset.duration", self.duration, "s"))
        for u10 in self.u10_range:
            try:
                Weather(u10, 0.0, self.fetch, self.duration)
            except ValueError as err:
                raise ValueError(f"preset {self.name!r}: the wind sea at u10 = {u10:g} m/s cannot be drawn: "
                                 f"{err}") from err

    def with_limits(self, fetch: float | None = OPEN_OCEAN, duration: float | None = None) -> WeatherPreset:
        """The same winds over another fetch or duration."""
        return dataclasses.replace(self, fetch=fetch, duration=duration)

    def wind_sea_ranges(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """``((hs_low, hs_high), (tp_low, tp_high))`` of the wind seas of this preset's ends, m and s (0 for a
        zero wind)."""
        ends = [cem_relation(u, self.fetch, self.duration) for u in self.u10_range]
        return (ends[0][0], ends[1][0]), (ends[0][1], ends[1][1])

    def sample(self, rng, *, direction: float | None = None, swell: Swell | None = None) -> Weather:
        """A :class:`Weather` with ``U10 ~ U(u10_range)`` and, unless given, a direction ~ U(-pi, pi).

        Two variates are always drawn from ``rng`` (a Generator or a seed), U10 then the direction, so the
        stream after the call does not depend on ``direction`` (:meth:`from_uniforms` of the two)."""
        if not isinstance(rng, np.random.Generator):
            if isinstance(rng, bool) or not isinstance(rng, (int, np.integer)) or rng < 0:
                raise ValueError(f"rng must be a numpy.random.Generator or a seed (int >= 0), got {rng!r}")
            rng = np.random.default_rng(int(rng))
        u = rng.random(2)
        return self.from_uniforms(float(u[0]), float(u[1]), direction=direction, swell=swell)

    def from_uniforms(self, u_speed: float, u_direction: float, *, direction: float | None = None,
                      swell: Swell | None = None) -> Weather:
        """The :class:`Weather` :meth:`sample` makes from its two U(0, 1) draws: ``U10 = low + u_speed (high -
        low)`` and, unless ``direction`` is given, the direction ``-pi + 2 pi u_direction``."""
        low, high = self.u10_range
        heading = -math.pi + TWO_PI * float(u_direction) if direction is None else direction
        return Weather(float(low + u_speed * (high - low)), heading, self.fetch, self.duration, swell)


_BEAUFORT_TABLE = (
    # force, WMO description, U10 range at 10 m (m/s), probable wave height (m), probable maximum (m):
    # the WMO Beaufort scale (WMO-No. 558, Manual on Marine Meteorological Services)
    (3, "gentle breeze", (3.4, 5.4), 0.6, 1.0),
    (4, "moderate breeze", (5.5, 7.9), 1.0, 1.5),
    (5, "fresh breeze", (8.0, 10.7), 2.0, 2.5),
    (6, "strong breeze", (10.8, 13.8), 3.0, 4.0),
    (7, "near gale", (13.9, 17.1), 4.0, 5.5),
)
BEAUFORT = MappingProxyType({force: WeatherPreset(f"Beaufort {force} ({description})", u10, OPEN_OCEAN, None,
                                                  probable, probable_max)
                             for force, description, u10, probable, probable_max in _BEAUFORT_TABLE})
"""Beaufort forces 3-7 over the open ocean, by force: the WMO Beaufort scale's U10 range and probable wave
heights. ``beaufort(force, fetch=COASTAL)`` gives the same winds over another fetch."""


def beaufort(force: int, fetch: float | None = OPEN_OCEAN, duration: float | None = None) -> WeatherPreset:
    """The preset of Beaufort ``force`` (3-7) over ``fetch`` m (default :data:`OPEN_OCEAN`) or ``duration`` s;
    ValueError listing the valid forces for any other."""
    if isinstance(force, bool) or not isinstance(force, (int, np.integer)) or int(force) not in BEAUFORT:
        raise ValueError(f"no Beaufort preset for force {force!r}; valid forces: {sorted(BEAUFORT)}")
    preset = BEAUFORT[int(force)]
    return preset if fetch is None and duration is None else preset.with_limits(fetch, duration)


def by_sea_state(code: int, fetch: float | None = OPEN_OCEAN, duration: float | None = None) -> WeatherPreset:
    """The winds whose wind sea over ``fetch`` (or ``duration``) has an Hs in WMO sea state ``code``'s range.

    The CEM relation's Hs grows monotonically with U10 at any fetch and duration (as ``u*^2`` fully
    developed, as ``u*`` fetch-limited, as ``u*^(5/4)`` duration-limited), so each end of
    :func:`shiplanding_env.spectra.sea_state` ``(code).hs_range`` is inverted alone, by root finding on U10
    in [0, 30] m/s. The periods are the relation's, not the preset's open-ocean (Bales 1983) periods: a
    fetch-limited sea of the same Hs is shorter and steeper. ValueError for an unknown code, and when even
    30 m/s over this fetch stays below the code's highest Hs (codes 4-6 over the 10 km coastal fetch: 1.83 m
    at most).
    """
    preset = sea_state(code)
    fetch, duration = _limit("fetch", fetch, "m"), _limit("duration", duration, "s")
    top = cem_relation(MAX_WIND, fetch, duration)[0]
    low, high = preset.hs_range
    if top < high:
        raise ValueError(f"sea state {preset.code} (Hs {low:g}-{high:g} m) needs a wind sea of Hs {high:g} m, but "
                         f"{MAX_WIND:g} m/s over fetch={fetch!r} m, duration={duration!r} s raises only "
                         f"{top:.3g} m")
    u10 = tuple(float(brentq(lambda u, target=h: cem_relation(u, fetch, duration)[0] - target, 0.0, MAX_WIND,
                             xtol=1e-10)) for h in (low, high))
    return WeatherPreset(f"WMO sea state {preset.code} ({preset.description})", u10, fetch, duration)


def beaufort_table() -> str:
    """The Markdown table of the Beaufort presets in ``docs/weather.md``: each force's U10 range, the WMO
    probable wave height, and the Hs and Tp ranges of the wind sea in the open ocean and over the coastal
    fetch (the ends of the U10 range; Tp fully developed is the longest a wind sea of that wind reaches)."""
    lines = ["| force | U10 (m/s) | WMO probable (max) wave height (m) | open ocean Hs (m) | open ocean Tp (s) | "
             "coastal 10 km Hs (m) | coastal 10 km Tp (s) |",
             "|---|---|---|---|---|---|---|"]
    for force, preset in BEAUFORT.items():
        (oh, ot), (ch, ct) = preset.wind_sea_ranges(), beaufort(force, COASTAL).wind_sea_ranges()
        lo, hi = preset.u10_range
        lines.append(f"| {preset.name} | {lo:.1f} - {hi:.1f} | {preset.probable_wave_height:.1f} "
                     f"({preset.probable_max_wave_height:.1f}) | {oh[0]:.2f} - {oh[1]:.2f} | {ot[0]:.1f} - {ot[1]:.1f} "
                     f"| {ch[0]:.2f} - {ch[1]:.2f} | {ct[0]:.1f} - {ct[1]:.1f} |")
    return "\n".join(lines)


def sea_state_table() -> str:
    """The Markdown table of :func:`by_sea_state` in ``docs/weather.md``: for WMO sea states 2-6, the U10
    range whose wind sea has the code's Hs in the open ocean and over the coastal fetch, with its Tp range."""
    lines = ["| WMO sea state | Hs (m) | open ocean U10 (m/s) | open ocean Tp (s) | coastal 10 km U10 (m/s) | "
             "coastal 10 km Tp (s) |", "|---|---|---|---|---|---|"]
    for code in range(2, 7):
        cells = []
        for fetch in (OPEN_OCEAN, COASTAL):
            try:
                preset = by_sea_state(code, fetch)
            except ValueError:
                cells.append("not reached at 30 m/s | -")
                continue
            (lo, hi), (_, (t_lo, t_hi)) = preset.u10_range, preset.wind_sea_ranges()
            cells.append(f"{lo:.1f} - {hi:.1f} | {t_lo:.1f} - {t_hi:.1f}")
        low, high = sea_state(code).hs_range
        lines.append(f"| {code} ({sea_state(code).description}) | {low:g} - {high:g} | {cells[0]} | {cells[1]} |")
    return "\n".join(lines)


__all__ = ["BEAUFORT", "COASTAL", "FULLY_DEVELOPED_HEIGHT", "FULLY_DEVELOPED_PERIOD", "HEIGHT_GROWTH",
           "MIN_COMPONENTS_PER_SEA", "OPEN_OCEAN", "PERIOD_GROWTH", "DURATION_FETCH", "SWELL_SPREADING",
           "W20_HEIGHT", "WIND_SEA_SPREADING", "Swell", "Weather", "WeatherPreset", "WeatherSea", "beaufort",
           "beaufort_table", "by_sea_state", "friction_velocity", "sea_state_table", "wind_sea_height_period"]


if __name__ == "__main__":
    print(beaufort_table(), sea_state_table(), sep="\n\n")
