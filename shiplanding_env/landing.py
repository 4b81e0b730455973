"""Touchdown figures: the landing metrics of DESIGN.md, from the state at first contact."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shiplanding_env.dynamics import rotation_matrix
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


def landing_report(state: np.ndarray, time: float, scenario: Scenario,
                   params: QuadrotorParams,
                   thresholds: SuccessThresholds = SuccessThresholds()) -> dict:
    """Landing figures for a quadrotor in ``state`` touching the deck at ``time``.

    Keys: ``time`` (t_c), ``peak_time_error`` (t_c - nearest deck-peak time),
    ``peak_height_error`` (crest height - deck height at t_c, >= 0),
    ``impact_velocity`` (quad vz - deck vz, signed; negative means closing),
    ``horizontal_speed`` (relative to the vessel), ``offset`` (landing-gear contact point
    from the pad centre, horizontal), ``tilt``, ``on_pad``, ``success``.
    """
    deck = scenario.deck
    vessel_xy = np.array(scenario.vessel.horizontal_position(time))
    gear_point = state[:3] - params.gear_height * rotation_matrix(*state[6:9])[:, 2]
    offset = float(np.hypot(*(gear_point[:2] - vessel_xy)))
    relative_xy = state[3:5] - np.array(scenario.vessel_velocity)
    impact_velocity = float(state[5] - deck.heave_rate(time))
    tilt = tilt_angle(state[6], state[7])
    on_pad = offset <= scenario.pad_radius
    success = (on_pad and abs(impact_velocity) <= thresholds.max_impact_speed
               and tilt <= thresholds.max_tilt)
    return {
        "time": float(time),
        "peak_time_error": float(time - deck.nearest_peak_time(time)),
        "peak_height_error": float(deck.crest_height - deck.height(time)),
        "impact_velocity": impact_velocity,
        "horizontal_speed": float(np.hypot(*relative_xy)),
        "offset": offset,
        "tilt": tilt,
        "on_pad": bool(on_pad),
        "success": bool(success),
    }
