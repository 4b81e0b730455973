"""Disturbances: the one place where the world differs from the model a controller knows.

A :class:`Disturbance` can push on the quadrotor (an external wrench: world-frame force,
body torque, held over each control period), corrupt what it observes, and change the action
before the rotors see it. The single and the vector env call it at the same points with the
same per-env generator, so a seeded episode is the same in both:

* ``reset(index, rng, scenario)`` at the start of every episode of env ``index``;
* ``action(index, action)`` on the physical action (after any normalisation), returning it;
* ``wrench(index, time, state, out)`` before the period is integrated (``out`` starts at zero);
* ``observation(index, obs)`` on the observation handed out (float32), returning it.

``rng`` is a generator of its own, spawned from the env's seed (``seed_sequence.spawn``), so
drawing disturbances never shifts the scenario stream. ShipLanding-v0 has none.
"""

from __future__ import annotations

import math

import numpy as np

from shiplanding_env.dynamics import WRENCH_SIZE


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


class ConstantWind(Disturbance):
    """A steady horizontal force on the airframe, in N (world frame), e.g. mean wind through a drag model."""

    def __init__(self, force=(0.5, 0.0, 0.0)) -> None:
        force = tuple(map(float, force))
        if len(force) != 3 or not all(map(math.isfinite, force)):
            raise ValueError(f"ConstantWind.force must be 3 finite numbers in N, got {force!r}")
        self.force = force

    def wrench(self, index, time, state, out) -> None:
        out[0] += self.force[0]
        out[1] += self.force[1]
        out[2] += self.force[2]


class ObservationNoise(Disturbance):
    """Zero-mean Gaussian noise on every observation entry, standard deviation ``std`` (scalar or per entry)."""

    def __init__(self, std) -> None:
        std = np.atleast_1d(np.asarray(std, dtype=np.float64))
        if not (np.all(np.isfinite(std)) and np.all(std >= 0)):
            raise ValueError(f"ObservationNoise.std must be finite and >= 0, got {std!r}")
        self.std = std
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


def disturbance_rng(env_rng: np.random.Generator) -> np.random.Generator:
    """The disturbances' generator of an env whose scenario generator is ``env_rng`` (spawned from its seed)."""
    child = env_rng.bit_generator.seed_seq.spawn(1)[0]
    return np.random.Generator(np.random.PCG64(child))


__all__ = ["ConstantWind", "Disturbance", "Disturbances", "ObservationNoise", "WRENCH_SIZE", "disturbance_rng"]
