"""Native vectorised ShipLanding-v0: one compiled call advances every episode.

``gymnasium.make_vec("ShipLanding-v0", num_envs=N, vectorization_mode="vector_entry_point")``
returns :class:`ShipLandingVectorEnv`. It has the semantics of N single envs in a
``SyncVectorEnv`` (Gymnasium 1.x autoreset, next-step by default; sub-env ``i`` seeded
with ``seed + i``; the ``TimeLimit`` of the registration), and the same observations,
rewards, terminations and truncations to round-off (a test holds them equal).

Any scenario sampler works (``scenario_sampler=``, as for the single env): each sub-env's
next scenario is prepared ahead from its own generator, in the order the single env would
draw it, and the compiled step swaps it in when the episode restarts. A
:class:`~shiplanding_env.samplers.UniformScenarioSampler` is prepared from blocks of
uniforms, every env that needs its next ones in one ``fill`` call (the paper sampler and the
sea-state sampler in compiled code), and its Scenario is built only when asked for
(``env.scenario(i)``, a touchdown's landing report, a disturbance's reset); any other sampler
in Python, one ``sample`` call per episode.
Disturbances are reset per env (Python), with the same per-env generators; per step only the hooks a
disturbance overrides (:meth:`~shiplanding_env.disturbances.Disturbance.per_step`) run in Python, per env: the
wind, its gusts and the airframe are world data the compiled step reads.

Differences from ``SyncVectorEnv`` of single envs: ``infos`` carry only what ended
(``termination_reason`` and ``landing``, with Gymnasium's ``_key`` masks; under
``final_info`` in the ``SAME_STEP`` mode, next to ``final_obs``), not the per-step
``time``/``applied_action``/``reward_terms`` of every env (building them per step cost a
fifth of the step at N = 1); no rendering;
no ``options["scenario"]``. With ``touchdown="contact"`` the contact phases of every touchdown of a
step run in one compiled call (over numba's threads from 64 envs and 2 touchdowns in a step on), and
``infos["landing"]`` holds the contact judgement's fields too (``outcome`` an object array of names, None
where no touchdown).
The states are ``env.states`` (N, 12), the times
``env.times`` and episode ``i``'s scenario ``env.scenario(i)``. From 64 envs on the step
runs on all numba threads.
"""

from __future__ import annotations

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from shiplanding_env import simulator as sim
from shiplanding_env.contact import RESULT_SIZE
from shiplanding_env.contact import compiled as contact_kernels
from shiplanding_env.disturbances import (
    airframe_deviations,
    disturbance_rng,
    disturbed_observation,
    wind_slot_values,
)
from shiplanding_env.dynamics import STATE_SIZE, WRENCH_SIZE
from shiplanding_env.env import ShipLandingEnv, contact_landing, real_array
from shiplanding_env.landing import CONTACT_FIELDS, LANDING_FIELDS, deck_landing
from shiplanding_env.reward import landing_reward, terminal_reward
from shiplanding_env.samplers import UniformScenarioSampler
from shiplanding_env.scenario import Scenario
from shiplanding_env.sea import DeckMotion
from shiplanding_env.sensors import episode_key, sensor_rng
from shiplanding_env.world import AIRFRAME_SLOTS, W_PAD_RADIUS, W_SENSOR_KEY, WIND_SLOTS, world_size

PARALLEL_THRESHOLD = 64
"""From this many envs on, the step runs on all numba threads."""
JUDGE_PARALLEL_THRESHOLD = 2
"""With ``touchdown="contact"`` and from :data:`PARALLEL_THRESHOLD` envs on: from this many touchdowns in one step
on, their contact phases (about 0.1 ms each) run on all numba threads (at 256 envs, 6 touchdowns a step, that
takes 76 us a touchdown on this project's 2-core machine, against 118 us on one thread)."""
_QUEUE_BLOCK = 64  # scenarios a compiled uniform sampler prepares per sub-env at once, unless it says (queue_block)
# An ended env's reason code: its limit code (1-4), or one of these for a contact and a state no longer finite.
_TOUCHDOWN, _WATER, _NON_FINITE = (len(sim.LIMIT_REASONS) + k for k in (1, 2, 3))
_REASONS = np.array([None] + [sim.LIMIT_REASONS[k] for k in sorted(sim.LIMIT_REASONS)]
                    + ["touchdown", "water", sim.NON_FINITE_REASON], dtype=object)
