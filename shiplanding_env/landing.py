"""Touchdown figures: the landing metrics of the project's design notes, from the state at first contact."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

import numpy as np

from shiplanding_env.dynamics import ATTITUDE, PITCH, POSITION, ROLL, VELOCITY, VZ, rotation_matrix
from shiplanding_env.params import QuadrotorParams
from shiplanding_env.scenario import Scenario


@dataclass(frozen=True)
class SuccessThresholds:
    """A touchdown is a success when it is on the pad and within these limits."""

    max_impact_speed: float = 1.0
    """Largest |impact_velocity| in m/s (relative vertical speed quad - deck)."""
    max_tilt: float = math.radians(15.0)
    """Largest angle between the body z axis and the vertical, in rad."""


def tilt_angle(roll: float, pitch: float) -> float:
    """Angle between the body z axis and the inertial z axis."""
    return math.acos(min(1.0, max(-1.0, math.cos(roll) * math.cos(pitch))))


@dataclass(frozen=True)
class Landing:
    """What a touchdown on the deck was like (SI units).

    ``time`` t_c; ``peak_time_error`` t_c minus the nearest deck-peak time; ``peak_height_error``
    deck height at that peak minus deck height at t_c (>= 0 at a maximum); ``impact_velocity``
    quad vz minus deck heave rate (signed, negative = closing); ``horizontal_speed`` relative to
    the vessel; ``offset`` of the landing-gear contact point from the pad centre, horizontal;
    ``tilt``; ``on_pad``; ``success``.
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

    def to_dict(self) -> dict:
        return asdict(self)


LANDING_FIELDS = tuple(f.name for f in fields(Landing))


def landing_report(state: np.ndarray, time: float, scenario: Scenario,
                   params: QuadrotorParams,
                   thresholds: SuccessThresholds = SuccessThresholds()) -> Landing:
    """The :class:`Landing` of a quadrotor in ``state`` touching the deck at ``time``."""
    deck = scenario.deck
    vessel_xy = np.array(scenario.vessel.horizontal_position(time))
    gear_point = state[POSITION] - params.gear_height * rotation_matrix(*state[ATTITUDE])[:, 2]
    offset = float(np.hypot(*(gear_point[:2] - vessel_xy)))
    relative_xy = state[VELOCITY][:2] - np.array(scenario.vessel.velocity)
    impact_velocity = float(state[VZ] - deck.heave_rate(time))
    tilt = tilt_angle(state[ROLL], state[PITCH])
    on_pad = offset <= scenario.vessel.pad_radius
    success = (on_pad and abs(impact_velocity) <= thresholds.max_impact_speed
               and tilt <= thresholds.max_tilt)
    peak = deck.nearest_peak_time(time)
    # One component: every peak is at the crest height exactly; more: the deck height at that peak.
    crest = deck.crest_height if len(scenario.sea.components()) == 1 else deck.height(peak)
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
    )
