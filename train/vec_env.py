"""stable-baselines3 VecEnv over the native vectorised ShipLanding-v0 (thin adapter).

SB3 resets finished episodes in the same step and hands the last observation over in
``info["terminal_observation"]``; the native env does exactly that in its ``SAME_STEP``
autoreset mode, so the adapter only reshapes the infos into SB3's list of dicts.
"""

from __future__ import annotations

import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from shiplanding_env.vector import ShipLandingVectorEnv


class NativeVecEnv(VecEnv):
    """SB3 view of :class:`~shiplanding_env.vector.ShipLandingVectorEnv`."""

    def __init__(self, num_envs: int, seed: int | None = None, **env_kwargs) -> None:
        self.env = ShipLandingVectorEnv(num_envs, autoreset_mode=AutoresetMode.SAME_STEP, **env_kwargs)
        super().__init__(num_envs, self.env.single_observation_space, self.env.single_action_space)
        self._seed = seed
        self._actions = None
        self._episode_returns = np.zeros(num_envs)
        self._episode_lengths = np.zeros(num_envs, dtype=np.int64)

    def reset(self):
        obs, _ = self.env.reset(seed=self._seed)
        self._seed = None  # later resets continue the sub-envs' streams
        self._episode_returns[:] = 0.0
        self._episode_lengths[:] = 0
        return obs

    def step_async(self, actions) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self):
        obs, rewards, terminated, truncated, infos = self.env.step(self._actions)
        self._episode_returns += rewards
        self._episode_lengths += 1
        dones = terminated | truncated
        out = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(dones):
            info = out[i]
            info["terminal_observation"] = infos["final_obs"][i]
            info["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
            info["episode"] = {"r": float(self._episode_returns[i]), "l": int(self._episode_lengths[i])}
            reason = infos["final_info"].get("termination_reason")
            if reason is not None and reason[i] is not None:
                info["termination_reason"] = reason[i]
            self._episode_returns[i] = 0.0
            self._episode_lengths[i] = 0
        return obs, rewards.astype(np.float32), dones, out

    def close(self) -> None:
        pass

    def seed(self, seed: int | None = None):
        self._seed = seed
        return [None if seed is None else seed + i for i in range(self.num_envs)]

    def get_attr(self, attr_name, indices=None):
        return [getattr(self.env, attr_name) for _ in self._indices(indices)]

    def set_attr(self, attr_name, value, indices=None) -> None:
        raise AttributeError(f"NativeVecEnv cannot set {attr_name!r} on sub-environments")

    def env_method(self, method_name, *args, indices=None, **kwargs):
        raise AttributeError(f"NativeVecEnv sub-environments have no method {method_name!r} to call")

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._indices(indices)]

    def _indices(self, indices):
        if indices is None:
            return range(self.num_envs)
        return [indices] if isinstance(indices, int) else indices
