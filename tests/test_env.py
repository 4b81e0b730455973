"""Gymnasium API, touchdown event and metrics, determinism, rendering."""

import json
import math
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from conftest import HOVER, level_scenario, make_raw_env
from scipy.optimize import brentq

import shiplanding_env
from shiplanding_env import QuadrotorParams, Scenario
from shiplanding_env.env import OBSERVATION_NAMES
from shiplanding_env.landing import Landing
from shiplanding_env.reward import landing_reward


def _check_env_warnings(env):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, skip_render_check=False)
        sb3_check_env(env, warn=True)
    return [str(w.message) for w in caught]


def test_check_env_passes_and_only_flags_the_physical_action_units():
    """Both checkers pass; their one remark is that actions are in N and N m, by design."""
    messages = _check_env_warnings(gym.make("ShipLanding-v0").unwrapped)
    assert messages and all("symmetric and normalized" in m.lower() for m in messages), messages


@pytest.mark.parametrize("kwargs", [{"normalize_actions": True}, {"action_mode": "attitude"}])
def test_check_env_passes_without_warnings_with_normalized_actions(kwargs):
    env = gym.make("ShipLanding-v0", **kwargs).unwrapped
    assert _check_env_warnings(env) == []


def test_normalized_actions_map_onto_the_physical_box():
    env = make_raw_env(normalize_actions=True)
    env.reset(options={"scenario": level_scenario()})
    hover = 2 * HOVER[0] / env.quadrotor.input_box()[1][0] - 1
    _, _, _, _, info = env.step(np.array([hover, 0.0, 0.0, 0.0], dtype=np.float32))
    np.testing.assert_allclose(info["applied_action"], HOVER, atol=1e-5)


def test_registered_with_time_limit(env):
    assert env.spec.id == "ShipLanding-v0"
    assert env.spec.max_episode_steps == shiplanding_env.MAX_EPISODE_STEPS == 300
    assert env.observation_space.dtype == np.float32 and env.observation_space.shape == (18,)
    assert env.action_space.shape == (4,) and len(OBSERVATION_NAMES) == 18
    assert set(env.metadata["render_modes"]) == {"human", "rgb_array"}


