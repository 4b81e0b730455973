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


def descending_actions(rng, n):
    """Attitude commands that sink and wobble: episodes end by touchdown, water or tilt."""
    a = rng.uniform(-1, 1, (n, 4)) * [0.25, 0.6, 0.6, 0.3]
    a[:, 0] -= 0.12
    return a.astype(np.float32)


def step_pair(sync, native, actions):
    """Step SyncVectorEnv ``sync`` and native ``native`` with ``actions``; assert they agree (observations
    to 1e-6, rewards to 1e-9, terminations and truncations exactly); return sync's results and both infos."""
    o_s, r_s, te_s, tr_s, info_s = sync.step(actions)
    o_n, r_n, te_n, tr_n, info_n = native.step(actions)
    np.testing.assert_allclose(o_n, o_s, rtol=0, atol=1e-6)
    np.testing.assert_allclose(r_n, r_s, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(te_n, te_s)
    np.testing.assert_array_equal(tr_n, tr_s)
    return o_s, r_s, te_s, tr_s, info_s, info_n
