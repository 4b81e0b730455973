"""A trained PPO agent (stable-baselines3) as a controller, and its on-disk format.

An agent is a folder with ``model.zip`` (SB3 PPO), ``vecnormalize.pkl`` (the observation
normalisation statistics, SB3 ``VecNormalize``) and ``agent.json`` (format tag, the env
id and ``env_kwargs`` it was trained with, and how it was trained). Loading it
reproduces the policy exactly. The shipped agents (:data:`SHIPPED_AGENTS`) live in ``controllers/ppo_agent/``
and ``controllers/ppo_random_agent/`` (the paper's privileged observation) and
``controllers/ppo_sensors_agent/`` (the sensor observation).

The agent's world (its env id's registered arguments, then its ``env_kwargs``) fixes the observation it
reads and the action mode it writes. A policy trained on a stack of the last ``frame_stack`` observations
(SB3 ``VecFrameStack`` over the normalised observations, as rl-zoo3 stacks them) keeps that stack here, so
such a controller follows one episode at a time.
"""

from __future__ import annotations

import json
import pickle
import zipfile
from pathlib import Path

import gymnasium as gym
import numpy as np

from shiplanding.controllers.base import check_observation
from shiplanding_env import ENV_IDS, Briefing, Scenario, id_world
from shiplanding_env.briefing import as_briefing
from shiplanding_env.observation import OBSERVATIONS, ObservationSpec

AGENT_FORMAT = "shiplanding-ppo-agent"
AGENT_VERSION = 1
SHIPPED_AGENT = Path(__file__).with_name("ppo_agent")
SHIPPED_AGENTS = {"ppo": SHIPPED_AGENT, "ppo-random": Path(__file__).with_name("ppo_random_agent"),
                  "ppo-sensors": Path(__file__).with_name("ppo_sensors_agent")}
"""The shipped agents by controller name: the paper-distribution agent, the ``random``-suite agent (both read
the privileged paper observation) and the sensor agent (irregular seas, wind, mismatch)."""
ACTION_KEYS = ("action_mode", "normalize_actions")
"""The env arguments that fix what an action means: the controller's ``env_kwargs``."""
MODEL_FILE, NORMALIZATION_FILE, METADATA_FILE = "model.zip", "vecnormalize.pkl", "agent.json"


def save_agent(directory: str | Path, model, vec_normalize, metadata: dict) -> Path:
    """Write ``model``, its ``VecNormalize`` statistics and ``metadata`` to ``directory``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    model.save(directory / MODEL_FILE)
    if vec_normalize is not None:
        vec_normalize.save(str(directory / NORMALIZATION_FILE))
    info = {"format": AGENT_FORMAT, "version": AGENT_VERSION, **metadata,
            "normalized_observations": vec_normalize is not None}
    (directory / METADATA_FILE).write_text(json.dumps(info, indent=2, default=str))
    return directory


def _fail(path: Path, expected: str) -> ValueError:
    return ValueError(f"{path}: {expected}")


def agent_world(metadata: dict) -> dict:
    """The env arguments the agent was trained under: its env id's registered ones, then its ``env_kwargs``."""
    return id_world(str(metadata.get("env_id", "ShipLanding-v0")), metadata.get("env_kwargs"))


def agent_observation(metadata: dict) -> tuple[str, ObservationSpec, int]:
    """The observation mode the agent reads, its spec, and how many of the last observations it stacks."""
    mode = agent_world(metadata).get("observation", "paper")
    frames = (metadata.get("config") or {}).get("frame_stack", 1)
    if mode not in OBSERVATIONS or not (isinstance(frames, int) and frames >= 1):
        raise ValueError(f"agent metadata: observation {mode!r} / frame_stack {frames!r}; expected one of "
                         f"{sorted(OBSERVATIONS)} and a positive integer")
    return mode, OBSERVATIONS[mode], frames


