"""ShipLanding-v0: land the paper's quadrotor on a heaving vessel at a wave peak."""

from __future__ import annotations

import copy
import dataclasses
from typing import Any

import gymnasium as gym
import numpy as np

from shiplanding_env import contact as contact_model
from shiplanding_env import simulator as sim
from shiplanding_env.briefing import Briefing
from shiplanding_env.contact import ContactJudge
from shiplanding_env.disturbances import (
    Disturbance,
    airframe_deviations,
    disturbance_rng,
    disturbed_observation,
    make_disturbance,
    wind_slot_values,
)
from shiplanding_env.dynamics import STATE_SIZE, WRENCH_SIZE
from shiplanding_env.landing import Landing, SuccessThresholds, judged_landing, landing_report
from shiplanding_env.observation import OBSERVATIONS, PRIVILEGED
from shiplanding_env.params import QuadrotorParams
from shiplanding_env.reward import RewardWeights, reward_terms, terminal_reward
from shiplanding_env.samplers import ScenarioSampler, make_sampler
from shiplanding_env.scenario import Scenario
from shiplanding_env.sensors import SensorModel, episode_key, sensor_rng
from shiplanding_env.world import AIRFRAME_SLOTS, W_SENSOR_KEY, WIND_SLOTS

OBSERVATION_NAMES = PRIVILEGED.names
OBSERVATION_SIZE = PRIVILEGED.size
_OBS_LOW, _OBS_HIGH = PRIVILEGED.low, PRIVILEGED.high

MAX_HORIZONTAL_DISTANCE = 20.0
MAX_ALTITUDE = 20.0
MAX_SPEED = 15.0
MAX_ROLL_PITCH = 1.2
MAX_BODY_RATE = 25.0
ENVELOPE = (MAX_HORIZONTAL_DISTANCE, MAX_ALTITUDE, MAX_SPEED, MAX_ROLL_PITCH, MAX_BODY_RATE)

ACTION_MODES = ("torques", "attitude")
MAX_TILT_COMMAND = 0.4
"""Roll/pitch command at |a| = 1 in the attitude action mode, rad."""
MAX_YAW_RATE_COMMAND = 1.0
"""Yaw-rate command at |a| = 1 in the attitude action mode, rad/s."""
ATTITUDE_GAINS = np.array([150.0, 20.0, 10.0])
"""Inner loop of the attitude mode: angle gain (1/s^2), rate gain (1/s), yaw-rate gain (1/s)."""

__all__ = ["ShipLandingEnv", "OBSERVATION_NAMES", "OBSERVATION_SIZE", "ACTION_MODES"]

