"""The world of one episode as one flat float64 array, and every sea and deck formula, written once.

The functions here are plain scalar Python (as :mod:`shiplanding_env.dynamics` is): the
simulator compiles them with numba for its kernels, and the Python objects of
:mod:`shiplanding_env.sea` call them as they are, so the compiled and the Python world can
never disagree.

Layout (``W_*`` offsets): a header, then ``M`` wave components of ``COMPONENT_SIZE`` floats.

========================  =================================================================
``W_SEA_KIND``            0: a sum of deep-water components (the only kind so far)
``W_COMPONENTS``          ``M`` (1 is the paper's monochromatic wave)
``W_DECK_KIND``           0: point float (deck heave = sea elevation at the vessel, no tilt)
``W_VESSEL_X0 .. VY``     vessel position at t = 0 and its constant velocity, eq. (11)
``W_DECK_OFFSET``         deck height above the local surface at the vessel
``W_DECK_RADIUS``         deck radius: landing gear farther out meets the water
``W_PAD_RADIUS``          landing-pad radius
``W_GEAR_HEIGHT``         landing gear below the centroid along body z
``W_CREST``               highest elevation the sea can reach, ``sum_j a_j``
``W_PERIOD``              encounter period of the dominant (largest) component, eq. (13)
``W_HEADING``             vessel heading (rad from +x): the yaw of a deck that rolls and pitches
                          (the six-dof deck yaws about it)
``W_SURFACE_TOP``         bound on the highest point of the water or the deck (contact test)
``W_HS``, ``W_TP``        significant wave height and peak period of a spectral sea (0: none)
``W_EPISODE_CREST``       highest pad-centre height over the episode (``Scenario.crest``)
``W_SENSOR_KEY``          the episode's key of the sensor noise (an integer below 2^52; 0 without sensors)
``W_MASS_DEV .. W_ROTOR_TAU``  the episode's airframe against the nominal one the controller knows:
                          relative deviations of mass, inertia, thrust and yaw-torque coefficients
                          (0: nominal) and the rotors' first-order time constant in s (0: instant)
``W_DECK_DOFS``           the linear-response deck's degrees of freedom: 6 (surge, sway, heave,
                          roll, pitch, yaw); any other value (3, or 0 in a world that never set
                          it) is the three-dof deck (heave, roll, pitch); unread for the point float
``W_WIND .. W_CDA_Z``     the episode's wind (:data:`WIND_SLOTS`, 0: none; written by a wind
                          disturbance at reset): its kind (:data:`WIND_NONE`, ``WIND_MEAN``,
                          ``WIND_GUSTS``), the mean speed in m/s and the cosine and sine of the
                          direction it blows towards, the Dryden intensities (u, v, w) in m/s and
                          scale lengths in m, the frozen-turbulence airspeed in m/s, the gusts' noise
                          key (an integer below 2^52) and the airframe's drag areas (x, y, z) in m^2
component ``j``           ``kx, ky, amplitude, omega, phase, rate`` at
                          ``HEADER_SIZE + COMPONENT_SIZE j`` (``rate = k . v_vessel - omega``),
                          then the deck's complex response per unit amplitude to it: heave
                          (m/m), roll and pitch (rad/m), then surge and sway (m/m) and yaw
                          (rad/m, read only by the six-dof deck), each as (real, imaginary)
========================  =================================================================

Component ``j`` contributes ``a_j cos(k_j . r - omega_j t + phi_j)`` (eq. (6)) with the
deep-water dispersion ``omega_j^2 = g |k_j|`` (eq. (8)).

Deck kinds. ``DECK_POINT_FLOAT`` (the paper's): the pad centre is at the vessel, ``W_DECK_OFFSET``
above the sea there, and never tilts. ``DECK_LINEAR_RESPONSE``: the hull's centre of rotation
(at the vessel, mean height 0) heaves, rolls and pitches as ``Re(G_j a_j e^{i theta_j(t)})`` summed
over the components, ``theta_j`` the component's phase at the vessel (a hull RAO table, or the
wave-slope follower, gives ``G``); the pad centre is ``W_DECK_OFFSET`` from it along the deck
normal (the lever arm), so it moves sideways as the deck tilts, and the deck is the plane through
the pad centre normal to ``R(heading, pitch, roll) e_z`` (Z-Y-X Euler angles).

The six-dof deck (``W_DECK_DOFS`` = 6) also surges, sways and yaws, each ``Re(G_j a_j e^{i theta_j(t)})``
summed in the same loop: the centre of rotation is displaced from the vessel's track by
``R(heading) (surge, sway)`` (surge along the hull's x, sway along its y; linear theory turns them by the
mean heading), and the deck's attitude is ``R(heading + yaw, pitch, roll)``. With three dofs those sums
are skipped (a branch, not added zeros), so the three-dof deck's numbers are those it always had. The
pad's height, and so its vertical speed and acceleration, the crest and the peak search, depend on none
of the three: the normal's z component is ``cos(pitch) cos(roll)`` whatever the yaw.
"""

