"""Compiled simulator step: rotor saturation, RK4 substeps, touchdown location, observation.

The physics is :func:`shiplanding_env.dynamics.state_derivative` and the sea and deck are the
functions of :mod:`shiplanding_env.world`, all compiled here by numba; this module only adds the
integrator (classical RK4 with ``substeps`` steps per control period), the contact event and
the observation. A kernel reads three flat float64 arrays and nothing else: the episode's
``world`` (sea, vessel, deck; layout in :mod:`shiplanding_env.world`), the ``model`` (rotor
mixing, integrator, action mode, envelope, shaping weights; layout ``M_*`` below, built by
:func:`model_array`) and the dynamics constants ``c``.
"""

from __future__ import annotations

import hashlib
import math
import os
import types
from pathlib import Path

import numba
import numpy as np

from shiplanding_env import world as _world_module
from shiplanding_env.dynamics import (
    PITCH,
    ROLL,
    STATE_SIZE,
    VX,
    VY,
    VZ,
    YAW,
    P,
    Q,
    R,
    X,
    Y,
    Z,
    state_derivative,
)
from shiplanding_env.gusts import AIR_DENSITY, GUST_STEP, gust_filter
from shiplanding_env.params import QuadrotorParams
from shiplanding_env.sensors import SENSOR_FIELDS, SensorModel
from shiplanding_env.world import (
    DECK_LINEAR_RESPONSE,
    DECK_MOTION_SIZE,
    W_CDA_X,
    W_CDA_Y,
    W_CDA_Z,
    W_CREST,
    W_DECK_KIND,
    W_DECK_OFFSET,
    W_DECK_RADIUS,
    W_EPISODE_CREST,
    W_GEAR_HEIGHT,
    W_GUST_AIRSPEED,
    W_GUST_KEY,
    W_GUST_SCALE_U,
    W_GUST_SIGMA_U,
    W_HS,
    W_INERTIA_DEV,
    W_MASS_DEV,
    W_PAD_RADIUS,
    W_PERIOD,
    W_ROTOR_TAU,
    W_SENSOR_KEY,
    W_SURFACE_TOP,
    W_THRUST_DEV,
    W_TORQUE_DEV,
    W_TP,
    W_VESSEL_VX,
    W_VESSEL_VY,
    W_WIND,
    W_WIND_COS,
    W_WIND_SIN,
    W_WIND_SPEED,
    WIND_GUSTS,
    WIND_NONE,
)

_JIT = {"cache": True, "error_model": "numpy"}