_DOC = r"""Land a quadrotor on a vessel heaving in a monochromatic sea, at a wave peak.

    ## Description

    The quadrotor of Cavanini et al. (thrust and three body torques, Table 1
    parameters) starts a few metres away from a vessel that moves at constant
    horizontal velocity and heaves with a monochromatic deep-water wave. The task is to
    touch down on the vessel's landing pad, gently, when the deck is at a wave crest
    (the maximum wave height, MWH). Equations (paper section 2):

    * ``dp/dt = v``, ``m dv/dt = m g + R [0, 0, f_t] - K_df v`` (1), (4)
    * ``d rpy/dt = T omega`` (2), ``I domega/dt = tau - K_dm omega - omega x I omega`` (5)
    * sea: ``h = A cos(k . r - omega t + phi)``, ``omega^2 = g |k|`` (6)-(8)
    * deck: the wave height at the vessel position; peaks every
      ``T_max = 2 pi / |omega - k . v|`` (13).

    Integrator: classical RK4 with ``substeps`` equal steps per control period
    (default 5 steps of 0.02 s in a period of 0.1 s, the paper's Ts). The input is
    held constant over the period. Touchdown (first contact of the landing gear with
    the deck, or with the water off the deck) is located inside the integration step by
    root finding on the RK4 step length, to about 1e-12 s.

    ## Action Space

    ``Box(4,)``, float32, physical units, the paper's input ``[f_t, tau_x, tau_y, tau_z]``:

    | Num | Action                    | Min      | Max     | Unit |
    |-----|---------------------------|----------|---------|------|
    | 0   | collective thrust f_t     | 0        | 25.28   | N    |
    | 1   | roll torque tau_x         | -1.327   | 1.327   | N m  |
    | 2   | pitch torque tau_y        | -1.327   | 1.327   | N m  |
    | 3   | yaw torque tau_z          | -0.1568  | 0.1568  | N m  |

    The bounds are the box around what the rotors can produce (rotor speeds in
    ``[0, 280]`` rad/s through the mixing (3)). Every finite action is accepted and
    saturated like the rotors: it is mapped to squared rotor speeds, each is clipped to
    its limits, and the result is mapped back. The input actually applied is
    ``info["applied_action"]`` (always in physical units). Non-finite or wrongly shaped
    actions, and any that is not an array of real numbers (complex numbers, strings, booleans),
    raise ``ValueError``.

    With ``normalize_actions=True`` the action space is ``Box(-1, 1, (4,))`` and ``a`` is
    mapped affinely onto the table's bounds (``-1`` to Min, ``1`` to Max) before the
    saturation: the rescaling a learning agent wants, inside the env.

    With ``action_mode="attitude"`` (what the PPO agent uses) the action is an attitude
    command in ``Box(-1, 1, (4,))``: collective thrust ``m g (1 + a_0)`` (``a = 0`` hovers),
    roll and pitch angles ``0.4 a_1``, ``0.4 a_2`` rad and yaw rate ``1.0 a_3`` rad/s. An
    inner loop at every RK4 substep turns it into the paper's input,
    ``tau_x = I_xx (150 (phi_c - phi) - 20 p)``, the same for pitch, and
    ``tau_z = I_zz 10 (r_c - r)``, which is saturated by the rotors as above. The
    physics, scenarios and metrics are the same in both modes. ``info["applied_action"]``
    is the mean applied input over the period.

    ## Observation Space

    ``Box(18,)``, float32. Relative quantities are quadrotor minus vessel/deck.

    {observation_table}

    Values are clipped to these bounds (only a terminal observation can reach them).
    ``env.unwrapped.state`` is the full 12-d inertial state and ``env.unwrapped.time``
    the simulation time; ``env.unwrapped.scenario`` the sea, vessel and initial state.

    ## Rewards

    Shaped for learning; it is *not* the evaluation metric (see ``info["landing"]``).
    With the potential ``Phi = -(d_xy + 0.5 |v_rel_xy| + 0.5 tilt + 0.5 h_crest + 4 w low)``
    (``d_xy`` horizontal distance to the pad centre, ``h_crest`` the height of the
    centroid above the deck crest, 0 below it; ``low`` how far the landing gear, taken
    untilted, is below a level 0.3 m above the highest crest deck or sea can reach, 0 above
    it; ``w`` 0 over the pad, rising linearly to 1 at the deck edge and beyond), each step
    gives ``Phi(s') - Phi(s) - 0.01``. The ``low`` term asks for the paper's approach:
    cross the water above the waves, come down over the pad. Touching the deck adds, on the pad,
    ``10 - 5 min(|v_imp|, 2) - 20 min(peak_height_error, 0.5) - 5 min(v_xy, 2) + 10 [success]``
    (``v_xy`` the horizontal speed relative to the vessel), and off
    the pad ``-10``; touching the water gives ``-30``, and leaving the flight envelope or a state that
    is no longer finite ``-10``.

    Every weight is a field of :class:`~shiplanding_env.reward.RewardWeights` (the
    ``reward_weights`` argument); ``info["reward_terms"]`` gives each step's ``shaping``
    (``Phi(s') - Phi(s)``), ``time`` and ``terminal`` terms, which sum to the reward.

    ## Starting State

    ``reset()`` samples a :class:`Scenario` with
    :class:`~shiplanding_env.samplers.PaperSampler` (the paper's sea, vessel and
    ``A_ref`` with randomised wave vector, amplitude, phase, vessel velocity and a
    hovering start 2-4 m away and 2-3 m up). ``reset(options={{"scenario": s}})`` uses
    ``s`` exactly.

    ## Episode End

    Terminated (``info["termination_reason"]``):

    * ``"touchdown"``: the landing gear touched the deck; ``info["landing"]`` holds
      ``time``, ``peak_time_error``, ``peak_height_error``, ``impact_velocity``,
      ``horizontal_speed``, ``offset``, ``tilt``, ``on_pad``, ``success``
      (success: on the pad, ``|impact_velocity| <= 1 m/s``, tilt <= 15 deg), and the deck at
      touchdown, ``deck_roll``, ``deck_pitch``, ``deck_heave_rate``, ``deck_tilt_rate`` and
      ``relative_tilt`` (on the paper's deck, which only heaves, the roll, pitch and tilt rate are 0 and
      ``relative_tilt`` is ``tilt``): the fields of :class:`~shiplanding_env.landing.Landing` as a
      dict (``Landing(**info["landing"])``). With ``touchdown="contact"`` the touchdown is judged by
      its contact phase instead (see Arguments): ``info["landing"]`` also holds ``outcome``
      (``held``, ``tipped``, ``slid``, ``bounced``, ``hard``, ``unsettled`` or ``off_pad``),
      ``threshold_success`` (the thresholds' verdict) and the phase's ``outcome_time``,
      ``foot_impact_speed``, ``rebound_speed``, ``max_slide``, ``max_relative_tilt``,
      ``bounce_height`` and ``peak_force``, and ``success`` is ``on_pad`` and ``outcome == "held"``.
    * ``"water"``: the landing gear touched the sea off the deck.
    * ``"arena"`` (more than 20 m from the vessel horizontally or above 20 m),
      ``"speed"`` (over 15 m/s), ``"tilt"`` (|roll| or |pitch| over 1.2 rad),
      ``"spin"`` (a body rate over 25 rad/s).
    * ``"non_finite"``: the state stopped being finite (NaN or infinite) during the step, e.g. under a
      disturbance whose wrench is NaN or overflows; ``env.unwrapped.state`` and ``time`` stay at the last
      finite RK4 substep, so the observation and the reward are finite. Its terminal reward is a crash's
      (``-10``), as for leaving the envelope by speed, tilt or spin.

    Truncated: by the ``TimeLimit`` wrapper after ``max_episode_steps`` (300 steps =
    30 s with the default control period).

    ## Arguments

    ```python
    gymnasium.make("ShipLanding-v0", render_mode=None, control_period=0.1, substeps=5,
                   quadrotor=QuadrotorParams(), thresholds=SuccessThresholds(),
                   scenario_sampler="paper-distribution", normalize_actions=False,
                   action_mode="torques", reward_weights=RewardWeights(), disturbance=None,
                   observation="paper", sensors=None, touchdown="thresholds")
    ```

    * ``control_period``: seconds between actions (0.1 s, the paper's Ts).
    * ``substeps``: RK4 steps per control period.
    * ``quadrotor``: :class:`QuadrotorParams` (Table 1 plus rotor limits, drag, gear).
    * ``thresholds``: :class:`SuccessThresholds` for ``info["landing"]["success"]``, or a dict of its
      fields (as ``env.spec.to_json()`` writes it).
    * ``scenario_sampler``: what ``reset`` draws scenarios from: a registered name
      (``shiplanding_env.samplers.available_samplers()``), a ``ScenarioSampler`` or a plain
      ``rng -> Scenario`` callable (default ``"paper-distribution"``).
    * ``reward_weights``: :class:`~shiplanding_env.reward.RewardWeights` (the reward above), or a dict of
      its fields (from a JSON config).
    * ``disturbance``: a :class:`~shiplanding_env.disturbances.Disturbance` (external wrench,
      observation noise, actuator effects; none in v0), or the name of a registered one
      (``"sensor-world"``: the Sensors ids' wind, gusts and airframe mismatch).
    * ``normalize_actions``: actions in [-1, 1] instead of physical units.
    * ``action_mode``: ``"torques"`` (the paper's input) or ``"attitude"`` (see Action Space).
    * ``observation``: ``"paper"`` (the table above) or ``"deck"``
      (``shiplanding_env.observation.PRIVILEGED_DECK``, 23 floats: relative to the moving pad, the
      true deck heave, roll, pitch and their rates, the true next heave maximum, Hs and Tp; the
      observation of the ``ShipLanding-SeaState`` ids) or ``"sensors"``
      (``shiplanding_env.observation.SENSORS``, 21 floats: what the quadrotor's sensors and the
      vessel's late motion broadcast tell, with noise and bias; the ``-Sensors`` ids; the briefing
      then withholds the sea, see ``docs/sensors.md``).
    * ``sensors``: the :class:`~shiplanding_env.sensors.SensorModel` (noise, bias, latency) of the
      ``"sensors"`` observation (default ``SensorModel()``).
    * ``touchdown``: how a touchdown on the deck is judged. ``"thresholds"`` (every id of ``ENV_IDS``):
      by ``thresholds`` on the state at first contact. ``"contact"``, or a
      :class:`~shiplanding_env.contact.ContactJudge` (landing gear, friction, restitution, rotor
      policy after touchdown, outcome criteria; or a dict of its fields): by what the quadrotor does
      in the next 1.5 s on four skid feet on the moving deck, simulated by the compiled contact model
      from the state, the rotors' thrust and the disturbance's force at touchdown, on the episode's
      deck (``docs/contact.md``); ``success`` is then ``outcome == "held"`` on the pad, and the
      touchdown reward's success bonus follows it.

    ## Version History

    * v0: initial version (the paper's benchmark; golden outputs in ``tests/data`` guard it).
    * v1: the benchmark tiers' ids (``ShipLanding-Calm-v1``, ...; ``shiplanding_env.tiers``), new worlds: the v0
      ids are unchanged."""


