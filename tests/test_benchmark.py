"""The benchmark tiers (shiplanding_env.tiers), the shiplanding-benchmark command and its leaderboard (schema v1),
and the docs/benchmark.md snippets that train on a tier id with the id alone.

Every registered id, the tiers' too, also goes through tests/test_registry.py (checkers, determinism, vector env).
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch

import shiplanding_env
from shiplanding.evaluate import benchmark
from shiplanding.evaluate.runner import EPISODE_COLUMNS
from shiplanding_env.contact import ContactJudge
from shiplanding_env.hulls import HULLS
from shiplanding_env.tiers import DEV_SEED, REPORT_SEED, TIER_BY_NAME, TIER_EPISODE_STEPS, TIER_LIST, TIERS, tier_id
from shiplanding_env.weather import BEAUFORT

torch.set_num_threads(1)
ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "benchmark.md"


# --- the tiers ------------------------------------------------------------------------------------


def test_tiers_are_listed_easiest_first_with_their_torque_ids():
    assert list(TIERS) == ["calm", "moderate", "rough", "severe"] == [t.name for t in TIER_LIST]
    assert TIERS == {name: f"ShipLanding-{name.capitalize()}-v1" for name in TIERS}
    assert shiplanding_env.TIERS is TIERS
    for name in TIERS:
        for mode, suffix in (("torques", ""), ("normalized", "-Normalized"), ("attitude", "-Attitude")):
            env_id = tier_id(name, mode)
            assert env_id == f"ShipLanding-{name.capitalize()}{suffix}-v1"
            spec = gym.spec(env_id)
            assert spec.max_episode_steps == TIER_EPISODE_STEPS == 600
            assert spec.kwargs == shiplanding_env.TIER_IDS[env_id]
            assert spec.kwargs["touchdown"] == "contact" and spec.kwargs["observation"] == "sensors"
    # harder tiers: stronger winds, never a weaker one
    forces = [t.forces for t in TIER_LIST]
    assert all(max(a) <= min(b) for a, b in zip(forces, forces[1:]))
    with pytest.raises(ValueError, match="unknown tier 'stormy'"):
        tier_id("stormy")
    with pytest.raises(ValueError, match="unknown action mode 'rates'"):
        tier_id("calm", "rates")


@pytest.mark.parametrize("name", list(TIERS))
def test_each_tier_id_draws_its_weather_hull_and_start(name):
    tier = TIER_BY_NAME[name]
    env = gym.make(tier_id(name, "attitude"))
    raw = env.unwrapped
    assert isinstance(raw.contact_judge, ContactJudge)
    low, high = min(BEAUFORT[f].u10_range[0] for f in tier.forces), max(BEAUFORT[f].u10_range[1] for f in tier.forces)
    for seed in range(4):
        env.reset(seed=seed)
        scenario = raw.scenario
        weather = scenario.weather
        assert low <= weather.u10 <= high and weather.fetch == tier.fetch
        assert (weather.swell is not None) == (tier.swell is not None)
        assert scenario.describe()["deck_model"] == f"rao6:{HULLS[tier.hull].hull_id}"
        assert scenario.vessel.deck_offset == HULLS[tier.hull].deck_height
        x, y, _ = scenario.start.position
        assert tier.start_distance[0] <= math.hypot(x, y) <= tier.start_distance[1]
    assert raw.briefing().scenario is None  # briefed without the sea: a sensor world
    env.close()


def test_seed_ranges_are_disjoint():
    assert max(shiplanding_env.tiers.TRAIN_SEEDS) < DEV_SEED < REPORT_SEED
    assert [benchmark.seed_role(s) for s in (REPORT_SEED, DEV_SEED, 7)] == ["report", "dev", "held-out"]


# --- the leaderboard from rows -------------------------------------------------------------------------


def _row(controller, success, time=10.0, heave_rate=0.1, tilt_rate=0.05, outcome="held", touched=True,
         reason="touchdown"):
    return {"controller": controller, "success": success, "touched_deck": touched, "outcome": outcome,
            "termination_reason": reason, "time_to_land": time if touched else math.nan,
            "impact_velocity": -0.3 if touched else math.nan, "deck_heave_rate": heave_rate,
            "deck_tilt_rate": tilt_rate}


def test_the_score_success_quiescence_and_outcomes_follow_their_definitions():
    rows = [_row("a", True, time=0.0), _row("a", True, time=60.0, heave_rate=-0.3),
            _row("a", False, outcome="slid", tilt_rate=0.2),
            _row("a", False, touched=False, outcome="", reason="water")]
    entry = benchmark.controller_entry("a", rows)
    assert entry["score"] == pytest.approx(100.0 * (1.0 + 0.5) / 4)
    assert entry["successes"] == 2 and entry["success_rate"] == 0.5
    low, high = entry["success_ci95"]
    assert 0.15 < low < 0.5 < high < 0.85  # Wilson, 2 of 4
    assert entry["touchdowns"] == 3 and entry["quiescent_touchdown_rate"] == pytest.approx(1 / 3)
    assert entry["median_impact_speed"] == pytest.approx(0.3) and entry["median_time_to_land"] == pytest.approx(30.0)
    assert entry["outcomes"] == {"held": 2, "slid": 1, "water": 1}
    none = benchmark.controller_entry("b", [_row("b", False, touched=False, outcome="", reason="time_limit")])
    assert none["score"] == 0.0 and none["quiescent_touchdown_rate"] is None and none["median_time_to_land"] is None


# --- the command --------------------------------------------------------------------------------------


@pytest.mark.parametrize("argv, named", [
    (["--tiers", "stormy"], r"--tiers: unknown name\(s\) \['stormy'\]"),
    (["--tiers", ","], "--tiers is empty"),
    (["--tiers", "calm,calm"], "--tiers lists a name twice"),
    (["--controllers", "pilot"], r"--controllers: unknown name\(s\) \['pilot'\]"),
    (["--episodes", "0"], r"expected an integer in \[1, "),
    (["--controllers", "nmpc", "--tiers", "calm"], "needs the true scenario"),
])
def test_bad_flags_are_refused_before_any_work(tmp_path, capsys, argv, named):
    with pytest.raises(SystemExit) as raised:
        benchmark.main([*argv, "--out", str(tmp_path / "b")])
    assert raised.value.code == 2
    assert re.search(named, capsys.readouterr().err)
    assert not (tmp_path / "b").exists()


def test_a_tier_folder_of_another_run_is_refused_before_any_tier_runs(tmp_path, capsys):
    """The rough tier's folder holds a run of other flags: refused at once, so the calm tier (run first) is not
    started either."""
    rough = tmp_path / "rough"
    rough.mkdir()
    (rough / "run.json").write_text(json.dumps({"controllers": ["robust-nmpc"], "suite": "tier-rough",
                                                "condition": "tier-rough", "episodes": 5, "seed": 1}))
    argv = ["--tiers", "calm,rough", "--controllers", "robust-nmpc", "--episodes", "2", "--out", str(tmp_path)]
    for extra in ([], ["--resume"]):
        with pytest.raises(SystemExit) as raised:
            benchmark.main([*argv, *extra])
        assert raised.value.code == 2
        assert str(rough) in capsys.readouterr().err
    assert not (tmp_path / "calm").exists()


def test_report_only_needs_a_run_there(tmp_path, capsys):
    with pytest.raises(SystemExit):
        benchmark.main(["--tiers", "calm", "--report-only", "--out", str(tmp_path)])
    assert "tier 'calm' has not run there" in capsys.readouterr().err


@pytest.mark.slow
def test_the_command_runs_a_tier_and_writes_a_v1_leaderboard(tmp_path):
    """Two report episodes of the calm tier with the robust NMPC, on one worker: the tier's evaluation folder,
    then leaderboard.json (schema v1) and the page from its rows; --report-only rewrites them from the rows."""
    out, page = tmp_path / "bench", tmp_path / "leaderboard.md"
    argv = ["--tiers", "calm", "--controllers", "robust-nmpc", "--episodes", "2", "--jobs", "1", "--out", str(out),
            "--page", str(page), "--no-progress"]
    assert benchmark.main(argv) == 0
    header = (out / "calm" / "episodes.csv").read_text().splitlines()[0].split(",")
    assert header[:-1] == list(EPISODE_COLUMNS) and "outcome" in header and "u10" in header
    board = json.loads((out / "leaderboard.json").read_text())
    assert (board["schema"], board["version"], board["seed"], board["seed_role"]) == (
        "shiplanding-leaderboard", "v1", REPORT_SEED, "report")
    assert board["episodes_per_controller"] == 2 and board["time_limit_s"] == 60.0
    assert set(board) == {"schema", "version", "created", "command", "seed", "seed_role", "episodes_per_controller",
                          "time_limit_s", "score_formula", "quiescent", "tiers"}
    (tier,) = board["tiers"]
    assert (tier["tier"], tier["id"], tier["suite"], tier["condition"]) == ("calm", "ShipLanding-Calm-v1",
                                                                            "tier-calm", "tier-calm")
    assert tier["run_command"] == board["command"] == "shiplanding-benchmark " + " ".join(argv)
    (entry,) = tier["controllers"]
    assert set(entry) == {"controller", "episodes", "successes", "success_rate", "success_ci95", "score",
                          "touchdowns", "quiescent_touchdown_rate", "median_impact_speed", "median_time_to_land",
                          "outcomes"}
    assert entry["controller"] == "robust-nmpc" and entry["episodes"] == 2 == sum(entry["outcomes"].values())
    assert 0.0 <= entry["score"] <= 100.0
    text = page.read_text()
    assert text == (out / "leaderboard.md").read_text()
    assert "Report episodes (suite seed 2000000)" in text and "| robust-nmpc |" in text
    rows = (out / "calm" / "episodes.csv").read_bytes()
    (out / "leaderboard.json").unlink()
    assert benchmark.main(["--tiers", "calm", "--report-only", "--out", str(out)]) == 0
    again = json.loads((out / "leaderboard.json").read_text())
    assert again["tiers"] == board["tiers"] and (out / "calm" / "episodes.csv").read_bytes() == rows
    assert again["command"].endswith("--report-only --out " + str(out))  # wrote it; run_command ran the episodes


# --- training on a tier id with the id alone -------------------------------------------------------


def _snippet(name: str) -> tuple[int, str]:
    text = PAGE.read_text()
    match = re.search(rf"<!-- snippet: {name} -->\n```\w+\n(.*?)^```\n<!-- /snippet -->", text, re.S | re.M)
    assert match, f"{PAGE.name} has no snippet {name!r}"
    return text.count("\n", 0, match.start(1)), match.group(1)


def test_own_controller_snippet_puts_a_registered_controller_on_the_leaderboard(monkeypatch, tmp_path):
    """The page's snippet, on two calm episodes of its controller alone, in this process (--jobs 1)."""
    from shiplanding import controllers

    line, code = _snippet("own_controller")
    code, count = re.subn(r"^EPISODES = .*$", "EPISODES = 2", code, flags=re.M)
    assert count == 1
    code, count = re.subn(r'"level-hover,robust-nmpc"', '"level-hover", "--tiers", "calm", "--jobs", "1", '
                                                        '"--no-progress"', code)
    assert count == 1
    monkeypatch.chdir(tmp_path)
    try:
        exec(compile("\n" * line + code, str(PAGE), "exec"), {})
        board = json.loads((tmp_path / "results" / "mine" / "leaderboard.json").read_text())
    finally:
        controllers.base._REGISTRY.pop("level-hover", None)
    (entry,) = board["tiers"][0]["controllers"]
    assert entry["controller"] == "level-hover" and entry["episodes"] == 2 and entry["successes"] == 0
    assert entry["score"] == 0.0 and board["seed_role"] == "report"


