"""One registered id per action mode, and the RL tooling the docs show (SB3, rl-zoo3, CleanRL).

The docs page ``docs/guides/rl-libraries.md`` ("Training with RL libraries") is the source: its id
table is parsed and checked against the registered spaces, and every one of its snippets (between
``<!-- snippet: NAME -->`` and ``<!-- /snippet -->``) is run, with fewer steps, so the page and these
checks cannot drift apart. rl-zoo3's training runs in a subprocess (one torch thread) and needs the
``dev`` extra; its test is skipped where rl-zoo3 is not installed.
"""

from __future__ import annotations

import ast
import dataclasses
import json
import os
import re
import subprocess
import sys
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from conftest import HOVER, descending_actions, level_scenario
from gymnasium.envs.registration import EnvSpec

import shiplanding_env
from shiplanding_env.vector import ShipLandingVectorEnv

torch.set_num_threads(1)

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "guides" / "rl-libraries.md"
TITLE = "# Training with RL libraries"
SNIPPETS = ("sb3", "rl_zoo3", "cleanrl")
"""Every snippet on the page; each has a test below that runs it."""
NEW_IDS = {"ShipLanding-Normalized-v0": {"normalize_actions": True},
           "ShipLanding-Attitude-v0": {"action_mode": "attitude"}}
ZOO_FILE = ROOT / "train" / "rl_zoo3" / "ppo.yml"
N_ENVS = 4


def _section() -> str:
    """The RL-tooling page, below its title."""
    text = PAGE.read_text()
    assert text.startswith(TITLE), f"{PAGE} must start with {TITLE!r}"
    return text.split("\n", 1)[1]


def _snippet(name: str) -> tuple[int, str]:
    """(line number of the code, code) of the fenced block between the page's markers of ``name``."""
    text = PAGE.read_text()
    match = re.search(rf"<!-- snippet: {name} -->\n```\w+\n(.*?)^```\n<!-- /snippet -->", text, re.S | re.M)
    assert match, f"{PAGE.name} has no snippet {name!r}"
    return text.count("\n", 0, match.start(1)), match.group(1)


def _parse_box(text: str) -> tuple:
    """``Box(low, high, shape, dtype)`` as written in the page's table, to (low, high, shape, dtype name)."""
    inner = re.fullmatch(r"Box\((.*)\)", text).group(1)
    low, high, shape, dtype = ast.literal_eval("(" + re.sub(r"(\w*float\w*)$", r"'\1'", inner) + ")")
    return np.asarray(low, dtype=float), np.asarray(high, dtype=float), shape, dtype


def _table() -> dict[str, list[str]]:
    """The id table of the section: id -> its cells (action space, observation, episode, purpose)."""
    rows = {}
    for line in _section().splitlines():
        match = re.match(r"\| `(ShipLanding[\w-]*)` \|(.*)\|$", line)
        if match:
            rows[match.group(1)] = [cell.strip() for cell in match.group(2).split(" | ")]
    return rows


def _episode_steps(cell: str, rows: dict) -> int:
    return int(re.match(r"(\d+) steps", rows["ShipLanding-v0"][2] if cell == "the same" else cell).group(1))


# --- the registered ids -------------------------------------------------------------------------


def test_shiplanding_v0_registration_is_unchanged():
    assert gym.spec("ShipLanding-v0") == EnvSpec(
        id="ShipLanding-v0", entry_point="shiplanding_env.env:ShipLandingEnv",
        vector_entry_point="shiplanding_env.vector:ShipLandingVectorEnv", max_episode_steps=300,
    )


@pytest.mark.parametrize("env_id", NEW_IDS)
def test_each_new_id_is_v0_but_for_its_action_mode(env_id):
    assert shiplanding_env.ENV_IDS[env_id] == NEW_IDS[env_id]
    v0 = gym.spec("ShipLanding-v0")
    assert gym.spec(env_id) == dataclasses.replace(v0, id=env_id, kwargs=NEW_IDS[env_id])