# The reason code of each contact code of the step, indexed by the code + _CONTACT_OFFSET; -1: none (no contact, or
# an action the env refused before the step), so the limit code decides.
_CONTACT_OFFSET = -min(sim.NON_FINITE, sim.INVALID_ACTION, sim.CONTACT_NONE)
_CONTACT_REASON = np.full(max(sim.CONTACT_DECK, sim.CONTACT_WATER) + _CONTACT_OFFSET + 1, -1)
_CONTACT_REASON[[sim.NON_FINITE + _CONTACT_OFFSET, sim.CONTACT_DECK + _CONTACT_OFFSET,
                 sim.CONTACT_WATER + _CONTACT_OFFSET]] = _NON_FINITE, _TOUCHDOWN, _WATER


def _checked_seed(seed, expected: str) -> int:
    """``seed`` as an int, refused as Gymnasium's single-env ``reset`` refuses it (TypeError if it is not an
    integer, ValueError if it is negative), with ``expected`` and the seed in the message."""
    if not isinstance(seed, (int, np.integer)):
        raise TypeError(f"{expected}, got {seed!r} ({type(seed).__name__})")
    if seed < 0:
        raise ValueError(f"{expected}, got {seed!r}")
    return int(seed)


class _ScenarioForReset:
    """The scenario of sub-env ``index`` as a disturbance's ``reset`` sees it: built only when it is asked for, and
    the weather straight from the episode's draws where the sampler has one (``sampler.weather(u)``, the function
    its scenario takes it from). :class:`~shiplanding_env.wind.DrydenWind` and the airframe read nothing of it,
    :class:`~shiplanding_env.wind.WeatherWind` (the benchmark tiers' wind) only the weather, so a vector reset of
    the sensor and tier worlds builds no Scenario per env (it was half of the tiers' step time at N = 256)."""

    def __init__(self, env: ShipLandingVectorEnv, index: int) -> None:
        self._env, self._index = env, index

    @property
    def weather(self):
        env = self._env
        if callable(getattr(env.sampler, "weather", None)):
            return env.sampler.weather(env._queue[4][self._index].tolist())
        return env.scenario(self._index).weather

    def __getattr__(self, name: str):
        return getattr(self._env.scenario(self._index), name)