from __future__ import annotations

import math

import numpy as np

from shiplanding_env.params import GRAVITY

(W_SEA_KIND, W_COMPONENTS, W_DECK_KIND, W_VESSEL_X0, W_VESSEL_Y0, W_VESSEL_VX, W_VESSEL_VY, W_DECK_OFFSET,
 W_DECK_RADIUS, W_PAD_RADIUS, W_GEAR_HEIGHT, W_CREST, W_PERIOD, W_HEADING, W_SURFACE_TOP, W_HS, W_TP,
 W_EPISODE_CREST, W_SENSOR_KEY, W_MASS_DEV, W_INERTIA_DEV, W_THRUST_DEV, W_TORQUE_DEV, W_ROTOR_TAU,
 W_DECK_DOFS, W_WIND, W_WIND_SPEED, W_WIND_COS, W_WIND_SIN, W_GUST_SIGMA_U, W_GUST_SIGMA_V, W_GUST_SIGMA_W,
 W_GUST_SCALE_U, W_GUST_SCALE_V, W_GUST_SCALE_W, W_GUST_AIRSPEED, W_GUST_KEY, W_CDA_X, W_CDA_Y,
 W_CDA_Z) = range(40)
AIRFRAME_SLOTS = slice(W_MASS_DEV, W_ROTOR_TAU + 1)
"""The header entries of the episode's airframe (written by a mismatch disturbance at reset)."""
WIND_SLOTS = slice(W_WIND, W_CDA_Z + 1)
"""The header entries of the episode's wind (written by a wind disturbance at reset, blown by the compiled step)."""
WIND_NONE, WIND_MEAN, WIND_GUSTS = 0, 1, 2
"""``W_WIND``: no wind; a mean wind alone; a mean wind with Dryden gusts."""
HEADER_SIZE = 40
(C_KX, C_KY, C_AMPLITUDE, C_OMEGA, C_PHASE, C_RATE, C_HEAVE_RE, C_HEAVE_IM, C_ROLL_RE, C_ROLL_IM, C_PITCH_RE,
 C_PITCH_IM, C_SURGE_RE, C_SURGE_IM, C_SWAY_RE, C_SWAY_IM, C_YAW_RE, C_YAW_IM) = range(18)
COMPONENT_SIZE = 18
DECK_THREE_DOFS, DECK_SIX_DOFS = 3, 6
"""``W_DECK_DOFS`` of the linear-response deck: heave, roll, pitch; or all six rigid-body dofs."""
RESPONSE_DOFS = ("heave", "roll", "pitch", "surge", "sway", "yaw")
"""The order of a component's complex responses (``C_HEAVE_RE .. C_YAW_IM``); the first three for three dofs."""

SEA_SUM_OF_COMPONENTS = 0
DECK_POINT_FLOAT = 0
DECK_LINEAR_RESPONSE = 1

DECK_MOTION_SIZE = 13
"""Entries :func:`deck_motion` fills: heave, heave rate, heave acceleration, roll, pitch, roll rate, pitch rate,
the pad centre's horizontal position (x, y) and velocity (vx, vy), and the deck's yaw about the heading and its
rate (0 but on the six-dof deck)."""
PEAK_SEARCH_HORIZON = 60.0
"""Longest time ahead (s) :func:`time_to_next_peak` looks for a deck maximum of a multi-component sea."""


def world_size(components: int) -> int:
    """Floats a world with ``components`` wave components needs."""
    return HEADER_SIZE + COMPONENT_SIZE * components


def set_component(world, j, kx, ky, amplitude, phase):
    """Write wave component ``j`` (the vessel velocity must already be in the header)."""
    base = HEADER_SIZE + COMPONENT_SIZE * j
    omega = math.sqrt(GRAVITY * math.hypot(kx, ky))
    world[base + C_KX] = kx
    world[base + C_KY] = ky
    world[base + C_AMPLITUDE] = amplitude
    world[base + C_OMEGA] = omega
    world[base + C_PHASE] = phase
    world[base + C_RATE] = kx * world[W_VESSEL_VX] + ky * world[W_VESSEL_VY] - omega


