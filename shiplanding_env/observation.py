"""Observation specs: one table (name, low, high, unit, meaning) per observation layout.

The observation space, the env docstring's table and the named indices all come from the
table, so a new observation mode (a sensor-only one) is a new table plus the kernel that fills it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from gymnasium import spaces


@dataclass(frozen=True)
class ObservationField:
    name: str
    low: float
    high: float
    unit: str
    meaning: str


@dataclass(frozen=True)
class ObservationSpec:
    """An ordered table of observation fields."""

    fields: tuple[ObservationField, ...]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.fields)

    @property
    def size(self) -> int:
        return len(self.fields)

    def index(self, name: str) -> int:
        """Position of field ``name``; raises ``ValueError`` naming the known fields."""
        try:
            return self.names.index(name)
        except ValueError:
            raise ValueError(f"unknown observation field {name!r}; expected one of {self.names}") from None

    @property
    def low(self) -> np.ndarray:
        return np.array([f.low for f in self.fields], dtype=np.float32)

    @property
    def high(self) -> np.ndarray:
        return np.array([f.high for f in self.fields], dtype=np.float32)

    def space(self) -> spaces.Box:
        return spaces.Box(self.low, self.high, dtype=np.float32)

    def markdown_table(self) -> str:
        """The table for docstrings and docs."""
        lines = ["| Num | Observation | Min | Max | Unit |", "|-----|-------------|-----|-----|------|"]
        for i, f in enumerate(self.fields):
            lines.append(f"| {i} | {f.name}: {f.meaning} | {f.low:.4g} | {f.high:.4g} | {f.unit} |")
        return "\n".join(lines)


PRIVILEGED = ObservationSpec((
    ObservationField("x_rel", -25, 25, "m", "x of the centroid relative to the pad centre"),
    ObservationField("y_rel", -25, 25, "m", "y of the centroid relative to the pad centre"),
    ObservationField("z_rel", -10, 25, "m", "z of the centroid above the deck"),
    ObservationField("vx_rel", -20, 20, "m/s", "x velocity relative to the vessel"),
    ObservationField("vy_rel", -20, 20, "m/s", "y velocity relative to the vessel"),
    ObservationField("vz_rel", -25, 25, "m/s", "vertical velocity relative to the deck"),
    ObservationField("roll", -1.3, 1.3, "rad", "roll"),
    ObservationField("pitch", -1.3, 1.3, "rad", "pitch"),
    ObservationField("yaw", -math.pi, math.pi, "rad", "yaw, wrapped to [-pi, pi)"),
    ObservationField("p", -30, 30, "rad/s", "body roll rate"),
    ObservationField("q", -30, 30, "rad/s", "body pitch rate"),
    ObservationField("r", -30, 30, "rad/s", "body yaw rate"),
    ObservationField("deck_heave", -3, 3, "m", "deck heave (height about its mean)"),
    ObservationField("deck_heave_rate", -25, 25, "m/s", "deck heave rate"),
    ObservationField("time_to_peak", 0, 60, "s", "time to the next deck peak"),
    ObservationField("encounter_period", 0, 60, "s", "encounter period T_max (13) of the dominant wave"),
    ObservationField("wave_amplitude", 0, 3, "m", "crest above the mean deck (sum of the wave amplitudes)"),
    ObservationField("gear_clearance", -1, 25, "m",
                     "landing-gear clearance above the deck or the water beneath it (an altimeter)"),
))
"""ShipLanding-v0's observation: the relative state plus the true deck motion and its next peak (privileged)."""