def _use_a_cache_of_this_source() -> None:
    """Keep numba's compiled kernels in a folder named after a hash of this package's source.

    numba invalidates a cached function only when its own file changes, but the kernels here inline
    the world and dynamics functions of other files (and the samplers' fill compiles them from
    samplers.py): after an edit to world.py alone they would run stale code. A folder per source
    hash cannot. ``NUMBA_CACHE_DIR``, when set, is left as the user chose it.
    """
    if numba.config.CACHE_DIR:
        return
    package = Path(__file__).parent
    digest = hashlib.sha256()
    for path in sorted(package.glob("*.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    root = Path(os.environ.get("SHIPLANDING_CACHE") or Path.home() / ".cache" / "shiplanding")
    numba.config.CACHE_DIR = str(root / "numba" / digest.hexdigest()[:16])


_use_a_cache_of_this_source()


def _compile_all(functions: dict, extra: dict | None = None) -> dict:
    """Compile plain scalar functions with numba so that they call one another's compiled versions.

    Each function is re-bound to a namespace in which the names of all of them (and ``extra``)
    refer to the compiled dispatchers; numba resolves those globals when it compiles.
    """
    namespace: dict = {}
    for function in functions.values():
        namespace.update(function.__globals__)
    namespace.update(extra or {})
    compiled = {}
    for name, function in functions.items():
        copy = types.FunctionType(function.__code__, namespace, name, function.__defaults__)
        copy.__qualname__ = function.__qualname__
        compiled[name] = numba.njit(inline="always", **_JIT)(copy)
    namespace.update(compiled)
    return compiled


_WORLD_FUNCTIONS = ("world_size", "set_component", "set_response", "set_horizontal_response", "_response_bounds",
                    "finish_header",
                    "vessel_position", "component_phase", "sea_elevation", "_linear_response", "_pad",
                    "deck_height", "deck_attitude", "deck_plane", "deck_surface", "deck_motion", "_add_rate_terms",
                    "_pad_vertical_speed", "_pad_heave_rate",
                    "_heave_rate", "_rotated_heave_rate", "_refine_peak", "_start_phasors", "_turn_phasors",
                    "time_to_next_peak", "peak_heave_rate",
                    "surface_rate_bounds", "pad_heights_on_grid", "highest_pad")
WORLD = _compile_all({name: getattr(_world_module, name) for name in _WORLD_FUNCTIONS})
"""The compiled functions of :mod:`shiplanding_env.world`, by name."""
vessel_position, sea_elevation = WORLD["vessel_position"], WORLD["sea_elevation"]
deck_surface, deck_motion, time_to_next_peak = WORLD["deck_surface"], WORLD["deck_motion"], WORLD["time_to_next_peak"]
deck_plane, deck_height = WORLD["deck_plane"], WORLD["deck_height"]
_pad, surface_rate_bounds = WORLD["_pad"], WORLD["surface_rate_bounds"]

_derivative = numba.njit(inline="always", **_JIT)(state_derivative)


def compile_with_world(function, *helpers, parallel: bool = False, name: str | None = None):
    """Compile ``function`` (plain scalar code calling the world functions and ``helpers``) with numba, over
    numba's threads with ``parallel`` (its ``numba.prange`` loops). ``name`` renames the compiled copy: numba's
    cache keys compiled code by name, so a second compilation of one function needs one of its own."""
    compiled_helpers = _compile_all({h.__name__: h for h in helpers}, WORLD)
    namespace = dict(function.__globals__, **WORLD, **compiled_helpers)
    copy = types.FunctionType(function.__code__, namespace, name or function.__name__, function.__defaults__)
    copy.__qualname__ = name or function.__qualname__
    return numba.njit(parallel=parallel, **_JIT)(copy)


CONTACT_NONE, CONTACT_DECK, CONTACT_WATER, INVALID_ACTION, NON_FINITE = 0, 1, 2, -1, -2
"""What :func:`advance` returns: no contact, touchdown on the deck, the water, an action that is not finite
(nothing integrated), or NON_FINITE: a substep made the state NaN or infinite (a disturbance's NaN or
overflowing wrench), so the state and time were left at the last finite substep and the episode ends with
``termination_reason`` :data:`NON_FINITE_REASON`."""
NON_FINITE_REASON = "non_finite"
ACTION_LIMIT = 1e9
"""Largest magnitude of a requested input (N, N m) before the rotor mixing: far beyond what the rotors
deliver, so it changes no action they could follow, and the mixing of any finite request stays finite."""
LIMIT_NONE, LIMIT_ARENA, LIMIT_SPEED, LIMIT_TILT, LIMIT_SPIN = 0, 1, 2, 3, 4
LIMIT_REASONS = {LIMIT_ARENA: "arena", LIMIT_SPEED: "speed", LIMIT_TILT: "tilt", LIMIT_SPIN: "spin"}
MODE_TORQUES, MODE_ATTITUDE = 0, 1

# Layout of the model array.
M_MIX, M_MIX_INV = 0, 16  # 4x4 row-major each
(M_W_LO, M_W_HI, M_STEP, M_SUBSTEPS, M_MODE, M_K_ANGLE, M_K_RATE, M_K_YAW, M_MAX_DISTANCE, M_MAX_ALTITUDE,
 M_MAX_SPEED, M_MAX_TILT, M_MAX_BODY_RATE, M_SHAPE_DISTANCE, M_SHAPE_SPEED, M_SHAPE_TILT, M_SHAPE_CREST,
 M_SHAPE_LOW, M_SAFE_MARGIN, M_OBSERVATION, M_DECK_LATENCY) = range(32, 53)
M_SENSOR_NOISE, M_SENSOR_BIAS = 53, 53 + SENSOR_FIELDS  # per-field noise and bias standard deviations
MODEL_SIZE = 53 + 2 * SENSOR_FIELDS
OBSERVE_PAPER, OBSERVE_DECK, OBSERVE_SENSORS = 0, 1, 2
"""Observation kinds (``M_OBSERVATION``): ShipLanding-v0's, the irregular-sea ids' privileged deck one, and
the sensor-only one."""

GUST = 98 + DECK_MOTION_SIZE
"""work[GUST:GUST + GUST_SIZE]: the gusts of the episode's wind, carried from step to step. work[GUST]: the index
``k`` of the gust sample in work[GUST + 1:GUST + 4] (NaN: the gusts have not started), sample ``k + 1`` in
work[GUST + 4:GUST + 7]; the three forming filters' states (2 each) in work[GUST + 7:GUST + 13] and coefficients
(b0, b1, b2, a1, a2 each) in work[GUST + 13:GUST + 28]; work[GUST + 28:GUST + 31]: the wind velocity (scratch)."""
_GUST_PREV, _GUST_NEXT, _GUST_STATE, _GUST_COEFF, _GUST_WIND = GUST + 1, GUST + 4, GUST + 7, GUST + 13, GUST + 28
GUST_SIZE = 31
SENSOR_BIAS = GUST + GUST_SIZE
"""work[SENSOR_BIAS]: the sensor key whose constant biases work[SENSOR_BIAS + 1:SENSOR_BIAS + 1 + SENSOR_FIELDS] hold,
each field's bias level times its normal (NaN: none yet this episode). The sensor observation draws them once
per episode instead of once per observation: the same numbers."""
WORK_SIZE = SENSOR_BIAS + 1 + SENSOR_FIELDS
"""Scratch floats each compiled step needs (kept by the caller, so the step allocates nothing), and the few
that carry over from one step to the next (the peak cache, the noise counter, the rotors' state, the contact
anchor)."""
_LAGGED = 52  # work[52:56]: the rotors' mean input over a substep (lagging rotors)
_MOTION = 98  # work[98:98 + DECK_MOTION_SIZE]: deck motion scratch of observe
PEAK_CACHE = 68
"""work[68:71]: the next deck-heave maximum found at time work[68] (NaN: none yet): its time and heave.
The deck observation searches it again only once time passes it."""
NOISE_COUNT = 72
"""work[72]: how many sensor observations this episode has drawn (the noise generator's counter)."""
ROTORS = 76
"""work[76:80]: the input the lagging rotors deliver now (NaN: the episode's first, taken as commanded)."""
ANCHOR = 80
"""work[80:90]: the contact anchors the deck and sensor observations leave, from which :func:`contact_gap`
bounds the gap without evaluating the sea. work[80:83]: the deck's, at time work[80] (NaN: none): the pad
centre's height and the deck's tilt angle. work[83:88]: the water's, at time work[83] (NaN: none): the
quadrotor's x and y, the horizontal length of its gear offset and the water's height under the gear.
work[88:92]: the world's surface rate bounds (:func:`~shiplanding_env.world.surface_rate_bounds`; NaN: not
computed yet this episode)."""
_PLANE = 92  # work[92:98]: the deck plane (pad centre, unit normal) observe evaluated with the deck motion


def model_array(params: QuadrotorParams, control_period: float, substeps: int, mode: int, gains, limits,
                shaping, observation: int = OBSERVE_PAPER, sensors: SensorModel | None = None) -> np.ndarray:
    """Pack everything a kernel needs besides the world and the dynamics constants.

    ``gains`` = (k_angle, k_rate, k_yaw) of the attitude mode; ``limits`` = (max horizontal
    distance, max altitude, max speed, max |roll|/|pitch|, max body rate); ``shaping`` the
    potential's weights (:meth:`RewardWeights.shaping_array`); ``sensors`` the noise of the
    sensor observation.
    """
    model = np.zeros(MODEL_SIZE)
    mix = params.mixing_matrix()
    model[M_MIX:M_MIX + 16] = mix.ravel()
    model[M_MIX_INV:M_MIX_INV + 16] = np.linalg.inv(mix).ravel()
    model[M_W_LO], model[M_W_HI] = params.squared_rotor_speed_bounds()
    model[M_STEP] = control_period / substeps
    model[M_SUBSTEPS] = substeps
    model[M_MODE] = mode
    model[M_K_ANGLE:M_K_YAW + 1] = gains
    model[M_MAX_DISTANCE:M_MAX_BODY_RATE + 1] = limits
    model[M_SHAPE_DISTANCE:M_SAFE_MARGIN + 1] = shaping
    model[M_OBSERVATION] = observation
    if sensors is not None:
        model[M_DECK_LATENCY] = sensors.deck_latency
        model[M_SENSOR_NOISE:M_SENSOR_NOISE + SENSOR_FIELDS] = sensors.noise_array()
        model[M_SENSOR_BIAS:M_SENSOR_BIAS + SENSOR_FIELDS] = sensors.bias_array()
    return model


@numba.njit(**_JIT)
def _rk4(x, u, c, w, h, out, tmp):
    k1 = _derivative(x, u, c, w)
    for i in range(STATE_SIZE):
        tmp[i] = x[i] + 0.5 * h * k1[i]
    k2 = _derivative(tmp, u, c, w)
    for i in range(STATE_SIZE):
        tmp[i] = x[i] + 0.5 * h * k2[i]
    k3 = _derivative(tmp, u, c, w)
    for i in range(STATE_SIZE):
        tmp[i] = x[i] + h * k3[i]
    k4 = _derivative(tmp, u, c, w)
    for i in range(STATE_SIZE):
        out[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@numba.njit(**_JIT)
def contact_gap(x, t, world, work=None):
    """Height of the landing gear above the surface under it, and which surface that is.

    Far above the highest possible surface (the crest of deck or water) the exact gap is
    not needed: a positive lower bound is returned without any trigonometry. With ``work``
    holding a contact anchor (:data:`ANCHOR`, left by the last observation), the bound is the
    anchor's surfaces grown at their largest rates since then (:func:`_anchored_gap_bound`),
    which keeps the sea unevaluated until the gear is near it.
    """
    bound = x[Z] - world[W_GEAR_HEIGHT] - world[W_SURFACE_TOP]
    if bound > 0.05:
        return bound, CONTACT_NONE
    if work is not None and work[ANCHOR] == work[ANCHOR]:
        bound = _anchored_gap_bound(x, t, world, work)
        if bound > 0.05:
            return bound, CONTACT_NONE
    return exact_contact_gap(x, t, world)


@numba.njit(**_JIT)
def _anchored_gap_bound(x, t, world, work):
    """A lower bound on the gear's gap at (x, t) from the anchors (:data:`ANCHOR`), valid for any state and time
    of this world.

    The deck's highest point on its disc is ``z_pad + R tan(tilt)``; since the deck anchor at ``t_d``, ``z_pad``
    rose at most ``Lz |t - t_d|`` and the tilt grew at most ``Ltilt |t - t_d|``. The water under the gear rose at
    most ``Lx |g - g_w| + Lt |t - t_w|`` since the water anchor, where the gear moved
    ``|g - g_w| <= |p - p_w| + |offset_w| + gear`` (its offset from the centroid is at most ``gear`` long), and
    it never passes the crest ``sum_j a_j``. When only the water's bound fails, the water is evaluated under
    the gear once and becomes the water anchor.
    """
    rates = ANCHOR + 8
    if work[rates] != work[rates]:
        work[rates], work[rates + 1], work[rates + 2], work[rates + 3] = surface_rate_bounds(world)
    gear = world[W_GEAR_HEIGHT]
    tilt = work[ANCHOR + 2] + work[rates + 3] * abs(t - work[ANCHOR])
    if tilt >= 1.4:
        return -math.inf
    deck_gap = (x[Z] - gear - work[ANCHOR + 1] - work[rates + 2] * abs(t - work[ANCHOR])
                - world[W_DECK_RADIUS] * math.tan(tilt))
    if deck_gap <= 0.05:
        return deck_gap
    water = world[W_CREST]
    if work[ANCHOR + 3] == work[ANCHOR + 3]:
        moved = math.hypot(x[X] - work[ANCHOR + 4], x[Y] - work[ANCHOR + 5]) + work[ANCHOR + 6] + gear
        water = min(water, work[ANCHOR + 7] + work[rates] * moved + work[rates + 1] * abs(t - work[ANCHOR + 3]))
    if x[Z] - gear - water > 0.05:
        return min(deck_gap, x[Z] - gear - water)
    gx, gy, gz = _gear_point(x, gear)
    _anchor_water(x, t, gx, gy, sea_elevation(world, gx, gy, t), work)
    return min(deck_gap, x[Z] - gear - work[ANCHOR + 7])


@numba.njit(**_JIT)
def _anchor_water(x, t, gx, gy, water, work):
    """Make the water's height ``water`` under the gear at (gx, gy), with the quadrotor at x at time t, the water
    anchor."""
    work[ANCHOR + 3], work[ANCHOR + 4], work[ANCHOR + 5] = t, x[X], x[Y]
    work[ANCHOR + 6], work[ANCHOR + 7] = math.hypot(gx - x[X], gy - x[Y]), water


@numba.njit(**_JIT)
def _gear_point(x, gear):
    """World position of the landing-gear point, ``gear`` below the centroid along body z."""
    s_phi, c_phi = math.sin(x[ROLL]), math.cos(x[ROLL])
    s_the, c_the = math.sin(x[PITCH]), math.cos(x[PITCH])
    s_psi, c_psi = math.sin(x[YAW]), math.cos(x[YAW])
    gx = x[X] - gear * (c_psi * s_the * c_phi + s_psi * s_phi)
    gy = x[Y] - gear * (s_psi * s_the * c_phi - c_psi * s_phi)
    gz = x[Z] - gear * c_the * c_phi
    return gx, gy, gz


@numba.njit(**_JIT)
def exact_contact_gap(x, t, world):
    """Height of the landing-gear point above the deck or the water under it."""
    gx, gy, gz = _gear_point(x, world[W_GEAR_HEIGHT])
    if int(world[W_DECK_KIND]) == DECK_LINEAR_RESPONSE:  # a tilting deck: its plane, computed once
        pad_x, pad_y, pad_z, nx, ny, nz = deck_plane(world, t)
        dx, dy = gx - pad_x, gy - pad_y
        if math.hypot(dx, dy) <= world[W_DECK_RADIUS]:
            return gz - (pad_z - (nx * dx + ny * dy) / nz), CONTACT_DECK
        return gz - sea_elevation(world, gx, gy, t), CONTACT_WATER
    vessel_x, vessel_y = vessel_position(world, t)
    dx, dy = gx - vessel_x, gy - vessel_y
    if math.hypot(dx, dy) <= world[W_DECK_RADIUS]:
        return gz - deck_surface(world, t, dx, dy), CONTACT_DECK
    return gz - sea_elevation(world, gx, gy, t), CONTACT_WATER


@numba.njit(**_JIT)
def _deck_motion_and_plane(world, t, motion, work):
    """``deck_motion(world, t, motion)``, and the deck plane into ``work[_PLANE:_PLANE + 6]``, from one evaluation
    of the linear-response deck (the same numbers as the two calls)."""
    if int(world[W_DECK_KIND]) != DECK_LINEAR_RESPONSE:
        deck_motion(world, t, motion)
        work[_PLANE], work[_PLANE + 1], work[_PLANE + 2], work[_PLANE + 3], work[_PLANE + 4], work[_PLANE + 5] = (
            deck_plane(world, t))
        return
    x, y, z, vx, vy, vz, az, nx, ny, nz, r, p, rr, pr, yaw, yaw_rate = _pad(world, t)
    motion[0], motion[1], motion[2] = z - world[W_DECK_OFFSET], vz, az
    motion[3], motion[4], motion[5], motion[6] = r, p, rr, pr
    motion[7], motion[8], motion[9], motion[10] = x, y, vx, vy
    motion[11], motion[12] = yaw, yaw_rate
    work[_PLANE], work[_PLANE + 1], work[_PLANE + 2], work[_PLANE + 3], work[_PLANE + 4], work[_PLANE + 5] = (
        x, y, z, nx, ny, nz)


@numba.njit(**_JIT)
def _observed_clearance(x, t, world, work):
    """``exact_contact_gap(x, t, world)[0]`` with the deck plane :func:`_deck_motion_and_plane` left in ``work``
    (the same number), and the contact anchor (:data:`ANCHOR`) at this state and time."""
    gear = world[W_GEAR_HEIGHT]
    gx, gy, gz = _gear_point(x, gear)
    pad_x, pad_y, pad_z = work[_PLANE], work[_PLANE + 1], work[_PLANE + 2]
    nx, ny, nz = work[_PLANE + 3], work[_PLANE + 4], work[_PLANE + 5]
    dx, dy = gx - pad_x, gy - pad_y
    radius = world[W_DECK_RADIUS]
    work[ANCHOR], work[ANCHOR + 1], work[ANCHOR + 2] = t, pad_z, math.atan2(math.hypot(nx, ny), nz)
    if math.hypot(dx, dy) <= radius:
        if int(world[W_DECK_KIND]) == DECK_LINEAR_RESPONSE:
            return gz - (pad_z - (nx * dx + ny * dy) / nz)
        return gz - deck_surface(world, t, dx, dy)
    water = sea_elevation(world, gx, gy, t)
    _anchor_water(x, t, gx, gy, water, work)
    return gz - water


@numba.njit(**_JIT)
def saturate_input(action, model, applied, ws):
    """Map the requested input to squared rotor speeds, clip them, map back (eq. (3)); ``ws`` is scratch (4).

    Each request is first clamped to +-ACTION_LIMIT so that a huge finite one (1e308) saturates the
    rotors instead of overflowing the mixing into inf - inf = NaN.
    """
    w_lo, w_hi = model[M_W_LO], model[M_W_HI]
    for i in range(4):
        w = 0.0
        for j in range(4):
            w += model[M_MIX_INV + 4 * i + j] * min(max(action[j], -ACTION_LIMIT), ACTION_LIMIT)
        ws[i] = min(max(w, w_lo), w_hi)
    for i in range(4):
        a = 0.0
        for j in range(4):
            a += model[M_MIX + 4 * i + j] * ws[j]
        applied[i] = a


@numba.njit(**_JIT)
def _attitude_loop(x, command, model, c, out):
    """Inner loop of the attitude action mode: thrust and torques from the command.

    ``command = [f_t, roll_cmd, pitch_cmd, yaw_rate_cmd]``; PD on roll and pitch, P on
    the yaw rate, each scaled by the axis inertia.
    """
    ixx, iyy, izz = c[1], c[2], c[3]
    k_angle, k_rate, k_yaw = model[M_K_ANGLE], model[M_K_RATE], model[M_K_YAW]
    out[0] = command[0]
    out[1] = ixx * (k_angle * (command[1] - x[ROLL]) - k_rate * x[P])
    out[2] = iyy * (k_angle * (command[2] - x[PITCH]) - k_rate * x[Q])
    out[3] = izz * k_yaw * (command[3] - x[R])


@numba.njit(**_JIT)
def _true_airframe(c, world):
    """The dynamics constants of the episode's airframe: ``c`` with the world's mass and inertia deviations."""
    mass, inertia = 1.0 + world[W_MASS_DEV], 1.0 + world[W_INERTIA_DEV]
    return (c[0] * mass, c[1] * inertia, c[2] * inertia, c[3] * inertia, c[4], c[5], c[6], c[7], c[8], c[9], c[10])


@numba.njit(**_JIT)
def _rotor_output(command, world, h, work):
    """The input the rotors deliver over a substep of length ``h`` for the saturated ``command``.

    The thrust and torque coefficients of the episode's airframe scale it; rotors with a time constant
    ``tau`` (``W_ROTOR_TAU`` > 0) follow it as a first-order lag, and the substep holds the lag's exact mean
    over the substep, ``u + (r0 - u) tau / h (1 - e^{-h / tau})`` (so the impulse is exact), ending at
    ``u + (r0 - u) e^{-h / tau}``. Written to ``work[_LAGGED:_LAGGED + 4]``, which is returned.
    """
    out = work[_LAGGED:_LAGGED + 4]
    thrust, torque = 1.0 + world[W_THRUST_DEV], 1.0 + world[W_TORQUE_DEV]
    out[0], out[1], out[2], out[3] = command[0] * thrust, command[1] * thrust, command[2] * thrust, command[3] * torque
    tau = world[W_ROTOR_TAU]
    if tau > 0.0:
        decay = math.exp(-h / tau)
        mean_gap = tau / h * (1.0 - decay)
        for i in range(4):
            u, r0 = out[i], work[ROTORS + i]
            if math.isnan(r0):
                r0 = u
            out[i] = u + (r0 - u) * mean_gap
            work[ROTORS + i] = u + (r0 - u) * decay
    return out


@numba.njit(**_JIT)
def advance(x, t, action, wrench, applied, c, model, world, work):
    """Integrate one control period in place.

    Action mode MODE_TORQUES: ``action`` is the input, saturated once and held.
    MODE_ATTITUDE: ``action`` is an attitude command; the inner loop recomputes the input at
    every substep (zero-order hold at the substep rate). ``wrench`` (6: world force, body
    torque) is held over the period. ``applied`` receives the mean input the rotors delivered.
    ``c`` are the nominal constants (the attitude loop's); the dynamics use the episode's airframe
    (the world's deviations, :func:`_true_airframe`, and :func:`_rotor_output`), which is ``c`` itself
    when the world has none.

    Returns ``(contact, t_end)``: ``contact`` is CONTACT_NONE, CONTACT_DECK or
    CONTACT_WATER (then ``x`` and ``t_end`` are the state and time of first contact,
    located to ~1e-12 s inside the substep), INVALID_ACTION if the action is not finite, or
    NON_FINITE if a substep's state is not finite (then ``x`` and ``t_end`` are the last finite
    ones: nothing NaN reaches the observation or the reward).
    ``work`` is scratch of at least WORK_SIZE floats.
    """
    for i in range(4):
        if not math.isfinite(action[i]):
            return INVALID_ACTION, t
    substeps, h, mode = int(model[M_SUBSTEPS]), model[M_STEP], int(model[M_MODE])
    # The wrench as a tuple of values: held in registers, not reloaded from memory the RK4 stages write to.
    w = (wrench[0], wrench[1], wrench[2], wrench[3], wrench[4], wrench[5])
    airframe = _true_airframe(c, world)
    x_next, tmp, x_try = work[0:12], work[12:24], work[24:36]
    command, request, mean, ws = work[36:40], work[40:44], work[44:48], work[48:52]
    mean[:] = 0.0
    if mode == MODE_TORQUES:
        saturate_input(action, model, command, ws)
    for step in range(substeps):
        t0 = t + step * h
        if mode == MODE_ATTITUDE:
            _attitude_loop(x, action, model, c, request)
            saturate_input(request, model, command, ws)
        u = _rotor_output(command, world, h, work)
        for i in range(4):
            mean[i] += u[i]
        _rk4(x, u, airframe, w, h, x_next, tmp)
        if not _is_finite(x_next):
            for i in range(4):
                applied[i] = mean[i] / (step + 1)
            return NON_FINITE, t0
        gap, surface = contact_gap(x_next, t0 + h, world, work)
        if gap <= 0.0:
            tau = _locate_contact(x, t0, u, airframe, w, h, world, gap, x_try, tmp)
            _rk4(x, u, airframe, w, tau, x_next, tmp)
            for i in range(4):
                applied[i] = mean[i] / (step + 1)
            if not _is_finite(x_next):
                return NON_FINITE, t0
            _, surface = exact_contact_gap(x_next, t0 + tau, world)
            x[:] = x_next
            return surface, t0 + tau
        x[:] = x_next
    for i in range(4):
        applied[i] = mean[i] / substeps
    return CONTACT_NONE, t + substeps * h


@numba.njit(**_JIT)
def _is_finite(x):
    """Whether every entry of the state ``x`` is finite (neither NaN nor infinite)."""
    for i in range(STATE_SIZE):
        if not math.isfinite(x[i]):
            return False
    return True


@numba.njit(**_JIT)
def _locate_contact(x, t0, u, c, w, h, world, gap_end, x_try, tmp):
    """Smallest ``tau`` in (0, h] with zero gear gap (Illinois regula falsi on an RK4 step)."""
    a, b = 0.0, h
    ga, _ = exact_contact_gap(x, t0, world)
    gb = gap_end
    if ga <= 0.0:
        return 0.0
    side = 0
    for _ in range(100):
        tau = b - gb * (b - a) / (gb - ga)
        if not (a < tau < b):
            tau = 0.5 * (a + b)
        _rk4(x, u, c, w, tau, x_try, tmp)
        g, _ = exact_contact_gap(x_try, t0 + tau, world)
        if g > 0.0:
            a, ga = tau, g
            if side == -1:
                gb *= 0.5
            side = -1
        else:
            b, gb = tau, g
            if side == 1:
                ga *= 0.5
            side = 1
        if abs(g) < 1e-13 or b - a < 1e-13:
            return tau
    return b


@numba.njit(**_JIT)
def start_episode(work):
    """Clear what carries over from step to step (a new episode): the cached next deck maximum, the
    noise counter, the rotors' state, the contact anchor and the gusts."""
    work[PEAK_CACHE] = math.nan
    work[NOISE_COUNT] = 0.0
    for i in range(4):
        work[ROTORS + i] = math.nan
    for i in range(ANCHOR, ANCHOR + 12):
        work[i] = math.nan
    work[GUST] = math.nan
    work[SENSOR_BIAS] = math.nan


@numba.njit(**_JIT)
def _next_peak(world, t, work):
    """(time to, heave at) the next deck-heave maximum after t, searched once per maximum (cached in work)."""
    start, peak = work[PEAK_CACHE], work[PEAK_CACHE + 1]
    if not (start <= t <= peak):
        peak = t + time_to_next_peak(world, t)
        work[PEAK_CACHE], work[PEAK_CACHE + 1] = t, peak
        work[PEAK_CACHE + 2] = deck_height(world, peak) - world[W_DECK_OFFSET] if math.isfinite(peak) else 0.0
    return peak - t, work[PEAK_CACHE + 2]


@numba.njit(**_JIT)
def _limit(x, distance, model):
    """Which envelope limit (if any) the state is outside."""
    if distance > model[M_MAX_DISTANCE] or x[Z] > model[M_MAX_ALTITUDE]:
        return LIMIT_ARENA
    if math.sqrt(x[VX] ** 2 + x[VY] ** 2 + x[VZ] ** 2) > model[M_MAX_SPEED]:
        return LIMIT_SPEED
    if max(abs(x[ROLL]), abs(x[PITCH])) > model[M_MAX_TILT]:
        return LIMIT_TILT
    if max(abs(x[P]), abs(x[Q]), abs(x[R])) > model[M_MAX_BODY_RATE]:
        return LIMIT_SPIN
    return LIMIT_NONE


@numba.njit(**_JIT)
def _potential(x, distance, horizontal_speed, crest_top, highest, world, model):
    """The reward-shaping potential (:mod:`shiplanding_env.reward`): distance to the pad, horizontal
    speed, tilt, height above ``crest_top`` and, off the pad, flying lower than ``highest`` plus the
    safety margin."""
    tilt = math.acos(min(1.0, max(-1.0, math.cos(x[ROLL]) * math.cos(x[PITCH]))))
    above_crest = max(x[Z] - crest_top, 0.0)
    too_low = max(highest + model[M_SAFE_MARGIN] - (x[Z] - world[W_GEAR_HEIGHT]), 0.0)
    pad, deck = world[W_PAD_RADIUS], world[W_DECK_RADIUS]
    off_pad = min(max((distance - pad) / (deck - pad), 0.0), 1.0) if deck > pad else (1.0 if distance > pad else 0.0)
    return -(model[M_SHAPE_DISTANCE] * distance + model[M_SHAPE_SPEED] * horizontal_speed
             + model[M_SHAPE_TILT] * tilt + model[M_SHAPE_CREST] * above_crest
             + model[M_SHAPE_LOW] * off_pad * too_low)


@numba.njit(**_JIT)
def _pad_relative_limit_and_potential(x, values, world, model):
    """Envelope limit and shaping potential of an observation whose first entries are the position and
    velocity relative to the moving pad (the deck and sensor kinds), with the episode's crest."""
    distance = math.hypot(values[0], values[1])
    crest = world[W_EPISODE_CREST]
    return _limit(x, distance, model), _potential(x, distance, math.hypot(values[3], values[4]), crest,
                                                  max(crest, 0.0), world, model)


@numba.njit(**_JIT)
def _observe_deck(x, t, world, model, low, high, obs, work):
    """The irregular-sea ids' observation (``observation.PRIVILEGED_DECK``): relative to the moving pad,
    the true deck motion and next heave maximum, Hs and Tp. Shaping as ShipLanding-v0's, with the
    episode's deck crest (``W_EPISODE_CREST``) for the sum of the amplitudes."""
    motion = work[_MOTION:_MOTION + DECK_MOTION_SIZE]
    _deck_motion_and_plane(world, t, motion, work)
    deck_z = world[W_DECK_OFFSET] + motion[0]
    two_pi = 2.0 * math.pi
    yaw = (x[YAW] + math.pi) % two_pi - math.pi
    clearance = _observed_clearance(x, t, world, work)
    to_peak, peak_heave = _next_peak(world, t, work)
    values = (
        x[X] - motion[7], x[Y] - motion[8], x[Z] - deck_z,
        x[VX] - motion[9], x[VY] - motion[10], x[VZ] - motion[1],
        x[ROLL], x[PITCH], yaw, x[P], x[Q], x[R],
        motion[0], motion[1], motion[3], motion[4], motion[5], motion[6],
        to_peak, peak_heave, world[W_HS], world[W_TP], clearance,
    )
    for i in range(len(values)):
        obs[i] = min(max(values[i], low[i]), high[i])
    return _pad_relative_limit_and_potential(x, values, world, model)


_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX_1, _MIX_2 = np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)
_BIAS_SALT = np.uint64(0xB1A5B1A5B1A5B1A5)
NOISE_STRIDE = 64
"""Noise indices per observation: sample ``n``'s field ``j`` draws index ``n * NOISE_STRIDE + j``."""


@numba.njit(**_JIT)
def _splitmix64(z):
    """SplitMix64's output function (Steele, Lea, Flood 2014) of the uint64 ``z``: a well-mixed uint64."""
    z = z + _GOLDEN
    z = (z ^ (z >> np.uint64(30))) * _MIX_1
    z = (z ^ (z >> np.uint64(27))) * _MIX_2
    return z ^ (z >> np.uint64(31))


@numba.njit(**_JIT)
def noise_uniform(key, index):
    """A uniform number in (0, 1) that depends only on the uint64 ``key`` and ``index`` (counter-based)."""
    return _hashed_uniform(_splitmix64(key), index)


@numba.njit(**_JIT)
def _hashed_uniform(hashed_key, index):
    """:func:`noise_uniform` of the key whose hash ``_splitmix64(key)`` is ``hashed_key`` (hashed once per use)."""
    z = _splitmix64(hashed_key ^ index)
    return (float(z >> np.uint64(11)) + 0.5) * (1.0 / 9007199254740992.0)


@numba.njit(**_JIT)
def noise_normal(key, index):
    """A standard normal number of ``key`` and ``index`` (Box-Muller on two counter-based uniforms)."""
    return _hashed_normal(_splitmix64(key), index)


@numba.njit(**_JIT)
def _hashed_normal(hashed_key, index):
    """:func:`noise_normal` of the key whose hash is ``hashed_key``: the same number, one hash fewer."""
    i = np.uint64(2) * index
    u1, u2 = _hashed_uniform(hashed_key, i), _hashed_uniform(hashed_key, i + np.uint64(1))
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


_GUST_START_SALT = np.uint64(0x6057574775575747)
_gust_filter = numba.njit(inline="always", **_JIT)(gust_filter)


@numba.njit(**_JIT)
def _next_gust(work, index, hashed_key):
    """Gust sample ``index`` of the three forming filters into work[_GUST_NEXT:], their states advanced: the
    transposed direct form of ``scipy.signal.lfilter``, driven by the counter-based normals of the gust key
    (``hashed_key`` its hash; sample ``n``'s axis ``a`` draws index ``3 n + a``)."""
    for axis in range(3):
        b0, b1, b2 = work[_GUST_COEFF + 5 * axis], work[_GUST_COEFF + 5 * axis + 1], work[_GUST_COEFF + 5 * axis + 2]
        a1, a2 = work[_GUST_COEFF + 5 * axis + 3], work[_GUST_COEFF + 5 * axis + 4]
        z = _GUST_STATE + 2 * axis
        e = _hashed_normal(hashed_key, np.uint64(3 * index + axis))
        y = b0 * e + work[z]
        work[z] = b1 * e + work[z + 1] - a1 * y
        work[z + 1] = b2 * e - a2 * y
        work[_GUST_NEXT + axis] = y


@numba.njit(**_JIT)
def _start_gusts(world, work):
    """The episode's forming filters (:func:`shiplanding_env.gusts.gust_filter`) in a state drawn from their
    stationary distribution (Cholesky factor of its covariance, two normals of the start key per axis), and gust
    samples 0 and 1."""
    key = np.uint64(world[W_GUST_KEY])
    start_key = key ^ _GUST_START_SALT
    for axis in range(3):
        b0, b1, b2, a1, a2, p11, p12, p22 = _gust_filter(world[W_GUST_SIGMA_U + axis], world[W_GUST_SCALE_U + axis],
                                                         world[W_GUST_AIRSPEED], axis == 0, GUST_STEP)
        base = _GUST_COEFF + 5 * axis
        work[base], work[base + 1], work[base + 2], work[base + 3], work[base + 4] = b0, b1, b2, a1, a2
        n1, n2 = noise_normal(start_key, np.uint64(2 * axis)), noise_normal(start_key, np.uint64(2 * axis + 1))
        l11 = math.sqrt(max(p11, 0.0))
        l21 = p12 / l11 if l11 > 0.0 else 0.0
        l22 = math.sqrt(max(p22 - l21 * l21, 0.0))
        work[_GUST_STATE + 2 * axis] = l11 * n1
        work[_GUST_STATE + 2 * axis + 1] = l21 * n1 + l22 * n2
    hashed = _splitmix64(key)
    _next_gust(work, 0, hashed)
    for axis in range(3):
        work[_GUST_PREV + axis] = work[_GUST_NEXT + axis]
    _next_gust(work, 1, hashed)
    work[GUST] = 0.0


@numba.njit(**_JIT)
def _gust_at(t, world, work):
    """The gust (u, v, w in the wind axes) at time ``t`` >= 0 of the episode, linear between the samples
    ``GUST_STEP`` apart; the filters run ahead as far as ``t`` needs (an earlier ``t`` restarts them)."""
    position = max(t, 0.0) / GUST_STEP
    k = int(position)
    if not work[GUST] <= k:  # not started (NaN), or asked for an earlier time
        _start_gusts(world, work)
    index = int(work[GUST])
    if index < k:
        hashed = _splitmix64(np.uint64(world[W_GUST_KEY]))
        while index < k:
            for axis in range(3):
                work[_GUST_PREV + axis] = work[_GUST_NEXT + axis]
            index += 1
            _next_gust(work, index + 1, hashed)
    work[GUST] = float(index)
    frac = position - k
    return ((1.0 - frac) * work[_GUST_PREV] + frac * work[_GUST_NEXT],
            (1.0 - frac) * work[_GUST_PREV + 1] + frac * work[_GUST_NEXT + 1],
            (1.0 - frac) * work[_GUST_PREV + 2] + frac * work[_GUST_NEXT + 2])


@numba.njit(**_JIT)
def wind_velocity(t, world, work, out):
    """The episode's wind (world frame, m/s) at ``t`` into ``out``: the mean towards the world's direction plus the
    gusts turned from the wind axes (u along the mean wind, v 90 deg to its left, w up). Zero without a wind."""
    speed, cos, sin = world[W_WIND_SPEED], world[W_WIND_COS], world[W_WIND_SIN]
    out[0], out[1], out[2] = speed * cos, speed * sin, 0.0
    if world[W_WIND] == WIND_GUSTS:
        u, v, w = _gust_at(t, world, work)
        out[0] += cos * u - sin * v
        out[1] += sin * u + cos * v
        out[2] += w


@numba.njit(**_JIT)
def add_wind_drag(x, t, world, work, wrench):
    """Add the wind's quadratic drag ``-1/2 rho CdA |v_a| v_a`` (``v_a`` = ground velocity - wind at ``t``) to the
    force of ``wrench``; nothing without a wind (``W_WIND`` 0). The step calls it once per control period, from
    the state at the period's start, and the drag is held over the period."""
    if world[W_WIND] == WIND_NONE:
        return
    wind = work[_GUST_WIND:_GUST_WIND + 3]
    wind_velocity(t, world, work, wind)
    ax, ay, az = x[VX] - wind[0], x[VY] - wind[1], x[VZ] - wind[2]
    speed = math.sqrt(ax * ax + ay * ay + az * az)
    half_rho = -0.5 * AIR_DENSITY
    wrench[0] += half_rho * world[W_CDA_X] * speed * ax
    wrench[1] += half_rho * world[W_CDA_Y] * speed * ay
    wrench[2] += half_rho * world[W_CDA_Z] * speed * az


@numba.njit(**_JIT)
def gust_record(world, out):
    """The episode's first ``len(out)`` gust samples (u, v, w) into ``out``, one every ``GUST_STEP``."""
    work = np.empty(WORK_SIZE)
    work[GUST] = math.nan
    for k in range(out.shape[0]):
        u, v, w = _gust_at(k * GUST_STEP, world, work)
        out[k, 0], out[k, 1], out[k, 2] = u, v, w


@numba.njit(**_JIT)
def _observe_sensors(x, t, world, model, low, high, obs, work):
    """The sensor-only observation (``observation.SENSORS``): the true readings plus the episode's bias and
    white noise (:mod:`shiplanding_env.sensors`), the deck broadcast ``M_DECK_LATENCY`` late. Limits and
    shaping from the true state, as the deck observation's."""
    motion = work[_MOTION:_MOTION + DECK_MOTION_SIZE]
    deck_motion(world, t - model[M_DECK_LATENCY], motion)
    late_heave, late_rate, late_roll, late_pitch = motion[0], motion[1], motion[3], motion[4]
    _deck_motion_and_plane(world, t, motion, work)
    deck_z = world[W_DECK_OFFSET] + motion[0]
    clearance = _observed_clearance(x, t, world, work)
    values = (
        x[X] - motion[7], x[Y] - motion[8], x[Z] - deck_z,
        x[VX] - motion[9], x[VY] - motion[10], x[VZ] - motion[1],
        x[ROLL], x[PITCH], x[YAW], x[P], x[Q], x[R],
        x[VX], x[VY], x[VZ], x[Z],
        late_heave, late_rate, late_roll, late_pitch, clearance,
    )
    key = np.uint64(world[W_SENSOR_KEY])
    hashed = _splitmix64(key)
    if not work[SENSOR_BIAS] == world[W_SENSOR_KEY]:  # the episode's biases, drawn at its first observation
        hashed_bias = _splitmix64(key ^ _BIAS_SALT)
        for i in range(SENSOR_FIELDS):
            bias = model[M_SENSOR_BIAS + i]
            work[SENSOR_BIAS + 1 + i] = bias * _hashed_normal(hashed_bias, np.uint64(i)) if bias > 0.0 else 0.0
        work[SENSOR_BIAS] = world[W_SENSOR_KEY]
    sample = work[NOISE_COUNT]
    work[NOISE_COUNT] = sample + 1.0
    base = np.uint64(sample) * np.uint64(NOISE_STRIDE)
    two_pi = 2.0 * math.pi
    for i in range(len(values)):
        value = values[i]
        noise = model[M_SENSOR_NOISE + i]
        if noise > 0.0:
            value += noise * _hashed_normal(hashed, base + np.uint64(i))
        if model[M_SENSOR_BIAS + i] > 0.0:
            value += work[SENSOR_BIAS + 1 + i]
        if i == 8:  # yaw, wrapped after the noise
            value = (value + math.pi) % two_pi - math.pi
        obs[i] = min(max(value, low[i]), high[i])
    return _pad_relative_limit_and_potential(x, values, world, model)


_LOG_SALT = np.uint64(0x10C510C510C510C5)
_LOG_FIELDS = 16  # the deck broadcast's first field in the sensor observation (heave, rate, roll, pitch follow)


@numba.njit(**_JIT)
def deck_broadcast_log(world, model, sample_time, out):
    """The vessel's broadcast before the episode: ``out[j]`` (heave, heave rate, roll, pitch) is the sample that
    arrived at ``t = -(len(out) - j) * sample_time``, ``M_DECK_LATENCY`` old, with the sensor model's noise (a
    stream of the episode's key of its own, so the episode's observations are the same with or without it)."""
    motion = np.empty(DECK_MOTION_SIZE)
    key = np.uint64(world[W_SENSOR_KEY]) ^ _LOG_SALT
    count = out.shape[0]
    for j in range(count):
        deck_motion(world, -(count - j) * sample_time - model[M_DECK_LATENCY], motion)
        values = (motion[0], motion[1], motion[3], motion[4])
        for c in range(4):
            noise = model[M_SENSOR_NOISE + _LOG_FIELDS + c]
            value = values[c]
            if noise > 0.0:
                value += noise * noise_normal(key, np.uint64(4 * j + c))
            out[j, c] = value


@numba.njit(**_JIT)
def observe(x, t, world, model, low, high, obs, work):
    """Fill the float32 observation of the model's kind; return ``(limit, potential)``.

    ``OBSERVE_PAPER``: ``observation.PRIVILEGED``; ``OBSERVE_DECK``: ``observation.PRIVILEGED_DECK``;
    ``OBSERVE_SENSORS``: ``observation.SENSORS``.
    ``limit`` says which limit (if any) the state is outside; ``potential`` is the
    reward-shaping potential of :mod:`shiplanding_env.reward`. The observation is clipped to
    ``[low, high]``.
    """
    if model[M_OBSERVATION] == OBSERVE_DECK:
        return _observe_deck(x, t, world, model, low, high, obs, work)
    if model[M_OBSERVATION] == OBSERVE_SENSORS:
        return _observe_sensors(x, t, world, model, low, high, obs, work)
    motion = work[_MOTION:_MOTION + DECK_MOTION_SIZE]
    deck_motion(world, t, motion)
    heave, heave_rate = motion[0], motion[1]
    vessel_x, vessel_y = vessel_position(world, t)
    two_pi = 2.0 * math.pi
    yaw = (x[YAW] + math.pi) % two_pi - math.pi
    clearance, _ = exact_contact_gap(x, t, world)
    crest = world[W_CREST]
    values = (
        x[X] - vessel_x, x[Y] - vessel_y, x[Z] - (world[W_DECK_OFFSET] + heave),
        x[VX] - world[W_VESSEL_VX], x[VY] - world[W_VESSEL_VY], x[VZ] - heave_rate,
        x[ROLL], x[PITCH], yaw, x[P], x[Q], x[R],
        heave, heave_rate, time_to_next_peak(world, t), world[W_PERIOD], crest, clearance,
    )
    for i in range(len(values)):
        obs[i] = min(max(values[i], low[i]), high[i])
    distance = math.hypot(values[0], values[1])
    return _limit(x, distance, model), _potential(x, distance, math.hypot(values[3], values[4]),
                                                  world[W_DECK_OFFSET] + crest,
                                                  max(world[W_DECK_OFFSET], 0.0) + crest, world, model)


# --- batched kernels for the native vector env ---------------------------------------------------


@numba.njit(**_JIT)
def _restart_env(i, queue, worlds, states, times, model, low, high, obs, potentials, steps, work):
    """Start env ``i``'s next episode: the next prepared world and initial state of its queue.

    ``queue = (worlds (N, K, W), states (N, K, 12), tags (N, K, T), cursors (N,), running tags (N, T))``:
    row ``cursors[i]`` of env ``i``'s queue is taken (the caller refills a queue before it runs out)
    and its tags (a uniform sampler's draws) are kept in the running tags to rebuild the Scenario.
    """
    queue_worlds, queue_states, queue_tags, cursors, tags = queue
    row = cursors[i]
    worlds[i, :] = queue_worlds[i, row]
    states[i, :] = queue_states[i, row]
    tags[i, :] = queue_tags[i, row]
    cursors[i] = row + 1
    steps[i] = 0
    times[i] = 0.0
    start_episode(work[i])
    _, potentials[i] = observe(states[i], 0.0, worlds[i], model, low, high, obs[i], work[i])


def _serial_and_parallel(func):
    """Compile ``func`` (a loop over ``numba.prange``) twice: over numba threads, and on one thread.

    The one-thread version is for small batches, where starting threads costs more than it
    saves. It is compiled from a renamed copy because numba's cache keys compiled code by the
    function's name, so the two would otherwise share (and overwrite) one cache entry.
    """
    serial = types.FunctionType(func.__code__, func.__globals__, func.__name__ + "_serial")
    serial.__qualname__ = serial.__name__
    serial.__doc__ = func.__doc__
    return numba.njit(parallel=True, **_JIT)(func), numba.njit(**_JIT)(serial)


def _batch_reset(indices, queue, worlds, states, times, model, low, high, obs, potentials, steps, work):
    """Restart every env of ``indices`` (see ``_restart_env``)."""
    for j in numba.prange(indices.shape[0]):
        _restart_env(indices[j], queue, worlds, states, times, model, low, high, obs, potentials, steps, work)


def _batch_step(restart, queue, worlds, states, times, actions, wrenches, applied, c, model,
                low, high, obs, potentials, rewards, contacts, limit_codes, steps, max_steps, terminated, truncated,
                time_penalty, work):
    """One vector step: each env restarts (a next-step autoreset) or is advanced and observed.

    The shaping reward goes into ``rewards``; the end-of-episode terms are the caller's.
    """
    for i in numba.prange(states.shape[0]):
        if restart[i]:
            _restart_env(i, queue, worlds, states, times, model, low, high, obs, potentials, steps, work)
            contact, limit, reward = CONTACT_NONE, LIMIT_NONE, 0.0
        else:
            add_wind_drag(states[i], times[i], worlds[i], work[i], wrenches[i])
            contact, t = advance(states[i], times[i], actions[i], wrenches[i], applied[i], c, model, worlds[i],
                                 work[i])
            times[i] = t
            limit, potential = observe(states[i], t, worlds[i], model, low, high, obs[i], work[i])
            reward = potential - potentials[i] - time_penalty
            potentials[i] = potential
            steps[i] += 1
        contacts[i] = contact
        limit_codes[i] = limit
        rewards[i] = reward
        terminated[i] = contact != CONTACT_NONE or limit != LIMIT_NONE
        truncated[i] = steps[i] >= max_steps


batch_reset, batch_reset_serial = _serial_and_parallel(_batch_reset)
batch_step, batch_step_serial = _serial_and_parallel(_batch_step)