def set_response(world, j, heave_re, heave_im, roll_re, roll_im, pitch_re, pitch_im):
    """Write the deck's complex response to component ``j`` (per unit amplitude; linear-response deck)."""
    base = HEADER_SIZE + COMPONENT_SIZE * j
    world[base + C_HEAVE_RE], world[base + C_HEAVE_IM] = heave_re, heave_im
    world[base + C_ROLL_RE], world[base + C_ROLL_IM] = roll_re, roll_im
    world[base + C_PITCH_RE], world[base + C_PITCH_IM] = pitch_re, pitch_im


def set_horizontal_response(world, j, surge_re, surge_im, sway_re, sway_im, yaw_re, yaw_im):
    """Write the six-dof deck's surge and sway (m/m) and yaw (rad/m) response to component ``j``."""
    base = HEADER_SIZE + COMPONENT_SIZE * j
    world[base + C_SURGE_RE], world[base + C_SURGE_IM] = surge_re, surge_im
    world[base + C_SWAY_RE], world[base + C_SWAY_IM] = sway_re, sway_im
    world[base + C_YAW_RE], world[base + C_YAW_IM] = yaw_re, yaw_im


def _response_bounds(world):
    """``sum_j a_j |G_j|`` of heave, of roll + pitch, and of their rates (bounds on the linear-response deck)."""
    heave = tilt = heave_rate = tilt_rate = 0.0
    for j in range(int(world[W_COMPONENTS])):
        base = HEADER_SIZE + COMPONENT_SIZE * j
        a, rate = world[base + C_AMPLITUDE], abs(world[base + C_RATE])
        h = a * math.hypot(world[base + C_HEAVE_RE], world[base + C_HEAVE_IM])
        r = a * (math.hypot(world[base + C_ROLL_RE], world[base + C_ROLL_IM])
                 + math.hypot(world[base + C_PITCH_RE], world[base + C_PITCH_IM]))
        heave, tilt, heave_rate, tilt_rate = heave + h, tilt + r, heave_rate + h * rate, tilt_rate + r * rate
    return heave, tilt, heave_rate, tilt_rate


def finish_header(world):
    """Fill ``W_CREST``, ``W_PERIOD`` and ``W_SURFACE_TOP`` from the components (and the deck's response)."""
    crest, largest, period = 0.0, -1.0, math.inf
    for j in range(int(world[W_COMPONENTS])):
        base = HEADER_SIZE + COMPONENT_SIZE * j
        amplitude = world[base + C_AMPLITUDE]
        crest += amplitude
        if amplitude > largest:
            largest = amplitude
            rate = abs(world[base + C_RATE])
            period = math.inf if rate == 0.0 else 2.0 * math.pi / rate
    world[W_CREST] = crest
    world[W_PERIOD] = period
    top = max(world[W_DECK_OFFSET], 0.0) + crest
    if int(world[W_DECK_KIND]) == DECK_LINEAR_RESPONSE:
        heave, tilt, _, _ = _response_bounds(world)
        lever = abs(world[W_DECK_OFFSET])
        deck_top = heave + lever + world[W_DECK_RADIUS] * math.tan(min(tilt, 1.4))
        top = max(crest, deck_top)
    world[W_SURFACE_TOP] = top


def peak_heave_rate(world):
    """Bound on the deck's heave rate: ``sum_j a_j |rate_j|`` for the point float (exact for one component);
    with the heave and tilt responses and the lever arm for the linear-response deck."""
    if int(world[W_DECK_KIND]) == DECK_LINEAR_RESPONSE:
        _, _, heave_rate, tilt_rate = _response_bounds(world)
        return heave_rate + abs(world[W_DECK_OFFSET]) * tilt_rate
    bound = 0.0
    for j in range(int(world[W_COMPONENTS])):
        base = HEADER_SIZE + COMPONENT_SIZE * j
        bound += world[base + C_AMPLITUDE] * abs(world[base + C_RATE])
    return bound


def vessel_position(world, t):
    """Vessel (x, y) at time t, eq. (11)."""
    return world[W_VESSEL_X0] + world[W_VESSEL_VX] * t, world[W_VESSEL_Y0] + world[W_VESSEL_VY] * t


