"""What happens after touchdown: the landing gear on the moving deck for the next second or two.

A touchdown is judged by its outcome, not by thresholds on the state at first contact. From that state the
quadrotor is simulated as one 3-D rigid body (the mass and inertia of :class:`QuadrotorParams`) standing on
four landing-gear feet, each a compliant penalty contact with Coulomb friction, on the deck plane as it heaves,
rolls and pitches, while the rotors follow a documented policy. The outcome is what the body did: it stayed on
the pad (``held``), fell over its gear (``tipped``), slid away or off the pad (``slid``), left the deck
(``bounced``), or struck it harder than the gear can take (``hard``). The model, every parameter and the
closed-form checks are in ``docs/contact.md``.

The body. Position ``p`` and velocity ``v`` (world frame, z up), attitude as a unit quaternion ``q``, angular
momentum ``L`` about the centroid (world frame; body rates ``omega = I^-1 R^T L``):
``m dv/dt = m g + f_t R e_z + F_ext - K_df v + sum_i F_i`` and ``dL/dt = sum_i r_i x F_i - R K_dm omega``
(Euler's equations; the rotors give no torque after touchdown). ``R`` is the attitude's rotation matrix,
``r_i`` the arm from the centroid to foot ``i``, ``f_t`` the thrust of the rotor policy, ``F_ext`` a constant
external force (the wind's).

The gear. Four feet at body ``(+-half_length, +-half_width, -gear_height)``: the ends of two skids along body x,
``2 half_width`` apart, ``gear_height`` below the centroid (:attr:`QuadrotorParams.gear_height`).

A foot. Penetration ``d = -(x_foot - p_deck) . n`` and normal speed ``u_n`` of the foot relative to the deck
material under it (negative: closing). Normal force ``F_n = max(0, k d - c u_n)`` while ``d >= 0`` (a linear
spring-damper that cannot pull); ``k`` and ``c`` per foot are set so that the body dropped flat on its four
feet (gravity aside) leaves after a force pulse of ``contact_time`` with the restitution ``e`` (closed form in
:func:`restitution_of_damping_ratio`; matched to the step by :func:`matched_contact`). Friction: a stick
spring from the foot to an anchor fixed in the deck (``k_t = k``, ``c_t = c``), its force limited to the
Coulomb cone ``|F_t| <= mu F_n``; past the cone the foot slips at ``mu F_n`` and the anchor follows it. Static
and kinetic friction are one ``mu``.

The deck. A rigid plane, given as a *deck track*: ``DECK_COLUMNS`` numbers sampled every ``deck_dt`` from the
touchdown on (row ``j`` at ``t0 + j deck_dt``): the pad centre's position (3) and velocity (3), the deck's
unit normal (3) and angular velocity (3, world frame). Between rows the pad centre and the normal are cubic
Hermite interpolants (with the velocity and ``omega x n`` as their derivatives), so the plane's motion and the
deck velocity the contacts see are one consistent motion. :func:`fill_deck_track` fills a track from a world
array (from :func:`~shiplanding_env.world.deck_motion`, with which it compiles: the plane of
:func:`~shiplanding_env.world.deck_plane`); :func:`moving_deck` builds one from a closed-form heave and roll.
:func:`judge_touchdown` runs the contact phase of a touchdown in an episode's world, its deck track filled as the
phase reads it, and stops a settled phase early (:func:`contact_phase`, :class:`ContactJudge`: the env's
``touchdown="contact"``).

The integrator. Semi-implicit (symplectic) Euler with a fixed step ``dt``, as leapfrog: the velocities and
``L`` are kicked by the forces at the step's start (the first kick half a step, so that they live at half
steps), then the position drifts with the new velocity and the attitude turns by the new body rates taken at
the half-step attitude (a midpoint rule; without it anisotropic inertia drifts the energy at first order).
A foot that touches between two steps has the damping part of its first force weighted ``1/2 + f``, ``f`` the
fraction of the last step since it crossed the plane (from its penetration and closing speed): the impulse the
kick should carry over its interval. Both keep the closed-form checks of ``docs/contact.md`` within 0.2 % at
the default 1 ms step.

:func:`touchdown_outcome` is the kernel: plain scalar Python on float arrays that numba compiles
(:func:`compiled` gives the compiled functions); :func:`touchdown` is its validated Python entry point and
:func:`contact_parameters` packs and validates everything it needs into one float array (layout ``P_*``).
"""

from __future__ import annotations

import math
import types
from dataclasses import dataclass, fields

import numba
import numpy as np

from shiplanding_env.dynamics import STATE_SIZE
from shiplanding_env.params import QuadrotorParams
from shiplanding_env.world import (
    DECK_MOTION_SIZE,
    W_DECK_OFFSET,
    W_HEADING,
    W_INERTIA_DEV,
    W_MASS_DEV,
    W_PAD_RADIUS,
    W_THRUST_DEV,
    deck_motion,
)

HELD, TIPPED, SLID, BOUNCED, HARD, UNSETTLED, OFF_PAD = range(7)
OUTCOME_NAMES = ("held", "tipped", "slid", "bounced", "hard", "unsettled", "off_pad")
"""The outcome codes of :func:`touchdown_outcome`, by code. Checked at every step in this order after the
contact forces; the first that holds ends the phase:

* ``hard``: a foot touched the deck closing faster than ``hard_speed`` along the deck normal, or one foot's
  normal force exceeded ``max_force`` (the gear's structural limits);
* ``bounced``: no foot has touched the deck for longer than ``bounce_time``, or the lowest foot is higher
  than ``bounce_height`` above the deck;
* ``tipped``: the body's tilt from the deck normal exceeds the gear's smallest static tip-over angle
  ``atan(min(half_width, half_length) / gear_height)`` plus ``tip_margin``: it has rotated over a support edge;
* ``slid``: the gear centre (``gear_height`` below the centroid along body z, on the deck) has moved more than
  ``slide_limit`` relative to the deck since touchdown, or is farther than ``pad_radius`` from the pad centre.

At the end of ``duration``: ``held`` if all four feet touch the deck, ``bounced`` if none does, ``unsettled``
(rocking on some of its feet) otherwise; with the early stop on (``TouchdownCriteria.settle_time``), ``held``
already once the body has settled on its four feet and the deck holds it quasi-statically to the end
(:func:`contact_phase`). ``off_pad``: the gear centre was already off the pad at touchdown (nothing is
simulated), and ``hard`` at time 0 a first foot that closes too fast (nothing is simulated either)."""

FEET = 4
DECK_COLUMNS = 12
"""A deck track row: pad centre x, y, z; its velocity; the deck's unit normal; its angular velocity (world)."""

(P_MASS, P_IXX, P_IYY, P_IZZ, P_GRAVITY, P_DRAG_X, P_DRAG_Y, P_DRAG_Z, P_ANGULAR_DRAG_X, P_ANGULAR_DRAG_Y,
 P_ANGULAR_DRAG_Z, P_HALF_LENGTH, P_HALF_WIDTH, P_GEAR_HEIGHT, P_STIFFNESS, P_DAMPING, P_FRICTION,
 P_TANGENT_STIFFNESS, P_TANGENT_DAMPING, P_HARD_SPEED, P_MAX_FORCE, P_IDLE_THRUST, P_RAMP_TIME, P_HOLD_DOWN,
 P_PAD_RADIUS, P_SLIDE_LIMIT, P_BOUNCE_TIME, P_BOUNCE_HEIGHT, P_TIP_TILT, P_DURATION, P_STEP, P_SETTLE_TIME,
 P_SETTLE_SPEED, P_SETTLE_RATE) = range(34)
PARAMETER_SIZE = 34
"""Layout of the parameter array :func:`contact_parameters` builds (SI units; per-foot stiffness and damping;
``P_SETTLE_TIME`` 0: no early stop)."""

GUARD_STEP = 0.1
"""The early stop's quasi-static check samples the rest of the phase about every this many seconds (every
``max(1, round(GUARD_STEP / deck_dt))`` track rows): 30 samples a period of a 3 s deck motion."""
GUARD_LOAD = 0.25
"""The early stop's check: the deck must keep pressing the carried body with at least this fraction of its
weight (else it could leave the deck)."""
GUARD_FRICTION = 0.8
"""... and the tangential force it needs must stay within this fraction of the friction cone ``mu F_n`` (else it
could slide) ..."""
GUARD_SUPPORT = 0.8
"""... and its centre of pressure within this fraction of the support rectangle, ``|s_x| / half_length +
|s_y| / half_width <= GUARD_SUPPORT`` (at 1 one foot unloads: the body starts to rock or tip)."""

RESULT_FIELDS = ("outcome", "time", "impact_speed", "rebound_speed", "max_slide", "max_relative_tilt",
                 "bounce_height", "peak_force")
"""What :func:`touchdown_outcome` returns, in order: the outcome code; the time of the outcome (s after
touchdown: when the failure was found; for ``held`` the last time not all four feet touched; else the
duration); the largest closing speed of a foot along the deck normal when it touched (m/s); the centroid's
normal speed away from the deck when the body first left it (0: it never did); the largest slide of the gear
centre relative to the deck (m); the largest angle between body z and the deck normal (rad); the largest height
of the lowest foot above the deck while no foot touched (m); the largest normal force on one foot (N)."""
RESULT_SIZE = len(RESULT_FIELDS)


# --------------------------------------------------------------------------------------------------------------
# The kernel: plain scalar Python, compiled by numba (see compiled()).
# --------------------------------------------------------------------------------------------------------------