def test_the_page_table_lists_every_registered_id():
    assert set(_table()) == set(shiplanding_env.ENV_IDS)
    assert set(shiplanding_env.ENV_IDS) <= set(gym.registry)


def test_every_snippet_on_the_page_has_its_test():
    assert re.findall(r"^<!-- snippet: (\w+) -->$", PAGE.read_text(), re.M) == list(SNIPPETS)


@pytest.mark.parametrize("env_id", list(shiplanding_env.ENV_IDS))
def test_spaces_and_episode_length_are_what_the_table_says(env_id):
    rows = _table()
    action_cell, observation_cell, episode_cell = rows[env_id][:3]
    low, high, shape, dtype = _parse_box(re.match(r"`(Box\(.*?\))`", action_cell).group(1))
    obs_cell = rows["ShipLanding-v0"][1] if observation_cell == "the same" else observation_cell
    obs_shape = (int(re.match(r"`Box\((\d+),\)`, float32", obs_cell).group(1)),)
    steps = _episode_steps(episode_cell, rows)

    env = gym.make(env_id)
    vec = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point")
    for space in (env.action_space, vec.single_action_space):
        assert isinstance(space, gym.spaces.Box) and space.shape == shape == (4,) and space.dtype == np.dtype(dtype)
        np.testing.assert_allclose(space.low, np.broadcast_to(low, shape), rtol=5e-4, atol=0)
        np.testing.assert_allclose(space.high, np.broadcast_to(high, shape), rtol=5e-4, atol=0)
    for space in (env.observation_space, vec.single_observation_space):
        assert space.shape == obs_shape == env.unwrapped.observation_spec.low.shape and space.dtype == np.float32
    assert env.spec.max_episode_steps == vec.max_episode_steps == steps == 300
    env.close()
    vec.close()


@pytest.mark.parametrize("env_id", NEW_IDS)
def test_check_env_is_quiet_on_the_new_ids(env_id, monkeypatch):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")  # check_env also opens the human render mode
    env = gym.make(env_id).unwrapped
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, skip_render_check=False)
        sb3_check_env(env, warn=True)
    assert [str(w.message) for w in caught] == []


def _actions(env_id: str, rng: np.random.Generator, n: int) -> np.ndarray:
    """Attitude commands that end episodes in several ways, or uniform normalized torques (tip in a few steps)."""
    if env_id == "ShipLanding-Attitude-v0":
        return descending_actions(rng, n)
    return rng.uniform(-1, 1, (n, 4)).astype(np.float32)


@pytest.mark.parametrize("env_id", NEW_IDS)
def test_single_env_equals_v0_with_the_argument_step_for_step(env_id):
    ours, reference = gym.make(env_id), gym.make("ShipLanding-v0", **NEW_IDS[env_id])
    o_a, i_a = ours.reset(seed=7)
    o_b, i_b = reference.reset(seed=7)
    np.testing.assert_array_equal(o_a, o_b)
    ends = 0
    for action in _actions(env_id, np.random.default_rng(0), 300):
        a = ours.step(action)
        b = reference.step(action)
        np.testing.assert_array_equal(a[0], b[0])
        assert a[1:4] == b[1:4]
        np.testing.assert_array_equal(a[4]["applied_action"], b[4]["applied_action"])
        assert a[4].get("termination_reason") == b[4].get("termination_reason")
        assert a[4].get("landing") == b[4].get("landing")
        if a[2] or a[3]:
            ends += 1
            np.testing.assert_array_equal(ours.reset()[0], reference.reset()[0])
    assert ends >= 3