def test_make_without_import_uses_module_prefix():
    code = ("import gymnasium as g; e = g.make('shiplanding_env:ShipLanding-v0'); "
            "o, _ = e.reset(seed=1); print(o.shape)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "(18,)"


def test_time_limit_truncates(env):
    env.reset(options={"scenario": level_scenario(quad_position=(0.0, 0.0, 10.0))})
    for k in range(300):
        _, _, terminated, truncated, _ = env.step(HOVER)
        assert not terminated
        assert truncated == (k == 299)


def test_observation_layout_matches_state():
    env = make_raw_env()
    s = level_scenario(quad_position=(1.0, -2.0, 3.0), quad_velocity=(0.2, 0.1, -0.3),
                       quad_attitude=(0.1, -0.05, 4.0))
    obs, _ = env.reset(options={"scenario": s})
    deck = s.deck
    from shiplanding_env.dynamics import rotation_matrix

    gear = np.array([1.0, -2.0, 3.0]) - 0.1 * rotation_matrix(0.1, -0.05, 4.0)[:, 2]
    assert math.hypot(*gear[:2]) > s.vessel.deck_radius  # over the water
    clearance = gear[2] - s.wave.height(gear[0], gear[1], 0.0)
    expected = [1.0, -2.0, 3.0 - deck.height(0), 0.2 - 0.5, 0.1, -0.3 - deck.heave_rate(0),
                0.1, -0.05, 4.0 - 2 * math.pi, 0, 0, 0, deck.heave(0), deck.heave_rate(0),
                deck.time_to_next_peak(0), deck.encounter_period, 0.5, clearance]
    np.testing.assert_allclose(obs, expected, atol=1e-6)
    assert obs.dtype == np.float32 and env.observation_space.contains(obs)


def _descent_case(offset_x=0.3, thrust=7.0):
    """Level quad above the pad moving with the vessel, constant thrust, no drag."""
    params = QuadrotorParams(linear_drag=(0.0, 0.0, 0.0))
    scenario = Scenario.monochromatic(phase=1.0, quad_position=(offset_x, 0.0, 2.0), quad_velocity=(0.5, 0.0, 0.0))
    return params, scenario, thrust


def test_touchdown_metrics_equal_hand_computed_values():
    params, scenario, thrust = _descent_case()
    env = make_raw_env(quadrotor=params)
    env.reset(options={"scenario": scenario})
    info, steps = {}, 0
    while "landing" not in info:
        _, _, terminated, _, info = env.step(np.array([thrust, 0.0, 0.0, 0.0]))
        steps += 1
        assert steps < 100
    assert terminated and info["termination_reason"] == "touchdown"

    # Hand computation: z(t) = 2 + a t^2 / 2, deck(t) = A cos(theta0 + rate t), gear 0.1 m.
    a = thrust - 9.81
    omega = math.sqrt(9.81 * math.sqrt(2))
    rate = 0.5 - omega  # k . v - omega
    theta0 = 1.0  # k . p_vessel(0) + phase
    gap = lambda t: 2 + 0.5 * a * t * t - 0.1 - 0.5 * math.cos(theta0 + rate * t)  # noqa: E731
    grid = np.arange(0, 10, 1e-3)
    first = np.argmax([gap(t) <= 0 for t in grid])
    t_c = brentq(gap, grid[first - 1], grid[first], xtol=1e-14)
    peaks = [(2 * math.pi * n - theta0) / rate for n in range(-10, 10)]
    t_peak = min(peaks, key=lambda tp: abs(tp - t_c))
    landing = info["landing"]
    assert landing["time"] == pytest.approx(t_c, abs=1e-9)
    assert env.time == pytest.approx(t_c, abs=1e-9)
    assert landing["peak_time_error"] == pytest.approx(t_c - t_peak, abs=1e-9)
    assert landing["peak_height_error"] == pytest.approx(0.5 - 0.5 * math.cos(theta0 + rate * t_c), abs=1e-9)
    v_deck = -0.5 * rate * math.sin(theta0 + rate * t_c)
    assert landing["impact_velocity"] == pytest.approx(a * t_c - v_deck, abs=1e-8)
    assert landing["offset"] == pytest.approx(0.3, abs=1e-9)
    assert landing["horizontal_speed"] == pytest.approx(0.0, abs=1e-12)
    assert landing["tilt"] == pytest.approx(0.0, abs=1e-12)
    assert landing["on_pad"] is True
    assert landing["success"] is (abs(landing["impact_velocity"]) <= 1.0)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(HOVER)


def test_touchdown_off_pad_and_in_water():
    params, scenario, thrust = _descent_case(offset_x=1.0)
    env = make_raw_env(quadrotor=params)
    env.reset(options={"scenario": scenario})
    info = {}
    while not info.get("termination_reason"):
        _, reward, _, _, info = env.step(np.array([thrust, 0.0, 0.0, 0.0]))
    assert info["termination_reason"] == "touchdown"
    assert info["landing"]["on_pad"] is False and info["landing"]["success"] is False
    assert reward < -5

    params, scenario, thrust = _descent_case(offset_x=3.0)
    env.reset(options={"scenario": scenario})
    info = {}
    while not info.get("termination_reason"):
        _, _, _, _, info = env.step(np.array([thrust, 0.0, 0.0, 0.0]))
    assert info["termination_reason"] == "water" and "landing" not in info


@pytest.mark.parametrize("distance, z, expected", [
    (3.0, 1.0, -(3.0 + 0.5 * 0.5)),        # above the waves: only distance and height above the crest
    (3.0, 0.6, -(3.0 + 0.05 + 4.0 * 1.0 * 0.3)),  # gear 0.3 m below crest + 0.3 m, off the deck: weight 1
    (1.0, 0.6, -(1.0 + 0.05 + 4.0 * 0.5 * 0.3)),  # halfway from the pad to the deck edge: weight 0.5
    (0.2, 0.6, -(0.2 + 0.05)),                    # over the pad, coming down is not "too low"
])
def test_shaping_potential_keeps_the_gear_above_the_waves_until_over_the_pad(distance, z, expected):
    from shiplanding_env import simulator as sim
    from shiplanding_env.env import _OBS_HIGH, _OBS_LOW

    env = make_raw_env()
    scenario = Scenario.monochromatic(amplitude=0.5, vessel_velocity=(0.0, 0.0), quad_position=(distance, 0.0, z))
    world = scenario.world_array(env.quadrotor.gear_height)
    obs = np.zeros(len(_OBS_LOW), dtype=np.float32)
    _, potential = sim.observe(scenario.initial_state(), 0.0, world, env.model, _OBS_LOW, _OBS_HIGH, obs,
                               np.zeros(sim.WORK_SIZE))
    assert potential == pytest.approx(expected, abs=1e-12)


def test_touchdown_reward_prefers_gentle_slow_landings_at_the_peak():
    ideal = {"time": 1.0, "peak_time_error": 0.0, "offset": 0.0, "tilt": 0.0, "on_pad": True, "success": True,
             "impact_velocity": 0.0, "peak_height_error": 0.0, "horizontal_speed": 0.0}

    def reward(**changes):
        return landing_reward(Landing(**{**ideal, **changes}))

    assert reward() == pytest.approx(20.0)
    # Each term costs what the docstring says, and is capped.
    assert reward(impact_velocity=-0.4) == pytest.approx(18.0)
    assert reward(peak_height_error=0.1) == pytest.approx(18.0)
    assert reward(horizontal_speed=1.0) == pytest.approx(15.0)
    assert reward(horizontal_speed=9.0) == pytest.approx(10.0)
    assert reward(success=False) == pytest.approx(10.0)
    # Off the pad every touchdown costs the same, whatever its speed.
    assert reward(on_pad=False, success=False) == -10.0


def test_flight_envelope_terminates_with_reason():
    env = make_raw_env()
    env.reset(options={"scenario": level_scenario()})
    info = {}
    for _ in range(20):
        _, _, terminated, _, info = env.step(np.array([9.81, 1.0, 0.0, 0.0]))
        if terminated:
            break
    assert terminated and info["termination_reason"] in ("tilt", "spin")


def _rollout(seed, steps=60):
    env = gym.make("ShipLanding-v0")
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    trajectory = [obs]
    for _ in range(steps):
        action = HOVER + 0.02 * env.action_space.sample()
        obs, reward, terminated, truncated, _ = env.step(action)
        trajectory.append(np.append(obs, reward))
        if terminated or truncated:
            obs, _ = env.reset()
    return trajectory


def test_same_seed_same_trajectory():
    a, b, c = _rollout(7), _rollout(7), _rollout(8)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c))


