"""ShipLanding-v0 is the paper's benchmark bit for bit: outputs recorded before the refactor are reproduced.

The recorded data and how they were made: ``tests/golden_v0.py``.
"""

import json

import numpy as np
import pytest
from golden_v0 import (
    JSON,
    LANDING_KEYS,
    MODES,
    NMPC_SEEDS,
    NPZ,
    PPO_SEEDS,
    action_sequence,
    controller_runs,
    native_env,
    sync_env,
    vector_rollout,
)

import shiplanding_env  # noqa: F401

GOLDEN = np.load(NPZ)
META = json.loads(JSON.read_text())


def _assert_landings_equal(got, want, atol):
    assert len(got) == len(want)
    for g, w in zip(got, want):
        for key, a, b in zip(LANDING_KEYS, g, w):
            if isinstance(b, bool):
                assert a == b, key
            else:
                assert a == pytest.approx(b, abs=atol), key


@pytest.mark.parametrize("make", [sync_env, native_env], ids=["single_envs", "native_vector_env"])
@pytest.mark.parametrize("mode", MODES)
def test_rollouts_reproduce_the_recorded_v0(mode, make):
    out = vector_rollout(make(mode), action_sequence(mode))
    np.testing.assert_allclose(out["obs"], GOLDEN[f"{mode}_obs"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(out["rewards"], GOLDEN[f"{mode}_rewards"], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(out["terminated"], GOLDEN[f"{mode}_terminated"])
    np.testing.assert_array_equal(out["truncated"], GOLDEN[f"{mode}_truncated"])
    recorded = META["rollouts"][mode]
    assert out["reasons"] == recorded["reasons"]
    assert [l[:2] for l in out["landings"]] == [l[:2] for l in recorded["landings"]]
    _assert_landings_equal([l[2:] for l in out["landings"]], [l[2:] for l in recorded["landings"]], 1e-12)


def test_nmpc_reproduces_the_recorded_actions_and_landings():
    runs = controller_runs("nmpc", NMPC_SEEDS)
    for got, want in zip(runs, META["nmpc"], strict=True):
        assert got["termination_reason"] == want["termination_reason"]
        np.testing.assert_allclose(got["actions"], want["actions"], rtol=0, atol=1e-7)
        _assert_landings_equal([got["landing"]], [want["landing"]], 1e-8)


def test_shipped_ppo_agent_reproduces_the_recorded_landings():
    runs = controller_runs("ppo", PPO_SEEDS)
    assert [r["termination_reason"] for r in runs] == [r["termination_reason"] for r in META["ppo"]]
    for got, want in zip(runs, META["ppo"], strict=True):
        if want["landing"] is not None:
            _assert_landings_equal([got["landing"]], [want["landing"]], 1e-9)
