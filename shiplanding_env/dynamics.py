"""The quadrotor equations of motion, written once (paper eqs. (1)-(5)).

:func:`state_derivative` is plain scalar Python. The simulator compiles it with numba;
:func:`casadi_state_derivative` re-binds the same code to CasADi's ``sin`` and ``cos``
so that the NMPC's prediction model is *this* function, not a copy of it.

State ``x = [p (3), v (3), rpy (3), omega_body (3)]``: inertial position, inertial
velocity, roll-pitch-yaw (Z-Y-X Euler angles, ``R = Rz(psi) Ry(theta) Rx(phi)``) and the
body angular rate. Input ``u = [f_t, tau_x, tau_y, tau_z]``: collective thrust along the
body z axis and body torques. z points up; gravity is ``[0, 0, -g]``. An external wrench
``w = [F_x, F_y, F_z, T_x, T_y, T_z]`` (force in the world frame, torque in the body frame: wind,
gusts, a tether) enters eqs. (4) and (5); it is zero unless a disturbance supplies one.
"""

from __future__ import annotations

import math
import types
from math import cos, sin

import numpy as np

STATE_SIZE = 12
INPUT_SIZE = 4
WRENCH_SIZE = 6
NO_WRENCH = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

# Named entries and slices of the state vector.
X, Y, Z, VX, VY, VZ, ROLL, PITCH, YAW, P, Q, R = range(STATE_SIZE)
POSITION, VELOCITY, ATTITUDE, BODY_RATES = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)


def state_derivative(x, u, c, w=NO_WRENCH):
    """Time derivative of the state, as a tuple of 12 scalars.

    ``c`` are the constants from :meth:`QuadrotorParams.dynamics_constants`:
    ``(m, Ixx, Iyy, Izz, kdf_x, kdf_y, kdf_z, kdm_x, kdm_y, kdm_z, g)``; ``w`` the external
    wrench (world-frame force, body torque; zero by default).

    * (1)+(4): ``m dv/dt = m g + R [0, 0, f_t] - K_df v + F_ext``;
    * (2): ``d rpy/dt = T omega`` with
      ``T = [[1, s_phi t_theta, c_phi t_theta], [0, c_phi, -s_phi], [0, s_phi/c_theta, c_phi/c_theta]]``;
    * (5): ``I domega/dt = tau + T_ext - K_dm omega - omega x (I omega)``, ``I`` diagonal.
    """
    m, ixx, iyy, izz, kfx, kfy, kfz, kmx, kmy, kmz, g = c
    vx, vy, vz = x[3], x[4], x[5]
    phi, theta, psi = x[6], x[7], x[8]
    p, q, r = x[9], x[10], x[11]
    f_t, tau_x, tau_y, tau_z = u[0], u[1], u[2], u[3]

    s_phi, c_phi = sin(phi), cos(phi)
    s_the, c_the = sin(theta), cos(theta)
    s_psi, c_psi = sin(psi), cos(psi)
    t_the = s_the / c_the

    # Third column of R (body z axis in the inertial frame) times the thrust.
    ax = (c_psi * s_the * c_phi + s_psi * s_phi) * f_t / m - kfx * vx / m + w[0] / m
    ay = (s_psi * s_the * c_phi - c_psi * s_phi) * f_t / m - kfy * vy / m + w[1] / m
    az = (c_the * c_phi) * f_t / m - g - kfz * vz / m + w[2] / m

    phi_dot = p + s_phi * t_the * q + c_phi * t_the * r
    theta_dot = c_phi * q - s_phi * r
    psi_dot = (s_phi * q + c_phi * r) / c_the

    p_dot = (tau_x + w[3] - kmx * p - (izz - iyy) * q * r) / ixx
    q_dot = (tau_y + w[4] - kmy * q - (ixx - izz) * p * r) / iyy
    r_dot = (tau_z + w[5] - kmz * r - (iyy - ixx) * p * q) / izz

    return (vx, vy, vz, ax, ay, az, phi_dot, theta_dot, psi_dot, p_dot, q_dot, r_dot)


def rotation_matrix(phi: float, theta: float, psi: float) -> np.ndarray:
    """Body-to-inertial rotation ``R = Rz(psi) Ry(theta) Rx(phi)`` of eq. (1)."""
    sf, cf = math.sin(phi), math.cos(phi)
    st, ct = math.sin(theta), math.cos(theta)
    sp, cp = math.sin(psi), math.cos(psi)
    return np.array([
        [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
        [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
        [-st, ct * sf, ct * cf],
    ])


def euler_rate_matrix(phi: float, theta: float) -> np.ndarray:
    """Matrix ``T`` of eq. (2): ``d rpy/dt = T omega_body``."""
    sf, cf = math.sin(phi), math.cos(phi)
    tt, ct = math.tan(theta), math.cos(theta)
    return np.array([[1.0, sf * tt, cf * tt], [0.0, cf, -sf], [0.0, sf / ct, cf / ct]])


def casadi_state_derivative(x, u, c, w=NO_WRENCH):
    """:func:`state_derivative` evaluated on CasADi symbols; returns a 12x1 expression."""
    import casadi

    namespace = dict(state_derivative.__globals__, sin=casadi.sin, cos=casadi.cos)
    symbolic = types.FunctionType(state_derivative.__code__, namespace, "casadi_state_derivative")
    return casadi.vertcat(*symbolic(x, u, c, w))


def numpy_rk4_step(x: np.ndarray, u: np.ndarray, c: tuple, h: float, w=NO_WRENCH) -> np.ndarray:
    """One classical RK4 step of length ``h`` in plain numpy (reference implementation)."""
    def f(state):
        return np.array(state_derivative(state, u, c, w))

    k1 = f(x)
    k2 = f(x + 0.5 * h * k1)
    k3 = f(x + 0.5 * h * k2)
    k4 = f(x + h * k3)
    return x + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