class ShipLandingVectorEnv(VectorEnv):
    """N ShipLanding-v0 episodes stepped together by compiled code (parallel over envs).

    Parameters are those of :class:`~shiplanding_env.env.ShipLandingEnv` (except
    ``render_mode``), plus ``num_envs``, ``max_episode_steps`` (300, the registered time limit)
    and ``autoreset_mode`` (``NEXT_STEP`` as in Gymnasium's default, or ``SAME_STEP``, which
    puts ``final_obs``/``final_info`` in infos).
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int, max_episode_steps: int = 300,
                 autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP, render_mode: str | None = None,
                 **env_kwargs) -> None:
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
        # One single env validates the configuration and holds the spaces, the model and the sampler.
        self.config = ShipLandingEnv(**env_kwargs)
        self.num_envs = int(num_envs)
        self.max_episode_steps = int(max_episode_steps)
        self.autoreset_mode = autoreset_mode
        self.metadata = {**self.metadata, "autoreset_mode": autoreset_mode}
        self.single_observation_space = self.config.observation_space
        self.single_action_space = self.config.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = None
        self.sampler = self.config.scenario_sampler
        # Terminal reward by reason code (a touchdown's comes from its landing report).
        weights = self.config.reward_weights
        self._end_terms = np.array([0.0 if r in (None, "touchdown") else terminal_reward(r, None, weights)
                                    for r in _REASONS])
        self.disturbance = self.config.disturbance
        self._per_step = self.config._per_step

        n = self.num_envs
        size = world_size(self.sampler.max_components)
        self.states = np.zeros((n, STATE_SIZE))
        self.times = np.zeros(n)
        self._worlds = np.zeros((n, size))
        self._obs = np.zeros((n, self.config.observation_spec.size), dtype=np.float32)
        self._potentials = np.zeros(n)
        self._rewards = np.zeros(n)
        self._applied = np.zeros((n, 4))
        self._wrenches = np.zeros((n, WRENCH_SIZE))
        self._work = np.zeros((n, sim.WORK_SIZE))
        self._contacts = np.zeros(n, dtype=np.int64)
        self._limit_codes = np.zeros(n, dtype=np.int64)
        self._steps = np.zeros(n, dtype=np.int64)
        self._terminated = np.zeros(n, dtype=bool)
        self._truncated = np.zeros(n, dtype=bool)
        self._autoreset = np.zeros(n, dtype=bool)
        # Each env's next episodes, prepared ahead from its own generator in the order it would draw them:
        # a uniform sampler with its own (compiled) fill in blocks of _QUEUE_BLOCK scenarios (or its
        # queue_block), any other one scenario at a time; the tags of a uniform sampler's episode are its
        # draws. The compiled restart takes the next row of the queue, so a restart costs no Python.
        self._uniform = isinstance(self.sampler, UniformScenarioSampler)
        own_fill = self._uniform and type(self.sampler).fill is not UniformScenarioSampler.fill
        k = getattr(self.sampler, "queue_block", _QUEUE_BLOCK) if own_fill else 1
        tags = self.sampler.draws if self._uniform else 0
        self._queue = (np.zeros((n, k, size)), np.zeros((n, k, STATE_SIZE)), np.zeros((n, k, tags)),
                       np.full(n, k, dtype=np.int64), np.zeros((n, tags)))
        # The running episodes' scenarios: a uniform sampler's built from its tags when first asked for (None
        # until then), any other's as it was sampled.
        self._scenarios = np.full(n, None, dtype=object)
        self._next_scenarios: list = [None] * n
        parallel = n >= PARALLEL_THRESHOLD
        self._step_kernel = sim.batch_step if parallel else sim.batch_step_serial
        self._reset_kernel = sim.batch_reset if parallel else sim.batch_reset_serial
        # The contact judgement's kernels (touchdown="contact"): every touchdown of a step in one call, over
        # numba's threads (as the step is) when there are JUDGE_PARALLEL_THRESHOLD or more.
        self._judge_kernels = None
        if self.config.contact_judge is not None:
            kernels = contact_kernels()
            self._judge_kernels = (kernels["judge_batch_serial"],
                                   kernels["judge_batch" if parallel else "judge_batch_serial"])
        self._rngs: list[np.random.Generator] | None = None
        self._noise_rngs: list[np.random.Generator] | None = None
        self._sensor_rngs: list[np.random.Generator] | None = None

    # --- episodes ------------------------------------------------------------------------------
    def scenario(self, index: int) -> Scenario:
        """The Scenario sub-env ``index`` is running (for a uniform sampler built on the first call, from its draws)."""
        if self._uniform and self._scenarios[index] is None:
            self._scenarios[index] = self.sampler.from_uniforms(self._queue[4][index].tolist())
        return self._scenarios[index]

    def _refill(self, indices: np.ndarray) -> None:
        """Prepare the next episodes of each env of ``indices`` (whose queue is used up) from its generator."""
        queue_worlds, queue_states, queue_tags, cursors, _ = self._queue
        gear = self.config.quadrotor.gear_height
        rows = np.arange(queue_tags.shape[1])
        if self._uniform:  # rng.random(out=(K, draws)) is the stream of K calls of rng.random(draws)
            for i in indices:
                self._rngs[i].random(out=queue_tags[i])
            k = len(rows)  # one fill for every row of these envs' queues, seen as (N K, ...) arrays
            self.sampler.fill(queue_tags.reshape(-1, queue_tags.shape[2]),
                              queue_worlds.reshape(-1, queue_worlds.shape[2]), queue_states.reshape(-1, STATE_SIZE),
                              gear, (indices[:, None] * k + rows).ravel())
        for i in indices:
            if not self._uniform:
                scenario = self.sampler.sample(self._rngs[i])
                if len(scenario.sea.components()) > self.sampler.max_components:
                    raise ValueError(f"sampler {self.sampler!r} drew a sea of {len(scenario.sea.components())} "
                                     f"components, more than its max_components={self.sampler.max_components}")
                scenario.world_array(gear, queue_worlds[i, 0])
                queue_states[i, 0] = scenario.initial_state()
                self._next_scenarios[i] = scenario
            if self._sensor_rngs is not None:  # each episode's noise key, in the order the single env draws them
                for row in rows:
                    queue_worlds[i, row, W_SENSOR_KEY] = episode_key(self._sensor_rngs[i])
            cursors[i] = 0

    def _started(self, indices: np.ndarray) -> None:
        """Bookkeeping after the envs of ``indices`` started their next episodes; refill used-up queues."""
        if self._uniform:
            self._scenarios[indices] = None
        else:
            for i in indices:
                self._scenarios[i] = self._next_scenarios[i]
        if self.disturbance is not None:
            for i in indices:
                scenario = _ScenarioForReset(self, int(i)) if self._uniform else self.scenario(int(i))
                self.disturbance.reset(int(i), self._noise_rngs[i], scenario)
                self._worlds[i, AIRFRAME_SLOTS] = airframe_deviations(self.disturbance, int(i))
                self._worlds[i, WIND_SLOTS] = wind_slot_values(self.disturbance, int(i))
        cursors = self._queue[3]
        used_up = indices[cursors[indices] >= self._queue[0].shape[1]]
        if len(used_up):
            self._refill(used_up)

    def _reset_envs(self, indices: np.ndarray) -> None:
        self._reset_kernel(indices, self._queue, self._worlds, self.states, self.times, self.config.model,
                           self.config._obs_low, self.config._obs_high, self._obs, self._potentials, self._steps,
                           self._work)
        self._started(indices)

    def reset(self, *, seed: int | list | None = None, options: dict | None = None):
        if options:
            raise ValueError(f"the native vector env takes no reset options, got {sorted(options)}")
        n = self.num_envs
        if seed is None:
            seeds = [None] * n
        elif isinstance(seed, (list, tuple, range, np.ndarray)):
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f"seed list must have num_envs={n} entries, got {len(seeds)}")
            expected = f"each seed of the list {seed!r} must be None or an integer >= 0"
            seeds = [None if s is None else _checked_seed(s, expected) for s in seeds]
        else:
            first = _checked_seed(seed, f"seed must be None, an integer >= 0 or a list of num_envs={n} of them")
            seeds = [first + i for i in range(n)]
        everyone = np.arange(n)
        if self._rngs is None or seed is not None:
            self._rngs = [seeding.np_random(s)[0] for s in seeds]
            if self.disturbance is not None:
                self._noise_rngs = [disturbance_rng(rng) for rng in self._rngs]
            if self.config.sensors is not None:
                self._sensor_rngs = [sensor_rng(rng) for rng in self._rngs]
            self._refill(everyone)
        self._reset_envs(everyone)
        self._autoreset[:] = False
        return self._observations(), {}

    def _observations(self, indices: np.ndarray | None = None) -> np.ndarray:
        """The observations handed out (of ``indices``, default all), through the disturbance if any."""
        if indices is None and "observation" not in self._per_step:
            return self._obs.copy()
        indices = np.arange(self.num_envs) if indices is None else indices
        obs = self._obs[indices]
        if "observation" in self._per_step:
            for row, i in enumerate(indices):
                obs[row] = disturbed_observation(self.disturbance, int(i), obs[row], self.config._obs_low,
                                                 self.config._obs_high)
        return obs

    def step(self, actions):
        if self._rngs is None:
            raise RuntimeError("step() called before reset()")
        actions = real_array(actions, f"actions must be ({self.num_envs}, 4) finite numbers")
        if actions.shape != (self.num_envs, 4):
            raise ValueError(f"actions must have shape ({self.num_envs}, 4), got {actions.shape}")
        if not np.isfinite(actions).all():
            bad = np.flatnonzero(~np.isfinite(actions).all(axis=1))
            raise ValueError(f"actions must be finite; rows {bad.tolist()} are not")
        config = self.config
        if config.normalize_actions:  # huge finite requests saturate instead of overflowing the scaling
            actions = config.physical_action(np.clip(actions, -sim.ACTION_LIMIT, sim.ACTION_LIMIT))
        # (In physical units the kernel clamps each request to +-ACTION_LIMIT itself.)
        restart = self._autoreset  # next-step autoreset: these envs restart instead of stepping
        if self.disturbance is not None:
            self._wrenches[:] = 0.0  # the compiled step adds the wind's drag; Python hooks only where there are any
            hooks = self._per_step
            if "action" in hooks:
                actions = np.array(actions)
            for i in np.flatnonzero(~restart) if hooks & {"action", "wrench"} else ():
                if "action" in hooks:
                    disturbed = self.disturbance.action(int(i), actions[i])
                    if np.isnan(disturbed).any():
                        raise ValueError(f"the disturbance {self.disturbance!r} turned the action of env {i} into "
                                         f"{disturbed!r}")
                    actions[i] = np.clip(disturbed, -sim.ACTION_LIMIT, sim.ACTION_LIMIT)
                if "wrench" in hooks:
                    self.disturbance.wrench(int(i), self.times[i], self.states[i], self._wrenches[i])
        self._step_kernel(restart, self._queue, self._worlds, self.states, self.times,
                          actions, self._wrenches, self._applied, config.constants, config.model,
                          config._obs_low, config._obs_high, self._obs, self._potentials, self._rewards,
                          self._contacts, self._limit_codes, self._steps, self.max_episode_steps,
                          self._terminated, self._truncated,
                          config.reward_weights.time_penalty, self._work)
        if restart.any():
            self._started(np.flatnonzero(restart))
        terminated, truncated = self._terminated.copy(), self._truncated.copy()
        rewards = self._rewards.copy()
        infos: dict = {}
        if terminated.any():
            infos = self._ending_infos(terminated, rewards)
        done = terminated | truncated
        obs = self._observations()
        if self.autoreset_mode == AutoresetMode.SAME_STEP:
            finished = np.flatnonzero(done)
            if len(finished):  # as SyncVectorEnv: the ending step's infos go under final_info
                infos = {"final_obs": np.where(done[:, None], obs, 0.0).astype(np.float32),
                         "_final_obs": done.copy(), "final_info": infos, "_final_info": done.copy()}
                self._reset_envs(finished)
                obs[finished] = self._observations(finished)
            self._autoreset[:] = False
        else:
            self._autoreset = done
        return obs, rewards, terminated, truncated, infos

    def _ending_infos(self, terminated: np.ndarray, rewards: np.ndarray) -> dict:
        """``termination_reason`` and touchdown ``landing`` figures for the envs that ended; adds their
        terminal reward terms to ``rewards``."""
        n = self.num_envs
        weights = self.config.reward_weights
        ended = np.flatnonzero(terminated)
        contacts = self._contacts[ended]
        codes = _CONTACT_REASON[contacts + _CONTACT_OFFSET]  # a table, not np.select: it runs at every ending step
        codes = np.where(codes < 0, self._limit_codes[ended], codes)
        reasons = np.full(n, None, dtype=object)
        reasons[ended] = _REASONS[codes]
        rewards[ended] += self._end_terms[codes]  # a touchdown's term is its landing's, added below
        infos = {"termination_reason": reasons, "_termination_reason": terminated.copy()}
        touchdowns = ended[codes == _TOUCHDOWN]
        if len(touchdowns):
            landed = np.zeros(n, dtype=bool)
            landed[touchdowns] = True
            judge = self.config.contact_judge
            keys = LANDING_FIELDS if judge is None else LANDING_FIELDS + CONTACT_FIELDS
            table = {key: np.zeros(n, dtype=bool if key in ("on_pad", "success", "threshold_success") else float)
                     for key in keys}
            if judge is not None:  # every touchdown's contact phase in one compiled call
                table["outcome"] = np.full(n, None, dtype=object)
                results = np.empty((len(touchdowns), RESULT_SIZE))
                kernel = self._judge_kernels[len(touchdowns) >= JUDGE_PARALLEL_THRESHOLD]
                kernel(touchdowns.astype(np.int64), self._worlds, self.times, self.states, self._applied,
                       self._wrenches, self.config.contact_parameters, judge.deck_dt, results)
            for k, i in enumerate(touchdowns):
                # The episode's deck from its running world when its Scenario was never built (a uniform sampler's):
                # the same numbers (the deck functions read only the world), without building one per touchdown.
                scenario = self._scenarios[i]
                deck = DeckMotion.of_world(self._worlds[i].copy()) if scenario is None else scenario.deck
                landing = deck_landing(self.states[i], self.times[i], deck, float(self._worlds[i, W_PAD_RADIUS]),
                                       self.config.quadrotor, self.config.thresholds)
                if judge is not None:
                    landing = contact_landing(landing, results[k])
                for key, value in landing.to_dict().items():
                    table[key][i] = value
                rewards[i] += landing_reward(landing, weights)
            for key in keys:
                table[f"_{key}"] = landed.copy()
            infos["landing"] = table
            infos["_landing"] = landed
        return infos
