"""Disturbances: the one place where the world differs from the model a controller knows.

A :class:`Disturbance` can push on the quadrotor (an external wrench: world-frame force,
body torque, held over each control period), corrupt what it observes, and change the action
before the rotors see it. The single and the vector env call it at the same points with the
same per-env generator, so a seeded episode is the same in both:

* ``reset(index, rng, scenario)`` at the start of every episode of env ``index``;
* ``action(index, action)`` on the physical action (after any normalisation), returning it;
* ``wrench(index, time, state, out)`` before the period is integrated (``out`` starts at zero);
* ``observation(index, obs)`` on the observation handed out (float32), returning it;
* ``airframe(index)`` after ``reset``: the episode's airframe as relative deviations from the nominal
  quadrotor (mass, inertia, thrust and yaw-torque coefficients) and the rotors' time constant, or
  ``None`` (nominal). The simulator flies that airframe; controllers are still told the nominal one.
* ``wind_slots(index)`` after ``reset``: the episode's wind as the world's ``WIND_SLOTS`` (a mean wind,
  Dryden gusts and the airframe's drag areas, :mod:`shiplanding_env.wind`), or ``None`` (no wind). The
  compiled step blows it: its drag is added to the wrench with no Python call.

A hook a disturbance does not override is not called per step: the envs ask :meth:`Disturbance.per_step`
which of ``action``, ``wrench`` and ``observation`` to call, so a world whose disturbances are all compiled
(wind, gusts, airframe; the sensors' noise is the observation's own) steps with no Python per env.

``rng`` is a generator of its own, spawned from the env's seed (``seed_sequence.spawn``), so
drawing disturbances never shifts the scenario stream. ShipLanding-v0 has none.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from shiplanding_env.dynamics import WRENCH_SIZE
from shiplanding_env.world import WIND_SLOTS

WIND_SIZE = WIND_SLOTS.stop - WIND_SLOTS.start
"""Floats of a wind's world slots (:data:`shiplanding_env.world.WIND_SLOTS`)."""


class Disturbance:
    """No disturbance; subclasses override the hooks they need."""

    def reset(self, index: int, rng: np.random.Generator, scenario) -> None:
        pass

    def action(self, index: int, action: np.ndarray) -> np.ndarray:
        return action

    def wrench(self, index: int, time: float, state: np.ndarray, out: np.ndarray) -> None:
        pass

    def observation(self, index: int, obs: np.ndarray) -> np.ndarray:
        return obs

    def airframe(self, index: int) -> tuple[float, float, float, float, float] | None:
        return None

    def wind_slots(self, index: int) -> np.ndarray | None:
        return None

    def per_step(self) -> frozenset:
        """The per-step hooks (of :data:`PER_STEP_HOOKS`) the envs must call: those this class overrides."""
        return frozenset(h for h in PER_STEP_HOOKS if getattr(type(self), h) is not getattr(Disturbance, h))


PER_STEP_HOOKS = ("action", "wrench", "observation")
"""The hooks called per env and step, in Python; one a disturbance leaves as :class:`Disturbance`'s is skipped."""


MAX_FORCE = 1000.0
"""Largest |component| of a :class:`ConstantWind` force, N: 40 times the rotors' full thrust (25 N) and four
times the drag of a 100 m/s wind on the airframe (245 N), so no wind a quadrotor can meet is refused; a
larger figure is a unit slip (1e308 would overflow the state to NaN)."""
MAX_NOISE_STD = 100.0
"""Largest :class:`ObservationNoise` standard deviation: wider than every observation's range (at most 60),
so more noise would only pin entries to their bounds."""


