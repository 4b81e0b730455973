"""shiplanding_env: a quadrotor landing on a heaving vessel at a wave peak (Gymnasium).

The world has seams, each a small interface with the paper's piece as its first
implementation: the sea (:class:`Sea`, a sum of wave components), the deck model
(:class:`PointFloatDeck`), disturbances (:mod:`shiplanding_env.disturbances`), scenario
samplers (:mod:`shiplanding_env.samplers`), the reward (:class:`RewardWeights`), the
observation spec (:mod:`shiplanding_env.observation`) and the controller's
:class:`Briefing`. See ``docs/extending.md``.
"""

from gymnasium.envs.registration import register, registry

from shiplanding_env.briefing import Briefing
from shiplanding_env.disturbances import register_disturbance
from shiplanding_env.landing import ROLLING_DECK_THRESHOLDS, Landing, SuccessThresholds, landing_report
from shiplanding_env.params import GRAVITY, QuadrotorParams
from shiplanding_env.reward import RewardWeights
from shiplanding_env.samplers import (
    ScenarioSampler,
    UniformScenarioSampler,
    make_sampler,
    register_sampler,
    sample_paper_scenario,
)
from shiplanding_env.scenario import Scenario, StartState
from shiplanding_env.sea import DeckMotion, MonochromaticWave, PointFloatDeck, Sea, Vessel, WaveComponents
from shiplanding_env.sensors import SensorModel
from shiplanding_env.tiers import TIER_EPISODE_STEPS, TIER_LIST, TIERS, tier_env_ids

__all__ = [
    "GRAVITY", "Briefing", "DeckMotion", "Landing", "MonochromaticWave", "PointFloatDeck", "QuadrotorParams",
    "RewardWeights", "Scenario", "ScenarioSampler", "Sea", "StartState", "SuccessThresholds",
    "UniformScenarioSampler", "Vessel", "WaveComponents", "landing_report", "make_sampler",
    "sample_paper_scenario", "SensorModel", "ShipLandingEnv", "MAX_EPISODE_STEPS", "ENV_IDS", "world_kwargs",
    "id_world", "sensor_world", "TIERS", "TIER_IDS",
]
__version__ = "0.1.0"

MAX_EPISODE_STEPS = 300
"""Time limit of every registered id: 300 control periods of 0.1 s = 30 s."""

SEA_STATE_WORLD = {"scenario_sampler": "sea-states", "observation": "deck",
                   "thresholds": ROLLING_DECK_THRESHOLDS}
"""The irregular-sea world: WMO sea states 2-4 (``SeaStateSampler``), the box-barge USV's RAO deck, the
privileged deck observation, success within 10 deg of the deck normal."""


SENSOR_WORLD_DISTURBANCE = "sensor-world"
"""The registered disturbance of the Sensors ids: a mean wind of 0-5 m/s with Dryden gusts, and an airframe drawn
per episode (mass and inertia +-15 %, thrust and torque coefficients +-5 %, rotor time constant 0-40 ms)."""


def _sensor_world_disturbance():
    from shiplanding_env.disturbances import AirframeMismatch, Disturbances
    from shiplanding_env.wind import DrydenWind

    return Disturbances(DrydenWind(), AirframeMismatch())


register_disturbance(SENSOR_WORLD_DISTURBANCE, _sensor_world_disturbance)


def _weather_wind():
    from shiplanding_env.wind import WeatherWind

    return WeatherWind()


def _weather_sensor_world():
    from shiplanding_env.disturbances import AirframeMismatch, Disturbances
    from shiplanding_env.wind import WeatherWind

    return Disturbances(WeatherWind(), AirframeMismatch())


register_disturbance("weather-wind", _weather_wind)
"""The wind of the scenario's weather with its Dryden gusts (:class:`~shiplanding_env.wind.WeatherWind`); needs a
scenario with a weather (``scenario_sampler="weather"``)."""
register_disturbance("weather-sensor-world", _weather_sensor_world)
""""sensor-world" with the weather's wind for its 0-5 m/s one: :class:`~shiplanding_env.wind.WeatherWind` and the
same :class:`~shiplanding_env.disturbances.AirframeMismatch` (mass and inertia +-15 %, thrust and torque
coefficients +-5 %, rotor time constant 0-40 ms)."""


def sensor_world(sea_world: dict | None = None) -> dict:
    """The sensor world's env arguments on a sea world (``{}``: the paper's sea, or ``SEA_STATE_WORLD``):
    the ``"sensors"`` observation with the default :class:`~shiplanding_env.sensors.SensorModel` and the
    disturbance :data:`SENSOR_WORLD_DISTURBANCE` (by name, so that the arguments stay plain data)."""
    world = dict(sea_world or {})
    world.update(observation="sensors", disturbance=SENSOR_WORLD_DISTURBANCE)
    return world


