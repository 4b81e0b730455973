"""Native vectorised ShipLanding-v0: one compiled call advances every episode.

``gymnasium.make_vec("ShipLanding-v0", num_envs=N, vectorization_mode="vector_entry_point")``
returns :class:`ShipLandingVectorEnv`. It has the semantics of N single envs in a
``SyncVectorEnv`` (Gymnasium 1.x autoreset, next-step by default; sub-env ``i`` seeded
with ``seed + i``; the ``TimeLimit`` of the registration), and the same observations,
rewards, terminations and truncations to round-off (a test holds them equal).

Differences from ``SyncVectorEnv`` of single envs: ``infos`` carry only what ended
(``termination_reason`` and ``landing``, with Gymnasium's ``_key`` masks; under
``final_info`` in the ``SAME_STEP`` mode, next to ``final_obs``), not the per-step
``time``/``applied_action`` of every env; no rendering; resets always sample the paper
distribution (no ``scenario_sampler`` or ``options["scenario"]``). The states are
``env.states`` (N, 12), the times ``env.times`` and episode ``i``'s scenario
``env.scenario(i)``. From 64 envs on the step runs on all numba threads.
"""

from __future__ import annotations

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from shiplanding_env import simulator as sim
from shiplanding_env.env import (
    _OBS_HIGH,
    _OBS_LOW,
    ATTITUDE_GAINS,
    CRASH_PENALTY,
    TIME_PENALTY,
    WATER_PENALTY,
    ShipLandingEnv,
    landing_reward,
)
from shiplanding_env.landing import landing_report
from shiplanding_env.scenario import PAPER_SAMPLE_SIZE, Scenario, paper_scenario_from_uniforms

PARALLEL_THRESHOLD = 64
"""From this many envs on, the step runs on all numba threads."""
_DRAWS_PER_REFILL = 64  # scenarios' worth of uniforms drawn from a sub-env's generator at once
# An ended env's reason code: its limit code (1-4), or one of these two for a contact.
_TOUCHDOWN, _WATER = len(sim.LIMIT_REASONS) + 1, len(sim.LIMIT_REASONS) + 2
_REASONS = np.array([None] + [sim.LIMIT_REASONS[k] for k in sorted(sim.LIMIT_REASONS)] + ["touchdown", "water"],
                    dtype=object)
_END_PENALTIES = np.array([0.0] + [CRASH_PENALTY] * len(sim.LIMIT_REASONS) + [0.0, WATER_PENALTY])


