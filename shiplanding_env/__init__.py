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
from shiplanding_env.landing import Landing, SuccessThresholds, landing_report
from shiplanding_env.params import GRAVITY, QuadrotorParams
from shiplanding_env.reward import RewardWeights
from shiplanding_env.samplers import ScenarioSampler, UniformScenarioSampler, make_sampler, sample_paper_scenario
from shiplanding_env.scenario import Scenario, StartState
from shiplanding_env.sea import DeckMotion, MonochromaticWave, PointFloatDeck, Sea, Vessel, WaveComponents

__all__ = [
    "GRAVITY", "Briefing", "DeckMotion", "Landing", "MonochromaticWave", "PointFloatDeck", "QuadrotorParams",
    "RewardWeights", "Scenario", "ScenarioSampler", "Sea", "StartState", "SuccessThresholds",
    "UniformScenarioSampler", "Vessel", "WaveComponents", "landing_report", "make_sampler",
    "sample_paper_scenario", "ShipLandingEnv", "MAX_EPISODE_STEPS",
]
__version__ = "0.1.0"

MAX_EPISODE_STEPS = 300
"""Time limit of ShipLanding-v0: 300 control periods of 0.1 s = 30 s."""

if "ShipLanding-v0" not in registry:
    register(
        id="ShipLanding-v0",
        entry_point="shiplanding_env.env:ShipLandingEnv",
        vector_entry_point="shiplanding_env.vector:ShipLandingVectorEnv",
        max_episode_steps=MAX_EPISODE_STEPS,
    )


def __getattr__(name):
    # The environment pulls in numba; import it only when asked for.
    if name == "ShipLandingEnv":
        from shiplanding_env.env import ShipLandingEnv

        return ShipLandingEnv
    raise AttributeError(f"module 'shiplanding_env' has no attribute {name!r}")