def deck_state(deck, deck_dt, t):
    """The deck at time t after touchdown, from the track ``deck`` (rows every ``deck_dt``): pad centre
    (x, y, z), its velocity, the unit normal and the angular velocity, 12 scalars.

    Cubic Hermite between rows for the pad centre (derivative: the rows' velocities) and the normal
    (derivative ``omega x n``); the velocity and ``omega`` are the interpolants' own rates (``omega``'s part
    along the normal, which no interpolant fixes, linear). Times past the track take its last row.
    """
    last = deck.shape[0] - 1
    s = t / deck_dt
    if s < 0.0:
        s = 0.0
    if s >= last:
        j = last - 1
        s = 1.0
    else:
        j = int(s)
        s -= j
    h = deck_dt
    s2, s3 = s * s, s * s * s
    h00, h10, h01, h11 = 2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, 3.0 * s2 - 2.0 * s3, s3 - s2
    d00, d10, d11 = (6.0 * s2 - 6.0 * s) / h, 3.0 * s2 - 4.0 * s + 1.0, 3.0 * s2 - 2.0 * s
    a, b = deck[j], deck[j + 1]
    px = h00 * a[0] + h10 * h * a[3] + h01 * b[0] + h11 * h * b[3]
    py = h00 * a[1] + h10 * h * a[4] + h01 * b[1] + h11 * h * b[4]
    pz = h00 * a[2] + h10 * h * a[5] + h01 * b[2] + h11 * h * b[5]
    vx = d00 * (a[0] - b[0]) + d10 * a[3] + d11 * b[3]
    vy = d00 * (a[1] - b[1]) + d10 * a[4] + d11 * b[4]
    vz = d00 * (a[2] - b[2]) + d10 * a[5] + d11 * b[5]
    # The normal's rate at each row: omega x n.
    ax_, ay_, az_ = a[10] * a[8] - a[11] * a[7], a[11] * a[6] - a[9] * a[8], a[9] * a[7] - a[10] * a[6]
    bx_, by_, bz_ = b[10] * b[8] - b[11] * b[7], b[11] * b[6] - b[9] * b[8], b[9] * b[7] - b[10] * b[6]
    nx = h00 * a[6] + h10 * h * ax_ + h01 * b[6] + h11 * h * bx_
    ny = h00 * a[7] + h10 * h * ay_ + h01 * b[7] + h11 * h * by_
    nz = h00 * a[8] + h10 * h * az_ + h01 * b[8] + h11 * h * bz_
    dnx = d00 * (a[6] - b[6]) + d10 * ax_ + d11 * bx_
    dny = d00 * (a[7] - b[7]) + d10 * ay_ + d11 * by_
    dnz = d00 * (a[8] - b[8]) + d10 * az_ + d11 * bz_
    norm = math.sqrt(nx * nx + ny * ny + nz * nz)
    nx, ny, nz = nx / norm, ny / norm, nz / norm
    along = dnx * nx + dny * ny + dnz * nz
    dnx, dny, dnz = (dnx - along * nx) / norm, (dny - along * ny) / norm, (dnz - along * nz) / norm
    # omega = n x dn/dt (its part across n) plus the spin about n, linear between the rows.
    spin_a = a[9] * a[6] + a[10] * a[7] + a[11] * a[8]
    spin_b = b[9] * b[6] + b[10] * b[7] + b[11] * b[8]
    spin = (1.0 - s) * spin_a + s * spin_b
    wx = ny * dnz - nz * dny + spin * nx
    wy = nz * dnx - nx * dnz + spin * ny
    wz = nx * dny - ny * dnx + spin * nz
    return px, py, pz, vx, vy, vz, nx, ny, nz, wx, wy, wz


def body_rates(qw, qx, qy, qz, lx, ly, lz, ixx, iyy, izz):
    """Body rates ``I^-1 R^T L`` of the angular momentum ``L`` (world frame) at attitude ``q``."""
    r00, r01, r02 = 1.0 - 2.0 * (qy * qy + qz * qz), 2.0 * (qx * qy - qw * qz), 2.0 * (qx * qz + qw * qy)
    r10, r11, r12 = 2.0 * (qx * qy + qw * qz), 1.0 - 2.0 * (qx * qx + qz * qz), 2.0 * (qy * qz - qw * qx)
    r20, r21, r22 = 2.0 * (qx * qz - qw * qy), 2.0 * (qy * qz + qw * qx), 1.0 - 2.0 * (qx * qx + qy * qy)
    return ((r00 * lx + r10 * ly + r20 * lz) / ixx, (r01 * lx + r11 * ly + r21 * lz) / iyy,
            (r02 * lx + r12 * ly + r22 * lz) / izz)


def rotate(qw, qx, qy, qz, wx, wy, wz, h):
    """The attitude ``q`` turned by the body rates ``(wx, wy, wz)`` for ``h`` s: ``q exp(h omega / 2)``,
    normalised."""
    angle2 = (wx * wx + wy * wy + wz * wz) * h * h
    if angle2 < 0.01:  # cos(a / 2) and sin(a / 2) / |omega| by their series, to a^6 / 46080
        ew = 1.0 - angle2 / 8.0 + angle2 * angle2 / 384.0
        sh = 0.5 * h * (1.0 - angle2 / 24.0 + angle2 * angle2 / 1920.0)
    else:
        angle = math.sqrt(angle2)
        ew, sh = math.cos(0.5 * angle), math.sin(0.5 * angle) * h / angle
    ex, ey, ez = sh * wx, sh * wy, sh * wz
    rw, rx = qw * ew - qx * ex - qy * ey - qz * ez, qw * ex + qx * ew + qy * ez - qz * ey
    ry, rz = qw * ey - qx * ez + qy * ew + qz * ex, qw * ez + qx * ey - qy * ex + qz * ew
    norm = math.sqrt(rw * rw + rx * rx + ry * ry + rz * rz)
    return rw / norm, rx / norm, ry / norm, rz / norm


def touchdown_outcome(state, thrust, force, deck, deck_dt, p, final):
    """Simulate the landing gear on the deck after touchdown; return the :data:`RESULT_FIELDS` as a tuple
    (the outcome an int, the rest floats) and write the body's final state into ``final`` (12, the layout of
    :mod:`shiplanding_env.dynamics`).

    ``state``: the quadrotor at touchdown (12, dynamics layout: position, velocity, roll-pitch-yaw, body
    rates). It is first moved along the deck normal so that its lowest foot is on the deck plane (the instant
    a foot touches; a state from a single gear point can be a few centimetres in or above the plane).
    ``thrust``: the collective thrust at touchdown (N); it ramps linearly to ``p[P_IDLE_THRUST]`` over
    ``p[P_RAMP_TIME]`` s (a ramp time of 0: idle at once). ``force``: a constant world-frame force on the
    centroid for the whole phase (3: the wind's drag at touchdown, say). ``deck``: the deck track from
    touchdown on (rows of :data:`DECK_COLUMNS` every ``deck_dt`` s, covering ``p[P_DURATION]``). ``p``: the
    parameters (:func:`contact_parameters`). Nothing is validated here (see :func:`touchdown`).

    With ``p[P_SETTLE_TIME] > 0`` the phase may end early as ``held`` (:func:`contact_phase`); ``final`` is then
    the state at that stop.
    """
    return contact_phase(state, thrust, force, deck, deck_dt, p, final, np.empty(0), 0.0)


def track_row(t, deck_dt, rows):
    """The first of the two track rows :func:`deck_state` reads at time ``t`` (a track of ``rows`` rows)."""
    s = t / deck_dt
    if s < 0.0:
        return 0
    if s >= rows - 1:
        return rows - 2
    return int(s)


def ensure_rows(world, t0, deck_dt, deck, have, j, motion):
    """Fill rows ``j`` and ``j + 1`` of the lazily filled track ``deck`` from ``world`` (those not yet filled,
    by the flags ``have``)."""
    for r in range(j, min(j + 2, deck.shape[0])):
        if have[r] == 0.0:
            fill_deck_rows(world, t0, deck_dt, deck, r, r + 1, motion)
            have[r] = 1.0