@pytest.mark.parametrize("env_id", NEW_IDS)
def test_native_vector_env_equals_v0_with_the_argument_and_sync_step_for_step(env_id):
    kwargs = NEW_IDS[env_id]
    ours = gym.make_vec(env_id, num_envs=N_ENVS, vectorization_mode="vector_entry_point")
    reference = gym.make_vec("ShipLanding-v0", num_envs=N_ENVS, vectorization_mode="vector_entry_point", **kwargs)
    sync = gym.make_vec(env_id, num_envs=N_ENVS, vectorization_mode="sync")
    assert isinstance(ours, ShipLandingVectorEnv) and ours.max_episode_steps == 300
    for name, value in kwargs.items():
        assert getattr(ours.config, name) == value  # the registered kwargs reached the vector entry point
    np.testing.assert_array_equal(ours.reset(seed=3)[0], reference.reset(seed=3)[0])
    sync.reset(seed=3)
    ends = 0
    for action in _actions(env_id, np.random.default_rng(1), 300 * N_ENVS).reshape(300, N_ENVS, 4):
        o, r, te, tr, info = ours.step(action)
        o_ref, r_ref, te_ref, tr_ref, info_ref = reference.step(action)
        o_s, r_s, te_s, tr_s, _ = sync.step(action)
        np.testing.assert_array_equal(o, o_ref)
        np.testing.assert_array_equal(r, r_ref)
        np.testing.assert_array_equal(te, te_ref)
        np.testing.assert_array_equal(tr, tr_ref)
        assert list(info.get("termination_reason", [])) == list(info_ref.get("termination_reason", []))
        # and the native env equals a SyncVectorEnv of the id's single envs (tolerances of tests/test_vector.py)
        np.testing.assert_allclose(o, o_s, rtol=0, atol=1e-6)
        np.testing.assert_allclose(r, r_s, rtol=0, atol=1e-9)
        np.testing.assert_array_equal(te, te_s)
        np.testing.assert_array_equal(tr, tr_s)
        ends += int(np.sum(te | tr))
    assert ends >= N_ENVS
    for env in (ours, reference, sync):
        env.close()


@pytest.mark.parametrize("env_id", NEW_IDS)
def test_the_time_limit_truncates_at_300_steps(env_id):
    env = gym.make(env_id)
    env.reset(options={"scenario": level_scenario(vessel_velocity=(0.0, 0.0))})
    hover = (np.zeros(4) if env_id == "ShipLanding-Attitude-v0"
             else (HOVER - env.unwrapped.action_offset) / env.unwrapped.action_scale).astype(np.float32)
    for step in range(1, 301):
        _, _, terminated, truncated, _ = env.step(hover)
        assert not terminated
        assert truncated == (step == 300)


# --- rl-zoo3's hyperparameter file ----------------------------------------------------------------


def _zoo_keys(config: dict) -> dict:
    """A shiplanding-train config in rl-zoo3's keys (as train/rl_zoo3/ppo.yml writes them)."""
    assert config["learning_rate_schedule"] == "linear"  # rl-zoo3's lin_<x>: x * progress_remaining, to 0
    return {"n_envs": config["n_envs"], "n_timesteps": float(config["total_timesteps"]), "policy": config["policy"],
            **{k: config[k] for k in ("n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda", "clip_range",
                                      "ent_coef", "vf_coef", "max_grad_norm")},
            "learning_rate": ("lin", config["learning_rate"]),
            "normalize": {"norm_obs": config["normalize_observations"], "norm_reward": config["normalize_rewards"]},
            "policy_kwargs": {"net_arch": config["net_arch"]}}


def _read_zoo(entry: dict) -> dict:
    """An entry of the file as rl-zoo3 reads it (the schedule split, the strings evaluated)."""
    schedule, rate = entry["learning_rate"].split("_")
    return {**entry, "n_timesteps": float(entry["n_timesteps"]), "learning_rate": (schedule, float(rate)),
            "normalize": eval(entry["normalize"]), "policy_kwargs": eval(entry["policy_kwargs"])}


