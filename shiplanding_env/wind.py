"""Wind: a mean wind plus Dryden turbulence (MIL-F-8785C, low altitude), and the airframe's drag in it.

Turbulence (MIL-F-8785C section 3.7, the form MIL-HDBK-1797 repeats): three velocity components
in the wind axes (``u`` along the mean wind, ``v`` across it, ``w`` vertical) with the Dryden
spectra in spatial frequency ``Omega`` (rad/m), each one-sided so that it integrates to sigma^2:

* ``Phi_u(Omega) = sigma_u^2 (2 L_u / pi) / (1 + (L_u Omega)^2)``
* ``Phi_v(Omega) = sigma_v^2 (L_v / pi) (1 + 3 (L_v Omega)^2) / (1 + (L_v Omega)^2)^2`` (and ``w`` alike).

Low altitude (h in ft, 10 <= h <= 1000): ``L_w = h``, ``L_u = L_v = h / (0.177 + 0.000823 h)^1.2``,
``sigma_w = 0.1 W20`` and ``sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4``, ``W20`` the wind
speed at 20 ft. Taylor's frozen-turbulence hypothesis turns space into time at the airspeed ``V``:
``omega = V Omega``. A quadrotor landing hovers, so its airspeed is about the mean wind speed; we take
``V = max(W20, 1 m/s)`` (the floor keeps the time scales finite in a calm). Below 10 ft the scale
lengths of 10 ft are used (the spec stops there).

The gusts are made by passing unit white noise through the Dryden forming filters, discretised
with the bilinear transform at ``GUST_STEP`` (:func:`forming_filter`, in closed form). They run inside
the compiled step (``shiplanding_env.simulator``): the noise is the sensors' counter-based normal of the
episode's gust key and the sample's index, so the single env and every row of the native vector env draw
the same gusts with no Python per step. Each episode's filters start in their stationary state, drawn
from its closed-form covariance (:func:`gust_filter`), so the first gust is as strong as any other.

Drag: ``F = -1/2 rho CdA |v_a| v_a`` per world axis, ``v_a`` the airframe's velocity relative to
the air (ground velocity minus wind). With the default areas a 5 m/s wind pushes a hovering
quadrotor with 0.61 N sideways (1/2 x 1.225 x 0.04 x 25), inside the 0.5-1 N of such 1 kg
airframes. This drag comes on top of the nominal model's linear drag (``QuadrotorParams.linear_drag``,
relative to the ground): the controller knows the latter, not the wind.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from shiplanding_env import simulator as sim
from shiplanding_env.disturbances import Disturbance
from shiplanding_env.gusts import AIR_DENSITY, GUST_STEP, gust_filter
from shiplanding_env.world import HEADER_SIZE, WIND_GUSTS, WIND_MEAN, WIND_SLOTS

FEET = 0.3048
MIN_AIRSPEED = 1.0
"""Floor on the airspeed of the frozen-turbulence hypothesis, m/s."""
MAX_WIND = 30.0
"""Largest mean wind accepted, m/s (a storm; far beyond where a small quadrotor can fly)."""
PROFILE_HEIGHT_RANGE = (0.01, 300.0)
"""Heights the weather's wind profile (:meth:`shiplanding_env.weather.Weather.wind_at`) takes, m. Above:
:class:`DrydenWind`'s altitude limit. Below 1 cm the log profile at 30 m/s (``C = 0.134``) turns negative near
6 mm; it is an extrapolation anywhere below about a metre, where the waves themselves shape the air flow."""


def dryden_parameters(w20: float, altitude: float) -> tuple[np.ndarray, np.ndarray]:
    """``(sigma_uvw, L_uvw)`` in m/s and m of the low-altitude Dryden model for the wind speed ``w20``
    (m/s) at 20 ft and the altitude (m); the altitude is clamped to [10, 1000] ft."""
    h = min(max(altitude / FEET, 10.0), 1000.0)
    base = 0.177 + 0.000823 * h
    scale_uv = h / base**1.2 * FEET
    sigma_w = 0.1 * w20
    sigma_uv = sigma_w / base**0.4
    return np.array([sigma_uv, sigma_uv, sigma_w]), np.array([scale_uv, scale_uv, h * FEET])


def dryden_psd(omega, sigma: float, scale: float, airspeed: float, longitudinal: bool) -> np.ndarray:
    """One-sided Dryden PSD in temporal frequency ``omega`` (rad/s), (m/s)^2 / (rad/s): the spatial spectrum
    over ``airspeed`` at ``Omega = omega / airspeed``."""
    big = np.asarray(omega, dtype=np.float64) * scale / airspeed
    if longitudinal:
        return sigma**2 * 2.0 * scale / (math.pi * airspeed) / (1.0 + big**2)
    return sigma**2 * scale / (math.pi * airspeed) * (1.0 + 3.0 * big**2) / (1.0 + big**2) ** 2


def forming_filter(sigma: float, scale: float, airspeed: float, longitudinal: bool, step: float = GUST_STEP):
    """Discrete ``(b, a)`` of the Dryden forming filter for unit-variance white noise sampled every ``step``.

    The continuous filter has ``|H(j omega)|^2 = pi Phi(omega) / step`` (the noise's one-sided PSD is
    ``step / pi``): ``H_u = sigma sqrt(2 T / step) / (1 + T s)`` and ``H_v = H_w = sigma sqrt(T / step)
    (1 + sqrt(3) T s) / (1 + T s)^2`` with ``T = L / V``. Its bilinear transform is written in closed form and its
    gain set so that the discrete output's variance is exactly ``sigma^2``: :func:`gust_filter`, which the compiled
    step runs.
    """
    b0, b1, b2, a1, a2, _, _, _ = gust_filter(float(sigma), float(scale), float(airspeed), bool(longitudinal),
                                              float(step))
    if longitudinal:
        return np.array([b0, b1]), np.array([1.0, a1])
    return np.array([b0, b1, b2]), np.array([1.0, a1, a2])


def wind_slots(kind: int, speed: float, heading: float, sigma, scale, airspeed: float, key: int, cda) -> np.ndarray:
    """The world's :data:`~shiplanding_env.world.WIND_SLOTS` of a wind: its ``kind`` (``WIND_MEAN`` or
    ``WIND_GUSTS``), mean ``speed`` (m/s) towards ``heading`` (rad from +x), the Dryden ``sigma`` and ``scale``
    (u, v, w), the frozen-turbulence ``airspeed``, the gusts' noise ``key`` (below 2^52) and the drag areas ``cda``."""
    return np.array([kind, speed, math.cos(heading), math.sin(heading), *sigma, *scale, airspeed, key, *cda],
                    dtype=np.float64)