def quasi_static_hold(deck, deck_dt, have, world, t0, motion, lazy, t_stop, p, f_t, force, rx, ry, rz,
                      xbx, xby, xbz, ybx, yby, ybz):
    """Whether a body at rest on its four feet at ``t_stop``, carried rigidly with the deck from there to the
    end of the phase, stays held with margins (the check of the early stop, :func:`contact_phase`).

    At track rows from ``t_stop`` to ``p[P_DURATION]``, about every :data:`GUARD_STEP` s: the centroid's
    acceleration carried with the deck, ``a = a_pad + dw/dt x r + w x (w x r)`` (``r`` its offset from the pad
    centre at the stop, ``(rx, ry, rz)``, kept; ``a_pad`` the second derivative of the cubic Hermite interpolant
    from the previous sample, ``dw/dt`` the difference of the two samples), and the contact force that needs,
    ``F_c = m a - (m g + f_t n + F_ext - K_df v - hold_down n)`` (body z along the deck normal ``n``, thrust
    ``f_t`` at idle). Held when ``F_c . n >= GUARD_LOAD m g`` (it stays pressed on), ``|F_t| <= GUARD_FRICTION
    mu F_n`` (no slide) and its centre of pressure ``s = -gear_height F_t / F_n`` stays inside the support
    rectangle, ``|s . x_b| / half_length + |s . y_b| / half_width <= GUARD_SUPPORT`` (``x_b``, ``y_b``, the
    body axes at the stop: all four feet stay loaded). Left out: the moment that turns the body with the deck,
    ``I dw/dt`` (for a roll of 0.1 rad and 3 s, under 0.5 % of the weight's righting moment ``m g half_width``),
    and the turn of ``r`` and of the body axes with the deck after the stop.
    """
    rows = deck.shape[0]
    m, g, mu = p[P_MASS], p[P_GRAVITY], p[P_FRICTION]
    gear, half_l, half_w = p[P_GEAR_HEIGHT], p[P_HALF_LENGTH], p[P_HALF_WIDTH]
    kdx, kdy, kdz, hold_down = p[P_DRAG_X], p[P_DRAG_Y], p[P_DRAG_Z], p[P_HOLD_DOWN]
    stride = max(1, int(GUARD_STEP / deck_dt + 0.5))
    end = min(int(math.ceil(p[P_DURATION] / deck_dt - 1e-9)), rows - 1)
    j = min(max(int(math.ceil(t_stop / deck_dt - 1e-9)), 1), end)
    previous = max(j - stride, 0)
    while True:
        if lazy:
            for r in (previous, j):
                if have[r] == 0.0:
                    fill_deck_rows(world, t0, deck_dt, deck, r, r + 1, motion)
                    have[r] = 1.0
        a, b = deck[previous], deck[j]
        h = (j - previous) * deck_dt
        # The pad centre's acceleration at row j: the second derivative at its end of the cubic Hermite
        # interpolant from the previous sample (the rows' positions and velocities), error h^2 / 12 of the
        # motion's fourth derivative.
        apx = (6.0 * (a[0] - b[0]) + h * (2.0 * a[3] + 4.0 * b[3])) / (h * h)
        apy = (6.0 * (a[1] - b[1]) + h * (2.0 * a[4] + 4.0 * b[4])) / (h * h)
        apz = (6.0 * (a[2] - b[2]) + h * (2.0 * a[5] + 4.0 * b[5])) / (h * h)
        nx, ny, nz, ox, oy, oz = b[6], b[7], b[8], b[9], b[10], b[11]
        odx, ody, odz = (b[9] - a[9]) / h, (b[10] - a[10]) / h, (b[11] - a[11]) / h
        wrx, wry, wrz = oy * rz - oz * ry, oz * rx - ox * rz, ox * ry - oy * rx  # w x r
        acx = apx + (ody * rz - odz * ry) + (oy * wrz - oz * wry)
        acy = apy + (odz * rx - odx * rz) + (oz * wrx - ox * wrz)
        acz = apz + (odx * ry - ody * rx) + (ox * wry - oy * wrx)
        vcx, vcy, vcz = b[3] + wrx, b[4] + wry, b[5] + wrz
        fcx = m * acx - (f_t - hold_down) * nx + kdx * vcx - force[0]
        fcy = m * acy - (f_t - hold_down) * ny + kdy * vcy - force[1]
        fcz = m * acz - (f_t - hold_down) * nz + kdz * vcz - force[2] + m * g
        fn = fcx * nx + fcy * ny + fcz * nz
        if fn < GUARD_LOAD * m * g:
            return False
        ftx, fty, ftz = fcx - fn * nx, fcy - fn * ny, fcz - fn * nz
        if math.sqrt(ftx * ftx + fty * fty + ftz * ftz) > GUARD_FRICTION * mu * fn:
            return False
        sx = -gear * (ftx * xbx + fty * xby + ftz * xbz) / fn
        sy = -gear * (ftx * ybx + fty * yby + ftz * ybz) / fn
        if abs(sx) / half_l + abs(sy) / half_w > GUARD_SUPPORT:
            return False
        if j >= end:
            return True
        previous, j = j, min(j + stride, end)


