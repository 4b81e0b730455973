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