def component_phase(world, j, x, y, t):
    """Phase ``k_j . r - omega_j t + phi_j`` of component ``j`` at (x, y) and time t, eq. (6)."""
    base = HEADER_SIZE + COMPONENT_SIZE * j
    return world[base + C_KX] * x + world[base + C_KY] * y - world[base + C_OMEGA] * t + world[base + C_PHASE]


def sea_elevation(world, x, y, t):
    """Sea surface height at (x, y) and time t: the sum of the components, eq. (6)."""
    height = 0.0
    for j in range(int(world[W_COMPONENTS])):
        height += world[HEADER_SIZE + COMPONENT_SIZE * j + C_AMPLITUDE] * math.cos(component_phase(world, j, x, y, t))
    return height


def _linear_response(world, t):
    """Heave, roll, pitch of the centre of rotation and their first two time derivatives at t; then surge, sway
    and yaw and their rates (0 on the three-dof deck, whose loop skips them).

    Each is ``sum_j Re(G_j a_j e^{i theta_j})`` with ``d theta_j / dt = rate_j``, so
    ``a (G_re cos - G_im sin)``, its rate ``a rate (-G_re sin - G_im cos)`` and acceleration
    ``-rate^2`` times the value.
    """
    vx, vy = vessel_position(world, t)
    six = world[W_DECK_DOFS] == DECK_SIX_DOFS
    h = hr = ha = r = rr = ra = p = pr = pa = 0.0
    su = sur = sw = swr = y = yr = 0.0
    for j in range(int(world[W_COMPONENTS])):
        base = HEADER_SIZE + COMPONENT_SIZE * j
        a, rate = world[base + C_AMPLITUDE], world[base + C_RATE]
        theta = component_phase(world, j, vx, vy, t)
        ac, as_ = a * math.cos(theta), a * math.sin(theta)
        rate2 = rate * rate
        g_re, g_im = world[base + C_HEAVE_RE], world[base + C_HEAVE_IM]
        value = g_re * ac - g_im * as_
        h, hr, ha = h + value, hr - rate * (g_re * as_ + g_im * ac), ha - rate2 * value
        g_re, g_im = world[base + C_ROLL_RE], world[base + C_ROLL_IM]
        value = g_re * ac - g_im * as_
        r, rr, ra = r + value, rr - rate * (g_re * as_ + g_im * ac), ra - rate2 * value
        g_re, g_im = world[base + C_PITCH_RE], world[base + C_PITCH_IM]
        value = g_re * ac - g_im * as_
        p, pr, pa = p + value, pr - rate * (g_re * as_ + g_im * ac), pa - rate2 * value
        if six:
            g_re, g_im = world[base + C_SURGE_RE], world[base + C_SURGE_IM]
            su, sur = su + (g_re * ac - g_im * as_), sur - rate * (g_re * as_ + g_im * ac)
            g_re, g_im = world[base + C_SWAY_RE], world[base + C_SWAY_IM]
            sw, swr = sw + (g_re * ac - g_im * as_), swr - rate * (g_re * as_ + g_im * ac)
            g_re, g_im = world[base + C_YAW_RE], world[base + C_YAW_IM]
            y, yr = y + (g_re * ac - g_im * as_), yr - rate * (g_re * as_ + g_im * ac)
    return h, hr, ha, r, rr, ra, p, pr, pa, su, sur, sw, swr, y, yr