class ShipLandingVectorEnv(VectorEnv):
    """N ShipLanding-v0 episodes stepped together by compiled code (parallel over envs).

    Parameters are those of :class:`~shiplanding_env.env.ShipLandingEnv` (except
    ``render_mode`` and ``scenario_sampler``), plus ``num_envs``, ``max_episode_steps``
    (300, the registered time limit) and ``autoreset_mode`` (``NEXT_STEP`` as in
    Gymnasium's default, or ``SAME_STEP``, which puts ``final_obs``/``final_info`` in infos).
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int, max_episode_steps: int = 300, control_period: float = 0.1,
                 substeps: int = 5, quadrotor=None, thresholds=None, normalize_actions: bool = False,
                 action_mode: str = "torques", autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
                 render_mode: str | None = None) -> None:
        if not (isinstance(num_envs, (int, np.integer)) and num_envs >= 1):
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        if not (isinstance(max_episode_steps, (int, np.integer)) and max_episode_steps >= 1):
            raise ValueError(f"max_episode_steps must be a positive integer, got {max_episode_steps!r}")
        if render_mode is not None:
            raise ValueError(f"the native vector env does not render; got render_mode={render_mode!r}")
        try:
            autoreset_mode = AutoresetMode(autoreset_mode)
        except ValueError:
            raise ValueError(f"autoreset_mode must be NextStep or SameStep, got {autoreset_mode!r}") from None
        if autoreset_mode == AutoresetMode.DISABLED:
            raise ValueError("autoreset_mode Disabled is not supported; use NextStep or SameStep")
        # One single env holds the validated configuration, spaces and constants.
        self._single = ShipLandingEnv(control_period=control_period, substeps=substeps, quadrotor=quadrotor,
                                      thresholds=thresholds, normalize_actions=normalize_actions,
                                      action_mode=action_mode)
        self.num_envs = int(num_envs)
        self.max_episode_steps = int(max_episode_steps)
        self.autoreset_mode = autoreset_mode
        self.metadata = {**self.metadata, "autoreset_mode": autoreset_mode}
        self.single_observation_space = self._single.observation_space
        self.single_action_space = self._single.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = None

        n = self.num_envs
        self.states = np.zeros((n, 12))
        self.times = np.zeros(n)
        self._seas = np.zeros((n, sim.SEA_SIZE))
        self._template = sim.sea_array(Scenario(), self._single.quadrotor)
        self._obs = np.zeros((n, sim.OBS_SIZE), dtype=np.float32)
        self._potentials = np.zeros(n)
        self._rewards = np.zeros(n)
        self._applied = np.zeros((n, 4))
        self._work = np.zeros((n, sim.WORK_SIZE))
        self._contacts = np.zeros(n, dtype=np.int64)
        self._limit_codes = np.zeros(n, dtype=np.int64)
        self._steps = np.zeros(n, dtype=np.int64)
        self._terminated = np.zeros(n, dtype=bool)
        self._truncated = np.zeros(n, dtype=bool)
        self._autoreset = np.zeros(n, dtype=bool)
        self._uniforms = np.zeros((n, PAPER_SAMPLE_SIZE))  # draws behind each env's current scenario
        self._draws = np.zeros((n, _DRAWS_PER_REFILL, PAPER_SAMPLE_SIZE))  # the next scenarios' draws
        self._cursor = np.full(n, _DRAWS_PER_REFILL, dtype=np.int64)  # next unused row of _draws
        parallel = n >= PARALLEL_THRESHOLD
        self._step_kernel = sim.batch_step if parallel else sim.batch_step_serial
        self._reset_kernel = sim.batch_reset if parallel else sim.batch_reset_serial
        self._rngs: list[np.random.Generator] | None = None

    # --- episodes ------------------------------------------------------------------------------
    def scenario(self, index: int) -> Scenario:
        """The Scenario sub-env ``index`` is running (built on demand)."""
        return paper_scenario_from_uniforms(self._uniforms[index].tolist())

    def _refill_draws(self, indices: np.ndarray) -> None:
        """Draw the next scenarios' uniforms for the envs of ``indices`` that have used theirs up.

        Blocks of ``rng.random`` from each sub-env's generator: the same stream as the single
        env's ``rng.random(12)`` per reset.
        """
        for i in indices[self._cursor[indices] >= _DRAWS_PER_REFILL]:
            self._rngs[i].random(out=self._draws[i])
            self._cursor[i] = 0

    def _reset_envs(self, indices: np.ndarray) -> None:
        self._refill_draws(indices)
        single = self._single
        self._reset_kernel(indices, self._draws, self._cursor, self._uniforms, self._template, self.states,
                           self.times, self._seas, _OBS_LOW, _OBS_HIGH, single._limits, self._obs,
                           self._potentials, self._steps)

    def reset(self, *, seed: int | list | None = None, options: dict | None = None):
        if options:
            raise ValueError(f"the native vector env takes no reset options, got {sorted(options)}")
        n = self.num_envs
        if seed is None:
            seeds = [None] * n
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(n)]
        else:
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f"seed list must have num_envs={n} entries, got {len(seeds)}")
        if self._rngs is None or seed is not None:
            self._rngs = [seeding.np_random(s)[0] for s in seeds]
            self._cursor[:] = _DRAWS_PER_REFILL
        self._reset_envs(np.arange(n))
        self._autoreset[:] = False
        return self._obs.copy(), {}

    def step(self, actions):
        if self._rngs is None:
            raise RuntimeError("step() called before reset()")
        actions = np.asarray(actions, dtype=np.float64)
        if actions.shape != (self.num_envs, 4):
            raise ValueError(f"actions must have shape ({self.num_envs}, 4), got {actions.shape}")
        if not np.isfinite(actions).all():
            bad = np.flatnonzero(~np.isfinite(actions).all(axis=1))
            raise ValueError(f"actions must be finite; rows {bad.tolist()} are not")
        single = self._single
        if single.normalize_actions:
            actions = single._action_offset + single._action_scale * actions
        restart = self._autoreset  # next-step autoreset: these envs restart instead of stepping
        exhausted = np.flatnonzero(restart & (self._cursor >= _DRAWS_PER_REFILL))
        if len(exhausted):
            self._refill_draws(exhausted)
        self._step_kernel(restart, self._draws, self._cursor, self._uniforms, self._template, self.states,
                          self.times, actions, self._applied, single._constants, single._mix, single._mix_inv,
                          single._w_lo, single._w_hi, self._seas, single.substeps, single._h, single._mode,
                          ATTITUDE_GAINS, _OBS_LOW, _OBS_HIGH, single._limits, self._obs, self._potentials,
                          self._rewards, self._contacts, self._limit_codes, self._steps, self.max_episode_steps,
                          self._terminated, self._truncated, TIME_PENALTY, self._work)
        terminated, truncated = self._terminated.copy(), self._truncated.copy()
        rewards = self._rewards.copy()
        infos: dict = {}
        if terminated.any():
            infos = self._ending_infos(terminated, rewards)
        done = terminated | truncated
        if self.autoreset_mode == AutoresetMode.SAME_STEP:
            finished = np.flatnonzero(done)
            if len(finished):  # as SyncVectorEnv: the ending step's infos go under final_info
                infos = {"final_obs": np.where(done[:, None], self._obs, 0.0).astype(np.float32),
                         "_final_obs": done.copy(), "final_info": infos, "_final_info": done.copy()}
                self._reset_envs(finished)
            self._autoreset[:] = False
        else:
            self._autoreset = done
        return self._obs.copy(), rewards, terminated, truncated, infos

    def _ending_infos(self, terminated: np.ndarray, rewards: np.ndarray) -> dict:
        """``termination_reason`` and touchdown ``landing`` figures for the envs that ended."""
        n = self.num_envs
        ended = np.flatnonzero(terminated)
        contacts = self._contacts[ended]
        codes = np.where(contacts == sim.CONTACT_DECK, _TOUCHDOWN,
                         np.where(contacts == sim.CONTACT_WATER, _WATER, self._limit_codes[ended]))
        reasons = np.full(n, None, dtype=object)
        reasons[ended] = _REASONS[codes]
        rewards[ended] -= _END_PENALTIES[codes]  # a touchdown's reward is its landing report's
        touchdowns = ended[codes == _TOUCHDOWN]
        landing_rows: dict[int, dict] = {}
        for i in touchdowns:
            landing = landing_report(self.states[i], self.times[i], self.scenario(int(i)),
                                     self._single.quadrotor, self._single.thresholds)
            landing_rows[int(i)] = landing
            rewards[i] += landing_reward(landing)
        infos = {"termination_reason": reasons, "_termination_reason": terminated.copy()}
        if landing_rows:
            landed = np.zeros(n, dtype=bool)
            landed[list(landing_rows)] = True
            keys = next(iter(landing_rows.values())).keys()
            table = {}
            for key in keys:
                column = np.zeros(n, dtype=bool if key in ("on_pad", "success") else float)
                for i, row in landing_rows.items():
                    column[i] = row[key]
                table[key] = column
                table[f"_{key}"] = landed.copy()
            infos["landing"] = table
            infos["_landing"] = landed
        return infos