def gust_samples(sigma, scale, airspeed: float, key: int, count: int) -> np.ndarray:
    """The first ``count`` gust samples (u, v, w in the wind axes, one every :data:`GUST_STEP`) that the compiled
    step draws for the Dryden ``sigma`` and ``scale`` (3 each), the frozen-turbulence ``airspeed`` and the noise
    ``key``: what an episode with these slots meets at ``t = k GUST_STEP``, ``(count, 3)``."""
    world = np.zeros(HEADER_SIZE)
    world[WIND_SLOTS] = wind_slots(WIND_GUSTS, 0.0, 0.0, sigma, scale, airspeed, key, (0.0, 0.0, 0.0))
    out = np.empty((int(count), 3))
    sim.gust_record(world, out)
    return out


def drag_force(relative_air_velocity, cda, density: float = AIR_DENSITY) -> np.ndarray:
    """Quadratic drag ``-1/2 rho CdA |v_a| v_a`` per axis (N) for the airframe's velocity relative to the air."""
    v = np.asarray(relative_air_velocity, dtype=np.float64)
    return -0.5 * density * np.asarray(cda) * np.linalg.norm(v) * v


def _is_number(value) -> bool:
    """A real number (numpy's included), not a bool."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _range(name: str, value, low: float, high: float, unit: str) -> tuple[float, float]:
    """A ``(lo, hi)`` range (or one number for both) inside [low, high]."""
    try:
        if _is_number(value):
            lo = hi = float(value)
        else:
            lo, hi = value
            if not (_is_number(lo) and _is_number(hi)):
                raise TypeError
            lo, hi = float(lo), float(hi)
    except (TypeError, ValueError):
        raise ValueError(f"DrydenWind.{name} must be a number or (low, high) in {unit}, got {value!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and low <= lo <= hi <= high):
        raise ValueError(f"DrydenWind.{name} must lie in [{low}, {high}] {unit} with low <= high, got {value!r}")
    return lo, hi


class _WindWithGusts(Disturbance):
    """What :class:`DrydenWind` and :class:`WeatherWind` share: an episode's mean wind plus Dryden gusts, per
    env index, pushing the airframe through its quadratic drag; a subclass's ``reset`` decides the mean wind
    and ``W20`` and calls :meth:`_start`."""

    def _set_airframe_and_turbulence(self, turbulence, altitude, cda) -> None:
        """Check and keep ``turbulence``, ``altitude`` (in (0, 300] m) and ``cda`` (messages name the class)."""
        name = type(self).__name__
        if not isinstance(turbulence, bool):
            raise ValueError(f"{name}.turbulence must be True or False, got {turbulence!r}")
        if not (_is_number(altitude) and math.isfinite(altitude) and 0.0 < altitude <= 300.0):
            raise ValueError(f"{name}.altitude must be in (0, 300] m, got {altitude!r}")
        try:
            areas = tuple(float(v) for v in np.asarray(cda, dtype=np.float64).ravel())
            shape_ok = np.ndim(cda) == 1
        except (TypeError, ValueError):
            areas, shape_ok = (), False
        if not shape_ok or len(areas) != 3 or not all(math.isfinite(v) and 0.0 <= v <= 1.0 for v in areas):
            raise ValueError(f"{name}.cda must be 3 drag areas in [0, 1] m^2, got {cda!r}")
        self.turbulence, self.altitude, self.cda = turbulence, float(altitude), areas
        self._episodes: dict[int, np.ndarray] = {}

    def _start(self, index: int, rng: np.random.Generator, speed: float, heading: float, w20: float) -> None:
        """Episode ``index``'s wind: the mean ``speed`` (m/s) towards ``heading`` (rad), and, with turbulence
        and ``w20 > 0``, Dryden gusts of the intensities and scales of ``w20`` (the wind at 20 ft) at the
        altitude, at the airspeed ``max(speed, 1 m/s)``, keyed by one draw of ``rng`` (its top 52 bits)."""
        key = int(rng.integers(2**63)) >> 11
        if self.turbulence and w20 > 0.0:
            sigma, scale = dryden_parameters(w20, self.altitude)
            kind, airspeed = WIND_GUSTS, max(speed, MIN_AIRSPEED)
        else:
            sigma = scale = (0.0, 0.0, 0.0)
            kind, airspeed = WIND_MEAN, 0.0
        self._episodes[index] = wind_slots(kind, speed, heading, sigma, scale, airspeed, key, self.cda)

    def wind_slots(self, index: int) -> np.ndarray:
        """Env ``index``'s wind as the world's :data:`~shiplanding_env.world.WIND_SLOTS`: the compiled step blows
        it (the wind at the period's start, its drag held over the period), so no Python runs per step."""
        return self._episodes[index]

    def mean_wind(self, index: int) -> np.ndarray:
        """The mean wind velocity (world frame, m/s) of env ``index``'s episode: :meth:`wind` without the gusts."""
        slots = self._episodes[index]
        return slots[1] * np.array([slots[2], slots[3], 0.0])

    def _world_and_work(self, index: int):
        world, work = np.zeros(HEADER_SIZE), np.zeros(sim.WORK_SIZE)
        world[WIND_SLOTS] = self._episodes[index]
        sim.start_episode(work)
        return world, work

    def wind(self, index: int, time: float) -> np.ndarray:
        """The wind velocity (world frame, m/s) env ``index`` meets at ``time``: the compiled step's, recomputed
        from the episode's start (for inspection and tests; the envs never call it)."""
        return self.wind_record(index, [time])[0]

    def wind_record(self, index: int, times) -> np.ndarray:
        """The wind (world frame, m/s) at each of ``times``, ``(n, 3)``: :meth:`wind` at each, the gusts run on
        from one time to the next (so an hour of increasing times costs an hour of gusts, not n of them)."""
        world, work = self._world_and_work(index)
        times = np.asarray(times, dtype=np.float64).ravel()
        out = np.empty((len(times), 3))
        for k, t in enumerate(times):
            sim.wind_velocity(float(t), world, work, out[k])
        return out

    def drag(self, index: int, time: float, state) -> np.ndarray:
        """The wind's force (world frame, N) on env ``index``'s airframe in ``state`` at ``time``: the force the
        compiled step holds over the period that starts then, ``drag_force(v - wind(index, time), cda)``."""
        world, work = self._world_and_work(index)
        out = np.zeros(6)
        sim.add_wind_drag(np.asarray(state, dtype=np.float64), float(time), world, work, out)
        return out[:3]


class DrydenWind(_WindWithGusts):
    """Mean wind plus Dryden turbulence, pushing the airframe through its quadratic drag.

    Parameters
    ----------
    mean_speed : m/s, a number or a range ``(lo, hi)`` drawn uniformly per episode (taken as ``W20``).
    direction : rad (the direction the wind blows towards, from +x), or ``None`` for uniform per episode.
    turbulence : ``False`` for the mean wind alone.
    altitude : m, the height the scale lengths and intensities are taken at (3 m: the landing's).
    cda : drag area ``C_D A`` per world axis, m^2 (x, y, z).
    """

    def __init__(self, mean_speed=(0.0, 5.0), direction: float | None = None, turbulence: bool = True,
                 altitude: float = 3.0, cda=(0.04, 0.04, 0.08)) -> None:
        self.mean_speed = _range("mean_speed", mean_speed, 0.0, MAX_WIND, "m/s")
        if direction is not None and not (_is_number(direction) and math.isfinite(direction)):
            raise ValueError(f"DrydenWind.direction must be a finite angle in rad or None, got {direction!r}")
        self.direction = None if direction is None else float(direction)
        self._set_airframe_and_turbulence(turbulence, altitude, cda)

    def __repr__(self) -> str:
        return (f"DrydenWind(mean_speed={self.mean_speed}, direction={self.direction}, "
                f"turbulence={self.turbulence}, altitude={self.altitude}, cda={self.cda})")

    def reset(self, index, rng, scenario) -> None:
        lo, hi = self.mean_speed
        speed = lo + (hi - lo) * float(rng.random())
        heading = float(rng.uniform(0.0, 2.0 * math.pi)) if self.direction is None else float(self.direction)
        self._start(index, rng, speed, heading, speed)


class WeatherWind(_WindWithGusts):
    """The wind of the episode's weather (``Scenario.weather``), with its Dryden turbulence, pushing the
    airframe through its quadratic drag as :class:`DrydenWind` does.

    At each ``reset`` the mean wind is the weather's at ``altitude``
    (:meth:`Weather.wind_at <shiplanding_env.weather.Weather.wind_at>`, the Frøya profile from ``U10``),
    towards the weather's ``direction`` (along which its wind sea travels); the gusts have the MIL-F-8785C
    intensities and scale lengths of its ``W20`` (:attr:`Weather.w20 <shiplanding_env.weather.Weather.w20>`,
    so ``sigma_w = 0.1 W20``: :meth:`Weather.dryden <shiplanding_env.weather.Weather.dryden>`) at
    ``altitude``, frozen at the airspeed ``max(mean, 1 m/s)``. One draw of the disturbances' generator seeds
    the gusts, as in :class:`DrydenWind`. The mean is taken at the one altitude for the whole episode.

    A scenario without a weather (``weather=None``: every sampler's but
    :class:`~shiplanding_env.samplers.WeatherSampler`'s) raises ValueError at reset.

    Parameters
    ----------
    turbulence : ``False`` for the mean wind alone.
    altitude : m, in [0.01, 300]: the height of the mean wind and of the Dryden scale lengths (3 m: the
        landing's).
    cda : drag area ``C_D A`` per world axis, m^2 (x, y, z).
    """

    def __init__(self, turbulence: bool = True, altitude: float = 3.0, cda=(0.04, 0.04, 0.08)) -> None:
        self._set_airframe_and_turbulence(turbulence, altitude, cda)
        low, high = PROFILE_HEIGHT_RANGE
        if not self.altitude >= low:  # the wind profile's least height
            raise ValueError(f"WeatherWind.altitude must be in [{low:g}, {high:g}] m, got {altitude!r}")

    def __repr__(self) -> str:
        return f"WeatherWind(turbulence={self.turbulence}, altitude={self.altitude}, cda={self.cda})"

    def reset(self, index, rng, scenario) -> None:
        weather = getattr(scenario, "weather", None)
        if weather is None:
            raise ValueError(
                f"WeatherWind blows the wind of Scenario.weather, but this episode's scenario has none "
                f"(got {'scenario None' if scenario is None else 'Scenario.weather = None'}): draw the "
                f"scenarios with a weather (scenario_sampler='weather', shiplanding_env.samplers.WeatherSampler) "
                f"or give the Scenario one (Scenario(..., weather=Weather(...)))")
        self._start(index, rng, weather.wind_at(self.altitude), weather.direction, weather.w20)


__all__ = ["AIR_DENSITY", "GUST_STEP", "DrydenWind", "WeatherWind", "drag_force", "dryden_parameters", "dryden_psd",
           "forming_filter", "gust_filter", "gust_samples", "wind_slots"]