def _pad(world, t):
    """Pad centre of the linear-response deck: position, velocity, vertical acceleration, the deck normal,
    roll, pitch and their rates, yaw and its rate (0 on the three-dof deck).

    The pad is ``L = W_DECK_OFFSET`` along the normal ``n = R(psi, pitch, roll) e_z`` from the centre of
    rotation; ``n`` and its derivatives follow from the Euler angles and their rates by the chain rule.
    ``psi`` is the heading; on the six-dof deck the heading plus the yaw, and the centre of rotation is
    ``R(heading) (surge, sway)`` off the vessel's track, so the pad's velocity adds ``R(heading)`` (surge
    rate, sway rate) and the lever arm's yaw term ``L yaw_rate dn / dpsi = L yaw_rate (-ny, nx, 0)``.
    """
    h, hr, ha, r, rr, ra, p, pr, pa, surge, surge_rate, sway, sway_rate, yaw, yaw_rate = _linear_response(world, t)
    six = world[W_DECK_DOFS] == DECK_SIX_DOFS
    lever, psi = world[W_DECK_OFFSET], world[W_HEADING]
    if six:
        psi = psi + yaw
    c_psi, s_psi = math.cos(psi), math.sin(psi)
    c_r, s_r, c_p, s_p = math.cos(r), math.sin(r), math.cos(p), math.sin(p)
    nx = c_psi * s_p * c_r + s_psi * s_r
    ny = s_psi * s_p * c_r - c_psi * s_r
    nz = c_p * c_r
    # d/dt of s_p c_r and of s_r; then of c_p c_r (once and twice).
    d_spcr = c_p * c_r * pr - s_p * s_r * rr
    d_sr = c_r * rr
    dnz = -s_p * c_r * pr - c_p * s_r * rr
    ddnz = (-c_p * c_r * (pr * pr + rr * rr) + 2.0 * s_p * s_r * pr * rr - s_p * c_r * pa - c_p * s_r * ra)
    vessel_x, vessel_y = vessel_position(world, t)
    if six:
        heading = world[W_HEADING]
        c_h, s_h = math.cos(heading), math.sin(heading)
        centre_x, centre_y = vessel_x + (c_h * surge - s_h * sway), vessel_y + (s_h * surge + c_h * sway)
        x, y, z = centre_x + lever * nx, centre_y + lever * ny, h + lever * nz
        vx = (world[W_VESSEL_VX] + (c_h * surge_rate - s_h * sway_rate)
              + lever * (c_psi * d_spcr + s_psi * d_sr - yaw_rate * ny))
        vy = (world[W_VESSEL_VY] + (s_h * surge_rate + c_h * sway_rate)
              + lever * (s_psi * d_spcr - c_psi * d_sr + yaw_rate * nx))
        return x, y, z, vx, vy, hr + lever * dnz, ha + lever * ddnz, nx, ny, nz, r, p, rr, pr, yaw, yaw_rate
    x, y, z = vessel_x + lever * nx, vessel_y + lever * ny, h + lever * nz
    vx = world[W_VESSEL_VX] + lever * (c_psi * d_spcr + s_psi * d_sr)
    vy = world[W_VESSEL_VY] + lever * (s_psi * d_spcr - c_psi * d_sr)
    return x, y, z, vx, vy, hr + lever * dnz, ha + lever * ddnz, nx, ny, nz, r, p, rr, pr, 0.0, 0.0


def deck_height(world, t):
    """Height of the pad centre at time t (point float: deck offset plus the sea at the vessel)."""
    if int(world[W_DECK_KIND]) == DECK_LINEAR_RESPONSE:
        return _pad(world, t)[2]
    vx, vy = vessel_position(world, t)
    return world[W_DECK_OFFSET] + sea_elevation(world, vx, vy, t)


def deck_attitude(world, t):
    """Deck (roll, pitch) at time t, rad, about the vessel's own axes; zero for the point float."""
    if int(world[W_DECK_KIND]) == DECK_LINEAR_RESPONSE:
        _, _, _, r, _, _, p, _, _, _, _, _, _, _, _ = _linear_response(world, t)
        return r, p
    return 0.0, 0.0


def deck_plane(world, t):
    """The pad centre (x, y, z) and the deck's unit normal (nx, ny, nz) at time t."""
    if int(world[W_DECK_KIND]) == DECK_LINEAR_RESPONSE:
        x, y, z, _, _, _, _, nx, ny, nz, _, _, _, _, _, _ = _pad(world, t)
        return x, y, z, nx, ny, nz
    vx, vy = vessel_position(world, t)
    return vx, vy, deck_height(world, t), 0.0, 0.0, 1.0


def deck_surface(world, t, dx, dy):
    """Height of the deck surface at horizontal offset (dx, dy) from the pad centre at time t.

    The plane through the pad centre normal to the deck normal: ``z_pad - (nx dx + ny dy) / nz``. The
    point float is flat: the pad-centre height everywhere.
    """
    if int(world[W_DECK_KIND]) == DECK_LINEAR_RESPONSE:
        _, _, z, nx, ny, nz = deck_plane(world, t)
        return z - (nx * dx + ny * dy) / nz
    return deck_height(world, t)