def test_reset_samples_documented_distribution():
    env = make_raw_env()
    for seed in range(30):
        env.reset(seed=seed)
        s = env.scenario
        assert math.sqrt(2) * 0.8 <= math.hypot(*s.wave.wave_vector) <= math.sqrt(2) * 1.2
        assert 0.4 <= s.wave.amplitude <= 0.6 and 0.3 <= math.hypot(*s.vessel.velocity) <= 0.7
        assert 2.0 <= math.hypot(*s.start.position[:2]) <= 4.0 and 2.0 <= s.start.position[2] <= 3.0
        assert s.start.position[2] > s.reference_altitude


def test_rgb_array_render_shows_a_picture():
    env = make_raw_env(render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (480, 720, 3) and frame.dtype == np.uint8
    colours = {tuple(c) for c in frame.reshape(-1, 3)[::97]}
    assert len(colours) > 5  # sky, water, hull, pad, quadrotor, text
    env.step(HOVER)
    assert not np.array_equal(frame, env.render())
    env.close()


@pytest.mark.parametrize("action, message", [
    ([np.nan, 0, 0, 0], "finite"),
    ([np.inf, 0, 0, 0], "finite"),
    ([9.81, 0, 0], "shape"),
    (np.zeros((2, 4)), "shape"),
    ("hover", "finite numbers"),
])
def test_bad_actions_raise(action, message):
    env = make_raw_env()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=message):
        env.step(action)