def test_sb3_snippet_trains_on_a_tier_id(monkeypatch, tmp_path):
    line, code = _snippet("sb3")
    code, count = re.subn(r"^TOTAL_TIMESTEPS = .*$", "TOTAL_TIMESTEPS = 256", code, flags=re.M)
    assert count == 1
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile("\n" * line + code, str(PAGE), "exec"), namespace)
    model, env = namespace["model"], namespace["env"]
    assert env.spec.id == "ShipLanding-Calm-Attitude-v1" and model.num_timesteps >= 256
    assert torch.get_num_threads() == 1


def test_cleanrl_snippet_names_a_tier_id_that_its_env_stack_steps():
    _, command = _snippet("cleanrl")
    env_id = re.fullmatch(r"python ppo_continuous_action.py --env-id (\S+)\n", command).group(1)
    envs = gym.vector.SyncVectorEnv([lambda: gym.wrappers.ClipAction(gym.wrappers.RecordEpisodeStatistics(
        gym.wrappers.FlattenObservation(gym.make(env_id)))) for _ in range(2)],
        autoreset_mode=gym.vector.AutoresetMode.SAME_STEP)
    obs, _ = envs.reset(seed=3)
    rng = np.random.default_rng(0)
    for _ in range(100):
        obs, reward, terminated, truncated, info = envs.step(rng.normal(size=(2, 4)).astype(np.float32))
        assert np.all(np.isfinite(obs)) and np.all(np.isfinite(reward))
    envs.close()


@pytest.mark.slow
def test_rl_zoo3_snippet_trains_on_a_tier_id(tmp_path):
    pytest.importorskip("rl_zoo3")
    _, code = _snippet("rl_zoo3")
    command = code.strip() + (" -n 256 --eval-freq 128 --eval-episodes 1 --verbose 0"
                              " --hyperparams n_envs:2 n_steps:64 batch_size:64 n_epochs:1")
    command = command.replace("train/rl_zoo3/ppo.yml", str(ROOT / "train" / "rl_zoo3" / "ppo.yml"))
    path = f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"
    result = subprocess.run(["bash", "-c", command], cwd=tmp_path, env={**os.environ, "OMP_NUM_THREADS": "1",
                            "PATH": path}, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert (tmp_path / "logs" / "ppo" / "ShipLanding-Calm-Attitude-v1_1" / "evaluations.npz").is_file()
