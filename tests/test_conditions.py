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

FAST = ["--episodes", "2", "--jobs", "1", "--no-progress"]


def test_each_condition_makes_an_env_that_runs():
    scenario = make_suite("sea-state-3", 1, 0)[0]
    world = world_kwargs(scenario)
    for name in CONDITIONS:
        env = gym.make("ShipLanding-v0", **{**world, **condition_kwargs(name, world)})
        obs, _ = env.reset(seed=1, options={"scenario": scenario})
        assert env.observation_space.contains(obs)
        expected = "sensors" if name.startswith("sensors") else "deck"
        assert env.unwrapped.observation == expected
        env.close()
    with pytest.raises(ValueError, match="unknown condition 'gale'"):
        condition_kwargs("gale", world)


def test_episode_seeds_are_fixed_and_distinct():
    seeds = [episode_seed(0, i) for i in range(1000)] + [episode_seed(1, i) for i in range(1000)]
    assert len(set(seeds)) == len(seeds)
    assert episode_seed(7, 3) == episode_seed(7, 3)


def test_a_condition_gives_every_controller_the_same_gusts_and_airframe():
    scenario = make_suite("paper", 1, 0)[0]
    kwargs = condition_kwargs("sensors", world_kwargs(scenario))
    runs = [run_episode(controllers.make("robust-nmpc"), scenario, env_kwargs=kwargs, seed=episode_seed(0, 0))
            for _ in range(2)]
    np.testing.assert_array_equal(runs[0].states, runs[1].states)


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
    assert table[("mass+15", "nmpc")]["successes"] == 0  # the paper NMPC is told the nominal mass
    assert table[("mass+15", "robust-nmpc")]["successes"] == 2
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
