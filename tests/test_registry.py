"""Every registered id passes Gymnasium's and SB3's env checkers and the passive checker, and reproduces itself.

Parametrised over ``gymnasium.registry``: a new id is covered without touching this file.
"""

import warnings

import gymnasium as gym
import numpy as np
import pytest

import shiplanding_env

IDS = sorted(i for i in gym.registry if i.startswith("ShipLanding"))
PHYSICAL_UNITS = "symmetric and normalized"
"""SB3's one remark on an id whose actions are in N and N m (by design: the paper's input)."""


def test_the_registry_holds_exactly_the_documented_ids():
    assert IDS == sorted([*shiplanding_env.ENV_IDS, *shiplanding_env.TIER_IDS])
    assert not set(shiplanding_env.ENV_IDS) & set(shiplanding_env.TIER_IDS)


@pytest.mark.parametrize("env_id", IDS)
def test_every_spec_round_trips_through_json_and_makes_the_same_env(env_id):
    """Registered arguments are plain data (a disturbance by its registered name), as Gymnasium's spec JSON,
    rl-zoo3's configs and remote workers need."""
    from gymnasium.envs.registration import EnvSpec

    spec = gym.spec(env_id)
    again = EnvSpec.from_json(spec.to_json())
    assert again.to_json() == spec.to_json()
    a, b = gym.make(spec), gym.make(again)
    np.testing.assert_array_equal(a.reset(seed=2)[0], b.reset(seed=2)[0])


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_and_sb3_checkers_pass(env_id):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = gym.make(env_id).unwrapped
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, skip_render_check=False)
        sb3_check_env(env, warn=True)
    messages = [str(w.message) for w in caught]
    normalized = np.array_equal(env.action_space.low, -np.ones(4)) and np.array_equal(env.action_space.high,
                                                                                      np.ones(4))
    allowed = [] if normalized else [m for m in messages if PHYSICAL_UNITS in m.lower()]
    assert [m for m in messages if m not in allowed] == []


@pytest.mark.parametrize("env_id", IDS)
def test_the_passive_checker_sees_a_whole_episode_without_a_warning(env_id):
    """``gym.make`` wraps every env in Gymnasium's PassiveEnvChecker; random actions until the episode ends."""
    env = gym.make(env_id)
    assert "PassiveEnvChecker" in str(env)
    env.action_space.seed(0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        obs, _ = env.reset(seed=0)
        for _ in range(env.spec.max_episode_steps):
            obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
            assert env.observation_space.contains(obs) and np.isfinite(reward)
            if terminated or truncated:
                break


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_same_episode_and_the_vector_env_agrees(env_id):
    actions = np.random.default_rng(1).uniform(-1, 1, (40, 4)).astype(np.float32)
    runs = []
    for _ in range(2):
        env = gym.make(env_id)
        low, high = env.action_space.low, env.action_space.high
        obs, _ = env.reset(seed=11)
        trace = [obs]
        for a in actions:
            obs, reward, terminated, truncated, _ = env.step(low + (a + 1) * 0.5 * (high - low))
            trace.append(np.append(obs, reward))
            if terminated or truncated:
                break
        runs.append(trace)
    assert len(runs[0]) == len(runs[1])
    for a, b in zip(*runs):
        np.testing.assert_array_equal(a, b)
    vec = gym.make_vec(env_id, num_envs=1, vectorization_mode="vector_entry_point")
    vobs, _ = vec.reset(seed=11)
    np.testing.assert_array_equal(vobs[0], runs[0][0])
    for a, want in zip(actions, runs[0][1:]):
        vobs, vreward, *_ = vec.step((low + (a + 1) * 0.5 * (high - low))[None])
        np.testing.assert_array_equal(np.append(vobs[0], vreward[0]), want)
