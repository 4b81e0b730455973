"""Compiled simulator step: rotor saturation, RK4 substeps, touchdown location, observation.

The physics is :func:`shiplanding_env.dynamics.state_derivative` compiled by numba;
this module only adds the integrator (classical RK4 with ``substeps`` steps per control
period), the contact event and the observation. The sea is passed as a flat float64
array (layout ``SEA_*`` below) so the compiled code needs no Python objects.
"""

from __future__ import annotations

import math
import types

import numba
import numpy as np

from shiplanding_env.dynamics import STATE_SIZE, state_derivative
from shiplanding_env.params import GRAVITY, QuadrotorParams
from shiplanding_env.scenario import Scenario

_derivative = numba.njit(cache=True, inline="always", error_model="numpy")(state_derivative)

# Layout of the sea/vessel array handed to the compiled code.
(SEA_KX, SEA_KY, SEA_AMPLITUDE, SEA_OMEGA, SEA_PHASE, SEA_VESSEL_X0, SEA_VESSEL_Y0,
 SEA_VESSEL_VX, SEA_VESSEL_VY, SEA_DECK_OFFSET, SEA_DECK_RADIUS, SEA_GEAR_HEIGHT,
 SEA_RATE, SEA_PERIOD, SEA_PAD_RADIUS, SEA_SIZE) = range(16)

CONTACT_NONE, CONTACT_DECK, CONTACT_WATER, INVALID_ACTION = 0, 1, 2, -1
LIMIT_NONE, LIMIT_ARENA, LIMIT_SPEED, LIMIT_TILT, LIMIT_SPIN = 0, 1, 2, 3, 4
LIMIT_REASONS = {LIMIT_ARENA: "arena", LIMIT_SPEED: "speed", LIMIT_TILT: "tilt", LIMIT_SPIN: "spin"}

OBS_SIZE = 18

SAFE_MARGIN = 0.3
"""Clearance (m) over the highest crest that the shaping asks for away from the pad."""
LOW_PENALTY = 4.0
"""Shaping weight per m below that clearance, at and beyond the deck edge."""


def sea_array(scenario: Scenario, params: QuadrotorParams) -> np.ndarray:
    """Pack the scenario's sea and vessel into the flat array the compiled step reads."""
    sea = np.zeros(SEA_SIZE)
    sea[SEA_KX], sea[SEA_KY] = scenario.wave_vector
    sea[SEA_AMPLITUDE] = scenario.amplitude
    sea[SEA_OMEGA] = scenario.wave.angular_frequency
    sea[SEA_PHASE] = scenario.phase
    sea[SEA_VESSEL_X0], sea[SEA_VESSEL_Y0] = scenario.vessel_position
    sea[SEA_VESSEL_VX], sea[SEA_VESSEL_VY] = scenario.vessel_velocity
    sea[SEA_DECK_OFFSET] = scenario.deck_offset
    sea[SEA_DECK_RADIUS] = scenario.deck_radius
    sea[SEA_PAD_RADIUS] = scenario.pad_radius
    sea[SEA_GEAR_HEIGHT] = params.gear_height
    sea[SEA_RATE] = scenario.deck.rate
    sea[SEA_PERIOD] = scenario.deck.encounter_period
    return sea


WORK_SIZE = 64
"""Scratch floats each compiled step needs (kept by the caller, so the step allocates nothing)."""