def test_out_of_bounds_action_is_saturated():
    env = make_raw_env()
    env.reset(options={"scenario": level_scenario()})
    _, _, _, _, info = env.step(np.array([100.0, 0.0, 0.0, 0.0]))
    assert info["applied_action"][0] == pytest.approx(env.action_space.high[0], rel=1e-6)
    _, _, _, _, info = env.step(np.array([-5.0, 0.0, 0.0, 0.0]))
    assert info["applied_action"][0] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("kwargs, message", [
    ({"control_period": 0.0}, "control_period"),
    ({"control_period": float("nan")}, "control_period"),
    ({"substeps": 0}, "substeps"),
    ({"substeps": 2.5}, "substeps"),
    ({"render_mode": "ascii"}, "render_mode"),
    ({"quadrotor": "heavy"}, "quadrotor"),
])
def test_bad_constructor_arguments_raise(kwargs, message):
    with pytest.raises(ValueError, match=message):
        make_raw_env(**kwargs)


@pytest.mark.parametrize("kwargs, message", [
    ({"amplitude": 0.0}, "amplitude"),
    ({"amplitude": float("nan")}, "amplitude"),
    ({"wave_vector": (0.0, 0.0)}, "wave_vector"),
    ({"wave_vector": (1.0, 1.0, 1.0)}, "wave_vector"),
    ({"vessel_velocity": (20.0, 0.0)}, "vessel speed"),
    ({"wave_vector": (1.0, 0.0), "vessel_velocity": (math.sqrt(9.81), 0.0)}, "encounter period"),
    ({"pad_radius": 2.0}, "pad_radius"),
    ({"quad_position": (0.0, 0.0, 0.2)}, "start position"),
    ({"quad_position": (0.0, float("inf"), 3.0)}, "StartState.position"),
    ({"quad_attitude": (1.5, 0.0, 0.0)}, "StartState.attitude"),
    ({"reference_altitude": 0.3}, "reference_altitude"),
])
def test_bad_scenario_values_raise(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Scenario.monochromatic(**kwargs)


def test_bad_reset_options_raise():
    env = make_raw_env()
    with pytest.raises(ValueError, match="unknown reset option"):
        env.reset(options={"scenaro": Scenario()})
    with pytest.raises(ValueError, match="Scenario"):
        env.reset(options={"scenario": {"amplitude": 0.5}})
    with pytest.raises(ValueError, match="flight envelope"):
        env.reset(options={"scenario": Scenario.monochromatic(quad_position=(30.0, 0.0, 3.0))})
    with pytest.raises(ValueError, match="QuadrotorParams.mass"):
        QuadrotorParams(mass=-1.0)


def test_scenario_round_trips_through_dict():
    s = Scenario.monochromatic(phase=0.4, quad_position=(1.0, 2.0, 3.0))
    assert Scenario.from_dict(json.loads(json.dumps(s.to_dict()))) == s
    with pytest.raises(ValueError, match="Scenario.to_dict"):
        Scenario.from_dict({"sea": [[1.0, 1.0, 0.5, 0.0]]})


def test_attitude_mode_hovers_at_zero_and_tracks_commands():
    env = make_raw_env(action_mode="attitude")
    assert env.action_space.low.tolist() == [-1.0] * 4 and env.action_space.high.tolist() == [1.0] * 4
    env.reset(options={"scenario": level_scenario()})
    start = env.state.copy()
    for _ in range(10):
        _, _, _, _, info = env.step(np.zeros(4, dtype=np.float32))
    np.testing.assert_allclose(env.state, start, atol=1e-9)
    np.testing.assert_allclose(info["applied_action"], HOVER, atol=1e-9)
    # A pitch command settles at 0.4 * a rad and accelerates the quadrotor towards +x.
    for _ in range(10):
        env.step(np.array([0.0, 0.0, 0.5, 0.0], dtype=np.float32))
    assert env.state[7] == pytest.approx(0.2, abs=0.01)
    assert env.state[3] > 0.5
    with pytest.raises(ValueError, match="action_mode"):
        make_raw_env(action_mode="rates")


def test_human_render_runs_headless(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    env = make_raw_env(render_mode="human")
    env.reset(seed=0)
    _, _, _, _, _ = env.step(HOVER)
    assert env._renderer.window is not None  # a window was opened and drawn into
    assert env.render() is None
    env.close()


def test_reward_terms_sum_to_the_reward_and_weights_change_it():
    from shiplanding_env import RewardWeights

    rewards = {}
    for label, weights in (("v0", None), ("no_time", RewardWeights(time_penalty=0.0, water_penalty=5.0))):
        env = make_raw_env(action_mode="attitude", reward_weights=weights)
        env.reset(seed=3)
        total, terms_total, info = 0.0, 0.0, {}
        for _ in range(300):
            _, r, terminated, _, info = env.step(np.array([-0.3, 0.4, 0.0, 0.0]))
            t = info["reward_terms"]
            assert r == pytest.approx(t["shaping"] + t["time"] + t["terminal"], abs=1e-12)
            total, terms_total = total + r, terms_total + t["terminal"]
            if terminated:
                break
        rewards[label] = (total, info.get("termination_reason"), terms_total)
    assert rewards["v0"][1] == rewards["no_time"][1] is not None
    if rewards["v0"][1] == "water":
        assert rewards["v0"][2] == -30.0 and rewards["no_time"][2] == -5.0
    assert rewards["v0"][0] != rewards["no_time"][0]


def test_leaving_the_arena_costs_the_escape_penalty_and_weights_come_from_a_dict():
    """ShipLanding-v0 charges an arena exit like a crash (-10); ``escape_penalty`` sets it alone, also in the
    native vector env, and a JSON config's dict of weights is checked by name where it enters."""
    from gymnasium.vector import AutoresetMode

    from shiplanding_env.vector import ShipLandingVectorEnv

    ends = {}
    for label, weights in (("v0", None), ("costly", {"escape_penalty": 30.0})):
        env = make_raw_env(action_mode="attitude", reward_weights=weights)
        env.reset(seed=3)
        for _ in range(300):
            _, _, terminated, _, info = env.step(np.array([0.2, 0.0, 0.0, 0.0]))  # climb: up and out
            if terminated:
                break
        ends[label] = (info["termination_reason"], info["reward_terms"]["terminal"])
        vec = ShipLandingVectorEnv(2, action_mode="attitude", reward_weights=weights,
                                   autoreset_mode=AutoresetMode.SAME_STEP)
        vec.reset(seed=3)
        last = np.full(2, np.nan)
        while np.isnan(last).any():
            _, rewards, terminated, _, infos = vec.step(np.tile([0.2, 0.0, 0.0, 0.0], (2, 1)))
            for i in np.flatnonzero(terminated & np.isnan(last)):
                assert infos["final_info"]["termination_reason"][i] == "arena"
                last[i] = rewards[i]
        ends[label + "-vector"] = last
    assert ends["v0"] == ("arena", -10.0) and ends["costly"] == ("arena", -30.0)
    np.testing.assert_allclose(ends["costly-vector"] - ends["v0-vector"], -20.0, atol=1e-9)
    with pytest.raises(ValueError, match=r"unknown weight\(s\) \['escape'\]"):
        make_raw_env(reward_weights={"escape": 30.0})
    with pytest.raises(ValueError, match="escape_penalty must be a finite number >= 0"):
        make_raw_env(reward_weights={"escape_penalty": -1.0})


def test_the_touchdown_tilt_penalty_charges_the_relative_tilt_and_is_off_in_v0():
    from shiplanding_env import Landing, RewardWeights
    from shiplanding_env.reward import landing_reward

    landing = Landing(time=3.0, peak_time_error=0.0, peak_height_error=0.0, impact_velocity=-0.2,
                      horizontal_speed=0.1, offset=0.2, tilt=0.25, on_pad=True, success=False, relative_tilt=0.25)
    v0 = landing_reward(landing)
    assert v0 == pytest.approx(10.0 - 5 * 0.2 - 5 * 0.1)
    assert landing_reward(landing, RewardWeights(tilt_penalty=20.0)) == pytest.approx(v0 - 20.0 * 0.25)
    capped = Landing(**{**landing.to_dict(), "relative_tilt": 1.2})
    assert landing_reward(capped, RewardWeights(tilt_penalty=20.0)) == pytest.approx(v0 - 20.0 * 0.5)