def deck_motion(world, t, out):
    """Fill ``out`` (DECK_MOTION_SIZE) with the deck's heave about its mean, heave rate and acceleration,
    roll, pitch and their rates, the pad centre's horizontal position and velocity, and the deck's yaw about the
    heading and its rate (0 but on the six-dof deck) at time t.

    "Heave" is the pad centre's height minus ``W_DECK_OFFSET``, so the pad is at height
    ``W_DECK_OFFSET + out[0]`` for either deck kind. For the point float the encounter phase of
    component j is ``theta_j(t) = k_j . p_vessel(t) - omega_j t + phi_j``, so
    ``d theta_j / dt = rate_j`` and the heave ``sum a_j cos(theta_j)`` has the exact derivatives used here.
    """
    if int(world[W_DECK_KIND]) == DECK_LINEAR_RESPONSE:
        x, y, z, vx, vy, vz, az, _, _, _, r, p, rr, pr, yaw, yaw_rate = _pad(world, t)
        out[0], out[1], out[2] = z - world[W_DECK_OFFSET], vz, az
        out[3], out[4], out[5], out[6] = r, p, rr, pr
        out[7], out[8], out[9], out[10] = x, y, vx, vy
        out[11], out[12] = yaw, yaw_rate
        return
    vx, vy = vessel_position(world, t)
    heave = rate_sum = acc_sum = 0.0
    for j in range(int(world[W_COMPONENTS])):
        base = HEADER_SIZE + COMPONENT_SIZE * j
        a, rate = world[base + C_AMPLITUDE], world[base + C_RATE]
        theta = component_phase(world, j, vx, vy, t)
        c = math.cos(theta)
        heave += a * c
        rate_sum += -a * rate * math.sin(theta)
        acc_sum += -a * rate * rate * c
    out[0], out[1], out[2] = heave, rate_sum, acc_sum
    out[3], out[4], out[5], out[6] = 0.0, 0.0, 0.0, 0.0
    out[7], out[8], out[9], out[10] = vx, vy, world[W_VESSEL_VX], world[W_VESSEL_VY]
    out[11], out[12] = 0.0, 0.0


def _pad_heave_rate(world, t):
    """The pad centre's vertical speed on the linear-response deck: ``_pad(world, t)[5]``, from only the sums it
    needs (the same operations in the same order, so the same number)."""
    vx, vy = vessel_position(world, t)
    hr = r = rr = p = pr = 0.0
    for j in range(int(world[W_COMPONENTS])):
        a = world[HEADER_SIZE + COMPONENT_SIZE * j + C_AMPLITUDE]
        theta = component_phase(world, j, vx, vy, t)
        hr, r, rr, p, pr = _add_rate_terms(world, j, a * math.cos(theta), a * math.sin(theta), hr, r, rr, p, pr)
    return _pad_vertical_speed(world, hr, r, rr, p, pr)


def _add_rate_terms(world, j, ac, as_, hr, r, rr, p, pr):
    """Component j's terms (``ac, as_ = a_j cos theta_j, a_j sin theta_j``) added to the sums of the heave rate,
    roll and its rate, pitch and its rate, as :func:`_linear_response` adds them."""
    base = HEADER_SIZE + COMPONENT_SIZE * j
    rate = world[base + C_RATE]
    g_re, g_im = world[base + C_HEAVE_RE], world[base + C_HEAVE_IM]
    hr = hr - rate * (g_re * as_ + g_im * ac)
    g_re, g_im = world[base + C_ROLL_RE], world[base + C_ROLL_IM]
    r, rr = r + (g_re * ac - g_im * as_), rr - rate * (g_re * as_ + g_im * ac)
    g_re, g_im = world[base + C_PITCH_RE], world[base + C_PITCH_IM]
    p, pr = p + (g_re * ac - g_im * as_), pr - rate * (g_re * as_ + g_im * ac)
    return hr, r, rr, p, pr


def _pad_vertical_speed(world, hr, r, rr, p, pr):
    """The pad's vertical speed from the sums: the heave rate plus the lever arm's, as :func:`_pad` has it."""
    c_r, s_r, c_p, s_p = math.cos(r), math.sin(r), math.cos(p), math.sin(p)
    return hr + world[W_DECK_OFFSET] * (-s_p * c_r * pr - c_p * s_r * rr)


def _heave_rate(world, t):
    if int(world[W_DECK_KIND]) == DECK_LINEAR_RESPONSE:
        return _pad_heave_rate(world, t)
    vx, vy = vessel_position(world, t)
    rate_sum = 0.0
    for j in range(int(world[W_COMPONENTS])):
        base = HEADER_SIZE + COMPONENT_SIZE * j
        rate_sum += -world[base + C_AMPLITUDE] * world[base + C_RATE] * math.sin(component_phase(world, j, vx, vy, t))
    return rate_sum