def contact_phase(state, thrust, force, deck, deck_dt, p, final, world, t0):
    """:func:`touchdown_outcome`, with two additions for the env.

    The deck track may be filled lazily: with a non-empty ``world`` (a world array, :mod:`shiplanding_env.world`)
    the rows of ``deck`` are filled from it (:func:`fill_deck_rows`, from time ``t0``) only when the phase first
    reads them, so a phase that ends early samples the deck only as far as it got; the rows are those
    :func:`fill_deck_track` gives, so the outcome is the same. With an empty ``world`` the track is read as given.

    The early stop (``p[P_SETTLE_TIME] > 0``): once the rotors are at idle (past ``p[P_RAMP_TIME]``), all four feet
    touch, and the centroid's velocity relative to the deck point under it and the body's angular velocity
    relative to the deck's stay below ``p[P_SETTLE_SPEED]`` and ``p[P_SETTLE_RATE]`` for ``p[P_SETTLE_TIME]`` s,
    the body has settled; if the rest of the phase is then held quasi-statically (:func:`quasi_static_hold`) the
    phase ends there as ``held`` (its time the last time not all four feet touched, as at the end of the phase;
    the figures are those up to the stop). Else it runs on (and the check is not tried again).
    """
    m, ixx, iyy, izz, g = p[P_MASS], p[P_IXX], p[P_IYY], p[P_IZZ], p[P_GRAVITY]
    kdx, kdy, kdz = p[P_DRAG_X], p[P_DRAG_Y], p[P_DRAG_Z]
    kmx, kmy, kmz = p[P_ANGULAR_DRAG_X], p[P_ANGULAR_DRAG_Y], p[P_ANGULAR_DRAG_Z]
    half_l, half_w, gear = p[P_HALF_LENGTH], p[P_HALF_WIDTH], p[P_GEAR_HEIGHT]
    k, c, mu, kt, ct = p[P_STIFFNESS], p[P_DAMPING], p[P_FRICTION], p[P_TANGENT_STIFFNESS], p[P_TANGENT_DAMPING]
    idle, ramp, hold_down = p[P_IDLE_THRUST], p[P_RAMP_TIME], p[P_HOLD_DOWN]
    dt = p[P_STEP]
    steps = int(math.ceil(p[P_DURATION] / dt - 1e-9))
    cos_tip = math.cos(p[P_TIP_TILT])
    slide2, pad2 = p[P_SLIDE_LIMIT] ** 2, p[P_PAD_RADIUS] ** 2

    # Attitude quaternion (w, x, y, z) from Z-Y-X Euler angles.
    cr, sr = math.cos(0.5 * state[6]), math.sin(0.5 * state[6])
    cp, sp = math.cos(0.5 * state[7]), math.sin(0.5 * state[7])
    cy, sy = math.cos(0.5 * state[8]), math.sin(0.5 * state[8])
    qw, qx = cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy
    qy, qz = cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy
    px, py, pz = state[0], state[1], state[2]
    vx, vy, vz = state[3], state[4], state[5]
    wbx, wby, wbz = state[9], state[10], state[11]
    lx = ly = lz = 0.0  # angular momentum about the centroid, world frame (set from the body rates at step 0)

    avx = avy = avz = awx = awy = awz = lag = 0.0
    touching = np.zeros(FEET)
    anchor = np.zeros(3 * FEET)
    lazy = world.shape[0] > 0
    rows = deck.shape[0]
    have = np.zeros(rows if lazy else 0)
    motion = np.empty(DECK_MOTION_SIZE if lazy else 0)
    settle_time, ramp_end = p[P_SETTLE_TIME], max(ramp, 0.0)
    settle_speed2, settle_rate2 = p[P_SETTLE_SPEED] ** 2, p[P_SETTLE_RATE] ** 2
    quiet_since, checked = -1.0, False

    outcome, t_out = -1, 0.0
    impact = rebound = max_slide2 = bounce = peak = 0.0
    min_cos = 1.0
    settled_at, airborne, was_touching = 0.0, 0.0, False
    tracer_x = tracer_y = tracer_z = 0.0
    t, contacts = 0.0, 0
    for step in range(steps + 1):
        t = step * dt
        if lazy:
            ensure_rows(world, t0, deck_dt, deck, have, track_row(t, deck_dt, rows), motion)
        dpx, dpy, dpz, dvx, dvy, dvz, nx, ny, nz, ox, oy, oz = deck_state(deck, deck_dt, t)
        # Rotation matrix (body to world) of the quaternion.
        r00 = 1.0 - 2.0 * (qy * qy + qz * qz)
        r01 = 2.0 * (qx * qy - qw * qz)
        r02 = 2.0 * (qx * qz + qw * qy)
        r10 = 2.0 * (qx * qy + qw * qz)
        r11 = 1.0 - 2.0 * (qx * qx + qz * qz)
        r12 = 2.0 * (qy * qz - qw * qx)
        r20 = 2.0 * (qx * qz - qw * qy)
        r21 = 2.0 * (qy * qz + qw * qx)
        r22 = 1.0 - 2.0 * (qx * qx + qy * qy)
        if step == 0:  # the lowest foot on the deck plane, and the deck point under the gear centre
            lowest = math.inf
            for i in range(FEET):
                bx, by = (1.0 - 2.0 * (i // 2)) * half_l, (1.0 - 2.0 * (i % 2)) * half_w
                fx = px + r00 * bx + r01 * by - r02 * gear
                fy = py + r10 * bx + r11 * by - r12 * gear
                fz = pz + r20 * bx + r21 * by - r22 * gear
                lowest = min(lowest, (fx - dpx) * nx + (fy - dpy) * ny + (fz - dpz) * nz)
            lowest += 1e-12  # the lowest foot just in contact
            px, py, pz = px - lowest * nx, py - lowest * ny, pz - lowest * nz
            gx, gy, gz = px - gear * r02, py - gear * r12, pz - gear * r22
            off = (gx - dpx) * nx + (gy - dpy) * ny + (gz - dpz) * nz
            tracer_x, tracer_y, tracer_z = gx - off * nx, gy - off * ny, gz - off * nz
            if ((tracer_x - dpx) ** 2 + (tracer_y - dpy) ** 2 + (tracer_z - dpz) ** 2) > pad2:
                outcome = OFF_PAD
                break
        if step == 0:
            lx = r00 * ixx * wbx + r01 * iyy * wby + r02 * izz * wbz
            ly = r10 * ixx * wbx + r11 * iyy * wby + r12 * izz * wbz
            lz = r20 * ixx * wbx + r21 * iyy * wby + r22 * izz * wbz
        wbx = (r00 * lx + r10 * ly + r20 * lz) / ixx  # omega = I^-1 R^T L
        wby = (r01 * lx + r11 * ly + r21 * lz) / iyy
        wbz = (r02 * lx + r12 * ly + r22 * lz) / izz
        wwx = r00 * wbx + r01 * wby + r02 * wbz
        wwy = r10 * wbx + r11 * wby + r12 * wbz
        wwz = r20 * wbx + r21 * wby + r22 * wbz

        if ramp > 0.0 and t < ramp:
            f_t = thrust + (idle - thrust) * (t / ramp)
        else:
            f_t = idle
        fsx = f_t * r02 - kdx * vx + force[0]
        fsy = f_t * r12 - kdy * vy + force[1]
        fsz = f_t * r22 - kdz * vz + force[2] - m * g
        tsx = tsy = tsz = 0.0  # contact torques about the centroid, world frame
        contacts, lowest = 0, math.inf
        for i in range(FEET):
            bx, by = (1.0 - 2.0 * (i // 2)) * half_l, (1.0 - 2.0 * (i % 2)) * half_w
            rx = r00 * bx + r01 * by - r02 * gear
            ry = r10 * bx + r11 * by - r12 * gear
            rz = r20 * bx + r21 * by - r22 * gear
            fx, fy, fz = px + rx, py + ry, pz + rz
            ex, ey, ez = fx - dpx, fy - dpy, fz - dpz
            gap = ex * nx + ey * ny + ez * nz
            lowest = min(lowest, gap)
            if gap > 0.0:
                touching[i] = 0.0
                continue
            contacts += 1
            # Foot velocity relative to the deck material under it.
            ux = vx + wwy * rz - wwz * ry - (dvx + oy * ez - oz * ey)
            uy = vy + wwz * rx - wwx * rz - (dvy + oz * ex - ox * ez)
            uz = vz + wwx * ry - wwy * rx - (dvz + ox * ey - oy * ex)
            un = ux * nx + uy * ny + uz * nz
            weight = 1.0
            if touching[i] == 0.0:  # it touches now: the closing speed, and a friction anchor under it
                touching[i] = 1.0
                impact = max(impact, -un)
                if un < 0.0 and step > 0:  # crossed the plane a fraction gap / (un dt) of a step ago
                    weight = 0.5 + min(1.0, gap / (un * dt))
                anchor[3 * i], anchor[3 * i + 1], anchor[3 * i + 2] = fx - gap * nx, fy - gap * ny, fz - gap * nz
            fn = -k * gap - c * un * weight
            if fn < 0.0:
                fn = 0.0
            sx, sy, sz = fx - anchor[3 * i], fy - anchor[3 * i + 1], fz - anchor[3 * i + 2]
            sn = sx * nx + sy * ny + sz * nz
            ftx = -kt * (sx - sn * nx) - ct * (ux - un * nx)
            fty = -kt * (sy - sn * ny) - ct * (uy - un * ny)
            ftz = -kt * (sz - sn * nz) - ct * (uz - un * nz)
            ft = math.sqrt(ftx * ftx + fty * fty + ftz * ftz)
            cone = mu * fn
            if ft > cone:  # slipping: the force on the cone, the anchor where the stick spring gives it
                scale = cone / ft
                ftx, fty, ftz = ftx * scale, fty * scale, ftz * scale
                anchor[3 * i], anchor[3 * i + 1], anchor[3 * i + 2] = fx + ftx / kt, fy + fty / kt, fz + ftz / kt
            fcx, fcy, fcz = fn * nx + ftx, fn * ny + fty, fn * nz + ftz
            fsx, fsy, fsz = fsx + fcx, fsy + fcy, fsz + fcz
            tsx += ry * fcz - rz * fcy
            tsy += rz * fcx - rx * fcz
            tsz += rx * fcy - ry * fcx
            peak = max(peak, fn)
        if contacts > 0 and hold_down > 0.0:
            fsx, fsy, fsz = fsx - hold_down * nx, fsy - hold_down * ny, fsz - hold_down * nz
        # Accelerations at t, and the torque about the centroid (world frame: contacts and rotor drag).
        avx, avy, avz = fsx / m, fsy / m, fsz / m
        awx = tsx - (r00 * kmx * wbx + r01 * kmy * wby + r02 * kmz * wbz)
        awy = tsy - (r10 * kmx * wbx + r11 * kmy * wby + r12 * kmz * wbz)
        awz = tsz - (r20 * kmx * wbx + r21 * kmy * wby + r22 * kmz * wbz)
        lag = 0.0 if step == 0 else 0.5 * dt  # the velocities are half a step behind the positions

        # The judgement of the state at t.
        if impact > p[P_HARD_SPEED] or peak > p[P_MAX_FORCE]:
            outcome = HARD
            break
        if contacts == 0:
            if was_touching and rebound == 0.0:
                rebound = ((vx + lag * avx - dvx - (oy * (pz - dpz) - oz * (py - dpy))) * nx
                           + (vy + lag * avy - dvy - (oz * (px - dpx) - ox * (pz - dpz))) * ny
                           + (vz + lag * avz - dvz - (ox * (py - dpy) - oy * (px - dpx))) * nz)
                if rebound > 0.0:  # back to the instant the lowest foot crossed the plane
                    rebound -= (avx * nx + avy * ny + avz * nz) * min(dt, lowest / rebound)
            airborne += dt
            bounce = max(bounce, lowest)
            if airborne > p[P_BOUNCE_TIME] or lowest > p[P_BOUNCE_HEIGHT]:
                outcome = BOUNCED
                break
        else:
            airborne = 0.0
            was_touching = True
        if contacts < FEET:
            settled_at = t
        cos_tilt = r02 * nx + r12 * ny + r22 * nz
        min_cos = min(min_cos, cos_tilt)
        if cos_tilt < cos_tip:
            outcome = TIPPED
            break
        gx, gy, gz = px - gear * r02, py - gear * r12, pz - gear * r22
        off = (gx - dpx) * nx + (gy - dpy) * ny + (gz - dpz) * nz
        gx, gy, gz = gx - off * nx, gy - off * ny, gz - off * nz
        slid = (gx - tracer_x) ** 2 + (gy - tracer_y) ** 2 + (gz - tracer_z) ** 2
        max_slide2 = max(max_slide2, slid)
        if slid > slide2 or (gx - dpx) ** 2 + (gy - dpy) ** 2 + (gz - dpz) ** 2 > pad2:
            outcome = SLID
            break
        if step == steps:
            break
        if settle_time > 0.0 and not checked:  # the early stop: settled on four feet, at idle, quiet for a while
            quiet = False
            if contacts == FEET and t >= ramp_end:
                ex, ey, ez = px - dpx, py - dpy, pz - dpz  # the centroid from the pad centre
                ux = vx + lag * avx - (dvx + oy * ez - oz * ey)
                uy = vy + lag * avy - (dvy + oz * ex - ox * ez)
                uz = vz + lag * avz - (dvz + ox * ey - oy * ex)
                quiet = (ux * ux + uy * uy + uz * uz <= settle_speed2
                         and (wwx - ox) ** 2 + (wwy - oy) ** 2 + (wwz - oz) ** 2 <= settle_rate2)
            if not quiet:
                quiet_since = -1.0
            elif quiet_since < 0.0:
                quiet_since = t
            elif t - quiet_since >= settle_time - 1e-9:
                checked = True
                if quasi_static_hold(deck, deck_dt, have, world, t0, motion, lazy, t, p, idle, force,
                                     px - dpx, py - dpy, pz - dpz, r00, r10, r20, r01, r11, r21):
                    break  # held (below: all four feet touch)

        # Semi-implicit Euler (leapfrog: the velocities at half steps, so the first kick is half a step):
        # velocities first, then positions and attitude from the new velocities.
        kick = 0.5 * dt if step == 0 else dt
        vx, vy, vz = vx + kick * avx, vy + kick * avy, vz + kick * avz
        lx, ly, lz = lx + kick * awx, ly + kick * awy, lz + kick * awz
        px, py, pz = px + dt * vx, py + dt * vy, pz + dt * vz
        # The attitude turns at the body rates of the new momentum at the half-step attitude (midpoint).
        wbx = (r00 * lx + r10 * ly + r20 * lz) / ixx
        wby = (r01 * lx + r11 * ly + r21 * lz) / iyy
        wbz = (r02 * lx + r12 * ly + r22 * lz) / izz
        hw, hx, hy, hz = rotate(qw, qx, qy, qz, wbx, wby, wbz, 0.5 * dt)
        wbx, wby, wbz = body_rates(hw, hx, hy, hz, lx, ly, lz, ixx, iyy, izz)
        qw, qx, qy, qz = rotate(qw, qx, qy, qz, wbx, wby, wbz, dt)
        # The anchors and the tracer are deck points: onto the plane, then carried with the deck.
        for i in range(FEET + 1):
            if i < FEET:
                if touching[i] == 0.0:
                    continue
                ax_, ay_, az_ = anchor[3 * i], anchor[3 * i + 1], anchor[3 * i + 2]
            else:
                ax_, ay_, az_ = tracer_x, tracer_y, tracer_z
            ex, ey, ez = ax_ - dpx, ay_ - dpy, az_ - dpz
            off = ex * nx + ey * ny + ez * nz
            ex, ey, ez = ex - off * nx, ey - off * ny, ez - off * nz
            ax_ = dpx + ex + dt * (dvx + oy * ez - oz * ey)
            ay_ = dpy + ey + dt * (dvy + oz * ex - ox * ez)
            az_ = dpz + ez + dt * (dvz + ox * ey - oy * ex)
            if i < FEET:
                anchor[3 * i], anchor[3 * i + 1], anchor[3 * i + 2] = ax_, ay_, az_
            else:
                tracer_x, tracer_y, tracer_z = ax_, ay_, az_

    if outcome == -1:
        if contacts == FEET:
            outcome, t_out = HELD, settled_at
        elif contacts == 0:
            outcome, t_out = BOUNCED, t
        else:
            outcome, t_out = UNSETTLED, t
    else:
        t_out = t
    # The final state, in the dynamics layout (Z-Y-X Euler angles of the quaternion; the velocities brought
    # level with the positions by the last half kick).
    final[0], final[1], final[2] = px, py, pz
    final[3], final[4], final[5] = vx + lag * avx, vy + lag * avy, vz + lag * avz
    final[6] = math.atan2(2.0 * (qy * qz + qw * qx), 1.0 - 2.0 * (qx * qx + qy * qy))
    final[7] = -math.asin(min(1.0, max(-1.0, 2.0 * (qx * qz - qw * qy))))
    final[8] = math.atan2(2.0 * (qx * qy + qw * qz), 1.0 - 2.0 * (qy * qy + qz * qz))
    final[9], final[10], final[11] = body_rates(qw, qx, qy, qz, lx + lag * awx, ly + lag * awy, lz + lag * awz,
                                                ixx, iyy, izz)
    max_tilt = math.acos(min(1.0, max(-1.0, min_cos)))
    return outcome, t_out, impact, rebound, math.sqrt(max_slide2), max_tilt, bounce, peak


def touchdown_batch(states, thrusts, forces, deck, deck_dt, p, results, finals):
    """:func:`touchdown_outcome` for each row of ``states`` (N x 12), ``thrusts`` (N) and ``forces`` (N x 3) on
    one deck track; the results into ``results`` (N x :data:`RESULT_SIZE`), the final states into ``finals``."""
    for j in range(states.shape[0]):
        o, t, a, b, s, tilt, h, f = touchdown_outcome(states[j], thrusts[j], forces[j], deck, deck_dt, p,
                                                      finals[j])
        results[j, 0], results[j, 1], results[j, 2], results[j, 3] = o, t, a, b
        results[j, 4], results[j, 5], results[j, 6], results[j, 7] = s, tilt, h, f


def fill_deck_track(world, t0, deck_dt, out):
    """Fill ``out`` (rows x :data:`DECK_COLUMNS`) with the deck of ``world`` at ``t0 + j deck_dt``
    (:func:`fill_deck_rows`, every row)."""
    fill_deck_rows(world, t0, deck_dt, out, 0, out.shape[0], np.empty(DECK_MOTION_SIZE))


def fill_deck_rows(world, t0, deck_dt, out, start, stop, motion):
    """Fill rows ``start`` to ``stop - 1`` of ``out`` with the deck of ``world`` at ``t0 + j deck_dt``
    (``motion``: scratch of ``DECK_MOTION_SIZE``), from one :func:`~shiplanding_env.world.deck_motion` a row.

    The pad centre and normal are :func:`~shiplanding_env.world.deck_plane`'s: the pad's horizontal position and
    ``W_DECK_OFFSET`` plus its heave, and ``n = R(psi, pitch, roll) e_z`` (the world's formula; yaw ``psi``: the
    heading ``W_HEADING`` plus the six-dof deck's yaw, ``deck_motion``'s entry 11, 0 on the others; roll and pitch
    0 on the point float: a flat deck). The velocity is the pad's (horizontal velocity and heave rate); the
    angular velocity follows from the Euler rates,
    ``omega = yaw_rate e_z + roll_rate Rz(psi) Ry(pitch) e_x + pitch_rate Rz(psi) e_y``.
    """
    for j in range(start, stop):
        t = t0 + j * deck_dt
        deck_motion(world, t, motion)
        roll, pitch, roll_rate, pitch_rate = motion[3], motion[4], motion[5], motion[6]
        psi = world[W_HEADING] + motion[11]
        c_psi, s_psi = math.cos(psi), math.sin(psi)
        c_r, s_r, c_p, s_p = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
        out[j, 0], out[j, 1], out[j, 2] = motion[7], motion[8], motion[0] + world[W_DECK_OFFSET]
        out[j, 3], out[j, 4], out[j, 5] = motion[9], motion[10], motion[1]
        out[j, 6] = c_psi * s_p * c_r + s_psi * s_r
        out[j, 7] = s_psi * s_p * c_r - c_psi * s_r
        out[j, 8] = c_p * c_r
        out[j, 9] = roll_rate * c_psi * c_p - pitch_rate * s_psi
        out[j, 10] = roll_rate * s_psi * c_p + pitch_rate * c_psi
        out[j, 11] = motion[12] - roll_rate * s_p


def judge_touchdown(world, t0, state, thrust, force, p, deck_dt, out):
    """The contact phase of a touchdown in the env: ``state`` at the contact time ``t0`` of the episode of
    ``world``, the rotors' ``thrust`` (N, at least 0) and the disturbance's world ``force`` (3) at touchdown; the
    :data:`RESULT_FIELDS` into ``out``.

    The parameters ``p`` are taken for the episode: the mass, inertia and idle thrust of its airframe (the
    world's ``W_MASS_DEV``, ``W_INERTIA_DEV`` and ``W_THRUST_DEV``; 0 but under a mismatch disturbance) and its
    pad radius (``W_PAD_RADIUS``). The deck track (rows every ``deck_dt`` from ``t0`` over ``p[P_DURATION]``) is
    filled from the world lazily, as the phase reads it (:func:`contact_phase`).
    """
    q = p.copy()
    mass, inertia = 1.0 + world[W_MASS_DEV], 1.0 + world[W_INERTIA_DEV]
    q[P_MASS] *= mass
    q[P_IXX] *= inertia
    q[P_IYY] *= inertia
    q[P_IZZ] *= inertia
    q[P_IDLE_THRUST] *= 1.0 + world[W_THRUST_DEV]
    q[P_PAD_RADIUS] = world[W_PAD_RADIUS]
    rows = int(math.ceil(q[P_DURATION] / deck_dt - 1e-9)) + 2
    track = np.empty((rows, DECK_COLUMNS))
    final = np.empty(STATE_SIZE)
    push = np.empty(3)  # a contiguous copy: the phase is compiled for the argument types touchdown_outcome gives it
    push[0], push[1], push[2] = force[0], force[1], force[2]
    o, t, a, b, s, tilt, h, f = contact_phase(state, max(thrust, 0.0), push, track, deck_dt, q, final, world, t0)
    out[0], out[1], out[2], out[3] = o, t, a, b
    out[4], out[5], out[6], out[7] = s, tilt, h, f


def judge_batch(indices, worlds, times, states, applied, wrenches, p, deck_dt, results):
    """:func:`judge_touchdown` for each env ``i`` of ``indices`` (its world, contact time, state, thrust
    ``applied[i, 0]`` and force ``wrenches[i, :3]``), into row ``k`` of ``results`` for ``indices[k]`` (over
    numba's threads in the parallel version)."""
    for k in numba.prange(indices.shape[0]):
        i = indices[k]
        judge_touchdown(worlds[i], times[i], states[i], applied[i, 0], wrenches[i, 0:3], p, deck_dt, results[k])


_COMPILED: dict = {}


def compiled() -> dict:
    """The compiled kernels, by name: ``touchdown_outcome``, ``touchdown_batch``, ``contact_phase``,
    ``judge_touchdown``, ``judge_batch`` (over numba's threads), ``judge_batch_serial`` (one thread),
    ``fill_deck_track`` and ``deck_state`` (numba, cached on disk with the simulator's kernels; compiled on the
    first call)."""
    if not _COMPILED:
        from shiplanding_env.simulator import compile_with_world

        def bound(function, name=None, **names):  # a copy of function whose globals name compiled kernels
            copy = types.FunctionType(function.__code__, dict(function.__globals__, **names), name or function.__name__)
            copy.__qualname__ = name or function.__qualname__
            return copy

        _COMPILED["deck_state"] = compile_with_world(deck_state)
        # The phase is compiled once; the entry points call it (not inlined copies: each would add its compile time).
        phase = compile_with_world(contact_phase, deck_state, body_rates, rotate, track_row, ensure_rows,
                                   fill_deck_rows, quasi_static_hold)
        _COMPILED["contact_phase"] = phase
        outcome = numba.njit(cache=True, error_model="numpy")(bound(touchdown_outcome, contact_phase=phase))
        _COMPILED["touchdown_outcome"] = outcome
        batch = bound(touchdown_batch, touchdown_outcome=outcome)
        _COMPILED["touchdown_batch"] = numba.njit(cache=True, error_model="numpy")(batch)
        _COMPILED["fill_deck_track"] = compile_with_world(fill_deck_track, fill_deck_rows)
        judge = compile_with_world(bound(judge_touchdown, contact_phase=phase))
        _COMPILED["judge_touchdown"] = judge
        _COMPILED["judge_batch"] = numba.njit(parallel=True, cache=True, error_model="numpy")(
            bound(judge_batch, judge_touchdown=judge))
        _COMPILED["judge_batch_serial"] = numba.njit(cache=True, error_model="numpy")(
            bound(judge_batch, "judge_batch_serial", judge_touchdown=judge))
    return _COMPILED


# --------------------------------------------------------------------------------------------------------------
# Parameters, validated where they enter.
# --------------------------------------------------------------------------------------------------------------

def _number(owner: str, name: str, value, *, low: float = 0.0, low_open: bool = True, high: float = math.inf,
            high_open: bool = True, infinite: bool = False) -> float:
    """``value`` as a float, or a ValueError naming ``owner.name`` and the value."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{owner}.{name} must be a number, got {value!r}")
    v = float(value)
    if math.isnan(v) or (math.isinf(v) and not infinite):
        raise ValueError(f"{owner}.{name} must be finite, got {value!r}")
    below = v <= low if low_open else v < low
    above = (v >= high if high_open else v > high) and not (infinite and v == math.inf)
    if below or above:
        lo, hi = ("(" if low_open else "["), (")" if high_open else "]")
        raise ValueError(f"{owner}.{name} must be in {lo}{low:g}, {high:g}{hi}, got {value!r}")
    return v


@dataclass(frozen=True)
class LandingGear:
    """The landing gear: geometry, contact, structural limits (SI units; sources in ``docs/contact.md``).

    Two skids along body x, ``2 half_width`` apart, each ``2 half_length`` long, their feet (the skid ends)
    ``gear_height`` below the centroid (``None``: :attr:`QuadrotorParams.gear_height`). ``friction`` the
    Coulomb coefficient of the feet on the deck; ``restitution`` and ``contact_time`` fix the feet's stiffness
    and damping (a flat drop on the four feet rebounds with ``restitution`` times its impact speed after a
    force pulse of ``contact_time``). ``hard_speed`` the largest closing speed of a foot the gear takes;
    ``max_force`` the largest normal force on one foot (``inf``: not checked).
    """

    half_width: float = 0.10
    half_length: float = 0.12
    gear_height: float | None = None
    friction: float = 0.65
    restitution: float = 0.3
    contact_time: float = 0.03
    hard_speed: float = 2.5
    max_force: float = math.inf

    def __post_init__(self) -> None:
        _number("LandingGear", "half_width", self.half_width)
        _number("LandingGear", "half_length", self.half_length)
        if self.gear_height is not None:
            _number("LandingGear", "gear_height", self.gear_height)
        _number("LandingGear", "friction", self.friction)
        _number("LandingGear", "restitution", self.restitution, high=1.0)
        _number("LandingGear", "contact_time", self.contact_time)
        _number("LandingGear", "hard_speed", self.hard_speed)
        _number("LandingGear", "max_force", self.max_force, infinite=True)


@dataclass(frozen=True)
class RotorPolicy:
    """What the rotors do after touchdown: the collective thrust falls linearly from its value at touchdown to
    ``idle_fraction`` of the hover thrust over ``ramp_time`` s (0: at once), with no torques; a ``hold_down``
    force (N, along minus the deck normal through the centroid, while a foot touches: a magnet or harpoon
    lock; 0: none)."""

    idle_fraction: float = 0.1
    ramp_time: float = 0.1
    hold_down: float = 0.0

    def __post_init__(self) -> None:
        _number("RotorPolicy", "idle_fraction", self.idle_fraction, low_open=False, high=1.0, high_open=False)
        _number("RotorPolicy", "ramp_time", self.ramp_time, low_open=False)
        _number("RotorPolicy", "hold_down", self.hold_down, low_open=False)


@dataclass(frozen=True)
class TouchdownCriteria:
    """How long the contact phase runs, its step, and the limits of the outcomes (:data:`OUTCOME_NAMES`).

    ``settle_time`` (s; ``None``: off, every phase runs its whole ``duration``) turns on the early stop of
    :func:`contact_phase`: a body on its four feet, at idle thrust, whose velocity relative to the deck stays
    below ``settle_speed`` (m/s) and whose angular velocity relative to the deck's stays below ``settle_rate``
    (rad/s) for ``settle_time`` s, and which the deck then holds quasi-statically to the end of the phase, is
    ``held`` there. The env's contact judgement (:class:`ContactJudge`) turns it on.
    """

    duration: float = 1.5
    step: float = 1e-3
    slide_limit: float = 0.1
    bounce_time: float = 0.2
    bounce_height: float = 0.05
    tip_margin: float = math.radians(10.0)
    settle_time: float | None = None
    settle_speed: float = 0.02
    settle_rate: float = 0.1

    def __post_init__(self) -> None:
        _number("TouchdownCriteria", "duration", self.duration, high=60.0, high_open=False)
        _number("TouchdownCriteria", "step", self.step, high=0.01, high_open=False)
        _number("TouchdownCriteria", "slide_limit", self.slide_limit)
        _number("TouchdownCriteria", "bounce_time", self.bounce_time)
        _number("TouchdownCriteria", "bounce_height", self.bounce_height)
        _number("TouchdownCriteria", "tip_margin", self.tip_margin, low_open=False, high=math.pi / 2)
        if self.settle_time is not None:
            _number("TouchdownCriteria", "settle_time", self.settle_time, high=self.duration)
        _number("TouchdownCriteria", "settle_speed", self.settle_speed)
        _number("TouchdownCriteria", "settle_rate", self.settle_rate)


def restitution_of_damping_ratio(zeta: float) -> float:
    """Coefficient of restitution of a mass on a linear spring-damper that cannot pull (released when its force
    reaches zero), with damping ratio ``zeta``, gravity aside.

    With ``beta = zeta w0``: underdamped, ``x = zeta / sqrt(1 - zeta^2)``, ``e = exp(-x (pi - 2 atan x))``;
    critically damped ``e = exp(-2)``; overdamped, ``y = sqrt(zeta^2 - 1) / zeta``,
    ``e = exp(-(2 / y) atanh y)``. (The force ``k d + c d'`` vanishes at ``w t = pi - 2 atan(beta / w)``, where
    the speed is ``exp(-beta t)`` times the impact speed; Schwager and Poeschel, Granular Matter 9, 2007, give
    the same result.) The spring-damper kept to ``d = 0`` would give ``exp(-zeta pi / sqrt(1 - zeta^2))``.
    """
    return math.exp(-_release_angle(zeta) * zeta / math.sqrt(abs(1.0 - zeta * zeta))) if zeta != 1.0 \
        else math.exp(-2.0)


def _release_angle(zeta: float) -> float:
    """``w t`` (``w`` the damped frequency, or ``sqrt(zeta^2 - 1) w0`` when overdamped) at which the force
    of the spring-damper returns to zero."""
    if zeta < 1.0:
        return math.pi - 2.0 * math.atan(zeta / math.sqrt(1.0 - zeta * zeta))
    return 2.0 * math.atanh(math.sqrt(zeta * zeta - 1.0) / zeta)


def contact_time_of(zeta: float, w0: float) -> float:
    """Duration of the force pulse of the released spring-damper (natural frequency ``w0``, ratio ``zeta``)."""
    if zeta == 1.0:
        return 2.0 / w0
    return _release_angle(zeta) / (w0 * math.sqrt(abs(1.0 - zeta * zeta)))


def damping_ratio_of_restitution(e: float) -> float:
    """The damping ratio whose released spring-damper rebounds with restitution ``e`` in (0, 1) (bisection on
    the monotone :func:`restitution_of_damping_ratio`)."""
    e = _number("restitution", "value", e, high=1.0)
    lo, hi = 0.0, 1.0
    while restitution_of_damping_ratio(hi) > e:
        lo, hi = hi, 2.0 * hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if restitution_of_damping_ratio(mid) > e:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def static_tip_angle(gear: LandingGear, quad: QuadrotorParams | None = None) -> float:
    """Deck tilt at which the body at rest on its gear tips over its nearest support edge (rad):
    ``atan(min(half_width, half_length) / gear_height)`` (the centroid above that edge); ``quad`` gives the
    gear height when the gear has none (default :class:`QuadrotorParams`)."""
    quad = QuadrotorParams() if quad is None else quad
    return math.atan(min(gear.half_width, gear.half_length) / _gear_height(gear, quad))


def _gear_height(gear: LandingGear, quad: QuadrotorParams) -> float:
    if gear.gear_height is not None:
        return float(gear.gear_height)
    if not quad.gear_height > 0.0:
        raise ValueError(f"QuadrotorParams.gear_height must be > 0 for a landing gear that can stand, "
                         f"got {quad.gear_height!r}")
    return float(quad.gear_height)


def matched_contact(mass: float, zeta: float, w0: float, step: float) -> tuple[float, float]:
    """Per-foot stiffness and damping whose discrete heave mode matches the continuous one at every step.

    The body of ``mass`` on its four feet is, in heave, ``x'' + 2 zeta w0 x' + w0^2 x = 0``. One step of
    semi-implicit Euler maps ``(x, v)`` by a matrix of determinant ``1 - b`` and trace ``2 - a^2 - b``
    (``a^2 = K dt^2 / m``, ``b = C dt / m``); the exact flow over ``dt`` has determinant ``exp(-2 zeta w0 dt)``
    and trace ``exp(l1 dt) + exp(l2 dt)`` (``l1``, ``l2`` the roots of ``l^2 + 2 zeta w0 l + w0^2``). Solving
    for ``K`` and ``C`` makes the discrete heave decay and ring as the continuous one, so the restitution of a
    flat drop is the documented one at any step (plain ``K = m w0^2``, ``C = 2 zeta m w0`` lose about
    ``t_c zeta^2 w0^2 dt`` of it: 5 % at 1 ms for the default gear). Returns ``(K / 4, C / 4)``.
    """
    beta = zeta * w0
    if zeta < 1.0:
        trace = 2.0 * math.exp(-beta * step) * math.cos(w0 * math.sqrt(1.0 - zeta * zeta) * step)
    else:
        trace = 2.0 * math.exp(-beta * step) * math.cosh(w0 * math.sqrt(zeta * zeta - 1.0) * step)
    b = 1.0 - math.exp(-2.0 * beta * step)
    a2 = 2.0 - b - trace
    return mass * a2 / step ** 2 / FEET, mass * b / step / FEET


def stable_step(quad: QuadrotorParams, half_length: float, half_width: float, gear_height: float,
                stiffness: float, damping: float) -> float:
    """The longest step (s) of the semi-implicit Euler integration for this gear on a level deck.

    For one mode of rate ``w`` and damping rate ``b``, semi-implicit Euler with explicit damping is stable for
    ``(w dt)^2 + 2 b dt < 4``. Here ``w^2`` and ``b`` are bounded by the traces of ``M^-1 K`` and ``M^-1 C``
    (the four feet, each a normal and two tangential springs of the same stiffness and damping, on the body's
    mass and inertia), and the step is kept to ``(w dt)^2 + 2 b dt <= 3``.
    """
    l2, w2, h2 = half_length ** 2, half_width ** 2, gear_height ** 2
    ixx, iyy, izz, m = quad.inertia_xx, quad.inertia_yy, quad.inertia_zz, quad.mass
    per_foot = (3.0 / m + w2 / ixx + l2 / iyy  # normal, then the two tangential directions
                + h2 / iyy + w2 / izz + h2 / ixx + l2 / izz)
    big_k, big_c = FEET * stiffness * per_foot, FEET * damping * per_foot
    return (-2.0 * big_c + math.sqrt(4.0 * big_c * big_c + 12.0 * big_k)) / (2.0 * big_k)


def contact_parameters(quad: QuadrotorParams | None = None, gear: LandingGear | None = None,
                       policy: RotorPolicy | None = None, criteria: TouchdownCriteria | None = None,
                       pad_radius: float = 0.5) -> np.ndarray:
    """The parameter array (layout ``P_*``) of :func:`touchdown_outcome` (``None``: the defaults of each class;
    ``pad_radius`` the landing pad's, as ``Vessel.pad_radius``).

    The per-foot normal stiffness and damping: with ``zeta`` from the restitution
    (:func:`damping_ratio_of_restitution`) and ``w0`` from the contact time (:func:`contact_time_of`), the body
    on its four feet has stiffness ``m w0^2`` and damping ``2 zeta m w0`` (as matched to the step by
    :func:`matched_contact`); a foot a quarter of each. The stick spring of friction has the same. The step must
    resolve the contact (at most a tenth of ``contact_time``) and keep the integration stable
    (:func:`stable_step`).
    """
    quad = QuadrotorParams() if quad is None else quad
    gear = LandingGear() if gear is None else gear
    policy = RotorPolicy() if policy is None else policy
    criteria = TouchdownCriteria() if criteria is None else criteria
    if not isinstance(quad, QuadrotorParams):
        raise ValueError(f"quad must be a QuadrotorParams, got {quad!r}")
    for name, value, kind in (("gear", gear, LandingGear), ("policy", policy, RotorPolicy),
                              ("criteria", criteria, TouchdownCriteria)):
        if not isinstance(value, kind):
            raise ValueError(f"{name} must be a {kind.__name__}, got {value!r}")
    pad_radius = _number("contact_parameters", "pad_radius", pad_radius)
    height = _gear_height(gear, quad)
    if criteria.step > gear.contact_time / 10.0:
        raise ValueError(f"TouchdownCriteria.step must be at most LandingGear.contact_time / 10 = "
                         f"{gear.contact_time / 10.0:g} s to resolve the contact, got {criteria.step!r}")
    zeta = damping_ratio_of_restitution(gear.restitution)
    w0 = contact_time_of(zeta, 1.0) / gear.contact_time
    k, c = matched_contact(quad.mass, zeta, w0, criteria.step)
    longest = stable_step(quad, gear.half_length, gear.half_width, height, k, c)
    if criteria.step > longest:
        raise ValueError(f"TouchdownCriteria.step {criteria.step!r} s is too long for this gear's contact "
                         f"stiffness and damping (the explicit integration needs at most {longest:.3g} s)")
    tip = math.atan(min(gear.half_width, gear.half_length) / height) + criteria.tip_margin
    if tip >= math.pi / 2:
        raise ValueError(f"TouchdownCriteria.tip_margin {criteria.tip_margin!r} plus the gear's static tip-over "
                         f"angle must stay below pi/2, got {tip!r}")
    m = quad.mass
    p = np.zeros(PARAMETER_SIZE)
    p[P_MASS], p[P_IXX], p[P_IYY], p[P_IZZ] = m, quad.inertia_xx, quad.inertia_yy, quad.inertia_zz
    p[P_GRAVITY] = quad.gravity
    p[P_DRAG_X:P_DRAG_Z + 1] = quad.linear_drag
    p[P_ANGULAR_DRAG_X:P_ANGULAR_DRAG_Z + 1] = quad.angular_drag
    p[P_HALF_LENGTH], p[P_HALF_WIDTH], p[P_GEAR_HEIGHT] = gear.half_length, gear.half_width, height
    p[P_STIFFNESS], p[P_DAMPING] = k, c
    p[P_FRICTION] = gear.friction
    p[P_TANGENT_STIFFNESS], p[P_TANGENT_DAMPING] = p[P_STIFFNESS], p[P_DAMPING]
    p[P_HARD_SPEED], p[P_MAX_FORCE] = gear.hard_speed, gear.max_force
    p[P_IDLE_THRUST] = policy.idle_fraction * quad.hover_thrust
    p[P_RAMP_TIME], p[P_HOLD_DOWN] = policy.ramp_time, policy.hold_down
    p[P_PAD_RADIUS], p[P_SLIDE_LIMIT] = pad_radius, criteria.slide_limit
    p[P_BOUNCE_TIME], p[P_BOUNCE_HEIGHT] = criteria.bounce_time, criteria.bounce_height
    p[P_TIP_TILT] = tip
    p[P_DURATION], p[P_STEP] = criteria.duration, criteria.step
    p[P_SETTLE_TIME] = 0.0 if criteria.settle_time is None else criteria.settle_time
    p[P_SETTLE_SPEED], p[P_SETTLE_RATE] = criteria.settle_speed, criteria.settle_rate
    return p


ENV_CRITERIA = TouchdownCriteria(settle_time=0.03)
"""The criteria of the env's contact judgement (:class:`ContactJudge`): the defaults with the early stop on (a body
within 2 cm/s and 0.1 rad/s of the deck's motion on its four feet for 30 ms, one contact pulse, then held
quasi-statically to the end of the phase, is ``held``)."""


@dataclass(frozen=True)
class ContactJudge:
    """How the env judges a touchdown by its contact phase: ``ShipLandingEnv(touchdown=ContactJudge(...))``
    (``touchdown="contact"`` is ``ContactJudge()``; see ``docs/contact.md``).

    ``gear``, ``policy`` and ``criteria``: the landing gear, the rotors after touchdown and the outcome limits
    (:func:`contact_parameters`, with the env's :class:`QuadrotorParams`; the criteria default to
    :data:`ENV_CRITERIA`, the early stop on). ``deck_dt``: the spacing (s) of the deck track sampled from the
    episode's world, at most 0.1 s (its cubic Hermite rows follow a deck of periods over 3 s to about 1e-5 of its
    motion at 0.05 s). A dict of these fields (the gear, policy and criteria as dicts of theirs) is taken too
    (:meth:`from_dict`, as a spec's JSON gives it back).

    The sections below are what the id pages of the docs take from this judge (``docs/hooks/env_pages.py``), for
    an id registered with ``touchdown="contact"`` (its defaults).

    ## Description

    A touchdown is judged by its contact phase, not by thresholds on the state at first contact: from that
    state, the rotors' thrust and the disturbance's force at touchdown, the compiled contact model
    (``docs/contact.md``) simulates the next 1.5 s of the quadrotor standing on four skid feet on the
    episode's deck as it moves, each foot a compliant contact with Coulomb friction (friction 0.65, restitution
    0.3), the body the episode's airframe (its mass, inertia and thrust deviations under an airframe mismatch),
    the rotors' thrust falling to 10 % of the hover thrust over 0.1 s with no torques. Its outcome,
    ``info["landing"]["outcome"]``, is what the body did: ``held`` (it stayed on the pad, on its four feet),
    ``tipped`` (it fell over its gear), ``slid`` (its gear centre moved more than 0.1 m over the deck, or off
    the pad), ``bounced`` (no foot on the deck for 0.2 s, or the lowest 5 cm above it), ``hard`` (a foot closed
    on the deck faster than 2.5 m/s), ``unsettled`` (still rocking on some of its feet at the end) or
    ``off_pad`` (the gear centre was already off the pad at touchdown). A body settled on its four feet at idle
    thrust (within 2 cm/s and 0.1 rad/s of the deck's motion for 30 ms) that the deck then holds
    quasi-statically to the end of the phase is ``held`` early. A touchdown is a success when it is on the pad
    and its outcome is ``held``; the ``thresholds`` do not decide it: they are kept only as
    ``threshold_success`` in ``info["landing"]``, their verdict on the state at first contact.

    ## Rewards

    The touchdown reward's success bonus (``RewardWeights.success_bonus``) follows the contact phase's
    ``success`` (``held`` on the pad), not the thresholds'; its other terms (impact speed, peak height,
    horizontal speed) are taken from the state at first contact, as without the contact phase.

    ## Episode End

    The episode still ends at the first contact (``"touchdown"``): the contact phase is simulated from it
    within that step and does not advance the episode's time. ``info["landing"]`` adds ``outcome``,
    ``threshold_success`` and the phase's ``outcome_time``, ``foot_impact_speed``, ``rebound_speed``,
    ``max_slide``, ``max_relative_tilt``, ``bounce_height`` and ``peak_force`` to the thresholds' fields, and
    its ``success`` is ``on_pad and outcome == "held"``.
    """

    gear: LandingGear = LandingGear()
    policy: RotorPolicy = RotorPolicy()
    criteria: TouchdownCriteria = ENV_CRITERIA
    deck_dt: float = 0.05

    def __post_init__(self) -> None:
        for name, kind in (("gear", LandingGear), ("policy", RotorPolicy), ("criteria", TouchdownCriteria)):
            value = getattr(self, name)
            if not isinstance(value, kind):
                raise ValueError(f"ContactJudge.{name} must be a {kind.__name__} (or a dict of its fields), "
                                 f"got {value!r}")
        _number("ContactJudge", "deck_dt", self.deck_dt, high=min(0.1, self.criteria.duration), high_open=False)

    @classmethod
    def from_dict(cls, data: dict) -> ContactJudge:
        """A judge from a mapping of its fields (each of ``gear``, ``policy``, ``criteria`` an instance or a dict
        of its fields); an unknown name raises ValueError naming it."""
        kinds = {"gear": LandingGear, "policy": RotorPolicy, "criteria": TouchdownCriteria}
        known = [f.name for f in fields(cls)]
        unknown = sorted(set(data) - set(known))
        if unknown:
            raise ValueError(f"touchdown: unknown ContactJudge field(s) {unknown}; expected names from {known}")
        values = dict(data)
        for name, kind in kinds.items():
            if isinstance(values.get(name), dict):
                names = {f.name for f in fields(kind)}
                wrong = sorted(set(values[name]) - names)
                if wrong:
                    raise ValueError(f"touchdown: unknown {kind.__name__} field(s) {wrong}; expected names from "
                                     f"{sorted(names)}")
                values[name] = kind(**values[name])
        return cls(**values)

    def parameters(self, quad: QuadrotorParams | None = None) -> np.ndarray:
        """The parameter array of the env's quadrotor (:func:`contact_parameters`; the pad radius and the
        airframe's deviations are set per episode from its world by :func:`judge_touchdown`)."""
        return contact_parameters(quad, self.gear, self.policy, self.criteria)


# --------------------------------------------------------------------------------------------------------------
# Deck tracks and the Python entry point.
# --------------------------------------------------------------------------------------------------------------

def moving_deck(duration: float, deck_dt: float = 0.01, *, height: float = 0.0, roll: float = 0.0,
                pitch: float = 0.0, heave_amplitude: float = 0.0, heave_period: float = 8.0,
                heave_phase: float = 0.0, roll_amplitude: float = 0.0, roll_period: float = 8.0,
                roll_phase: float = 0.0, lever: float = 0.0, tilt_ramp: float = 0.0) -> np.ndarray:
    """A deck track (rows every ``deck_dt`` over ``duration`` s) of a closed-form deck.

    The centre of rotation is at height ``height + heave_amplitude sin(2 pi t / heave_period + heave_phase)``
    above the origin; the deck rolls about world x, ``roll + roll_amplitude sin(2 pi t / roll_period +
    roll_phase)``, at a fixed ``pitch`` (Z-Y-X angles, yaw 0: normal ``(sin p cos r, -sin r, cos p cos r)``);
    the pad centre is ``lever`` from the centre of rotation along the normal. Angles in rad. With ``tilt_ramp``
    > 0 the fixed ``roll`` and ``pitch`` rise from 0 over ``tilt_ramp`` s (smoothstep ``3 u^2 - 2 u^3``: a
    tilt table, for a body that must start at rest on a level deck).
    """
    duration = _number("moving_deck", "duration", duration)
    deck_dt = _number("moving_deck", "deck_dt", deck_dt)
    for name, value in (("height", height), ("roll", roll), ("pitch", pitch), ("heave_amplitude", heave_amplitude),
                        ("heave_phase", heave_phase), ("roll_amplitude", roll_amplitude),
                        ("roll_phase", roll_phase), ("lever", lever)):
        _number("moving_deck", name, value, low=-math.inf)
    tilt_ramp = _number("moving_deck", "tilt_ramp", tilt_ramp, low_open=False)
    heave_period = _number("moving_deck", "heave_period", heave_period)
    roll_period = _number("moving_deck", "roll_period", roll_period)
    if abs(pitch) >= 1.4 or abs(roll) + abs(roll_amplitude) >= 1.4:
        raise ValueError(f"moving_deck: |roll| + |roll_amplitude| and |pitch| must stay below 1.4 rad, got roll="
                         f"{roll!r}, roll_amplitude={roll_amplitude!r}, pitch={pitch!r}")
    t = np.arange(int(math.ceil(duration / deck_dt - 1e-9)) + 2) * deck_dt
    wh, wr = 2.0 * math.pi / heave_period, 2.0 * math.pi / roll_period
    z = height + heave_amplitude * np.sin(wh * t + heave_phase)
    zr = heave_amplitude * wh * np.cos(wh * t + heave_phase)
    if tilt_ramp > 0.0:
        u = np.minimum(t / tilt_ramp, 1.0)
        ramp, ramp_rate = 3.0 * u ** 2 - 2.0 * u ** 3, (6.0 * u - 6.0 * u ** 2) / tilt_ramp
    else:
        ramp, ramp_rate = np.ones_like(t), np.zeros_like(t)
    r = roll * ramp + roll_amplitude * np.sin(wr * t + roll_phase)
    rr = roll * ramp_rate + roll_amplitude * wr * np.cos(wr * t + roll_phase)
    pt, pr = pitch * ramp, pitch * ramp_rate
    cp, sp = np.cos(pt), np.sin(pt)
    n = np.stack([sp * np.cos(r), -np.sin(r), cp * np.cos(r)], axis=1)
    omega = np.stack([rr * cp, pr, -rr * sp], axis=1)
    n_dot = np.cross(omega, n)
    track = np.empty((t.size, DECK_COLUMNS))
    track[:, 0:3] = lever * n
    track[:, 2] += z
    track[:, 3:6] = lever * n_dot
    track[:, 5] += zr
    track[:, 6:9] = n
    track[:, 9:12] = omega
    return track


def world_deck_track(world: np.ndarray, t0: float, duration: float, deck_dt: float = 0.01) -> np.ndarray:
    """The deck track of a world array (:mod:`shiplanding_env.world`) from time ``t0`` over ``duration``
    (:func:`fill_deck_track`, compiled)."""
    t0 = _number("world_deck_track", "t0", t0, low=-math.inf)
    duration = _number("world_deck_track", "duration", duration)
    deck_dt = _number("world_deck_track", "deck_dt", deck_dt)
    out = np.empty((int(math.ceil(duration / deck_dt - 1e-9)) + 2, DECK_COLUMNS))
    compiled()["fill_deck_track"](np.ascontiguousarray(world, dtype=float), t0, deck_dt, out)
    return out


@dataclass(frozen=True)
class Touchdown:
    """The outcome of one contact phase (:func:`touchdown`): the fields of :data:`RESULT_FIELDS` (``outcome``
    by name, ``code`` its number) and the body's state at the end (``final``, dynamics layout)."""

    outcome: str
    code: int
    time: float
    impact_speed: float
    rebound_speed: float
    max_slide: float
    max_relative_tilt: float
    bounce_height: float
    peak_force: float
    final: np.ndarray

    @property
    def success(self) -> bool:
        return self.code == HELD


def check_inputs(state, deck, deck_dt, parameters, thrust, force) -> tuple:
    """The inputs of :func:`touchdown_outcome` as float arrays, or a ValueError naming the one that is wrong."""
    p = np.asarray(parameters, dtype=float)
    if p.shape != (PARAMETER_SIZE,) or not np.all(np.isfinite(np.delete(p, P_MAX_FORCE))):
        raise ValueError(f"parameters must be the {PARAMETER_SIZE} finite numbers of contact_parameters(), "
                         f"got shape {p.shape}")
    x = np.asarray(state, dtype=float)
    if x.shape != (STATE_SIZE,) or not np.all(np.isfinite(x)):
        raise ValueError(f"state must be {STATE_SIZE} finite numbers (dynamics layout), got {state!r}")
    deck_dt = _number("touchdown", "deck_dt", deck_dt)
    d = np.ascontiguousarray(deck, dtype=float)
    if d.ndim != 2 or d.shape[1] != DECK_COLUMNS or d.shape[0] < 2 or not np.all(np.isfinite(d)):
        raise ValueError(f"deck must be a track of at least 2 rows of {DECK_COLUMNS} finite numbers, "
                         f"got shape {d.shape}")
    norms = np.linalg.norm(d[:, 6:9], axis=1)
    if np.any(np.abs(norms - 1.0) > 1e-6) or np.any(d[:, 8] <= 0.0):
        raise ValueError(f"deck normals (columns 6-8) must be unit vectors pointing up, got norms "
                         f"{norms.min():g} to {norms.max():g}")
    if (d.shape[0] - 1) * deck_dt < p[P_DURATION] - 1e-9:
        raise ValueError(f"deck track covers {(d.shape[0] - 1) * deck_dt:g} s, less than the duration "
                         f"{p[P_DURATION]:g} s")
    thrust = _number("touchdown", "thrust", thrust, low_open=False)
    f = np.asarray(force, dtype=float)
    if f.shape != (3,) or not np.all(np.isfinite(f)):
        raise ValueError(f"external_force must be 3 finite numbers (N, world frame), got {force!r}")
    return x, d, deck_dt, p, thrust, f


def touchdown(state, deck, deck_dt: float, parameters: np.ndarray, thrust: float | None = None,
              external_force=(0.0, 0.0, 0.0), python: bool = False) -> Touchdown:
    """Judge a touchdown by simulating its contact phase (:func:`touchdown_outcome`, compiled; ``python``: the
    plain Python function, slow, for checks). ``thrust`` at touchdown defaults to the hover thrust."""
    p = np.asarray(parameters, dtype=float)
    if thrust is None and p.shape == (PARAMETER_SIZE,):
        thrust = float(p[P_MASS] * p[P_GRAVITY])
    x, d, deck_dt, p, thrust, f = check_inputs(state, deck, deck_dt, parameters, thrust, external_force)
    final = np.empty(STATE_SIZE)
    kernel = touchdown_outcome if python else compiled()["touchdown_outcome"]
    code, *figures = kernel(x, thrust, f, d, deck_dt, p, final)
    return Touchdown(OUTCOME_NAMES[int(code)], int(code), *map(float, figures), final)


def state_on_deck(deck_row, relative_roll: float = 0.0, relative_pitch: float = 0.0, normal_speed: float = 0.0,
                  tangential_velocity=(0.0, 0.0, 0.0), body_rates=(0.0, 0.0, 0.0), offset=(0.0, 0.0)) -> np.ndarray:
    """A touchdown state (dynamics layout) over a deck track row: the body tilted from the deck's attitude by
    ``relative_roll`` about its x axis, then ``relative_pitch`` about y, closing on the deck at ``normal_speed``
    (m/s, > 0 towards it) relative to the pad centre, plus ``tangential_velocity`` (world), centred ``offset``
    (deck x, y) from the pad. :func:`touchdown_outcome` puts its lowest foot on the deck.

    The deck's attitude is the Z-Y-X rotation with yaw 0 whose z axis is the row's normal.
    """
    row = np.asarray(deck_row, dtype=float)
    n = row[6:9]
    deck_pitch = math.atan2(n[0], n[2])
    deck_roll = math.atan2(-n[1], math.hypot(n[0], n[2]))
    from shiplanding_env.dynamics import rotation_matrix

    rot = rotation_matrix(deck_roll, deck_pitch, 0.0) @ rotation_matrix(relative_roll, relative_pitch, 0.0)
    roll = math.atan2(rot[2, 1], rot[2, 2])
    pitch = -math.asin(max(-1.0, min(1.0, rot[2, 0])))
    yaw = math.atan2(rot[1, 0], rot[0, 0])
    deck_rot = rotation_matrix(deck_roll, deck_pitch, 0.0)
    centre = row[0:3] + deck_rot @ np.array([offset[0], offset[1], 0.0]) + 0.5 * n
    state = np.zeros(STATE_SIZE)
    state[0:3] = centre
    state[3:6] = row[3:6] - normal_speed * n + np.asarray(tangential_velocity, dtype=float)
    state[6:9] = roll, pitch, yaw
    state[9:12] = body_rates
    return state