TOUCHDOWN_JUDGEMENTS = ("thresholds", "contact")
"""The names ``touchdown=`` takes: the thresholds on the state at first contact (every id of ``ENV_IDS``), or
the contact phase (the benchmark tiers' ids) with :class:`~shiplanding_env.contact.ContactJudge`'s defaults."""


def touchdown_judge(touchdown) -> ContactJudge | None:
    """The contact judge ``touchdown=`` asks for (``None``: the thresholds), or a ValueError naming the value."""
    if isinstance(touchdown, str) and touchdown in TOUCHDOWN_JUDGEMENTS:
        return None if touchdown == "thresholds" else ContactJudge()
    if isinstance(touchdown, ContactJudge):
        return touchdown
    if isinstance(touchdown, dict):
        return ContactJudge.from_dict(touchdown)
    raise ValueError(f"touchdown must be one of {TOUCHDOWN_JUDGEMENTS}, a shiplanding_env.contact.ContactJudge or a "
                     f"dict of its fields, got {touchdown!r}")


def contact_landing(landing: Landing, result: np.ndarray) -> Landing:
    """``landing`` judged by the contact phase whose :data:`~shiplanding_env.contact.RESULT_FIELDS` are
    ``result``."""
    return judged_landing(landing, contact_model.OUTCOME_NAMES[int(result[0])], result[1:])