def _rotated_heave_rate(world, phasors):
    """The heave rate from each component's unit phasor ``(cos theta_j, sin theta_j)`` (``phasors[2j:2j+2]``):
    the same sums as :func:`_heave_rate`, without trigonometry per component."""
    linear = int(world[W_DECK_KIND]) == DECK_LINEAR_RESPONSE
    hr = r = rr = p = pr = 0.0
    for j in range(int(world[W_COMPONENTS])):
        base = HEADER_SIZE + COMPONENT_SIZE * j
        a = world[base + C_AMPLITUDE]
        ac, as_ = a * phasors[2 * j], a * phasors[2 * j + 1]
        if linear:
            hr, r, rr, p, pr = _add_rate_terms(world, j, ac, as_, hr, r, rr, p, pr)
        else:
            hr -= world[base + C_RATE] * as_
    return _pad_vertical_speed(world, hr, r, rr, p, pr) if linear else hr


def _start_phasors(world, t, step, phasors, turns):
    """``phasors[2j:2j+2]``: (cos, sin) of component j's phase at the vessel at time t; ``turns[2j:2j+2]``: of the
    angle it turns through in ``step`` s (``rate_j step``)."""
    vx, vy = vessel_position(world, t)
    for j in range(int(world[W_COMPONENTS])):
        theta = component_phase(world, j, vx, vy, t)
        turn = world[HEADER_SIZE + COMPONENT_SIZE * j + C_RATE] * step
        phasors[2 * j], phasors[2 * j + 1] = math.cos(theta), math.sin(theta)
        turns[2 * j], turns[2 * j + 1] = math.cos(turn), math.sin(turn)


