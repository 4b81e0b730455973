"""Quadrotor parameters (paper Table 1) and the rotor mixing of eq. (3)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

GRAVITY = 9.81
"""Gravitational acceleration in m/s^2, used by the quadrotor and the wave dispersion (8)."""


@dataclass(frozen=True)
class QuadrotorParams:
    """Physical parameters of the quadrotor.

    Mass, inertia, thrust factor ``b``, drag factor ``d`` and arm length ``l`` are the
    paper's Table 1. The paper gives no values for the drag matrices ``K_df``, ``K_dm``,
    the rotor speed limits or the landing gear; the values here are our choice:

    * ``rotor_speed_max`` = 280 rad/s, so that the maximum collective thrust
      ``4 b Omega_max^2`` = 25.3 N is about 2.6 times the hover thrust ``m g`` = 9.81 N.
    * ``rotor_speed_min`` = 0 rad/s (rotors can stop, they cannot reverse).
    * ``linear_drag`` = 0.05 N s/m per axis, ``angular_drag`` = 1e-3 N m s/rad per axis.
    * ``gear_height`` = 0.1 m: the landing gear touches down 0.1 m below the centroid
      along the body z axis (the offset visible after landing in the paper's Fig. 5).
    """

    mass: float = 1.0
    inertia_xx: float = 0.01
    inertia_yy: float = 0.01
    inertia_zz: float = 0.02
    thrust_factor: float = 8.06e-5
    drag_factor: float = 1.0e-6
    arm_length: float = 0.21
    linear_drag: tuple[float, float, float] = (0.05, 0.05, 0.05)
    angular_drag: tuple[float, float, float] = (1.0e-3, 1.0e-3, 1.0e-3)
    rotor_speed_min: float = 0.0
    rotor_speed_max: float = 280.0
    gear_height: float = 0.1
    gravity: float = GRAVITY

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            values = value if isinstance(value, tuple) else (value,)
            if f.name in ("linear_drag", "angular_drag") and len(values) != 3:
                raise ValueError(f"QuadrotorParams.{f.name} must have 3 entries, got {value!r}")
            for v in values:
                if not (isinstance(v, (int, float)) and math.isfinite(v)):
                    raise ValueError(f"QuadrotorParams.{f.name} must be finite numbers, got {value!r}")
        positive = ("mass", "inertia_xx", "inertia_yy", "inertia_zz", "thrust_factor",
                    "drag_factor", "arm_length", "rotor_speed_max", "gravity")
        for name in positive:
            if getattr(self, name) <= 0:
                raise ValueError(f"QuadrotorParams.{name} must be > 0, got {getattr(self, name)!r}")
        if any(v < 0 for v in self.linear_drag + self.angular_drag):
            raise ValueError(
                f"drag coefficients must be >= 0, got linear_drag={self.linear_drag!r}, "
                f"angular_drag={self.angular_drag!r}"
            )
        if not 0 <= self.rotor_speed_min < self.rotor_speed_max:
            raise ValueError(
                f"need 0 <= rotor_speed_min < rotor_speed_max, got {self.rotor_speed_min!r} "
                f"and {self.rotor_speed_max!r}"
            )
        if self.gear_height < 0:
            raise ValueError(f"QuadrotorParams.gear_height must be >= 0, got {self.gear_height!r}")

    def dynamics_constants(self) -> tuple[float, ...]:
        """The constants of eqs. (4)-(5), in the order :func:`state_derivative` takes them."""
        return (float(self.mass), float(self.inertia_xx), float(self.inertia_yy),
                float(self.inertia_zz), *map(float, self.linear_drag),
                *map(float, self.angular_drag), float(self.gravity))

    @property
    def hover_thrust(self) -> float:
        """Collective thrust that balances gravity, in N."""
        return self.mass * self.gravity

    def mixing_matrix(self) -> np.ndarray:
        """Matrix ``M`` of eq. (3): ``[f_t, tau_x, tau_y, tau_z] = M @ Omega**2``."""
        b, d, l = self.thrust_factor, self.drag_factor, self.arm_length
        return np.array([
            [b, b, b, b],
            [b * l, 0.0, -b * l, 0.0],
            [0.0, b * l, 0.0, -b * l],
            [d, -d, d, -d],
        ])

    def squared_rotor_speed_bounds(self) -> tuple[float, float]:
        """Lower and upper bound of each ``Omega_i**2``."""
        return self.rotor_speed_min**2, self.rotor_speed_max**2

    def input_box(self) -> tuple[np.ndarray, np.ndarray]:
        """Smallest box containing every input the rotors can produce (the action space).

        The reachable set itself is the polytope ``M @ [w_min, w_max]^4``; inputs inside
        the box but outside the polytope are saturated by :func:`saturate_input`.
        """
        w_lo, w_hi = self.squared_rotor_speed_bounds()
        b, d, l = self.thrust_factor, self.drag_factor, self.arm_length
        span = w_hi - w_lo
        low = np.array([4 * b * w_lo, -b * l * span, -b * l * span, -2 * d * span])
        high = np.array([4 * b * w_hi, b * l * span, b * l * span, 2 * d * span])
        return low, high
