import numpy as np
import pytest

from shiplanding_env import QuadrotorParams, Scenario


@pytest.fixture
def env():
    import gymnasium as gym

    import shiplanding_env  # noqa: F401

    e = gym.make("ShipLanding-v0")
    yield e
    e.close()


def make_raw_env(**kwargs):
    from shiplanding_env.env import ShipLandingEnv

    return ShipLandingEnv(**kwargs)


def level_scenario(**overrides) -> Scenario:
    """Paper sea, quadrotor level and at rest well above the vessel."""
    base = dict(quad_position=(0.0, 0.0, 5.0), quad_attitude=(0.0, 0.0, 0.0))
    base.update(overrides)
    return Scenario.monochromatic(**base)


HOVER = np.array([QuadrotorParams().hover_thrust, 0.0, 0.0, 0.0])