def _is_real(value) -> bool:
    """A real number (numpy's included), not a bool or a string."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


class ConstantWind(Disturbance):
    """A steady force on the airframe, in N (world frame), e.g. mean wind through a drag model.

    Each component is refused beyond +-:data:`MAX_FORCE` (1000 N, far past any real wind's push).
    """

    def __init__(self, force=(0.5, 0.0, 0.0)) -> None:
        try:
            values = tuple(force)
        except TypeError:
            values = ()
        if len(values) != 3 or not all(_is_real(f) and math.isfinite(f) and abs(f) <= MAX_FORCE for f in values):
            raise ValueError(f"ConstantWind.force must be 3 numbers in [-{MAX_FORCE:g}, {MAX_FORCE:g}] N, "
                             f"got {force!r}")
        self.force = tuple(map(float, values))

    def wrench(self, index, time, state, out) -> None:
        out[0] += self.force[0]
        out[1] += self.force[1]
        out[2] += self.force[2]


class ObservationNoise(Disturbance):
    """Zero-mean Gaussian noise on every observation entry, standard deviation ``std`` (scalar or per entry)."""

    def __init__(self, std) -> None:
        values = np.atleast_1d(np.asarray(std))
        if not (values.dtype.kind in "iuf" and np.all(values >= 0) and np.all(values <= MAX_NOISE_STD)):
            raise ValueError(f"ObservationNoise.std must be numbers in [0, {MAX_NOISE_STD:g}], got {std!r}")
        self.std = values.astype(np.float64)
        self._rngs: dict[int, np.random.Generator] = {}

    def reset(self, index, rng, scenario) -> None:
        self._rngs[index] = rng

    def observation(self, index, obs):
        noise = self._rngs[index].standard_normal(obs.shape) * self.std
        return (obs + noise).astype(obs.dtype)


class Disturbances(Disturbance):
    """Several disturbances applied in order (actions and observations pass through each; wrenches add)."""

    def __init__(self, *parts: Disturbance) -> None:
        for p in parts:
            if not isinstance(p, Disturbance):
                raise ValueError(f"Disturbances takes Disturbance objects, got {type(p).__name__}")
        self.parts = parts

    def reset(self, index, rng, scenario) -> None:
        for p in self.parts:
            p.reset(index, rng, scenario)

    def action(self, index, action):
        for p in self.parts:
            action = p.action(index, action)
        return action

    def wrench(self, index, time, state, out) -> None:
        for p in self.parts:
            p.wrench(index, time, state, out)

    def observation(self, index, obs):
        for p in self.parts:
            obs = p.observation(index, obs)
        return obs

    def airframe(self, index):
        """The one part's airframe that is not nominal (two parts that both change it are refused at reset)."""
        return self._only("airframe", index, "AirframeMismatch")

    def wind_slots(self, index):
        """The one part's wind (two parts that both blow one are refused at reset)."""
        return self._only("wind_slots", index, "wind")

    def _only(self, hook: str, index: int, what: str):
        found = [a for a in (getattr(p, hook)(index) for p in self.parts) if a is not None]
        if len(found) > 1:
            raise ValueError(f"Disturbances: more than one part sets the {hook.replace('_slots', '')}; combine "
                             f"them into one {what}")
        return found[0] if found else None

    def per_step(self) -> frozenset:
        """The hooks any part needs per step."""
        return frozenset().union(*(p.per_step() for p in self.parts))


AIRFRAME_DEVIATIONS = ("mass", "inertia", "thrust", "torque")
"""The relative deviations an :class:`AirframeMismatch` draws, in the order of the world's airframe slots."""


class AirframeMismatch(Disturbance):
    """The quadrotor that flies is not the one the controller knows: drawn per episode.

    Each relative deviation is drawn uniformly in ``[-r, r]`` (``mass=0.15``: the true mass is 0.85 to 1.15
    times the nominal one); ``inertia`` scales all three principal moments together, ``thrust`` the rotor
    thrust factor ``b`` (so the collective thrust and the roll/pitch torques), ``torque`` the rotor drag
    factor ``d`` (the yaw torque). ``rotor_time_constant = (lo, hi)`` draws the rotors' first-order time
    constant uniformly in s (the nominal model has instant rotors). The rotor mixing still uses the nominal
    coefficients, as a flight controller's mixer does.

    ## Starting State

    Each ``reset()`` draws the episode's airframe: every deviation uniform in its ``[-r, r]`` and the rotor
    time constant uniform in ``rotor_time_constant``, from the disturbances' generator; ``airframe(0)``
    (``env.unwrapped.disturbance.airframe(0)`` in the single env) gives it.
    """

    def __init__(self, mass: float = 0.15, inertia: float = 0.15, thrust: float = 0.05, torque: float = 0.05,
                 rotor_time_constant: tuple[float, float] = (0.0, 0.04)) -> None:
        self.ranges = {}
        for name, value in zip(AIRFRAME_DEVIATIONS, (mass, inertia, thrust, torque)):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value <= 0.5:
                raise ValueError(f"AirframeMismatch.{name} must be a relative range in [0, 0.5], got {value!r}")
            self.ranges[name] = float(value)
        try:
            lo, hi = (float(v) for v in rotor_time_constant)
        except (TypeError, ValueError):
            raise ValueError("AirframeMismatch.rotor_time_constant must be (low, high) in s, got "
                             f"{rotor_time_constant!r}") from None
        if not 0.0 <= lo <= hi <= 0.2:
            raise ValueError(f"AirframeMismatch.rotor_time_constant must satisfy 0 <= low <= high <= 0.2 s, got "
                             f"{rotor_time_constant!r}")
        self.rotor_time_constant = (lo, hi)
        self._drawn: dict[int, tuple[float, ...]] = {}

    def __repr__(self) -> str:
        ranges = ", ".join(f"{k}={v}" for k, v in self.ranges.items())
        return f"AirframeMismatch({ranges}, rotor_time_constant={self.rotor_time_constant})"

    def reset(self, index, rng, scenario) -> None:
        draws = rng.random(len(AIRFRAME_DEVIATIONS) + 1)
        deviations = [r * (2.0 * u - 1.0) for r, u in zip(self.ranges.values(), draws)]
        lo, hi = self.rotor_time_constant
        self._drawn[index] = (*deviations, lo + (hi - lo) * float(draws[-1]))

    def airframe(self, index):
        return self._drawn[index]


class FixedAirframe(Disturbance):
    """One known airframe deviation in every episode (``mass=0.15``: 15 % heavier than the nominal model)."""

    def __init__(self, mass: float = 0.0, inertia: float = 0.0, thrust: float = 0.0, torque: float = 0.0,
                 rotor_time_constant: float = 0.0) -> None:
        values = (mass, inertia, thrust, torque)
        for name, value in zip(AIRFRAME_DEVIATIONS, values):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not -0.5 <= value <= 0.5:
                raise ValueError(f"FixedAirframe.{name} must be a relative deviation in [-0.5, 0.5], got {value!r}")
        if not (isinstance(rotor_time_constant, (int, float)) and 0.0 <= rotor_time_constant <= 0.2):
            raise ValueError(f"FixedAirframe.rotor_time_constant must be in [0, 0.2] s, got {rotor_time_constant!r}")
        self.deviations = (*map(float, values), float(rotor_time_constant))

    def __repr__(self) -> str:
        names = (*AIRFRAME_DEVIATIONS, "rotor_time_constant")
        return "FixedAirframe(" + ", ".join(f"{n}={v}" for n, v in zip(names, self.deviations) if v) + ")"

    def airframe(self, index):
        return self.deviations


def airframe_deviations(disturbance: Disturbance, index: int) -> np.ndarray:
    """The world's airframe slots for env ``index`` (zeros: nominal), checked to describe a real quadrotor."""
    drawn = disturbance.airframe(index)
    if drawn is None:
        return np.zeros(5)
    values = np.asarray(drawn, dtype=np.float64)
    if values.shape != (5,) or not np.isfinite(values).all() or (values[:4] <= -1.0).any() or values[4] < 0:
        raise ValueError(f"{disturbance!r}.airframe() must give 4 relative deviations > -1 and a rotor time "
                         f"constant >= 0 s, got {drawn!r}")
    return values


def wind_slot_values(disturbance: Disturbance, index: int) -> np.ndarray:
    """The world's wind slots for env ``index`` (zeros: no wind), checked to be finite and of the right size."""
    slots = disturbance.wind_slots(index)
    if slots is None:
        return np.zeros(WIND_SIZE)
    values = np.asarray(slots, dtype=np.float64)
    if values.shape != (WIND_SIZE,) or not np.isfinite(values).all():
        raise ValueError(f"{disturbance!r}.wind_slots() must give {WIND_SIZE} finite numbers (world.WIND_SLOTS), "
                         f"got {slots!r}")
    return values


def disturbed_observation(disturbance: Disturbance, index: int, obs: np.ndarray, low: np.ndarray,
                          high: np.ndarray) -> np.ndarray:
    """Env ``index``'s observation ``obs`` through ``disturbance.observation``, clipped to ``[low, high]`` as the
    true one is (float32); ValueError if the disturbance made an entry NaN, which no clipping can mend."""
    out = np.clip(disturbance.observation(index, obs), low, high).astype(np.float32)
    if np.isnan(out).any():
        raise ValueError(f"the disturbance {disturbance!r} turned the observation {obs!r} of env {index} into {out!r}")
    return out


_REGISTERED: dict = {}


def register_disturbance(name: str, factory) -> None:
    """Make ``factory()`` (a new :class:`Disturbance`) available by ``name``: a registered id's arguments then
    stay plain data (``env.spec.to_json()`` works, and each env builds its own)."""
    _REGISTERED[name] = factory


def available_disturbances() -> list[str]:
    return sorted(_REGISTERED)


def make_disturbance(disturbance) -> Disturbance | None:
    """``None``, a :class:`Disturbance`, or a new one from a registered name (:func:`available_disturbances`)."""
    if isinstance(disturbance, str):
        if disturbance not in _REGISTERED:
            raise ValueError(f"unknown disturbance {disturbance!r}; expected a Disturbance or one of "
                             f"{available_disturbances()}")
        return _REGISTERED[disturbance]()
    if disturbance is not None and not isinstance(disturbance, Disturbance):
        raise ValueError(f"disturbance must be a shiplanding_env.disturbances.Disturbance or a registered name "
                         f"{available_disturbances()}, got {type(disturbance).__name__}")
    return disturbance


def disturbance_rng(env_rng: np.random.Generator) -> np.random.Generator:
    """The disturbances' generator of an env whose scenario generator is ``env_rng`` (spawned from its seed)."""
    child = env_rng.bit_generator.seed_seq.spawn(1)[0]
    return np.random.Generator(np.random.PCG64(child))


__all__ = ["AIRFRAME_DEVIATIONS", "MAX_FORCE", "MAX_NOISE_STD", "AirframeMismatch", "ConstantWind", "Disturbance",
           "Disturbances", "FixedAirframe", "ObservationNoise", "PER_STEP_HOOKS", "WIND_SIZE", "WRENCH_SIZE",
           "airframe_deviations", "wind_slot_values",
           "available_disturbances", "disturbance_rng", "disturbed_observation", "make_disturbance",
           "register_disturbance"]
