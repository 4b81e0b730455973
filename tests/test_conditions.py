"""Evaluation conditions: what they add to a suite's world, their seeding, the CLI flag and the table."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from shiplanding import controllers
from shiplanding.controllers.rollout import run_episode
from shiplanding.evaluate import cli
from shiplanding.evaluate.condition_table import condition_rows, markdown
from shiplanding.evaluate.conditions import CONDITIONS, condition_kwargs, episode_seed
from shiplanding.evaluate.runner import read_rows
from shiplanding.evaluate.suites import make_suite
from shiplanding_env import world_kwargs
from shiplanding_env.world import AIRFRAME_SLOTS, W_SENSOR_KEY

FAST = ["--episodes", "2", "--jobs", "1", "--no-progress"]


def test_each_condition_makes_an_env_that_runs():
    sea_state = make_suite("sea-state-3", 1, 0)[0]
    for name in CONDITIONS:
        tier = name.startswith("tier-")  # a benchmark tier's world needs its suite's weather
        scenario = make_suite(name, 1, 0)[0] if tier else sea_state
        world = world_kwargs(scenario)
        env = gym.make("ShipLanding-v0", **{**world, **condition_kwargs(name, world)})
        obs, _ = env.reset(seed=1, options={"scenario": scenario})
        assert env.observation_space.contains(obs)
        expected = "sensors" if name.startswith("sensors") or tier else "deck"
        assert env.unwrapped.observation == expected
        if tier:
            assert env.spec.max_episode_steps == 600 and env.unwrapped.contact_judge is not None
        env.close()
    with pytest.raises(ValueError, match="unknown condition 'gale'"):
        condition_kwargs("gale", world)


def test_episode_seeds_are_fixed_and_distinct():
    seeds = [episode_seed(0, i) for i in range(1000)] + [episode_seed(1, i) for i in range(1000)]
    assert len(set(seeds)) == len(seeds)
    assert episode_seed(7, 3) == episode_seed(7, 3)


def _sensors_episode(name: str, scenario, episode: int, fly: bool = True):
    """Episode ``episode`` of the paper suite under ``sensors`` for controller ``name``, in an env made as
    :func:`run_episode` makes it (suite world, condition, the controller's action arguments), kept open so that
    what its disturbance drew can be read: (the episode, at most 6 s, or None if ``fly`` is false and the env is
    only reset; mean wind, gust samples, airframe, the airframe the simulator flies, sensor key)."""
    controller = controllers.make(name)
    world = world_kwargs(scenario)
    env = gym.make("ShipLanding-v0", max_episode_steps=60,  # 6 s: what is drawn is drawn at reset
                   **{**world, **condition_kwargs("sensors", world), **controller.env_kwargs})
    if fly:
        run = run_episode(controller, scenario, env=env, seed=episode_seed(0, episode))
    else:
        run = None
        env.reset(seed=episode_seed(0, episode), options={"scenario": scenario})
    raw = env.unwrapped
    wind, mismatch = raw.disturbance.parts
    gusts = wind.wind_record(0, np.arange(1200) * 0.05) - wind.mean_wind(0)  # the first 60 s of gusts
    drawn = (run, wind.mean_wind(0), gusts, np.array(mismatch.airframe(0)),
             raw._world[AIRFRAME_SLOTS].copy(), raw._world[W_SENSOR_KEY])
    env.close()
    return drawn


def test_a_condition_gives_every_controller_the_same_gusts_and_airframe():
    """The robust NMPC and the shipped sensor PPO agent (another policy, its own action arguments) fly episode 0 of
    the paper suite under ``sensors`` differently, yet meet the same mean wind, gusts (the first 60 s of
    them), airframe and sensor-noise key; episode 1 draws other ones."""
    scenario = make_suite("paper", 1, 0)[0]
    nmpc_run, *nmpc_drawn = _sensors_episode("robust-nmpc", scenario, 0)
    ppo_run, *ppo_drawn = _sensors_episode("ppo-sensors", scenario, 0)
    _, *other_drawn = _sensors_episode("ppo-sensors", scenario, 1, fly=False)
    steps = min(len(nmpc_run.states), len(ppo_run.states))
    assert not np.array_equal(nmpc_run.states[:steps], ppo_run.states[:steps])  # two different flights
    (mean, gusts, airframe, slots, key), (ppo_mean, ppo_gusts, ppo_airframe, ppo_slots, ppo_key) = nmpc_drawn, ppo_drawn
    assert np.linalg.norm(mean) > 0.0 and gusts.std() > 0.0 and np.any(airframe != 0.0)
    np.testing.assert_array_equal(ppo_mean, mean)
    np.testing.assert_array_equal(ppo_gusts, gusts)
    np.testing.assert_array_equal(ppo_airframe, airframe)
    np.testing.assert_array_equal(ppo_slots, slots)
    np.testing.assert_array_equal(slots, airframe)  # what the simulator flies is what was drawn
    assert ppo_key == key
    other_mean, other_gusts, other_airframe, _, other_key = other_drawn
    assert not np.array_equal(other_mean, mean) and not np.array_equal(other_gusts[:100], gusts[:100])
    assert not np.array_equal(other_airframe, airframe) and other_key != key


@pytest.mark.slow
def test_cli_condition_column_table_and_resume_check(tmp_path, capsys):
    folders = []
    for condition in ("privileged", "mass+15"):
        out = tmp_path / condition
        assert cli.main(["--controllers", "nmpc,robust-nmpc", "--condition", condition, "--out", str(out),
                         *FAST]) == 0
        assert {r["condition"] for r in read_rows(out / "episodes.csv")} == {condition}
        folders.append(out)
    table = {(r["condition"], r["controller"]): r for r in condition_rows(folders)}
    assert table[("privileged", "nmpc")]["successes"] == 2
    assert table[("mass+15", "robust-nmpc")]["successes"] == 2
    # the paper NMPC is told the nominal mass: its result there is a figure (0/2 when written), not a requirement
    with capsys.disabled():
        print(f"paper NMPC under mass+15: {table[('mass+15', 'nmpc')]['successes']}/2")
    assert {(c, n) for c in ("privileged", "mass+15") for n in ("nmpc", "robust-nmpc")} == set(table)
    assert "| paper | mass+15 | robust-nmpc | 2/2" in markdown(list(table.values()))
    with pytest.raises(SystemExit):
        cli.main(["--controllers", "nmpc,robust-nmpc", "--condition", "privileged", "--out", str(folders[1]),
                  "--resume", *FAST])
    assert "different flags" in capsys.readouterr().err


def test_controllers_that_cannot_run_a_condition_are_refused_before_any_work(tmp_path, capsys):
    with pytest.raises(SystemExit):
        cli.main(["--controllers", "nmpc", "--condition", "sensors", "--out", str(tmp_path / "o"), *FAST])
    assert "cannot run on suite 'paper' under condition 'sensors'" in capsys.readouterr().err
    assert not (tmp_path / "o" / "episodes.csv").exists()