def test_rl_zoo3_file_holds_every_id_with_the_shipped_configs_in_rl_zoo3_keys():
    """rl-zoo3 finds hyperparameters for every registered id (it reads the file with yaml.safe_load and looks the
    id up): train/ppo.json's for the paper and sea-state ids, train/ppo_sensors.json's for the Sensors ids."""
    yaml = pytest.importorskip("yaml")
    from shiplanding.train.config import DEFAULT_CONFIG

    paper = json.loads(DEFAULT_CONFIG.read_text())
    sensors = {**paper, **json.loads((DEFAULT_CONFIG.parent / "ppo_sensors.json").read_text())}
    hyperparams = yaml.safe_load(ZOO_FILE.read_text())
    assert set(hyperparams) == set(shiplanding_env.ENV_IDS) | set(shiplanding_env.TIER_IDS)
    for env_id, entry in hyperparams.items():
        assert "env_kwargs" not in entry, env_id  # the id carries its world and action mode
        sensor_world = "Sensors" in env_id or env_id in shiplanding_env.TIER_IDS  # every tier is a sensor world
        assert _read_zoo(entry) == _zoo_keys(sensors if sensor_world else paper), env_id
    # ppo.json trains ShipLanding-v0 with env_kwargs; the file's id is that env alone
    assert gym.spec("ShipLanding-Attitude-v0").kwargs == {**gym.spec(paper["env_id"]).kwargs, **paper["env_kwargs"]}
    assert gym.spec(sensors["env_id"]).kwargs["action_mode"] == "attitude"


def test_the_rl_zoo3_file_is_found_as_the_page_finds_it():
    # That a built wheel carries it is checked in tests/test_packaging.py.
    from importlib.resources import files

    assert Path(str(files("shiplanding.train") / "rl_zoo3/ppo.yml")) == ZOO_FILE


# --- the page's snippets ------------------------------------------------------------------------


def test_sb3_snippet_trains_saves_and_flies_an_episode(tmp_path, monkeypatch):
    line, code = _snippet("sb3")
    code, count = re.subn(r"^TOTAL_TIMESTEPS = .*$", "TOTAL_TIMESTEPS = 256", code, flags=re.M)
    assert count == 1, "the SB3 snippet must set TOTAL_TIMESTEPS on one line"
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile("\n" * line + code, str(PAGE), "exec"), namespace)
    assert torch.get_num_threads() == 1
    model, env = namespace["model"], namespace["env"]
    assert env.spec.id == "ShipLanding-Attitude-v0" and model.num_timesteps >= 256
    assert model.action_space == env.action_space
    config = json.loads((ROOT / "train" / "ppo.json").read_text())
    assert (model.n_steps, model.batch_size, model.n_epochs, model.gamma, model.gae_lambda) == tuple(
        config[k] for k in ("n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda"))
    assert model.n_envs == config["n_envs"] and model.policy.net_arch == config["net_arch"]
    assert (tmp_path / "ppo_shiplanding.zip").is_file() and (tmp_path / "vecnormalize.pkl").is_file()
    assert namespace["terminated"] or namespace["truncated"]


def _zoo_command() -> str:
    """The page's rl-zoo3 command as one line."""
    _, code = _snippet("rl_zoo3")
    command = code.replace("\\\n", " ").strip()
    assert "\n" not in command and command.startswith("python -m rl_zoo3.train ")
    return command


def test_rl_zoo3_snippet_trains_a_model_that_acts_in_the_attitude_space(tmp_path):
    pytest.importorskip("rl_zoo3")
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    # The page's command, shortened: later flags override earlier ones in rl-zoo3's argparse.
    command = (_zoo_command() + " -n 256 --eval-freq 128 --eval-episodes 1 --verbose 0"
               " --hyperparams n_envs:2 n_steps:64 batch_size:64 n_epochs:1")
    path = f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"  # `python` is this interpreter
    result = subprocess.run(["bash", "-c", command], cwd=tmp_path, env={**os.environ, "OMP_NUM_THREADS": "1",
                            "PATH": path}, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]

    run = tmp_path / "logs" / "ppo" / "ShipLanding-Attitude-v0_1"
    assert (run / "evaluations.npz").is_file()  # its evaluation env ran (the id alone: the attitude mode)
    model = PPO.load(run / "ShipLanding-Attitude-v0.zip", device="cpu")
    venv = VecNormalize.load(str(run / "ShipLanding-Attitude-v0" / "vecnormalize.pkl"),
                             DummyVecEnv([lambda: gym.make("ShipLanding-Attitude-v0")]))
    venv.training = False
    assert model.action_space == venv.action_space == gym.spaces.Box(-1, 1, (4,), np.float32)
    assert model.observation_space == venv.observation_space and model.num_timesteps >= 256
    obs = venv.reset()
    for _ in range(50):
        action, _ = model.predict(obs, deterministic=True)
        assert venv.action_space.contains(action[0].astype(np.float32))
        obs, reward, _, _ = venv.step(action)
        assert np.all(np.isfinite(obs)) and np.all(np.isfinite(reward))
    venv.close()