PRIVILEGED_DECK = ObservationSpec((
    *PRIVILEGED.fields[:3],
    ObservationField("vx_rel", -20, 20, "m/s", "x velocity relative to the pad centre"),
    ObservationField("vy_rel", -20, 20, "m/s", "y velocity relative to the pad centre"),
    *PRIVILEGED.fields[5:12],
    ObservationField("deck_heave", -5, 5, "m", "pad-centre height about the deck's mean height"),
    ObservationField("deck_heave_rate", -25, 25, "m/s", "pad-centre vertical speed"),
    ObservationField("deck_roll", -1.3, 1.3, "rad", "deck roll about the vessel's bow axis"),
    ObservationField("deck_pitch", -1.3, 1.3, "rad", "deck pitch about the vessel's beam axis"),
    ObservationField("deck_roll_rate", -10, 10, "rad/s", "deck roll rate"),
    ObservationField("deck_pitch_rate", -10, 10, "rad/s", "deck pitch rate"),
    ObservationField("time_to_peak", 0, 60, "s", "time to the next local maximum of the true deck heave"),
    ObservationField("peak_heave", -5, 5, "m", "deck heave at that maximum"),
    ObservationField("hs", 0, 20, "m", "significant wave height of the sea state"),
    ObservationField("tp", 0, 30, "s", "peak period of the sea state"),
    PRIVILEGED.fields[17],
))
"""The privileged observation of the irregular-sea ids: the relative state, the true deck motion (heave, roll,
pitch and their rates), the true next heave maximum (the oracle), and the sea state's Hs and Tp."""

SENSORS = ObservationSpec((
    ObservationField("x_rel", -25, 25, "m", "x of the centroid relative to the pad centre (relative positioning)"),
    ObservationField("y_rel", -25, 25, "m", "y of the centroid relative to the pad centre (relative positioning)"),
    ObservationField("z_rel", -10, 25, "m", "z of the centroid above the pad centre (relative positioning)"),
    ObservationField("vx_rel", -20, 20, "m/s", "x velocity relative to the pad centre"),
    ObservationField("vy_rel", -20, 20, "m/s", "y velocity relative to the pad centre"),
    ObservationField("vz_rel", -25, 25, "m/s", "vertical velocity relative to the pad centre"),
    ObservationField("roll", -1.3, 1.3, "rad", "roll (AHRS)"),
    ObservationField("pitch", -1.3, 1.3, "rad", "pitch (AHRS)"),
    ObservationField("yaw", -math.pi, math.pi, "rad", "yaw (AHRS), wrapped to [-pi, pi)"),
    ObservationField("p", -30, 30, "rad/s", "body roll rate (gyroscope)"),
    ObservationField("q", -30, 30, "rad/s", "body pitch rate (gyroscope)"),
    ObservationField("r", -30, 30, "rad/s", "body yaw rate (gyroscope)"),
    ObservationField("vx", -20, 20, "m/s", "own x velocity over ground (GNSS)"),
    ObservationField("vy", -20, 20, "m/s", "own y velocity over ground (GNSS)"),
    ObservationField("vz", -25, 25, "m/s", "own vertical velocity (GNSS)"),
    ObservationField("altitude", -10, 30, "m", "own height above mean sea level (GNSS)"),
    ObservationField("deck_heave", -5, 5, "m", "pad-centre height about the deck's mean, broadcast (late)"),
    ObservationField("deck_heave_rate", -25, 25, "m/s", "pad-centre vertical speed, broadcast by the vessel (late)"),
    ObservationField("deck_roll", -1.3, 1.3, "rad", "deck roll, broadcast by the vessel (late)"),
    ObservationField("deck_pitch", -1.3, 1.3, "rad", "deck pitch, broadcast by the vessel (late)"),
    ObservationField("gear_clearance", -1, 25, "m", "landing-gear clearance above the surface below (rangefinder)"),
))
"""The sensor-only observation: what the quadrotor's own sensors and the vessel's motion broadcast tell
(noise, bias and latency from :class:`shiplanding_env.sensors.SensorModel`); no wave parameters and no
time to the next peak."""

OBSERVATIONS = {"paper": PRIVILEGED, "deck": PRIVILEGED_DECK, "sensors": SENSORS}
"""Observation modes by name (the env's ``observation`` argument)."""
