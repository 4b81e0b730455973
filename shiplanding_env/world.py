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
component ``j``           ``kx, ky, amplitude, omega, phase, rate`` at
                          ``HEADER_SIZE + COMPONENT_SIZE j`` (``rate = k . v_vessel - omega``)
========================  =================================================================

Component ``j`` contributes ``a_j cos(k_j . r - omega_j t + phi_j)`` (eq. (6)) with the
deep-water dispersion ``omega_j^2 = g |k_j|`` (eq. (8)).
"""

from __future__ import annotations

import math

from shiplanding_env.params import GRAVITY

(W_SEA_KIND, W_COMPONENTS, W_DECK_KIND, W_VESSEL_X0, W_VESSEL_Y0, W_VESSEL_VX, W_VESSEL_VY, W_DECK_OFFSET,
 W_DECK_RADIUS, W_PAD_RADIUS, W_GEAR_HEIGHT, W_CREST, W_PERIOD) = range(13)
HEADER_SIZE = 16
C_KX, C_KY, C_AMPLITUDE, C_OMEGA, C_PHASE, C_RATE = range(6)
COMPONENT_SIZE = 6

SEA_SUM_OF_COMPONENTS = 0
DECK_POINT_FLOAT = 0

DECK_MOTION_SIZE = 7
"""Entries :func:`deck_motion` fills: heave, heave rate, heave acceleration, roll, pitch, roll rate, pitch rate."""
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


def finish_header(world):
    """Fill ``W_CREST`` and ``W_PERIOD`` from the components."""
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


def peak_heave_rate(world):
    """Bound on the point-float deck's heave rate, ``sum_j a_j |rate_j|`` (exact for one component)."""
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


def deck_height(world, t):
    """Height of the pad centre at time t (point float: deck offset plus the sea at the vessel)."""
    vx, vy = vessel_position(world, t)
    return world[W_DECK_OFFSET] + sea_elevation(world, vx, vy, t)


def deck_attitude(world, t):
    """Deck (roll, pitch) at time t, rad; zero for the point float."""
    return 0.0, 0.0


def deck_surface(world, t, dx, dy):
    """Height of the deck surface at horizontal offset (dx, dy) from the pad centre at time t.

    The contact test uses this; a deck that tilts makes it the plane through the pad centre at
    its roll and pitch. The point float is flat: the pad-centre height everywhere.
    """
    return deck_height(world, t)


def deck_motion(world, t, out):
    """Fill ``out`` (DECK_MOTION_SIZE) with the deck's heave about its mean, heave rate and acceleration,
    roll, pitch and their rates at time t.

    For the point float the encounter phase of component j is
    ``theta_j(t) = k_j . p_vessel(t) - omega_j t + phi_j``, so ``d theta_j / dt = rate_j`` and the
    heave ``sum a_j cos(theta_j)`` has the exact derivatives used here.
    """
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


def _heave_rate(world, t):
    vx, vy = vessel_position(world, t)
    rate_sum = 0.0
    for j in range(int(world[W_COMPONENTS])):
        base = HEADER_SIZE + COMPONENT_SIZE * j
        rate_sum += -world[base + C_AMPLITUDE] * world[base + C_RATE] * math.sin(component_phase(world, j, vx, vy, t))
    return rate_sum


def time_to_next_peak(world, t):
    """Time from t to the next deck maximum, >= 0 (inf when none comes within PEAK_SEARCH_HORIZON).

    One component: exact, ``((-sgn(rate) theta) mod 2 pi) / |rate|``, in [0, T_max). More
    components: the first down-crossing of the heave rate, bracketed on a grid of 1/16 of the
    shortest encounter period and refined by bisection to 1e-9 s.
    """
    m = int(world[W_COMPONENTS])
    two_pi = 2.0 * math.pi
    if m == 1:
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
    a, ra = 0.0, _heave_rate(world, t)
    while a < PEAK_SEARCH_HORIZON:
        b = a + step
        rb = _heave_rate(world, t + b)
        if ra > 0.0 >= rb:
            for _ in range(200):
                mid = 0.5 * (a + b)
                if _heave_rate(world, t + mid) > 0.0:
                    a = mid
                else:
                    b = mid
                if b - a < 1e-9:
                    break
            return b
        a, ra = b, rb
    return math.inf
