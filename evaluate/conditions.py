"""Conditions an evaluation runs a suite under: what the world adds to the suite's scenarios.

A suite fixes the scenarios (sea, vessel, start); a condition fixes how the controller meets them:
what it observes and what the world does that its model does not know. ``privileged`` is the
suite's own world (the paper's: the true sea, the exact quadrotor). Each episode's disturbance and
sensor streams are seeded by :func:`episode_seed` from the suite seed and the episode index, so
every controller meets the same gusts, airframe and sensor noise in the same episode.

=================  ==========================================================================
``privileged``     the suite's world as registered (true sea, nominal airframe, no wind)
``mass+15``        the airframe is 15 % heavier (inertia unchanged) than the controller's model
``mass-15``        15 % lighter
``wind-0.5N``      a steady 0.5 N horizontal push (+x), as a mean wind through drag would give
``noise``          privileged observation with 2 cm position and 5 cm/s velocity noise
``sensors``        the Sensors ids' world (:func:`shiplanding_env.sensor_world`): the sensor
                   observation, a mean wind of 0-5 m/s with Dryden gusts and an airframe drawn
                   per episode; the controller is briefed without the sea
``sensors-calm``   the sensor observation alone (no wind, nominal airframe)
``tier-<name>``    a benchmark tier's world (:mod:`shiplanding_env.tiers`) on its own suite
                   ``tier-<name>``: sensors, the weather's wind, airframe, contact touchdowns,
                   600 steps (``shiplanding-benchmark`` runs these)
=================  ==========================================================================
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from shiplanding_env import sensor_world
from shiplanding_env.disturbances import ConstantWind, FixedAirframe, ObservationNoise
from shiplanding_env.observation import OBSERVATIONS
from shiplanding_env.tiers import TIER_EPISODE_STEPS, TIER_LIST


def _noise(world: dict) -> dict:
    spec = OBSERVATIONS[world.get("observation", "paper")]
    std = np.zeros(spec.size)
    std[[spec.index(n) for n in ("x_rel", "y_rel", "z_rel")]] = 0.02
    std[[spec.index(n) for n in ("vx_rel", "vy_rel", "vz_rel")]] = 0.05
    return {"disturbance": ObservationNoise(std)}


CONDITIONS = {
    "privileged": lambda world: {},
    "mass+15": lambda world: {"disturbance": FixedAirframe(mass=0.15)},
    "mass-15": lambda world: {"disturbance": FixedAirframe(mass=-0.15)},
    "wind-0.5N": lambda world: {"disturbance": ConstantWind((0.5, 0.0, 0.0))},
    "noise": _noise,
    "sensors": lambda world: sensor_world(),
    "sensors-calm": lambda world: {"observation": "sensors"},
}
"""Condition name -> function of the suite's world arguments giving the arguments the condition adds."""


def _tier_condition(tier) -> Callable[[dict], dict]:
    return lambda world: {**tier.world_kwargs(), "max_episode_steps": TIER_EPISODE_STEPS}


for _tier in TIER_LIST:  # the benchmark tiers' worlds (shiplanding_env.tiers): "tier-calm", ...
    CONDITIONS[_tier.sampler_name] = _tier_condition(_tier)
del _tier


def condition(name: str) -> Callable[[dict], dict]:
    """Condition ``name``: its function of a scenario's world arguments giving the arguments it adds (what
    :func:`shiplanding.controllers.rollout.episode_env_kwargs` and ``run_episode(env_kwargs=...)`` take)."""
    if name not in CONDITIONS:
        raise ValueError(f"unknown condition {name!r}; expected one of {sorted(CONDITIONS)}")
    return CONDITIONS[name]


def condition_kwargs(name: str, world: dict) -> dict:
    """The env arguments of condition ``name`` on a suite whose scenario runs under ``world``."""
    return condition(name)(world)


def episode_seed(suite_seed: int, episode: int) -> int:
    """The env seed of one episode of a suite (drives its disturbance and sensor streams, not its scenario)."""
    return int(np.random.SeedSequence([int(suite_seed), int(episode), 0xC0D]).generate_state(1)[0])


__all__ = ["CONDITIONS", "condition", "condition_kwargs", "episode_seed"]