@numba.njit(cache=True, error_model="numpy")
def _rk4(x, u, c, h, out, tmp):
    k1 = _derivative(x, u, c)
    for i in range(STATE_SIZE):
        tmp[i] = x[i] + 0.5 * h * k1[i]
    k2 = _derivative(tmp, u, c)
    for i in range(STATE_SIZE):
        tmp[i] = x[i] + 0.5 * h * k2[i]
    k3 = _derivative(tmp, u, c)
    for i in range(STATE_SIZE):
        tmp[i] = x[i] + h * k3[i]
    k4 = _derivative(tmp, u, c)
    for i in range(STATE_SIZE):
        out[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@numba.njit(cache=True, error_model="numpy")
def _contact_gap(x, t, sea):
    """Height of the landing gear above the surface under it, and which surface that is.

    Far above the highest possible surface (the crest of deck or water) the exact gap is
    not needed: a positive lower bound is returned without any trigonometry.
    """
    highest = max(sea[SEA_DECK_OFFSET], 0.0) + sea[SEA_AMPLITUDE]
    bound = x[2] - sea[SEA_GEAR_HEIGHT] - highest
    if bound > 0.05:
        return bound, CONTACT_NONE
    return _exact_contact_gap(x, t, sea)


@numba.njit(cache=True, error_model="numpy")
def _exact_contact_gap(x, t, sea):
    """Height of the landing gear point above the deck or water under it."""
    gear = sea[SEA_GEAR_HEIGHT]
    s_phi, c_phi = math.sin(x[6]), math.cos(x[6])
    s_the, c_the = math.sin(x[7]), math.cos(x[7])
    s_psi, c_psi = math.sin(x[8]), math.cos(x[8])
    gx = x[0] - gear * (c_psi * s_the * c_phi + s_psi * s_phi)
    gy = x[1] - gear * (s_psi * s_the * c_phi - c_psi * s_phi)
    gz = x[2] - gear * c_the * c_phi
    vessel_x = sea[SEA_VESSEL_X0] + sea[SEA_VESSEL_VX] * t
    vessel_y = sea[SEA_VESSEL_Y0] + sea[SEA_VESSEL_VY] * t
    kx, ky, omega = sea[SEA_KX], sea[SEA_KY], sea[SEA_OMEGA]
    if math.hypot(gx - vessel_x, gy - vessel_y) <= sea[SEA_DECK_RADIUS]:
        surface = sea[SEA_DECK_OFFSET] + sea[SEA_AMPLITUDE] * math.cos(
            kx * vessel_x + ky * vessel_y - omega * t + sea[SEA_PHASE])
        return gz - surface, CONTACT_DECK
    surface = sea[SEA_AMPLITUDE] * math.cos(kx * gx + ky * gy - omega * t + sea[SEA_PHASE])
    return gz - surface, CONTACT_WATER


@numba.njit(cache=True, error_model="numpy")
def saturate_input(action, mix, mix_inv, w_lo, w_hi, applied, ws):
    """Map the requested input to squared rotor speeds, clip them, map back (eq. (3)); ``ws`` is scratch (4)."""
    for i in range(4):
        w = 0.0
        for j in range(4):
            w += mix_inv[i, j] * action[j]
        ws[i] = min(max(w, w_lo), w_hi)
    for i in range(4):
        a = 0.0
        for j in range(4):
            a += mix[i, j] * ws[j]
        applied[i] = a


MODE_TORQUES, MODE_ATTITUDE = 0, 1


@numba.njit(cache=True, error_model="numpy")
def _attitude_loop(x, command, gains, c, out):
    """Inner loop of the attitude action mode: thrust and torques from the command.

    ``command = [f_t, roll_cmd, pitch_cmd, yaw_rate_cmd]``; PD on roll and pitch, P on
    the yaw rate, each scaled by the axis inertia; ``gains = [k_angle, k_rate, k_yaw]``.
    """
    ixx, iyy, izz = c[1], c[2], c[3]
    out[0] = command[0]
    out[1] = ixx * (gains[0] * (command[1] - x[6]) - gains[1] * x[9])
    out[2] = iyy * (gains[0] * (command[2] - x[7]) - gains[1] * x[10])
    out[3] = izz * gains[2] * (command[3] - x[11])


@numba.njit(cache=True, error_model="numpy")
def advance(x, t, action, applied, c, mix, mix_inv, w_lo, w_hi, sea, substeps, h, mode, gains, work):
    """Integrate one control period in place.

    ``mode`` MODE_TORQUES: ``action`` is the input, saturated once and held.
    MODE_ATTITUDE: ``action`` is an attitude command; the inner loop recomputes the
    input at every substep (zero-order hold at the substep rate). ``applied`` receives
    the mean saturated input over the period.

    Returns ``(contact, t_end)``: ``contact`` is CONTACT_NONE, CONTACT_DECK or
    CONTACT_WATER (then ``x`` and ``t_end`` are the state and time of first contact,
    located to ~1e-12 s inside the substep), or INVALID_ACTION if the action is not finite.
    ``work`` is scratch of at least WORK_SIZE floats.
    """
    for i in range(4):
        if not math.isfinite(action[i]):
            return INVALID_ACTION, t
    x_next, tmp, x_try = work[0:12], work[12:24], work[24:36]
    u, request, mean, ws = work[36:40], work[40:44], work[44:48], work[48:52]
    mean[:] = 0.0
    if mode == MODE_TORQUES:
        saturate_input(action, mix, mix_inv, w_lo, w_hi, u, ws)
    for step in range(substeps):
        t0 = t + step * h
        if mode == MODE_ATTITUDE:
            _attitude_loop(x, action, gains, c, request)
            saturate_input(request, mix, mix_inv, w_lo, w_hi, u, ws)
        for i in range(4):
            mean[i] += u[i]
        _rk4(x, u, c, h, x_next, tmp)
        gap, surface = _contact_gap(x_next, t0 + h, sea)
        if gap <= 0.0:
            tau = _locate_contact(x, t0, u, c, h, sea, gap, x_try, tmp)
            _rk4(x, u, c, tau, x_next, tmp)
            _, surface = _exact_contact_gap(x_next, t0 + tau, sea)
            x[:] = x_next
            for i in range(4):
                applied[i] = mean[i] / (step + 1)
            return surface, t0 + tau
        x[:] = x_next
    for i in range(4):
        applied[i] = mean[i] / substeps
    return CONTACT_NONE, t + substeps * h


@numba.njit(cache=True, error_model="numpy")
def _locate_contact(x, t0, u, c, h, sea, gap_end, x_try, tmp):
    """Smallest ``tau`` in (0, h] with zero gear gap (Illinois regula falsi on an RK4 step)."""
    a, b = 0.0, h
    ga, _ = _exact_contact_gap(x, t0, sea)
    gb = gap_end
    if ga <= 0.0:
        return 0.0
    side = 0
    for _ in range(100):
        tau = b - gb * (b - a) / (gb - ga)
        if not (a < tau < b):
            tau = 0.5 * (a + b)
        _rk4(x, u, c, tau, x_try, tmp)
        g, _ = _exact_contact_gap(x_try, t0 + tau, sea)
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


@numba.njit(cache=True, error_model="numpy")
def observe(x, t, sea, low, high, limits, obs):
    """Fill the float32 observation; return ``(limit, potential)``.

    ``limit`` says which limit (if any) the state is outside; ``potential`` is the
    reward-shaping potential ``-(d_xy + 0.5 |v_rel_xy| + 0.5 tilt + 0.5 h_crest + 4 w low)``
    with ``h_crest`` the centroid's height above the deck crest (0 below it), ``low`` how far
    the landing gear (taken untilted) is below ``SAFE_MARGIN`` above the highest crest deck
    or sea can reach, and ``w`` 0 over the pad rising to 1 at the deck edge (env docstring).

    ``limits`` = (max horizontal distance, max altitude, max speed, max |roll|/|pitch|,
    max body rate). The observation is clipped to ``[low, high]``.
    """
    vessel_x = sea[SEA_VESSEL_X0] + sea[SEA_VESSEL_VX] * t
    vessel_y = sea[SEA_VESSEL_Y0] + sea[SEA_VESSEL_VY] * t
    theta = (sea[SEA_KX] * sea[SEA_VESSEL_X0] + sea[SEA_KY] * sea[SEA_VESSEL_Y0]
             + sea[SEA_PHASE] + sea[SEA_RATE] * t)
    amplitude, rate = sea[SEA_AMPLITUDE], sea[SEA_RATE]
    heave = amplitude * math.cos(theta)
    heave_rate = -amplitude * rate * math.sin(theta)
    sign = 1.0 if rate > 0.0 else -1.0
    two_pi = 2.0 * math.pi
    to_peak = (((-sign * theta) % two_pi) + two_pi) % two_pi / abs(rate)
    yaw = (x[8] + math.pi) % two_pi - math.pi
    clearance, _ = _exact_contact_gap(x, t, sea)
    values = (
        x[0] - vessel_x, x[1] - vessel_y, x[2] - (sea[SEA_DECK_OFFSET] + heave),
        x[3] - sea[SEA_VESSEL_VX], x[4] - sea[SEA_VESSEL_VY], x[5] - heave_rate,
        x[6], x[7], yaw, x[9], x[10], x[11],
        heave, heave_rate, to_peak, sea[SEA_PERIOD], amplitude, clearance,
    )
    for i in range(OBS_SIZE):
        obs[i] = min(max(values[i], low[i]), high[i])
    limit = LIMIT_NONE
    if math.hypot(values[0], values[1]) > limits[0] or x[2] > limits[1]:
        limit = LIMIT_ARENA
    elif math.sqrt(x[3] ** 2 + x[4] ** 2 + x[5] ** 2) > limits[2]:
        limit = LIMIT_SPEED
    elif max(abs(x[6]), abs(x[7])) > limits[3]:
        limit = LIMIT_TILT
    elif max(abs(x[9]), abs(x[10]), abs(x[11])) > limits[4]:
        limit = LIMIT_SPIN
    tilt = math.acos(min(1.0, max(-1.0, math.cos(x[6]) * math.cos(x[7]))))
    distance = math.hypot(values[0], values[1])
    above_crest = max(x[2] - (sea[SEA_DECK_OFFSET] + amplitude), 0.0)
    highest = max(sea[SEA_DECK_OFFSET], 0.0) + amplitude
    too_low = max(highest + SAFE_MARGIN - (x[2] - sea[SEA_GEAR_HEIGHT]), 0.0)
    pad, deck = sea[SEA_PAD_RADIUS], sea[SEA_DECK_RADIUS]
    off_pad = min(max((distance - pad) / (deck - pad), 0.0), 1.0) if deck > pad else (1.0 if distance > pad else 0.0)
    potential = -(distance + 0.5 * math.hypot(values[3], values[4]) + 0.5 * tilt + 0.5 * above_crest
                  + LOW_PENALTY * off_pad * too_low)
    return limit, potential


# --- batched kernels for the native vector env ---------------------------------------------------


@numba.njit(cache=True, error_model="numpy")
def paper_scenario_arrays(u, template, sea, state):
    """Sea array and initial state of ``paper_scenario_from_uniforms(u)``, compiled.

    ``template`` is the sea array of a default Scenario (vessel start, deck geometry, gear);
    the fields the sampler varies are overwritten. Same formulas as the Python sampler.
    """
    deg = math.pi / 180.0
    k_norm = math.sqrt(2.0) * (0.8 + 0.4 * u[0])
    k_dir = (45.0 - 15.0 + 30.0 * u[1]) * deg
    speed = 0.3 + 0.4 * u[4]
    heading = (-15.0 + 30.0 * u[5]) * deg
    distance = 2.0 + 2.0 * u[6]
    bearing = 2.0 * math.pi * u[7]
    sea[:] = template
    sea[SEA_KX] = k_norm * math.cos(k_dir)
    sea[SEA_KY] = k_norm * math.sin(k_dir)
    sea[SEA_AMPLITUDE] = 0.4 + 0.2 * u[2]
    sea[SEA_OMEGA] = math.sqrt(GRAVITY * math.hypot(sea[SEA_KX], sea[SEA_KY]))
    sea[SEA_PHASE] = 2.0 * math.pi * u[3]
    sea[SEA_VESSEL_VX] = speed * math.cos(heading)
    sea[SEA_VESSEL_VY] = speed * math.sin(heading)
    sea[SEA_RATE] = sea[SEA_KX] * sea[SEA_VESSEL_VX] + sea[SEA_KY] * sea[SEA_VESSEL_VY] - sea[SEA_OMEGA]
    sea[SEA_PERIOD] = 2.0 * math.pi / abs(sea[SEA_RATE])
    state[:] = 0.0
    state[0] = distance * math.cos(bearing)
    state[1] = distance * math.sin(bearing)
    state[2] = 2.0 + u[8]
    state[6] = -0.05 + 0.1 * u[9]
    state[7] = -0.05 + 0.1 * u[10]
    state[8] = (math.pi / 6) * (2.0 * u[11] - 1.0)


@numba.njit(cache=True, error_model="numpy")
def _restart_env(i, draws, cursors, uniforms, template, states, times, seas, low, high, limits, obs, potentials,
                 steps):
    """Start env ``i``'s next paper-distribution episode from its next row of pre-drawn uniforms.

    ``draws[i]`` holds uniforms drawn ahead from env ``i``'s generator and ``cursors[i]`` the
    next unused row (the caller refills before a row runs out); the row used is kept in
    ``uniforms[i]`` so the episode's Scenario can be rebuilt.
    """
    uniforms[i] = draws[i, cursors[i]]
    cursors[i] += 1
    steps[i] = 0
    paper_scenario_arrays(uniforms[i], template, seas[i], states[i])
    times[i] = 0.0
    _, potentials[i] = observe(states[i], 0.0, seas[i], low, high, limits, obs[i])


def _serial_and_parallel(func):
    """Compile ``func`` (a loop over ``numba.prange``) twice: over numba threads, and on one thread.

    The one-thread version is for small batches, where starting threads costs more than it
    saves. It is compiled from a renamed copy because numba's cache keys compiled code by the
    function's name, so the two would otherwise share (and overwrite) one cache entry.
    """
    serial = types.FunctionType(func.__code__, func.__globals__, func.__name__ + "_serial")
    serial.__qualname__ = serial.__name__
    serial.__doc__ = func.__doc__
    jit = numba.njit(cache=True, error_model="numpy")
    return numba.njit(cache=True, parallel=True, error_model="numpy")(func), jit(serial)


def _batch_reset(indices, draws, cursors, uniforms, template, states, times, seas, low, high, limits, obs,
                 potentials, steps):
    """Restart every env of ``indices`` (see ``_restart_env``)."""
    for j in numba.prange(indices.shape[0]):
        _restart_env(indices[j], draws, cursors, uniforms, template, states, times, seas, low, high, limits, obs,
                     potentials, steps)


def _batch_step(restart, draws, cursors, uniforms, template, states, times, actions, applied, c, mix, mix_inv,
                w_lo, w_hi, seas, substeps, h, mode, gains, low, high, limits, obs, potentials, rewards, contacts,
                limit_codes, steps, max_steps, terminated, truncated, time_penalty, work):
    """One vector step: each env restarts (a next-step autoreset) or is advanced and observed.

    The shaping reward goes into ``rewards``; the end-of-episode terms are the caller's.
    """
    for i in numba.prange(states.shape[0]):
        if restart[i]:
            _restart_env(i, draws, cursors, uniforms, template, states, times, seas, low, high, limits, obs,
                         potentials, steps)
            contact, limit, reward = CONTACT_NONE, LIMIT_NONE, 0.0
        else:
            contact, t = advance(states[i], times[i], actions[i], applied[i], c, mix, mix_inv, w_lo, w_hi, seas[i],
                                 substeps, h, mode, gains, work[i])
            times[i] = t
            limit, potential = observe(states[i], t, seas[i], low, high, limits, obs[i])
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