def _cleanrl_make_env(env_id, idx, capture_video, run_name, gamma):
    """CleanRL's ``make_env`` of ppo_continuous_action.py, with the observation space Gymnasium 1.x asks for."""

    def thunk():
        if capture_video and idx == 0:
            env = gym.make(env_id, render_mode="rgb_array")
            env = gym.wrappers.RecordVideo(env, f"videos/{run_name}")
        else:
            env = gym.make(env_id)
        env = gym.wrappers.FlattenObservation(env)
        env = gym.wrappers.RecordEpisodeStatistics(env)
        env = gym.wrappers.ClipAction(env)
        env = gym.wrappers.NormalizeObservation(env)
        env = gym.wrappers.TransformObservation(env, lambda obs: np.clip(obs, -10, 10), env.observation_space)
        env = gym.wrappers.NormalizeReward(env, gamma=gamma)
        env = gym.wrappers.TransformReward(env, lambda reward: np.clip(reward, -10, 10))
        return env

    return thunk


def test_cleanrl_snippet_names_the_id_and_the_import():
    _, command = _snippet("cleanrl")
    assert command.strip() == "python ppo_continuous_action.py --env-id ShipLanding-Attitude-v0"
    assert "```python\nimport shiplanding_env" in _section()
    # The page shows the Gymnasium 1.x form of the script's observation clipping, the one _cleanrl_make_env runs.
    assert "TransformObservation(env, lambda obs: np.clip(obs, -10, 10), env.observation_space)" in _section()


@pytest.mark.parametrize("env_id", NEW_IDS)
def test_cleanrl_env_stack_steps_with_random_actions_and_autoresets(env_id):
    """The env as CleanRL builds it, stepped the way its loop does (same-step autoreset, final_info)."""
    envs = gym.vector.SyncVectorEnv([_cleanrl_make_env(env_id, i, False, "test", 0.999) for i in range(N_ENVS)],
                                    autoreset_mode=gym.vector.AutoresetMode.SAME_STEP)
    assert isinstance(envs.single_action_space, gym.spaces.Box)
    rng = np.random.default_rng(0)
    obs, _ = envs.reset(seed=1)
    lengths, episodes = np.zeros(N_ENVS, dtype=int), []
    for _ in range(300):
        action = rng.normal(size=(N_ENVS, 4)).astype(np.float32)  # an untrained Gaussian policy, unclipped
        obs, reward, terminations, truncations, infos = envs.step(action)
        lengths += 1
        assert obs.shape == (N_ENVS, 18) and np.all(np.isfinite(obs)) and np.all(np.abs(obs) <= 10)
        assert np.all(np.isfinite(reward)) and np.all(np.abs(reward) <= 10)
        done = np.logical_or(terminations, truncations)
        if "final_info" in infos:  # what CleanRL's loop reads
            over = np.nonzero(infos["final_info"]["_episode"])[0]
            np.testing.assert_array_equal(over, np.nonzero(done)[0])
            np.testing.assert_array_equal(infos["final_info"]["episode"]["l"][over], lengths[over])
            assert np.all(np.isfinite(infos["final_info"]["episode"]["r"][over]))
            episodes += list(infos["final_info"]["episode"]["l"][over])
        else:
            assert not done.any()
        lengths[done] = 0  # same-step autoreset: obs is already the next episode's first
    assert len(episodes) >= N_ENVS
    envs.close()