def _turn_phasors(phasors, turns):
    """Turn every phasor by its turn (one step later): a complex product, no trigonometry."""
    for j in range(phasors.shape[0] // 2):
        c, s = phasors[2 * j], phasors[2 * j + 1]
        phasors[2 * j] = c * turns[2 * j] - s * turns[2 * j + 1]
        phasors[2 * j + 1] = s * turns[2 * j] + c * turns[2 * j + 1]


def time_to_next_peak(world, t):
    """Time from t to the next deck maximum, >= 0 (inf when none comes within PEAK_SEARCH_HORIZON).

    One component on the point float: exact, ``((-sgn(rate) theta) mod 2 pi) / |rate|``, in
    [0, T_max). Otherwise: the first down-crossing of the heave rate, bracketed on a grid of 1/16
    of the shortest encounter period and refined to 1e-9 s (:func:`_refine_peak`). On the grid each
    component's phasor is turned by its step (``theta_j`` grows by ``rate_j`` per second), which
    costs no trigonometry; the bisection evaluates the heave rate directly.
    """
    m = int(world[W_COMPONENTS])
    two_pi = 2.0 * math.pi
    if m == 1 and int(world[W_DECK_KIND]) == DECK_POINT_FLOAT:
        rate = world[HEADER_SIZE + C_RATE]
        vx, vy = vessel_position(world, t)
        theta = component_phase(world, 0, vx, vy, t)
        sign = 1.0 if rate > 0.0 else -1.0
        return (((-sign * theta) % two_pi) + two_pi) % two_pi / abs(rate)
    fastest = 0.0
    for j in range(m):
        fastest = max(fastest, abs(world[HEADER_SIZE + COMPONENT_SIZE * j + C_RATE]))
    if fastest == 0.0:
        return math.inf
    step = two_pi / fastest / 16.0
    phasors, turns = np.empty(2 * m), np.empty(2 * m)
    _start_phasors(world, t, step, phasors, turns)
    a, ra = 0.0, _heave_rate(world, t)
    while a < PEAK_SEARCH_HORIZON:
        b = a + step
        _turn_phasors(phasors, turns)
        rb = _rotated_heave_rate(world, phasors)
        if ra > 0.0 >= rb:
            rb = _heave_rate(world, t + b)  # the bracket from the direct evaluation, as the bisection's
            if not ra > 0.0 >= rb:  # round-off moved the crossing past b: go on from the direct value
                a, ra = b, rb
                continue
            return _refine_peak(world, t, a, b, ra, rb)
        a, ra = b, rb
    return math.inf


def pad_heights_on_grid(world, start, step, count, out):
    """Pad-centre heights at the times ``start + k step``, ``k < count``, into ``out``: as :func:`deck_height`,
    each component's phasor at the vessel turned by its step from one time to the next (no trigonometry per
    component and time).

    Component by component, each adding its terms at every time (so a time's sums still run over the
    components in order, the numbers of a loop over times outside): the loop over times then has no chain
    through its sums, only the phasor's turn.
    """
    m = int(world[W_COMPONENTS])
    linear = int(world[W_DECK_KIND]) == DECK_LINEAR_RESPONSE
    offset = world[W_DECK_OFFSET]
    h, r, p = np.zeros(count), np.zeros(count), np.zeros(count)
    vx, vy = vessel_position(world, start)
    for j in range(m):
        base = HEADER_SIZE + COMPONENT_SIZE * j
        theta = component_phase(world, j, vx, vy, start)
        turn = world[base + C_RATE] * step
        c, s, turn_c, turn_s = math.cos(theta), math.sin(theta), math.cos(turn), math.sin(turn)
        a = world[base + C_AMPLITUDE]
        heave_re, heave_im = world[base + C_HEAVE_RE], world[base + C_HEAVE_IM]
        roll_re, roll_im = world[base + C_ROLL_RE], world[base + C_ROLL_IM]
        pitch_re, pitch_im = world[base + C_PITCH_RE], world[base + C_PITCH_IM]
        for k in range(count):
            ac, as_ = a * c, a * s
            if linear:
                h[k] += heave_re * ac - heave_im * as_
                r[k] += roll_re * ac - roll_im * as_
                p[k] += pitch_re * ac - pitch_im * as_
            else:
                h[k] += ac
            c, s = c * turn_c - s * turn_s, s * turn_c + c * turn_s
    for k in range(count):
        out[k] = h[k] + offset * math.cos(r[k]) * math.cos(p[k]) if linear else offset + h[k]


def highest_pad(world, duration, step):
    """Highest pad-centre height over [0, duration]: the largest of the heights every ``step`` s, refined on a
    50 times finer grid around it (:func:`pad_heights_on_grid`)."""
    count = int(math.ceil((duration + step) / step))
    heights = np.empty(count)
    pad_heights_on_grid(world, 0.0, step, count, heights)
    best = int(np.argmax(heights))
    low, high = step * max(best - 1, 0), step * min(best + 1, count - 1)
    fine = np.empty(101)
    pad_heights_on_grid(world, low, (high - low) / 100.0, 101, fine)
    return max(heights[best], fine.max())


def _refine_peak(world, t, a, b, ra, rb):
    """The down-crossing of the heave rate in (a, b] after t (``ra > 0 >= rb``) to 1e-9 s: Illinois regula falsi
    (a few evaluations where bisection takes 25), ending on the side where the rate is <= 0."""
    side = 0
    for _ in range(100):
        if b - a < 1e-9:
            break
        tau = b - rb * (b - a) / (rb - ra)
        if not a < tau < b:
            tau = 0.5 * (a + b)
        rate = _heave_rate(world, t + tau)
        if rate > 0.0:
            a, ra = tau, rate
            if side == -1:
                rb *= 0.5
            side = -1
        else:
            b, rb = tau, rate
            if side == 1:
                ra *= 0.5
            side = 1
            if rate == 0.0:
                break
    return b


def surface_rate_bounds(world):
    """Bounds on how fast the surfaces can move: ``(Lx, Lt, Lz, Ltilt)``.

    The water: ``|eta(p, t) - eta(p', t')| <= Lx |p - p'| + Lt |t - t'|`` with ``Lx = sum_j a_j |k_j|`` and
    ``Lt = sum_j a_j omega_j``. The deck: the pad centre's height moves at most ``Lz`` m/s
    (:func:`peak_heave_rate`) and its tilt angle at most ``Ltilt`` rad/s (the tilt, ``acos(cos(roll)
    cos(pitch))``, changes at most at the roll rate plus the pitch rate, whatever the six-dof deck's yaw; 0 for
    the point float). The six-dof deck's surge and sway move the pad horizontally, which none of these bounds
    needs: the deck's highest point is bounded over its whole disc, wherever the disc is. The simulator's
    contact test grows the surfaces it last evaluated at these rates to skip the exact gap far from contact.
    """
    lx = lt = 0.0
    for j in range(int(world[W_COMPONENTS])):
        base = HEADER_SIZE + COMPONENT_SIZE * j
        a = world[base + C_AMPLITUDE]
        lx += a * math.hypot(world[base + C_KX], world[base + C_KY])
        lt += a * world[base + C_OMEGA]
    tilt_rate = 0.0
    if int(world[W_DECK_KIND]) == DECK_LINEAR_RESPONSE:
        _, _, _, tilt_rate = _response_bounds(world)
    return lx, lt, peak_heave_rate(world), tilt_rate