def world_kwargs(scenario: Scenario) -> dict:
    """The env arguments a scenario is run under when none are given (rollouts, the evaluation):
    ShipLanding-v0's for the paper's kind of deck (one wave, point float), the irregular-sea world's
    observation and success thresholds for any other."""
    if scenario.deck.is_single_wave_float:
        return {}
    return {k: v for k, v in SEA_STATE_WORLD.items() if k != "scenario_sampler"}


ENV_IDS = {
    "ShipLanding-v0": {},
    "ShipLanding-Normalized-v0": {"normalize_actions": True},
    "ShipLanding-Attitude-v0": {"action_mode": "attitude"},
    "ShipLanding-SeaState-v0": dict(SEA_STATE_WORLD),
    "ShipLanding-SeaState-Normalized-v0": {**SEA_STATE_WORLD, "normalize_actions": True},
    "ShipLanding-SeaState-Attitude-v0": {**SEA_STATE_WORLD, "action_mode": "attitude"},
    "ShipLanding-Sensors-v0": sensor_world(),
    "ShipLanding-Sensors-Attitude-v0": {**sensor_world(), "action_mode": "attitude"},
    "ShipLanding-SeaState-Sensors-v0": sensor_world(SEA_STATE_WORLD),
    "ShipLanding-SeaState-Sensors-Attitude-v0": {**sensor_world(SEA_STATE_WORLD), "action_mode": "attitude"},
}
"""Registered ids and the :class:`ShipLandingEnv` arguments each one fixes.

The first three are the paper's world (sea, vessel, scenario sampler, reward, observation, time limit)
and differ only in its action space: ``ShipLanding-v0`` takes the paper's input in N and N m,
``ShipLanding-Normalized-v0`` the same input scaled to [-1, 1], ``ShipLanding-Attitude-v0``
[-1, 1] thrust, roll, pitch and yaw-rate commands through the inner attitude loop. Names are
``ShipLanding[-<World>][-<ActionMode>]-v<N>``: another world adds its name before the mode
(``ShipLanding-SeaState-Attitude-v0``), the paper's torques are the mode without a name. An id
alone selects the mode, for clients that cannot pass keyword arguments (CleanRL, rl-zoo3's
evaluation and ``record_video``). Each id also has the native vector entry point
(``gymnasium.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")``, which passes
the id's arguments to :class:`~shiplanding_env.vector.ShipLandingVectorEnv`).

The ``-Sensors`` ids are the same seas seen through sensors only (:func:`sensor_world`): noisy, biased
readings and a late deck broadcast, wind with gusts and an airframe that differs from the nominal one;
their controllers are briefed without the sea (:meth:`Briefing.public`).
"""

TIER_IDS = tier_env_ids()
"""The benchmark tiers' ids (:mod:`shiplanding_env.tiers`, :data:`TIERS`) and the arguments each fixes: every tier in
the three action modes, each with a time limit of :data:`~shiplanding_env.tiers.TIER_EPISODE_STEPS`."""


def id_world(env_id: str, env_kwargs: dict | None = None) -> dict:
    """The :class:`ShipLandingEnv` arguments of ``gym.make(env_id, **env_kwargs)``: the id's registered ones
    (none for an id outside :data:`ENV_IDS` and :data:`TIER_IDS`), then ``env_kwargs``."""
    return {**ENV_IDS.get(env_id, TIER_IDS.get(env_id, {})), **(env_kwargs or {})}


for _ids, _steps in ((ENV_IDS, MAX_EPISODE_STEPS), (TIER_IDS, TIER_EPISODE_STEPS)):
    for _env_id, _env_kwargs in _ids.items():
        if _env_id not in registry:
            register(
                id=_env_id,
                entry_point="shiplanding_env.env:ShipLandingEnv",
                vector_entry_point="shiplanding_env.vector:ShipLandingVectorEnv",
                max_episode_steps=_steps,
                kwargs=dict(_env_kwargs),
            )
for _tier in TIER_LIST:
    register_sampler(_tier.sampler_name, _tier.sampler)
del _ids, _steps, _env_id, _env_kwargs, _tier


def __getattr__(name):
    # The environment pulls in numba; import it only when asked for.
    if name == "ShipLandingEnv":
        from shiplanding_env.env import ShipLandingEnv

        return ShipLandingEnv
    raise AttributeError(f"module 'shiplanding_env' has no attribute {name!r}")
