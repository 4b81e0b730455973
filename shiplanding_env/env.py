"""ShipLanding-v0: land the paper's quadrotor on a heaving vessel at a wave peak."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from shiplanding_env import simulator as sim
from shiplanding_env.landing import SuccessThresholds, landing_report
from shiplanding_env.params import QuadrotorParams
from shiplanding_env.scenario import Scenario, sample_paper_scenario

OBSERVATION_NAMES = (
    "x_rel", "y_rel", "z_rel", "vx_rel", "vy_rel", "vz_rel", "roll", "pitch", "yaw",
    "p", "q", "r", "deck_heave", "deck_heave_rate", "time_to_peak", "encounter_period",
    "wave_amplitude", "gear_clearance",
)
OBSERVATION_SIZE = len(OBSERVATION_NAMES)
_OBS_LOW = np.array([-25, -25, -10, -20, -20, -25, -1.3, -1.3, -math.pi, -30, -30, -30,
                     -3, -25, 0, 0, 0, -1], dtype=np.float32)
_OBS_HIGH = np.array([25, 25, 25, 20, 20, 25, 1.3, 1.3, math.pi, 30, 30, 30,
                      3, 25, 60, 60, 3, 25], dtype=np.float32)

MAX_HORIZONTAL_DISTANCE = 20.0
MAX_ALTITUDE = 20.0
MAX_SPEED = 15.0
MAX_ROLL_PITCH = 1.2
MAX_BODY_RATE = 25.0

ACTION_MODES = ("torques", "attitude")
MAX_TILT_COMMAND = 0.4
"""Roll/pitch command at |a| = 1 in the attitude action mode, rad."""
MAX_YAW_RATE_COMMAND = 1.0
"""Yaw-rate command at |a| = 1 in the attitude action mode, rad/s."""
ATTITUDE_GAINS = np.array([150.0, 20.0, 10.0])
"""Inner loop of the attitude mode: angle gain (1/s^2), rate gain (1/s), yaw-rate gain (1/s)."""

TIME_PENALTY = 0.01
LANDING_BONUS = 10.0
SUCCESS_BONUS = 10.0
CRASH_PENALTY = 10.0
WATER_PENALTY = 30.0
"""Touching the sea off the deck: the costliest way to end (PPO swooped low over the wave crests)."""
IMPACT_PENALTY = 5.0
"""Per m/s of |impact_velocity| (capped at 2 m/s), subtracted at touchdown on the pad."""
PEAK_HEIGHT_PENALTY = 20.0
"""Per m of peak_height_error (capped at 0.5 m), subtracted at touchdown on the pad."""
SLIDE_PENALTY = 5.0
"""Per m/s of horizontal speed relative to the vessel (capped at 2 m/s), subtracted at touchdown
on the pad: without it PPO learnt to swoop onto the pad at 2-4 m/s to catch the first peak."""


def landing_reward(landing: dict) -> float:
    """The touchdown term of the reward (see the env docstring)."""
    if not landing["on_pad"]:
        return -CRASH_PENALTY
    reward = (LANDING_BONUS - IMPACT_PENALTY * min(abs(landing["impact_velocity"]), 2.0)
              - PEAK_HEIGHT_PENALTY * min(landing["peak_height_error"], 0.5)
              - SLIDE_PENALTY * min(landing["horizontal_speed"], 2.0))
    return reward + (SUCCESS_BONUS if landing["success"] else 0.0)


class ShipLandingEnv(gym.Env):
    r"""Land a quadrotor on a vessel heaving in a monochromatic sea, at a wave peak.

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
    actions raise ``ValueError``.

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

    | Num | Observation                                   | Min   | Max  | Unit  |
    |-----|-----------------------------------------------|-------|------|-------|
    | 0-1 | x, y of the centroid relative to pad centre   | -25   | 25   | m     |
    | 2   | z of the centroid above the deck              | -10   | 25   | m     |
    | 3-4 | horizontal velocity relative to the vessel    | -20   | 20   | m/s   |
    | 5   | vertical velocity relative to the deck        | -25   | 25   | m/s   |
    | 6-7 | roll, pitch                                   | -1.3  | 1.3  | rad   |
    | 8   | yaw, wrapped to [-pi, pi)                     | -pi   | pi   | rad   |
    | 9-11| body rates p, q, r                            | -30   | 30   | rad/s |
    | 12  | deck heave (height about its mean)            | -3    | 3    | m     |
    | 13  | deck heave rate                               | -25   | 25   | m/s   |
    | 14  | time to the next deck peak                    | 0     | 60   | s     |
    | 15  | encounter period T_max (13)                   | 0     | 60   | s     |
    | 16  | wave amplitude A (crest above the mean deck)  | 0     | 3    | m     |
    | 17  | landing-gear clearance above the deck or the  | -1    | 25   | m     |
    |     | water beneath it (what an altimeter reads)    |       |      |       |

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
    the pad ``-10``; touching the water gives ``-30`` and leaving the flight envelope ``-10``.

    ## Starting State

    ``reset()`` samples a :class:`Scenario` with
    :func:`~shiplanding_env.scenario.sample_paper_scenario` (the paper's sea, vessel and
    ``A_ref`` with randomised wave vector, amplitude, phase, vessel velocity and a
    hovering start 2-4 m away and 2-3 m up). ``reset(options={"scenario": s})`` uses
    ``s`` exactly.

    ## Episode End

    Terminated (``info["termination_reason"]``):

    * ``"touchdown"``: the landing gear touched the deck; ``info["landing"]`` holds
      ``time``, ``peak_time_error``, ``peak_height_error``, ``impact_velocity``,
      ``horizontal_speed``, ``offset``, ``tilt``, ``on_pad``, ``success``
      (success: on the pad, ``|impact_velocity| <= 1 m/s``, tilt <= 15 deg).
    * ``"water"``: the landing gear touched the sea off the deck.
    * ``"arena"`` (more than 20 m from the vessel horizontally or above 20 m),
      ``"speed"`` (over 15 m/s), ``"tilt"`` (|roll| or |pitch| over 1.2 rad),
      ``"spin"`` (a body rate over 25 rad/s).

    Truncated: by the ``TimeLimit`` wrapper after ``max_episode_steps`` (300 steps =
    30 s with the default control period).

    ## Arguments

    ```python
    gymnasium.make("ShipLanding-v0", render_mode=None, control_period=0.1, substeps=5,
                   quadrotor=QuadrotorParams(), thresholds=SuccessThresholds(),
                   scenario_sampler=sample_paper_scenario, normalize_actions=False,
                   action_mode="torques")
    ```

    * ``control_period``: seconds between actions (0.1 s, the paper's Ts).
    * ``substeps``: RK4 steps per control period.
    * ``quadrotor``: :class:`QuadrotorParams` (Table 1 plus rotor limits, drag, gear).
    * ``thresholds``: :class:`SuccessThresholds` for ``info["landing"]["success"]``.
    * ``scenario_sampler``: ``rng -> Scenario`` used by ``reset`` without a scenario.
    * ``normalize_actions``: actions in [-1, 1] instead of physical units.
    * ``action_mode``: ``"torques"`` (the paper's input) or ``"attitude"`` (see Action Space).

    ## Version History

    * v0: initial version.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 10}

    def __init__(
        self,
        render_mode: str | None = None,
        control_period: float = 0.1,
        substeps: int = 5,
        quadrotor: QuadrotorParams | None = None,
        thresholds: SuccessThresholds | None = None,
        scenario_sampler: Callable[[np.random.Generator], Scenario] = sample_paper_scenario,
        normalize_actions: bool = False,
        action_mode: str = "torques",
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
        if thresholds is not None and not isinstance(thresholds, SuccessThresholds):
            raise ValueError(f"thresholds must be a SuccessThresholds, got {type(thresholds).__name__}")
        if action_mode not in ACTION_MODES:
            raise ValueError(f"action_mode must be one of {ACTION_MODES}, got {action_mode!r}")
        if not isinstance(normalize_actions, bool):
            raise ValueError(f"normalize_actions must be True or False, got {normalize_actions!r}")
        if not callable(scenario_sampler):
            raise ValueError(f"scenario_sampler must be callable(rng) -> Scenario, got {scenario_sampler!r}")

        self.render_mode = render_mode
        self.control_period = float(control_period)
        self.substeps = int(substeps)
        self.quadrotor = quadrotor or QuadrotorParams()
        self.thresholds = thresholds or SuccessThresholds()
        self.scenario_sampler = scenario_sampler
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self.control_period)}

        self.action_mode = action_mode
        self._mode = sim.MODE_ATTITUDE if action_mode == "attitude" else sim.MODE_TORQUES
        low, high = self.quadrotor.input_box()
        self.normalize_actions = normalize_actions or action_mode == "attitude"
        self._action_offset = 0.5 * (high + low)
        self._action_scale = 0.5 * (high - low)
        if action_mode == "attitude":
            hover = self.quadrotor.hover_thrust
            self._action_offset = np.array([hover, 0.0, 0.0, 0.0])
            self._action_scale = np.array([hover, MAX_TILT_COMMAND, MAX_TILT_COMMAND, MAX_YAW_RATE_COMMAND])
        if self.normalize_actions:
            self.action_space = spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
        else:
            self.action_space = spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)
        self.observation_space = spaces.Box(_OBS_LOW, _OBS_HIGH, dtype=np.float32)

        self._constants = self.quadrotor.dynamics_constants()
        self._mix = self.quadrotor.mixing_matrix()
        self._mix_inv = np.linalg.inv(self._mix)
        self._w_lo, self._w_hi = self.quadrotor.squared_rotor_speed_bounds()
        self._h = self.control_period / self.substeps
        self._limits = np.array([MAX_HORIZONTAL_DISTANCE, MAX_ALTITUDE, MAX_SPEED,
                                 MAX_ROLL_PITCH, MAX_BODY_RATE])
        self._applied = np.zeros(4)
        self._work = np.zeros(sim.WORK_SIZE)
        self._obs = np.zeros(sim.OBS_SIZE, dtype=np.float32)
        self.scenario: Scenario | None = None
        self.state = np.zeros(12)
        self.time = 0.0
        self._potential = 0.0
        self._done = True
        self._renderer = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = dict(options or {})
        scenario = options.pop("scenario", None)
        if options:
            raise ValueError(f"unknown reset option(s) {sorted(options)}; expected only 'scenario'")
        if scenario is None:
            scenario = self.scenario_sampler(self.np_random)
        if not isinstance(scenario, Scenario):
            raise ValueError(f"options['scenario'] must be a shiplanding_env.Scenario, got {type(scenario).__name__}")
        self.scenario = scenario
        self._sea = sim.sea_array(scenario, self.quadrotor)
        self.state = scenario.initial_state()
        self.time = 0.0
        limit, self._potential = sim.observe(self.state, 0.0, self._sea, _OBS_LOW, _OBS_HIGH,
                                             self._limits, self._obs)
        if limit != sim.LIMIT_NONE:
            raise ValueError(
                f"scenario starts outside the flight envelope ({sim.LIMIT_REASONS[limit]}): "
                f"quad_position={scenario.quad_position}, vessel_position={scenario.vessel_position}"
            )
        gap, _ = sim._contact_gap(self.state, 0.0, self._sea)
        if gap <= 0.0:
            raise ValueError(f"scenario starts with the landing gear touching the surface: {scenario!r}")
        self._done = False
        if self.render_mode == "human":
            self.render()
        return self._obs.copy(), {"time": 0.0, "scenario": scenario}

    def step(self, action):
        if self._done:
            raise RuntimeError("step() called on a finished episode; call reset() first")
        if not (type(action) is np.ndarray and action.dtype == np.float64):
            try:
                action = np.asarray(action, dtype=np.float64)
            except (TypeError, ValueError):
                raise ValueError(
                    f"action must be 4 finite numbers [f_t, tau_x, tau_y, tau_z], got {action!r}"
                ) from None
        if action.shape != (4,):
            raise ValueError(f"action must have shape (4,) [f_t, tau_x, tau_y, tau_z], got shape {action.shape}")
        if self.normalize_actions:
            action = self._action_offset + self._action_scale * action
        contact, self.time = sim.advance(self.state, self.time, action, self._applied, self._constants,
                                         self._mix, self._mix_inv, self._w_lo, self._w_hi, self._sea,
                                         self.substeps, self._h, self._mode, ATTITUDE_GAINS, self._work)
        if contact == sim.INVALID_ACTION:
            raise ValueError(f"action must be finite, got {action!r}")
        limit, potential = sim.observe(self.state, self.time, self._sea, _OBS_LOW, _OBS_HIGH,
                                       self._limits, self._obs)
        reward = potential - self._potential - TIME_PENALTY
        self._potential = potential
        info = {"time": self.time, "applied_action": self._applied.copy()}
        terminated = True
        if contact == sim.CONTACT_DECK:
            landing = landing_report(self.state, self.time, self.scenario, self.quadrotor, self.thresholds)
            info["termination_reason"] = "touchdown"
            info["landing"] = landing
            reward += landing_reward(landing)
        elif contact == sim.CONTACT_WATER:
            info["termination_reason"] = "water"
            reward -= WATER_PENALTY
        elif limit != sim.LIMIT_NONE:
            info["termination_reason"] = sim.LIMIT_REASONS[limit]
            reward -= CRASH_PENALTY
        else:
            terminated = False
        self._done = terminated
        if self.render_mode == "human":
            self.render()
        return self._obs.copy(), float(reward), terminated, False, info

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

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
