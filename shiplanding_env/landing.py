"""Touchdown figures: the landing metrics of the project's design notes, from the state at first contact."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np

from shiplanding_env import world as W
from shiplanding_env.dynamics import ATTITUDE, PITCH, POSITION, ROLL, VELOCITY, VZ, rotation_matrix
from shiplanding_env.params import QuadrotorParams
from shiplanding_env.scenario import Scenario
from shiplanding_env.sea import DeckMotion


@dataclass(frozen=True)
class SuccessThresholds:
    """A touchdown is a success when it is on the pad and within these limits."""

    max_impact_speed: float = 1.0
    """Largest |impact_velocity| in m/s (relative vertical speed quad - deck)."""
    max_tilt: float = math.radians(15.0)
    """Largest angle between the body z axis and the vertical, in rad."""
    max_relative_tilt: float | None = None
    """Largest angle between the body z axis and the deck normal, in rad (``None``: not checked, as on
    the paper's deck, which never tilts; the ids with a rolling deck use 10 deg)."""

    def __post_init__(self) -> None:
        for name in ("max_impact_speed", "max_tilt", "max_relative_tilt"):
            value = getattr(self, name)
            if value is None and name == "max_relative_tilt":
                continue
            if not (isinstance(value, (int, float)) and 0.0 < value < math.inf):
                raise ValueError(f"SuccessThresholds.{name} must be a finite number > 0, got {value!r}")


ROLLING_DECK_THRESHOLDS = SuccessThresholds(max_relative_tilt=math.radians(10.0))
"""Success on a deck that rolls and pitches: also within 10 deg of the deck's normal."""


def tilt_angle(roll: float, pitch: float) -> float:
    """Angle between the body z axis and the inertial z axis."""
    return math.acos(min(1.0, max(-1.0, math.cos(roll) * math.cos(pitch))))


@dataclass(frozen=True)
class Landing:
    """What a touchdown on the deck was like (SI units).

    ``time`` t_c; ``peak_time_error`` t_c minus the time of the nearest local maximum of the
    true deck heave (found after the fact from the known sea: exact for one component, by
    search for more); ``peak_height_error`` deck height at that maximum minus deck height at
    t_c (>= 0 at a maximum); ``impact_velocity`` the quad's velocity relative to the deck point
    under it, along the deck normal (quad vz minus deck heave rate on a flat deck; signed,
    negative = closing); ``horizontal_speed`` relative to the pad; ``offset`` of the
    landing-gear contact point from the pad centre, horizontal; ``tilt`` of the body z axis from
    the vertical; ``on_pad``; ``success``. The deck at t_c: ``deck_roll``, ``deck_pitch``,
    ``deck_heave_rate`` (m/s) and ``deck_tilt_rate`` (rad/s, the norm of the roll and pitch
    rates: with the heave rate, how quiescent the deck was); ``relative_tilt`` between the body z
    axis and the deck normal.

    Judged by the contact phase (the env's ``touchdown="contact"``, :mod:`shiplanding_env.contact`), a landing
    also has (else they are ``None`` and :meth:`to_dict` leaves them out, so the threshold judgement's dict is
    the fields above alone, :data:`LANDING_FIELDS`):

    * ``outcome``: what the body did in the contact phase, one of ``held`` (stayed on the pad on its four
      feet), ``tipped`` (fell over its gear), ``slid`` (slid 10 cm or off the pad), ``bounced`` (left the
      deck), ``hard`` (a foot struck it faster than the gear takes, 2.5 m/s by default), ``unsettled``
      (still rocking on some feet at the end of the phase) or ``off_pad`` (touched down off the pad: nothing
      simulated); ``success`` is then ``on_pad and outcome == "held"``;
    * ``threshold_success``: what ``success`` would have been by the thresholds (``SuccessThresholds``);
    * ``outcome_time``: when the outcome was decided, s after touchdown (for ``held`` the last time not all
      four feet touched);
    * ``foot_impact_speed``: the largest closing speed of a foot along the deck normal when it touched (m/s,
      >= 0; the lowest foot first, so it can exceed ``|impact_velocity|`` of the gear centre);
    * ``rebound_speed``: the centroid's speed along the deck normal, away from the deck, when it first left it
      (m/s, signed: a rocking body can leave it moving towards it; 0: it never left);
    * ``max_slide``: the largest slide of the gear centre over the deck (m);
    * ``max_relative_tilt``: the largest angle between the body z axis and the deck normal in the phase (rad);
    * ``bounce_height``: the largest height of the lowest foot above the deck while no foot touched (m);
    * ``peak_force``: the largest normal force on one foot (N).
    """

    time: float
    peak_time_error: float
    peak_height_error: float
    impact_velocity: float
    horizontal_speed: float
    offset: float
    tilt: float
    on_pad: bool
    success: bool
    deck_roll: float = 0.0
    deck_pitch: float = 0.0
    deck_heave_rate: float = 0.0
    deck_tilt_rate: float = 0.0
    relative_tilt: float = 0.0
    outcome: str | None = None
    threshold_success: bool | None = None
    outcome_time: float | None = None
    foot_impact_speed: float | None = None
    rebound_speed: float | None = None
    max_slide: float | None = None
    max_relative_tilt: float | None = None
    bounce_height: float | None = None
    peak_force: float | None = None

    def to_dict(self) -> dict:
        """The fields by name: :data:`LANDING_FIELDS`, and :data:`CONTACT_FIELDS` when judged by contact."""
        names = LANDING_FIELDS if self.outcome is None else ALL_FIELDS
        return {name: getattr(self, name) for name in names}


CONTACT_FIELDS = ("outcome", "threshold_success", "outcome_time", "foot_impact_speed", "rebound_speed", "max_slide",
                  "max_relative_tilt", "bounce_height", "peak_force")
"""The fields of :class:`Landing` a contact judgement adds (``None`` under the thresholds)."""
LANDING_FIELDS = tuple(f.name for f in fields(Landing) if f.name not in CONTACT_FIELDS)
"""The fields of every :class:`Landing` (``info["landing"]`` under the threshold judgement)."""
ALL_FIELDS = tuple(f.name for f in fields(Landing))
CONTACT_FIGURES = CONTACT_FIELDS[2:]
"""The contact phase's figures, in the order of ``shiplanding_env.contact.RESULT_FIELDS[1:]``."""


def judged_landing(landing: Landing, outcome: str, figures) -> Landing:
    """``landing`` (the threshold judgement's) judged by a contact phase: its ``outcome`` and ``figures`` (the
    :data:`CONTACT_FIGURES`, as ``shiplanding_env.contact.RESULT_FIELDS[1:]`` gives them); ``success`` becomes
    ``on_pad and outcome == "held"``, the thresholds' verdict ``threshold_success``."""
    return replace(landing, success=bool(landing.on_pad and outcome == "held"), outcome=str(outcome),
                   threshold_success=bool(landing.success),
                   **{name: float(value) for name, value in zip(CONTACT_FIGURES, figures, strict=True)})


def landing_report(state: np.ndarray, time: float, scenario: Scenario,
                   params: QuadrotorParams,
                   thresholds: SuccessThresholds = SuccessThresholds()) -> Landing:
    """The :class:`Landing` of a quadrotor in ``state`` touching the deck at ``time``."""
    return deck_landing(state, time, scenario.deck, scenario.vessel.pad_radius, params, thresholds)


def deck_landing(state: np.ndarray, time: float, deck: DeckMotion, pad_radius: float, params: QuadrotorParams,
                 thresholds: SuccessThresholds = SuccessThresholds()) -> Landing:
    """:func:`landing_report` from the episode's deck motion and pad radius alone (a
    :meth:`DeckMotion.of_world <shiplanding_env.sea.DeckMotion.of_world>` will do: no Scenario needed)."""
    motion = deck.motion(time)
    heave_rate, roll, pitch, roll_rate, pitch_rate = motion[1], motion[3], motion[4], motion[5], motion[6]
    pad_xy, pad_velocity = motion[7:9], motion[9:11]
    body_z = rotation_matrix(*state[ATTITUDE])[:, 2]
    gear_point = state[POSITION] - params.gear_height * body_z
    offset = float(np.hypot(*(gear_point[:2] - pad_xy)))
    relative_xy = state[VELOCITY][:2] - pad_velocity
    tilt = tilt_angle(state[ROLL], state[PITCH])
    if deck.kind == W.DECK_POINT_FLOAT:
        impact_velocity = float(state[VZ] - deck.heave_rate(time))
        relative_tilt = tilt
    else:
        normal = deck.normal(time)
        deck_point_velocity = _deck_point_velocity(deck, time, gear_point)
        impact_velocity = float(np.dot(state[VELOCITY] - deck_point_velocity, normal))
        relative_tilt = float(math.acos(min(1.0, max(-1.0, float(np.dot(body_z, normal))))))
    on_pad = offset <= pad_radius
    success = (on_pad and abs(impact_velocity) <= thresholds.max_impact_speed
               and tilt <= thresholds.max_tilt
               and (thresholds.max_relative_tilt is None or relative_tilt <= thresholds.max_relative_tilt))
    peak = deck.nearest_peak_time(time)
    # One component on the point float: every peak is at the crest height exactly; else the deck height there.
    crest = deck.crest_height if deck.is_single_wave_float else deck.height(peak)
    return Landing(
        time=float(time),
        peak_time_error=float(time - peak),
        peak_height_error=float(crest - deck.height(time)),
        impact_velocity=impact_velocity,
        horizontal_speed=float(np.hypot(*relative_xy)),
        offset=offset,
        tilt=tilt,
        on_pad=bool(on_pad),
        success=bool(success),
        deck_roll=float(roll),
        deck_pitch=float(pitch),
        deck_heave_rate=float(heave_rate),
        deck_tilt_rate=float(math.hypot(roll_rate, pitch_rate)),
        relative_tilt=relative_tilt,
    )


def _deck_point_velocity(deck, time: float, point: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """Velocity of the deck-plane point under ``point`` (the plane moves rigidly with the hull).

    Three dofs: by central differences of the plane height at the same offset from the pad: the
    point's horizontal motion is the pad's, and the vertical speed is that of the plane at the point
    (its component along the normal is the rigid hull's, as for any point kept on the plane).
    Six dofs: the rigid hull's, ``v_pad + omega x r`` (:func:`_rigid_deck_point_velocity`), whose
    horizontal part also turns with the yaw rate.
    """
    if deck.kind == W.DECK_LINEAR_RESPONSE and int(deck.world[W.W_DECK_DOFS]) == W.DECK_SIX_DOFS:
        return _rigid_deck_point_velocity(deck, time, point)
    pad0 = np.array(deck.pad_position(time))
    dx, dy = point[:2] - pad0

    def plane_height(t):
        x, y = deck.pad_position(t)
        return float(deck._world_functions.deck_surface(deck.world, t, dx, dy)), x, y

    (z1, x1, y1), (z0, x0, y0) = plane_height(time + h), plane_height(time - h)
    return np.array([(x1 - x0) / (2 * h), (y1 - y0) / (2 * h), (z1 - z0) / (2 * h)])


def hull_angular_velocity(heading: float, yaw: float, pitch: float, roll: float, yaw_rate: float,
                          pitch_rate: float, roll_rate: float) -> np.ndarray:
    """The hull's angular velocity in the world frame for ``R = Rz(heading + yaw) Ry(pitch) Rx(roll)``:
    ``yaw_rate e_z + pitch_rate Rz e_y + roll_rate Rz Ry e_x``."""
    c, s = math.cos(heading + yaw), math.sin(heading + yaw)
    c_p, s_p = math.cos(pitch), math.sin(pitch)
    return np.array([-pitch_rate * s + roll_rate * c * c_p, pitch_rate * c + roll_rate * s * c_p,
                     yaw_rate - roll_rate * s_p])


def _rigid_deck_point_velocity(deck, time: float, point: np.ndarray) -> np.ndarray:
    """Velocity of the hull-fixed deck point under ``point``: ``v_pad + omega x r``, ``r`` from the pad centre to
    the point of the deck plane under ``point``, ``omega`` :func:`hull_angular_velocity` (the pad moves with the
    hull: ``d(L n)/dt = omega x L n``)."""
    motion = deck.motion(time)
    x, y, z, nx, ny, nz = deck._world_functions.deck_plane(deck.world, time)
    dx, dy = point[0] - x, point[1] - y
    r = np.array([dx, dy, -(nx * dx + ny * dy) / nz])
    omega = hull_angular_velocity(float(deck.world[W.W_HEADING]), motion[11], motion[4], motion[3], motion[12],
                                  motion[6], motion[5])
    return np.array([motion[9], motion[10], motion[1]]) + np.cross(omega, r)