def load_agent(directory: str | Path):
    """Load an agent folder; returns ``(model, normalizer_or_None, metadata)``.

    Raises ``ValueError`` naming the file when it is missing, truncated or not what an
    agent folder holds.
    """
    from stable_baselines3 import PPO

    directory = Path(directory)
    meta_path = directory / METADATA_FILE
    if not meta_path.is_file():
        raise _fail(meta_path, f"missing; expected an agent folder with {MODEL_FILE}, {NORMALIZATION_FILE}, "
                               f"{METADATA_FILE} (as written by shiplanding-train)")
    try:
        metadata = json.loads(meta_path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise _fail(meta_path, f"not valid JSON ({err}); expected agent metadata") from None
    if not isinstance(metadata, dict) or metadata.get("format") != AGENT_FORMAT:
        raise _fail(meta_path, f"not a {AGENT_FORMAT!r} metadata file")
    if metadata.get("version") != AGENT_VERSION:
        raise _fail(meta_path, f"agent format version {metadata.get('version')!r}, expected {AGENT_VERSION}")
    model_path = directory / MODEL_FILE
    if not model_path.is_file():
        raise _fail(model_path, "missing; expected a stable-baselines3 PPO model")
    if not zipfile.is_zipfile(model_path):
        raise _fail(model_path, "not a zip archive (truncated or foreign file); expected a stable-baselines3 PPO model")
    try:
        model = PPO.load(model_path, device="cpu")
    except Exception as err:  # SB3 raises many kinds for a damaged archive
        reason = f"{type(err).__name__}: {err}"
        raise _fail(model_path, f"cannot be loaded as a stable-baselines3 PPO model ({reason})") from None
    try:
        mode, spec, frames = agent_observation(metadata)
    except ValueError as err:
        raise _fail(meta_path, str(err)) from None
    if model.observation_space.shape != (spec.size * frames,) or model.action_space.shape != (4,):
        raise _fail(model_path, f"spaces {model.observation_space.shape} -> {model.action_space.shape} do not match "
                                f"the agent's env ({frames} x {spec.size} {mode!r} observations,) -> (4,)")
    normalizer = None
    if metadata.get("normalized_observations", True):
        norm_path = directory / NORMALIZATION_FILE
        if not norm_path.is_file():
            raise _fail(norm_path, "missing; expected the VecNormalize statistics saved with the model")
        try:
            with open(norm_path, "rb") as f:
                normalizer = pickle.load(f)
            _ = normalizer.obs_rms.mean, normalizer.obs_rms.var, normalizer.clip_obs, normalizer.epsilon
        except Exception as err:
            raise _fail(norm_path, f"not a VecNormalize file ({type(err).__name__}: {err})") from None
        if np.shape(normalizer.obs_rms.mean) != (spec.size,):
            raise _fail(norm_path, f"statistics of shape {np.shape(normalizer.obs_rms.mean)}, "
                                   f"expected ({spec.size},)")
    return model, normalizer, metadata


class PPOController:
    """Deterministic policy of a saved PPO agent, behind the controller interface.

    ``env_kwargs`` (the action arguments of the agent's world, e.g. ``{"action_mode": "attitude"}``) say
    which action mode the returned actions are for; the rollout and the evaluation harness build the env
    with them, on the same physical scenarios. The observation mode is the agent's too: ``reset`` refuses an
    env whose briefing names another (the sensor agent in a privileged world, or the reverse).
    """

    def __init__(self, path: str | Path | None = None) -> None:
        self.path = Path(path) if path is not None else SHIPPED_AGENT
        self.model, normalizer, self.metadata = load_agent(self.path)
        world = agent_world(self.metadata)
        self.env_kwargs = {k: world[k] for k in ACTION_KEYS if k in world}
        self.observation, self.spec, self.frame_stack = agent_observation(self.metadata)
        if normalizer is None:
            self._mean, self._scale = np.zeros(self.spec.size), np.ones(self.spec.size)
            self._clip = np.inf
        else:
            rms = normalizer.obs_rms
            self._mean = np.asarray(rms.mean, dtype=np.float64)
            self._scale = 1.0 / np.sqrt(np.asarray(rms.var, dtype=np.float64) + normalizer.epsilon)
            self._clip = float(normalizer.clip_obs)
        self._stack: np.ndarray | None = None
        self.briefing: Briefing | None = None

    @property
    def env_id(self) -> str:
        """The registered id that alone makes an env the agent acts in, for tools that take only an id: its
        world's, the reward weights and then the scenario sampler aside, which shape training but not what
        the agent reads or writes (``ShipLanding-Attitude-v0`` for the paper agent, trained as ShipLanding-v0
        with ``action_mode="attitude"``, and for ``ppo-random``, trained there on the random sampler)."""
        world = {k: v for k, v in agent_world(self.metadata).items() if k != "reward_weights"}
        for ignored in ((), ("scenario_sampler",)):
            mine = {k: v for k, v in world.items() if k not in ignored}
            for env_id, kwargs in ENV_IDS.items():
                if {k: v for k, v in kwargs.items() if k not in ignored} == mine:
                    return env_id
        return str(self.metadata.get("env_id", "ShipLanding-v0"))

    def make_env(self, **kwargs) -> gym.Env:
        """The env the agent was trained in (its id and ``env_kwargs``), plus ``kwargs``."""
        fixed = dict(self.metadata.get("env_kwargs", {}))
        clash = sorted(set(kwargs) & set(fixed))
        if clash:
            raise ValueError(f"make_env: {clash} are fixed by the agent ({fixed}); pass other kwargs only")
        return gym.make(str(self.metadata.get("env_id", "ShipLanding-v0")), **fixed, **kwargs)

    def reset(self, briefing: Briefing | Scenario) -> None:
        """Check the env against the agent and start a new episode (an empty observation stack).

        Raises ``ValueError`` when the briefing says the env's action space or observation is not the
        agent's (the shipped agent in ShipLanding-v0's torques would score 0 %).
        """
        briefing = as_briefing(briefing)
        briefing.require_action_space("PPOController", self.env_kwargs)
        briefing.require_observation("PPOController", self.observation)
        self.briefing = briefing
        self._stack = None

    def diagnostics(self) -> dict:
        return {}

    def normalize(self, observation: np.ndarray) -> np.ndarray:
        """The observation as the policy saw it in training (VecNormalize's formula)."""
        return np.clip((observation - self._mean) * self._scale, -self._clip, self._clip).astype(np.float32)

    def _stacked(self, normalized: np.ndarray) -> np.ndarray:
        """The last ``frame_stack`` normalised observations, oldest first, zeros before the episode's first
        (``VecFrameStack``'s layout)."""
        if self._stack is None:
            self._stack = np.zeros(self.spec.size * self.frame_stack, dtype=np.float32)
        self._stack = np.roll(self._stack, -self.spec.size)
        self._stack[-self.spec.size:] = normalized
        return self._stack.copy()

    def act(self, observation: np.ndarray) -> np.ndarray:
        """The deterministic action for one observation, or actions (n, 4) for a batch (n, size) where the
        policy reads one observation (stateless: one controller can serve many envs). An agent that stacks
        observations follows one episode from ``reset``."""
        observation = check_observation("PPOController", observation, batch=self.frame_stack == 1, spec=self.spec)
        normalized = self.normalize(observation)
        if self.frame_stack > 1:
            normalized = self._stacked(normalized)
        action, _ = self.model.predict(normalized, deterministic=True)
        return np.asarray(action, dtype=np.float64)