def real_array(values, expected: str) -> np.ndarray:
    """``values`` as a float64 array if they are real numbers (integers or floats), else ValueError with
    ``expected``: numpy would turn numeric strings into numbers and drop imaginary parts silently."""
    try:
        array = np.asarray(values)
    except (TypeError, ValueError):
        array = None
    if array is None or array.dtype.kind not in "iuf":
        kind = "" if array is None else f" (dtype {array.dtype})"
        raise ValueError(f"{expected}, an array of real numbers (integers or floats); got {values!r}{kind}")
    return array.astype(np.float64, copy=False)


class ShipLandingEnv(gym.Env):
    __doc__ = _DOC.format(observation_table=PRIVILEGED.markdown_table().replace("\n", "\n    "))

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 10}
    observation_spec = PRIVILEGED

    def __init__(
        self,
        render_mode: str | None = None,
        control_period: float = 0.1,
        substeps: int = 5,
        quadrotor: QuadrotorParams | None = None,
        thresholds: SuccessThresholds | None = None,
        scenario_sampler: str | ScenarioSampler | Any = "paper-distribution",
        normalize_actions: bool = False,
        action_mode: str = "torques",
        reward_weights: RewardWeights | None = None,
        disturbance: Disturbance | str | None = None,
        observation: str = "paper",
        sensors: SensorModel | None = None,
        touchdown: str | ContactJudge | dict = "thresholds",
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}"
            )
        if not (isinstance(control_period, (int, float)) and 0.001 <= control_period <= 1.0):
            raise ValueError(f"control_period must be a number in [0.001, 1] s, got {control_period!r}")
        if not (isinstance(substeps, (int, np.integer)) and not isinstance(substeps, bool)
                and 1 <= substeps <= 1000):
            raise ValueError(f"substeps must be an integer in [1, 1000], got {substeps!r}")
        if quadrotor is not None and not isinstance(quadrotor, QuadrotorParams):
            raise ValueError(f"quadrotor must be a QuadrotorParams, got {type(quadrotor).__name__}")
        if isinstance(thresholds, dict):  # as a spec's JSON gives it back
            known = {f.name for f in dataclasses.fields(SuccessThresholds)}
            if not set(thresholds) <= known:
                raise ValueError(f"thresholds: unknown field(s) {sorted(set(thresholds) - known)}; expected "
                                 f"names from {sorted(known)}")
            thresholds = SuccessThresholds(**thresholds)
        if thresholds is not None and not isinstance(thresholds, SuccessThresholds):
            raise ValueError(f"thresholds must be a SuccessThresholds or a dict of its fields, "
                             f"got {type(thresholds).__name__}")
        if action_mode not in ACTION_MODES:
            raise ValueError(f"action_mode must be one of {ACTION_MODES}, got {action_mode!r}")
        if not isinstance(normalize_actions, bool):
            raise ValueError(f"normalize_actions must be True or False, got {normalize_actions!r}")
        if isinstance(reward_weights, dict):
            reward_weights = RewardWeights.from_dict(reward_weights)
        if reward_weights is not None and not isinstance(reward_weights, RewardWeights):
            raise ValueError(f"reward_weights must be a RewardWeights or a dict of its fields, "
                             f"got {type(reward_weights).__name__}")
        if observation not in OBSERVATIONS:
            raise ValueError(f"observation must be one of {sorted(OBSERVATIONS)}, got {observation!r}")
        if sensors is not None and not isinstance(sensors, SensorModel):
            raise ValueError(f"sensors must be a shiplanding_env.SensorModel, got {type(sensors).__name__}")
        if sensors is not None and observation != "sensors":
            raise ValueError(f"sensors= sets the noise of observation='sensors'; this env observes {observation!r}")
        disturbance = make_disturbance(disturbance)
        judge = touchdown_judge(touchdown)

        self.render_mode = render_mode
        self.control_period = float(control_period)
        self.substeps = int(substeps)
        self.quadrotor = quadrotor or QuadrotorParams()
        self.thresholds = thresholds or SuccessThresholds()
        self.scenario_sampler = make_sampler(scenario_sampler)
        self.reward_weights = reward_weights or RewardWeights()
        # Each env owns its disturbance's state (SyncVectorEnv hands every sub-env the same kwargs).
        self.disturbance = copy.deepcopy(disturbance)
        self._per_step = frozenset() if disturbance is None else self.disturbance.per_step()
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self.control_period)}

        self.action_mode = action_mode
        low, high = self.quadrotor.input_box()
        self.normalize_actions = normalize_actions or action_mode == "attitude"
        self.action_offset = 0.5 * (high + low)
        self.action_scale = 0.5 * (high - low)
        if action_mode == "attitude":
            hover = self.quadrotor.hover_thrust
            self.action_offset = np.array([hover, 0.0, 0.0, 0.0])
            self.action_scale = np.array([hover, MAX_TILT_COMMAND, MAX_TILT_COMMAND, MAX_YAW_RATE_COMMAND])
        if self.normalize_actions:
            self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
        else:
            self.action_space = gym.spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)
        self.observation = observation
        self.sensors = (sensors or SensorModel()) if observation == "sensors" else None
        self.observation_spec = OBSERVATIONS[observation]
        self.observation_space = self.observation_spec.space()
        self._obs_low, self._obs_high = self.observation_spec.low, self.observation_spec.high

        # Terminal reward of each way to end but touchdown (whose term comes from its landing report).
        self._end_terms = {r: terminal_reward(r, None, self.reward_weights)
                           for r in ("water", *sim.LIMIT_REASONS.values(), sim.NON_FINITE_REASON)}
        self.constants = self.quadrotor.dynamics_constants()
        mode = sim.MODE_ATTITUDE if action_mode == "attitude" else sim.MODE_TORQUES
        kind = {"paper": sim.OBSERVE_PAPER, "deck": sim.OBSERVE_DECK, "sensors": sim.OBSERVE_SENSORS}[observation]
        self.model = sim.model_array(self.quadrotor, self.control_period, self.substeps, mode, ATTITUDE_GAINS,
                                     ENVELOPE, self.reward_weights.shaping_array(), kind, self.sensors)
        self._applied = np.zeros(4)
        self._wrench = np.zeros(WRENCH_SIZE)
        self._work = np.zeros(sim.WORK_SIZE)
        self._obs = np.zeros(self.observation_spec.size, dtype=np.float32)
        self._noise_rng: np.random.Generator | None = None
        self._sensor_rng: np.random.Generator | None = None
        self.scenario: Scenario | None = None
        self.state = np.zeros(STATE_SIZE)
        self.time = 0.0
        self._world = np.zeros(0)
        # The touchdown judgement: the thresholds (contact_judge None) or the contact phase and its parameters
        # (its kernels compile, or load from numba's cache, at the first touchdown).
        self.touchdown = "thresholds" if judge is None else judge
        self.contact_judge = judge
        self.contact_parameters = None if judge is None else judge.parameters(self.quadrotor)
        self._potential = 0.0
        self._done = True
        self._renderer = None

    def physical_action(self, action: np.ndarray) -> np.ndarray:
        """The action in the paper's units (``[f_t, tau_x, tau_y, tau_z]`` or the attitude command)."""
        return self.action_offset + self.action_scale * action if self.normalize_actions else action

    def briefing(self) -> Briefing:
        """What a controller may know about this episode at reset: the true scenario in the privileged
        observation modes; in the sensor mode only the public facts (pad, deck, nominal quadrotor, sensors)."""
        if self.scenario is None:
            raise RuntimeError("briefing() called before reset()")
        if self.observation == "sensors":
            log = np.empty((int(round(self.sensors.deck_history / self.control_period)), 4))
            sim.deck_broadcast_log(self._world, self.model, self.control_period, log)
            return Briefing.public(self.scenario, self.quadrotor, self.control_period, self.action_mode,
                                   self.normalize_actions, self.sensors, log)
        return Briefing.privileged(self.scenario, self.quadrotor, self.control_period, self.action_mode,
                                   self.normalize_actions, self.observation)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        if self.disturbance is not None and (seed is not None or self._noise_rng is None):
            self._noise_rng = disturbance_rng(self.np_random)
        if self.sensors is not None and (seed is not None or self._sensor_rng is None):
            self._sensor_rng = sensor_rng(self.np_random)
        options = dict(options or {})
        scenario = options.pop("scenario", None)
        if options:
            raise ValueError(f"unknown reset option(s) {sorted(options)}; expected only 'scenario'")
        if scenario is None:
            scenario = self.scenario_sampler.sample(self.np_random)
        if not isinstance(scenario, Scenario):
            raise ValueError(f"options['scenario'] must be a shiplanding_env.Scenario, got {type(scenario).__name__}")
        self.scenario = scenario
        self._world = scenario.world_array(self.quadrotor.gear_height)
        if self.sensors is not None:
            self._world[W_SENSOR_KEY] = episode_key(self._sensor_rng)
        self.state = scenario.initial_state()
        self.time = 0.0
        sim.start_episode(self._work)
        limit, self._potential = sim.observe(self.state, 0.0, self._world, self.model, self._obs_low,
                                             self._obs_high, self._obs, self._work)
        if limit != sim.LIMIT_NONE:
            raise ValueError(
                f"scenario starts outside the flight envelope ({sim.LIMIT_REASONS[limit]}): "
                f"start position={scenario.start.position}, vessel position={scenario.vessel.position}"
            )
        gap, _ = sim.contact_gap(self.state, 0.0, self._world)
        if gap <= 0.0:
            raise ValueError(f"scenario starts with the landing gear touching the surface: {scenario!r}")
        if self.disturbance is not None:
            self.disturbance.reset(0, self._noise_rng, scenario)
            self._world[AIRFRAME_SLOTS] = airframe_deviations(self.disturbance, 0)
            self._world[WIND_SLOTS] = wind_slot_values(self.disturbance, 0)
        self._done = False
        if self.render_mode == "human":
            self.render()
        return self._observation(), {"time": 0.0, "scenario": scenario}

    def _observation(self) -> np.ndarray:
        obs = self._obs.copy()
        if "observation" not in self._per_step:
            return obs
        return disturbed_observation(self.disturbance, 0, obs, self._obs_low, self._obs_high)

    def step(self, action):
        if self._done:
            raise RuntimeError("step() called on a finished episode; call reset() first")
        if not (type(action) is np.ndarray and action.dtype == np.float64):
            action = real_array(action, "action must be 4 finite numbers [f_t, tau_x, tau_y, tau_z]")
        if action.shape != (4,):
            raise ValueError(f"action must have shape (4,) [f_t, tau_x, tau_y, tau_z], got shape {action.shape}")
        request = action
        if self.normalize_actions:
            action = self.action_offset + self.action_scale * action
        if self.disturbance is not None:
            if "action" in self._per_step:
                action = self.disturbance.action(0, action)
            self._wrench[:] = 0.0
            if "wrench" in self._per_step:
                self.disturbance.wrench(0, self.time, self.state, self._wrench)
            sim.add_wind_drag(self.state, self.time, self._world, self._work, self._wrench)
        contact, self.time = sim.advance(self.state, self.time, action, self._wrench, self._applied, self.constants,
                                         self.model, self._world, self._work)
        if contact == sim.INVALID_ACTION:  # the kernel returned before integrating: the state is unchanged
            action = self._finite_request(request, action)
            contact, self.time = sim.advance(self.state, self.time, action, self._wrench, self._applied,
                                             self.constants, self.model, self._world, self._work)
        limit, potential = sim.observe(self.state, self.time, self._world, self.model, self._obs_low, self._obs_high,
                                       self._obs, self._work)
        weights = self.reward_weights
        shaping = potential - self._potential
        reward = shaping - weights.time_penalty
        self._potential = potential
        info = {"time": self.time, "applied_action": self._applied.copy()}
        reason, landing = None, None
        if contact == sim.NON_FINITE:
            reason = sim.NON_FINITE_REASON
        elif contact == sim.CONTACT_DECK:
            reason = "touchdown"
            landing = landing_report(self.state, self.time, self.scenario, self.quadrotor, self.thresholds)
            if self.contact_judge is not None:  # the vector env's compiled batch, of one touchdown
                results = np.empty((1, contact_model.RESULT_SIZE))
                contact_model.compiled()["judge_batch_serial"](
                    np.zeros(1, dtype=np.int64), self._world[None, :], np.array([self.time]), self.state[None, :],
                    self._applied[None, :], self._wrench[None, :], self.contact_parameters,
                    self.contact_judge.deck_dt, results)
                landing = contact_landing(landing, results[0])
            info["landing"] = landing.to_dict()
        elif contact == sim.CONTACT_WATER:
            reason = "water"
        elif limit != sim.LIMIT_NONE:
            reason = sim.LIMIT_REASONS[limit]
        terminated = reason is not None
        terminal = 0.0
        if terminated:
            terminal = self._end_terms[reason] if landing is None else terminal_reward(reason, landing, weights)
            reward += terminal
            info["termination_reason"] = reason
        info["reward_terms"] = reward_terms(shaping, weights, terminal)
        self._done = terminated
        if self.render_mode == "human":
            self.render()
        return self._observation(), float(reward), terminated, False, info

    def _finite_request(self, request: np.ndarray, action: np.ndarray) -> np.ndarray:
        """The input for a finite ``request`` whose scaled form overflowed (a request of 1e308 in the
        normalised modes): clamped to +-ACTION_LIMIT, as the vector env and the kernel clamp it."""
        if not np.isfinite(request).all():
            raise ValueError(f"action must be finite, got {request!r}")
        if np.isnan(action).any():
            raise ValueError(f"the disturbance {self.disturbance!r} turned the action {request!r} into {action!r}")
        return np.clip(action, -sim.ACTION_LIMIT, sim.ACTION_LIMIT)

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        if self.scenario is None:
            raise RuntimeError("render() called before reset()")
        if self._renderer is None:
            from shiplanding_env.rendering import SideViewRenderer

            self._renderer = SideViewRenderer(self.render_mode, self.metadata["render_fps"])
        return self._renderer.draw(self.state, self.time, self.scenario, self.quadrotor)

    def __getstate__(self) -> dict:
        # The renderer holds pygame surfaces and the pygame module: a copy or pickle draws with a new one.
        state = self.__dict__.copy()
        state["_renderer"] = None
        return state

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
