"""The deck seam tested the way the field tests a deck: limits, exact derivatives, geometry and contact.

A hull in a wave much longer than itself rides the surface and its slope; in a wave much
shorter it does not move. The paper's point float must stay exactly what eq. (11) says. The
deck motion is differentiated in closed form, so its rates must match finite differences of
its own positions. The tilted deck is a plane through the pad centre, which sits the deck
offset along the normal from the centre of rotation; the compiled contact test must find the
landing gear on that plane and the water beyond the deck radius. The landing figures on a
tilted deck must follow from the deck's normal and the velocity of the deck point under the
gear, and a scenario must come back from its dict with the very same world array.

Expected values are computed independently of :mod:`shiplanding_env.world` wherever possible
(from the RAO table, the sea's components and :func:`shiplanding_env.dynamics.rotation_matrix`),
so a slip in the world formulas shows up as a difference and not as a tautology.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from shiplanding_env import Scenario, StartState, landing_report, simulator
from shiplanding_env import world as W
from shiplanding_env.dynamics import STATE_SIZE, rotation_matrix
from shiplanding_env.landing import ROLLING_DECK_THRESHOLDS, SuccessThresholds, tilt_angle
from shiplanding_env.params import GRAVITY, QuadrotorParams
from shiplanding_env.rao import RaoTable, encounter, relative_direction
from shiplanding_env.sea import (
    DeckMotion,
    PointFloatDeck,
    RaoDeck,
    Vessel,
    WaveComponents,
    WaveSlopeDeck,
    deck_model_from_dict,
    pack_world,
)
from shiplanding_env.spectra import SpectralSea, sea_state

GEAR = QuadrotorParams().gear_height
HEADING = 0.7
"""Course of the moving vessel (rad from +x): neither along an axis nor a table direction."""
MOVING = Vessel(position=(1.0, -2.0), velocity=(0.5 * math.cos(HEADING), 0.5 * math.sin(HEADING)), deck_offset=0.4)
"""The vessel of the issue: 0.5 m/s, the shipped hull's 0.4 m deck height above its centre of rotation."""
LINEAR_DECKS = [pytest.param(WaveSlopeDeck(), id="wave_slope"), pytest.param(RaoDeck(), id="rao")]


@pytest.fixture(scope="module")
def table() -> RaoTable:
    return RaoTable.load()


@pytest.fixture(scope="module")
def code3_sea() -> SpectralSea:
    """One realisation of WMO sea state 3 (64 components; Hs 0.98 m, Tp 7.6 s for this seed)."""
    rng = np.random.default_rng(0)
    return SpectralSea.draw(sea_state(3).sample_spectrum(rng), 64, rng)


def motion(world: np.ndarray, t: float) -> np.ndarray:
    out = np.zeros(W.DECK_MOTION_SIZE)
    W.deck_motion(world, t, out)
    return out


def phases(sea, vessel: Vessel, t: float) -> np.ndarray:
    """Phase of every component at the vessel, ``k . p(t) - omega t + phi`` (eq. (6)), from the components."""
    x, y = vessel.horizontal_position(t)
    return np.array([w.wave_vector[0] * x + w.wave_vector[1] * y - w.angular_frequency * t + w.phase
                     for w in sea.components()])


def centre_of_rotation_motion(sea, vessel: Vessel, deck, t: float) -> tuple[float, float, float]:
    """Heave, roll, pitch of the hull's centre of rotation: ``sum_j Re(G_j a_j e^{i theta_j})`` with the
    deck's own per-component response ``G`` (independent of the world array's sums)."""
    gains = deck.response(sea.components(), vessel)
    amplitude = np.array([w.amplitude for w in sea.components()])
    wave = amplitude * np.exp(1j * phases(sea, vessel, t))
    heave, roll, pitch = (wave @ gains).real
    return float(heave), float(roll), float(pitch)


def quad_state(gear_point, attitude, velocity=(0.0, 0.0, 0.0)) -> np.ndarray:
    """A quadrotor state whose landing gear (``GEAR`` below the centroid along body z) is at ``gear_point``."""
    state = np.zeros(STATE_SIZE)
    body_z = rotation_matrix(*attitude)[:, 2]
    state[0:3] = np.asarray(gear_point) + GEAR * body_z
    state[3:6] = velocity
    state[6:9] = attitude
    return state


def attitude_with_body_z(body_z, yaw: float) -> tuple[float, float, float]:
    """(roll, pitch, yaw) whose ``R = Rz(yaw) Ry(pitch) Rx(roll)`` has third column ``body_z``.

    ``Rz(-yaw) b = Ry Rx e_z = (sin(pitch) cos(roll), -sin(roll), cos(pitch) cos(roll))``.
    """
    c, s = math.cos(yaw), math.sin(yaw)
    bx, by, bz = c * body_z[0] + s * body_z[1], -s * body_z[0] + c * body_z[1], body_z[2]
    return -math.asin(by), math.atan2(bx, bz), yaw


# ---------------------------------------------------------------------------------------------------------
# Limits: a long wave lifts a small hull with it; a short one does not move it.
# ---------------------------------------------------------------------------------------------------------


def long_wave_tolerance(table: RaoTable, wavenumber: float, omega_e: float, beta: float) -> tuple[float, float]:
    """Per metre of wave amplitude: how far the RAO deck may be from the surface follower in heave (m/m) and
    in roll and pitch (rad/m), derived from the table's long-wave end.

    Below the table's first frequency ``omega_0`` the loader blends ``L + (H(omega_0) - L) (omega /
    omega_0)^2`` (``L`` = 1 for heave, 0 for roll and pitch). The slope ``k_e = omega_e^2 / g`` scales with
    ``omega^2`` too, so there the departure of roll and pitch from ``i k_e sin(beta)``, ``-i k_e cos(beta)``
    is exactly ``|H(omega_0) - i k_0 sin(beta)|`` (resp. pitch) times ``(omega_e / omega_0)^2``, and that of
    heave from 1 is ``|H(omega_0) - 1| (omega_e / omega_0)^2``.

    Inside the first cells the table is linear in omega between two nodes (``beta`` is on a table
    direction here, so there is no interpolation across directions): the departure is at most the larger
    of the two nodes' own departures, plus, for roll and pitch, the chord error of the linear interpolation
    of the slope ``omega^2 / g``, ``(omega - omega_i)(omega_{i+1} - omega) / g``.

    On top comes the encounter-frequency approximation: the table's slope is ``k_e`` where the surface
    follower's is the wave's own ``|k|``: ``|k_e - |k||`` rad/m (up to 4.5 % of the slope at 0.5 m/s in
    head or following seas of |k| = 0.02 rad/m).
    """
    w = table.omega
    j = int(np.argmin(np.abs(table.direction - beta % (2.0 * math.pi))))
    assert math.isclose(table.direction[j], beta % (2.0 * math.pi), abs_tol=1e-9), "beta must be a table direction"
    slope = (1j * np.sin(beta), -1j * np.cos(beta))  # roll, pitch per unit slope

    def departures(i: int) -> tuple[float, float]:
        k_i = w[i] ** 2 / GRAVITY
        heave = abs(table.heave[i, j] - 1.0)
        tilt = max(abs(table.roll[i, j] - slope[0] * k_i), abs(table.pitch[i, j] - slope[1] * k_i))
        return heave, tilt

    if omega_e < w[0]:
        heave, tilt = departures(0)
        scale = (omega_e / w[0]) ** 2
        heave, tilt = heave * scale, tilt * scale
    else:
        i = int(np.searchsorted(w, omega_e, side="right")) - 1
        (h0, t0), (h1, t1) = departures(i), departures(i + 1)
        heave = max(h0, h1)
        tilt = max(t0, t1) + (omega_e - w[i]) * (w[i + 1] - omega_e) / GRAVITY
    return heave, tilt + abs(omega_e**2 / GRAVITY - wavenumber)


@pytest.mark.parametrize("wavenumber", [0.02, 0.003])  # wavelengths 314 m (inside the table), 2.1 km (the blend)
@pytest.mark.parametrize("speed, heading_deg, wave_deg", [
    (0.0, 0.0, 0.0), (0.0, 0.0, 45.0), (0.0, 0.0, 90.0), (0.0, 0.0, 135.0), (0.0, 0.0, 180.0), (0.0, 0.0, 300.0),
    (0.5, 30.0, 30.0), (0.5, 30.0, 120.0), (0.5, -100.0, 125.0), (0.5, -160.0, 20.0), (0.5, 70.0, 265.0),
])
def test_long_wave_lifts_the_hull_with_it(table, wavenumber, speed, heading_deg, wave_deg):
    """Heave = sea elevation at the vessel; roll and pitch = the surface follower's slope angles.

    The tolerance is :func:`long_wave_tolerance` times the amplitude, plus for heave the lever arm:
    ``deck_motion`` reports the pad's heave, ``L (cos roll cos pitch - 1)`` below the centre's,
    at most ``L tilt^2 / 2``. It is asserted to be small, so that the test has teeth.
    """
    amplitude, heading, direction = 0.3, math.radians(heading_deg), math.radians(wave_deg)
    sea = WaveComponents.monochromatic((wavenumber * math.cos(direction), wavenumber * math.sin(direction)),
                                       amplitude, 0.4)
    vessel = Vessel(position=(3.0, -2.0), velocity=(speed * math.cos(heading), speed * math.sin(heading)),
                    deck_offset=0.4)
    assert vessel.heading == pytest.approx(heading if speed else 0.0)
    rao, follower = DeckMotion(sea, vessel, RaoDeck()), DeckMotion(sea, vessel, WaveSlopeDeck())
    omega_e, _ = encounter(sea.waves[0].wave_vector, vessel.velocity)
    beta = float(relative_direction(direction, vessel.heading))
    heave_tol, tilt_tol = long_wave_tolerance(table, wavenumber, float(omega_e), beta)
    tilt_amplitude = amplitude * (wavenumber + tilt_tol)
    heave_tol = amplitude * heave_tol + vessel.deck_offset * tilt_amplitude**2 / 2.0 + 1e-12
    tilt_tol = amplitude * tilt_tol + 1e-12
    assert heave_tol < 1e-3 * amplitude and tilt_tol < 0.15 * amplitude * wavenumber  # the limit is sharp

    times = np.linspace(0.0, 2.0 * rao.encounter_period, 33)
    heave = np.array([rao.motion(t)[0] for t in times])
    elevation = np.array([sea.elevation(*vessel.horizontal_position(t), t) for t in times])
    np.testing.assert_allclose(heave, elevation, rtol=0.0, atol=heave_tol)
    attitude = np.array([rao.attitude(t) for t in times])
    slope = np.array([follower.attitude(t) for t in times])
    np.testing.assert_allclose(attitude, slope, rtol=0.0, atol=tilt_tol)
    # The follower's angles are the surface slope itself: pitch = -slope along the bow, roll = slope to port.
    kx, ky = sea.waves[0].wave_vector
    c, s = math.cos(vessel.heading), math.sin(vessel.heading)
    along, across = c * kx + s * ky, -s * kx + c * ky
    sine = np.array([math.sin(phases(sea, vessel, t)[0]) for t in times])
    np.testing.assert_allclose(slope[:, 0], -amplitude * across * sine, rtol=0.0, atol=1e-15)
    np.testing.assert_allclose(slope[:, 1], amplitude * along * sine, rtol=0.0, atol=1e-15)


@pytest.mark.parametrize("speed, heading_deg, wave_deg, largest", [
    (0.0, 0.0, 30.0, 0.0),  # at rest: omega_e = 8.86 rad/s, above the table: no response at all
    (0.5, 0.0, 180.0, 0.0),  # head seas: omega_e = 12.9 rad/s
    (0.5, 0.0, 90.0, 0.0),  # beam seas: omega_e = omega
    # Following seas at 0.5 m/s: omega_e = 8.86 - 4 = 4.86 rad/s, where the encounter-frequency approximation
    # (documented in shiplanding_env/rao.py) reads the table at the table's wavenumber 2.4 rad/m, not the
    # wave's 8: a residual 3.6 % heave and 0.5 % of the slope in pitch.
    (0.5, 0.0, 0.0, 0.04),
])
def test_short_wave_moves_the_rao_deck_almost_not_at_all(speed, heading_deg, wave_deg, largest):
    """|k| = 8 rad/m (wavelength 0.79 m, a fifth of the 4 m hull): the RAO deck stays still, the point float
    heaves with the full amplitude."""
    amplitude, heading, direction = 0.05, math.radians(heading_deg), math.radians(wave_deg)
    sea = WaveComponents.monochromatic((8.0 * math.cos(direction), 8.0 * math.sin(direction)), amplitude, 1.0)
    vessel = Vessel(velocity=(speed * math.cos(heading), speed * math.sin(heading)), deck_offset=0.4)
    rao, float_ = DeckMotion(sea, vessel, RaoDeck()), DeckMotion(sea, vessel, PointFloatDeck())
    times = np.linspace(0.0, 3.0 * rao.encounter_period, 61)
    heave = np.array([rao.motion(t)[0] for t in times])
    tilt = np.array([rao.attitude(t) for t in times])
    slope = amplitude * 8.0
    assert np.abs(heave).max() <= max(largest, 1e-3) * amplitude
    assert np.abs(tilt).max() <= max(largest / 4.0, 1e-3) * slope
    if largest == 0.0:
        assert np.all(heave == 0.0) and np.all(tilt == 0.0)
    floating = np.array([float_.height(t) for t in times]) - vessel.deck_offset
    elevation = np.array([sea.elevation(*vessel.horizontal_position(t), t) for t in times])
    np.testing.assert_allclose(floating, elevation, rtol=0.0, atol=1e-12)
    assert np.ptp(floating) > 1.9 * amplitude


# ---------------------------------------------------------------------------------------------------------
# The paper's deck is untouched.
# ---------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("wave_vector, velocity", [
    ((1.0, 1.0), (0.5, 0.0)),  # the paper's section 4
    ((-0.3, 0.8), (0.2, -0.4)),
    ((4.0, 0.0), (2.0, 0.0)),  # the vessel overtakes the waves: k . v = 8 > omega = 6.26, rate > 0
])
def test_point_float_is_the_papers_deck(wave_vector, velocity):
    """Height ``deck_offset + A cos(theta)``, no tilt, flat deck, and the closed-form time to the next crest."""
    amplitude, phase, offset = 0.5, 0.3, 0.25
    sea = WaveComponents.monochromatic(wave_vector, amplitude, phase)
    vessel = Vessel(position=(0.7, -1.1), velocity=velocity, deck_offset=offset)
    deck = DeckMotion(sea, vessel)
    wave = sea.waves[0]
    rate = wave.encounter_rate(velocity)
    period = 2.0 * math.pi / abs(rate)
    assert deck.is_single_wave_float and deck.encounter_period == pytest.approx(period, rel=1e-12)
    assert deck.crest_height == offset + amplitude and deck.highest(30.0) == deck.crest_height
    for t in np.linspace(0.0, 3.0 * period, 37):
        theta = phases(sea, vessel, t)[0]
        assert deck.height(t) == pytest.approx(offset + amplitude * math.cos(theta), abs=1e-12)
        np.testing.assert_allclose(
            deck.motion(t),
            [amplitude * math.cos(theta), -amplitude * rate * math.sin(theta), -amplitude * rate**2 * math.cos(theta),
             0.0, 0.0, 0.0, 0.0, *vessel.horizontal_position(t), *velocity, 0.0, 0.0], rtol=0.0, atol=1e-12)
        assert deck.attitude(t) == (0.0, 0.0)
        np.testing.assert_array_equal(deck.normal(t), [0.0, 0.0, 1.0])
        for dx, dy in ((0.0, 0.0), (1.2, -0.4), (-0.9, 0.9)):
            assert W.deck_surface(deck.world, t, dx, dy) == deck.height(t)
        # The next crest: theta(t + tau) = theta(t) + rate tau = 0 mod 2 pi, the smallest tau >= 0.
        tau = (theta % (2.0 * math.pi)) / -rate if rate < 0.0 else ((-theta) % (2.0 * math.pi)) / rate
        assert deck.time_to_next_peak(t) == pytest.approx(tau, abs=1e-9)
        assert 0.0 <= deck.time_to_next_peak(t) < period
        assert deck.height(t + tau) == pytest.approx(deck.crest_height, abs=1e-12)


# ---------------------------------------------------------------------------------------------------------
# Derivatives are exact.
# ---------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("deck", LINEAR_DECKS)
def test_deck_motion_rates_are_the_derivatives_of_its_positions(code3_sea, deck):
    """Heave rate and acceleration, roll and pitch rates and the pad's horizontal velocity against central
    differences of ``deck_motion``'s own heave, angles and pad position.

    The truncation error of a central difference is ``h^2 |f'''| / 6`` (first derivative) and
    ``h^2 |f''''| / 12`` (second difference); ``|f^(n)|`` is bounded by ``B_n = (1 + |L| + L^2) sum_j a_j
    (|G_heave| + |G_roll| + |G_pitch|) |rate_j|^n`` (the lever arm ``L`` multiplies the angles' rates, and
    their squares enter the pad's height). Round-off adds ``~ 1e-16 |f| / h`` and ``4e-16 |f| / h^2``.
    """
    world = pack_world(code3_sea, MOVING, deck, GEAR)
    m = int(world[W.W_COMPONENTS])
    comps = world[W.HEADER_SIZE:].reshape(m, W.COMPONENT_SIZE)
    gain = (np.hypot(comps[:, W.C_HEAVE_RE], comps[:, W.C_HEAVE_IM]) + np.hypot(comps[:, W.C_ROLL_RE],
            comps[:, W.C_ROLL_IM]) + np.hypot(comps[:, W.C_PITCH_RE], comps[:, W.C_PITCH_IM]))
    lever = abs(world[W.W_DECK_OFFSET])

    def bound(n: int) -> float:
        rates = np.abs(comps[:, W.C_RATE]) ** n
        return (1.0 + lever + lever**2) * float(np.sum(comps[:, W.C_AMPLITUDE] * gain * rates))

    h1, h2 = 1e-4, 1e-3
    roundoff = 1e-16 * 50.0  # |f| up to ~50: the pad's x, y are tens of metres from the origin by t = 60 s

    def first(n: int) -> float:
        """Tolerance of a central difference of a quantity whose n-th derivative is compared."""
        return h1**2 * bound(n + 2) / 6.0 + roundoff / h1

    second_tol = h2**2 * bound(4) / 12.0 + 4.0 * roundoff / h2**2
    assert first(1) < 1e-6 and first(2) < 1e-5 and second_tol < 1e-3  # sharp against rates of order 0.01-1
    for t in np.linspace(0.0, 60.0, 13):
        before, now, after = motion(world, t - h1), motion(world, t), motion(world, t + h1)
        d1 = (after - before) / (2.0 * h1)
        assert d1[0] == pytest.approx(now[1], abs=first(1))  # heave rate
        assert d1[1] == pytest.approx(now[2], abs=first(2))  # heave acceleration, from the heave rate
        assert d1[3] == pytest.approx(now[5], abs=first(1))  # roll rate
        assert d1[4] == pytest.approx(now[6], abs=first(1))  # pitch rate
        assert d1[7] == pytest.approx(now[9], abs=first(1))  # pad vx
        assert d1[8] == pytest.approx(now[10], abs=first(1))  # pad vy
        second = (motion(world, t + h2)[0] - 2.0 * now[0] + motion(world, t - h2)[0]) / h2**2
        assert second == pytest.approx(now[2], abs=second_tol)  # heave acceleration, from the heave
    assert np.abs(motion(world, 10.0)[[1, 2, 5, 6]]).min() > 1e-3  # the rates compared are not all zero


# ---------------------------------------------------------------------------------------------------------
# Geometry of the tilted deck, and the compiled contact test on it.
# ---------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("deck", LINEAR_DECKS)
def test_tilted_deck_is_the_plane_through_the_pad_normal_to_the_hull_z_axis(code3_sea, deck):
    """Normal ``R(heading, pitch, roll) e_z``; pad ``L`` along it from the centre of rotation; the plane holds
    every point ``pad + s R e_x + u R e_y``, and the compiled contact test finds landing gear placed there."""
    world = pack_world(code3_sea, MOVING, deck, GEAR)
    lever = MOVING.deck_offset
    radius = MOVING.deck_radius
    dm = DeckMotion(code3_sea, MOVING, deck)
    # rotation_matrix takes (roll, pitch, yaw): check the order on a pure pitch (bow down turns e_z to +x).
    np.testing.assert_allclose(rotation_matrix(0.0, 0.3, 0.0)[:, 2], [math.sin(0.3), 0.0, math.cos(0.3)], atol=1e-15)
    np.testing.assert_allclose(rotation_matrix(0.3, 0.0, 0.0)[:, 2], [0.0, -math.sin(0.3), math.cos(0.3)], atol=1e-15)
    tilts = []
    for t in np.linspace(3.0, 40.0, 8):
        heave, roll, pitch = centre_of_rotation_motion(code3_sea, MOVING, deck, t)
        assert W.deck_attitude(world, t) == pytest.approx((roll, pitch), abs=1e-13)
        rot = rotation_matrix(roll, pitch, MOVING.heading)
        normal = rot[:, 2]
        x, y, z, nx, ny, nz = W.deck_plane(world, t)
        assert math.hypot(nx, ny, nz) == pytest.approx(1.0, abs=1e-15)
        np.testing.assert_allclose((nx, ny, nz), normal, rtol=0.0, atol=1e-14)
        np.testing.assert_allclose(dm.normal(t), normal, rtol=0.0, atol=1e-14)
        centre = np.array([*MOVING.horizontal_position(t), heave])
        pad = centre + lever * normal
        np.testing.assert_allclose((x, y, z), pad, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(dm.pad_position(t), pad[:2], rtol=0.0, atol=1e-12)
        assert W.deck_height(world, t) == pytest.approx(pad[2], abs=1e-12) == dm.height(t)
        tilts.append(math.acos(nz))
        for s, u, attitude in ((0.7, -0.3, (0.15, -0.1, 1.2)), (-1.0, 0.9, (0.0, 0.0, 0.0)),
                               (0.2, 1.3, (-0.2, 0.25, -2.0))):
            point = pad + s * rot[:, 0] + u * rot[:, 1]  # on the plane, |(s, u)| < deck radius
            assert W.deck_surface(world, t, point[0] - x, point[1] - y) == pytest.approx(point[2], abs=1e-12)
            state = quad_state(point, attitude)
            gap, surface = simulator.exact_contact_gap(state, t, world)
            assert surface == simulator.CONTACT_DECK and gap == pytest.approx(0.0, abs=1e-12)
            state[2] += 0.03
            assert simulator.exact_contact_gap(state, t, world)[0] == pytest.approx(0.03, abs=1e-12)
            assert simulator.contact_gap(state, t, world) == pytest.approx((0.03, simulator.CONTACT_DECK), abs=1e-12)
        # Landing gear just inside / just outside the deck radius (horizontally from the pad centre).
        for angle in (0.4, 2.5, -1.8):
            for factor, expected in ((0.99, simulator.CONTACT_DECK), (1.01, simulator.CONTACT_WATER)):
                gx, gy, gz = x + factor * radius * math.cos(angle), y + factor * radius * math.sin(angle), z + 0.2
                gap, surface = simulator.exact_contact_gap(quad_state((gx, gy, gz), (0.1, 0.05, 0.3)), t, world)
                assert surface == expected
                under = (W.deck_surface(world, t, gx - x, gy - y) if expected == simulator.CONTACT_DECK
                         else code3_sea.elevation(gx, gy, t))
                assert gap == pytest.approx(gz - under, abs=1e-12)
    assert max(tilts) > math.radians(0.5)  # the deck does tilt: the plane test is not on a flat deck


# ---------------------------------------------------------------------------------------------------------
# The contact bound is a bound.
# ---------------------------------------------------------------------------------------------------------


def _sea_elevation(world: np.ndarray, x: np.ndarray, y: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The sea at many points at once, from the world array's components (numpy)."""
    m = int(world[W.W_COMPONENTS])
    comps = world[W.HEADER_SIZE:W.HEADER_SIZE + m * W.COMPONENT_SIZE].reshape(m, W.COMPONENT_SIZE)
    theta = (comps[:, W.C_KX] * x[..., None] + comps[:, W.C_KY] * y[..., None] - comps[:, W.C_OMEGA] * t[..., None]
             + comps[:, W.C_PHASE])
    return (comps[:, W.C_AMPLITUDE] * np.cos(theta)).sum(axis=-1)


@pytest.mark.parametrize("deck", [pytest.param(PointFloatDeck(), id="point_float"), *LINEAR_DECKS])
@pytest.mark.parametrize("sea_name", ["code3", "paper", "paper_low_deck"])
def test_surface_top_bounds_the_deck_and_the_water(code3_sea, deck, sea_name):
    """Over 30 min of an irregular sea (and 60 s of the paper's steep wave, whose point float reaches the
    bound exactly), neither the pad, nor any point of the deck plane within the deck radius (the highest is on
    the rim, ``z_pad + R tan(tilt)``; rim points are also sampled), nor the sea near the vessel ever rises above
    ``W_SURFACE_TOP``; nor does the pad's heave rate exceed ``world.peak_heave_rate``. Sampled with the
    compiled ``deck_plane`` and ``deck_motion`` (equal to the Python ones, test below).

    Measured (highest deck point / water / bound, m): code 3 point float 1.20 / 0.83 / 2.29, RAO deck
    1.26 / 0.83 / 3.13; the paper's wave, point float 0.90 / 0.50 / 0.90 (exact), RAO deck 1.33 / 0.50 / 1.92.
    """
    if sea_name == "code3":
        sea, vessel, duration = code3_sea, MOVING, 1800.0
    else:
        sea, duration = WaveComponents.monochromatic(), 60.0
        vessel = Vessel(velocity=(0.5, 0.0), deck_offset=0.4 if sea_name == "paper" else -0.3)
    world = pack_world(sea, vessel, deck, GEAR)
    top = world[W.W_SURFACE_TOP]
    times = np.arange(0.0, duration, 0.05 if sea_name == "code3" else 0.005)
    plane = np.array([simulator.deck_plane(world, t) for t in times])
    pad_z, normal = plane[:, 2], plane[:, 3:]
    rim = pad_z + vessel.deck_radius * np.hypot(normal[:, 0], normal[:, 1]) / normal[:, 2]
    assert pad_z.max() <= top and rim.max() <= top
    angles = np.linspace(0.0, 2.0 * math.pi, 12, endpoint=False)
    dx, dy = vessel.deck_radius * np.cos(angles), vessel.deck_radius * np.sin(angles)
    sampled = pad_z[:, None] - (normal[:, :1] * dx + normal[:, 1:2] * dy) / normal[:, 2:]
    assert sampled.max() <= rim.max() + 1e-12 and sampled.max() <= top
    every = 10 if sea_name == "code3" else 1  # the water every 0.5 s on 5 x 5 points 6 m across around the pad
    offsets = np.linspace(-3.0, 3.0, 5)
    px = plane[::every, 0, None, None] + offsets[:, None]
    py = plane[::every, 1, None, None] + offsets[None, :]
    water = _sea_elevation(world, px, py, np.broadcast_to(times[::every, None, None], px.shape))
    assert water.max() <= top
    # The deck's heave-rate bound (Scenario.peak_deck_speed) is a bound too.
    out = np.zeros(W.DECK_MOTION_SIZE)
    rates = np.empty(times.size)
    for i, t in enumerate(times):
        simulator.deck_motion(world, t, out)
        rates[i] = out[1]
    assert np.abs(rates).max() <= W.peak_heave_rate(world)


@pytest.mark.parametrize("deck", [pytest.param(PointFloatDeck(), id="point_float"), *LINEAR_DECKS])
def test_the_episode_crest_is_the_highest_pad_height(code3_sea, deck):
    """``DeckMotion.highest`` (compiled phasor sums on a 0.05 s grid, refined 50x around the largest) is the
    highest pad-centre height over the 30 s: no direct evaluation every 1 ms is higher (to 1 mm: the grid's
    resolution near a crest), and the grid's heights are the direct ones to 1e-12."""
    motion = DeckMotion(code3_sea, MOVING, deck)
    crest = motion.highest(30.0)
    dense = np.array([simulator.deck_height(motion.world, t) for t in np.arange(0.0, 30.0, 0.001)])
    assert dense.max() <= crest + 1e-3 and crest <= dense.max() + 1e-9
    grid = np.empty(601)
    simulator.WORLD["pad_heights_on_grid"](motion.world, 0.0, 0.05, 601, grid)
    direct = [simulator.deck_height(motion.world, 0.05 * k) for k in range(601)]
    np.testing.assert_allclose(grid, direct, rtol=0.0, atol=1e-12)


@pytest.mark.parametrize("deck", [pytest.param(PointFloatDeck(), id="point_float"), *LINEAR_DECKS])
def test_the_anchored_contact_bound_never_exceeds_the_exact_gap(code3_sea, deck):
    """The contact test skips the sea while the last observation's anchor proves the gear is clear: the anchor's
    deck top and water height grown at ``world.surface_rate_bounds`` since then. Over 4,000 random anchors and
    later states (up to 1 s later, 1.5 m away, any attitude within 0.6 rad, the gear from 1 m below to 3 m above the
    pad), the bound is never above the exact gap; and it does its job: 1 m above the deck and 0.1 s after the
    anchor it proves the gear clear (> 0.05 m) in most cases. The observation's clearance is the exact gap."""
    world = pack_world(code3_sea, MOVING, deck, GEAR)
    rng = np.random.default_rng(3)
    motion, work = np.zeros(W.DECK_MOTION_SIZE), np.full(simulator.WORK_SIZE, np.nan)
    worst, skipped = -np.inf, []
    for _ in range(4000):
        t_a = rng.uniform(0.0, 600.0)
        simulator._deck_motion_and_plane(world, t_a, motion, work)
        pad = np.array(W.deck_plane(world, t_a)[:3])
        x_a = np.zeros(STATE_SIZE)
        x_a[:3] = pad + np.append(rng.uniform(-2.5, 2.5, 2), rng.uniform(-1.0, 3.0))
        x_a[6:9] = rng.uniform(-0.6, 0.6, 3)
        assert simulator._observed_clearance(x_a, t_a, world, work) == simulator.exact_contact_gap(x_a, t_a, world)[0]
        x = x_a.copy()
        elapsed = rng.uniform(-1.0, 1.0)
        x[:2] += rng.uniform(-1.5, 1.5, 2) * rng.random()
        x[2] += rng.uniform(-0.5, 0.5)
        x[6:9] = rng.uniform(-0.6, 0.6, 3)
        exact = simulator.exact_contact_gap(x, t_a + elapsed, world)[0]
        bound = simulator._anchored_gap_bound(x, t_a + elapsed, world, work)
        worst = max(worst, bound - exact)
        x_a[:2], x_a[2] = pad[:2], pad[2] + 1.0
        simulator._observed_clearance(x_a, t_a, world, work)
        skipped.append(simulator._anchored_gap_bound(x_a, t_a + 0.1, world, work) > 0.05)
    assert worst <= 1e-12
    assert np.mean(skipped) > 0.5


# ---------------------------------------------------------------------------------------------------------
# Compiled = Python.
# ---------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("case", ["paper", "point_float", "wave_slope", "rao"])
def test_compiled_world_functions_equal_the_python_ones(code3_sea, case):
    if case == "paper":
        world = Scenario.paper().world_array(GEAR)
    else:
        world = pack_world(code3_sea, MOVING, {"point_float": PointFloatDeck(), "wave_slope": WaveSlopeDeck(),
                                                "rao": RaoDeck()}[case], GEAR)
    compiled, python = np.zeros(W.DECK_MOTION_SIZE), np.zeros(W.DECK_MOTION_SIZE)
    for t in (0.0, 1.37, 12.5, 47.9):
        simulator.WORLD["deck_motion"](world, t, compiled)
        W.deck_motion(world, t, python)
        np.testing.assert_allclose(compiled, python, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(simulator.WORLD["deck_plane"](world, t), W.deck_plane(world, t), rtol=0.0,
                                   atol=1e-12)
        assert simulator.WORLD["deck_surface"](world, t, 0.8, -0.6) == pytest.approx(
            W.deck_surface(world, t, 0.8, -0.6), abs=1e-12)
        assert simulator.WORLD["time_to_next_peak"](world, t) == pytest.approx(W.time_to_next_peak(world, t),
                                                                                abs=1e-12)


# ---------------------------------------------------------------------------------------------------------
# Peaks of an irregular deck.
# ---------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("deck", [pytest.param(PointFloatDeck(), id="point_float"), pytest.param(RaoDeck(), id="rao")])
def test_nearest_peak_is_the_closest_local_maximum(code3_sea, deck):
    """``nearest_peak_time(t)`` is a local maximum of the height (>= the height 1 ms either side, heave rate
    ~0: the search bisects the rate's down-crossing to 1e-9 s), and the height sampled every 1 ms has no
    local maximum strictly closer to t (by more than the 1 ms sampling)."""
    dm = DeckMotion(code3_sea, MOVING, deck)
    for t in (11.3, 26.0, 41.7, 58.2):
        peak = dm.nearest_peak_time(t)
        distance = abs(peak - t)
        assert distance < dm.encounter_period
        height = dm.height(peak)
        assert height >= dm.height(peak - 1e-3) and height >= dm.height(peak + 1e-3)
        assert abs(dm.heave_rate(peak)) < 1e-7
        times = np.arange(t - distance - 0.01, t + distance + 0.01, 1e-3)
        sampled = dm.heights(times)
        assert sampled[len(sampled) // 2] == pytest.approx(dm.height(times[len(sampled) // 2]), abs=1e-12)
        inner = np.nonzero((sampled[1:-1] > sampled[:-2]) & (sampled[1:-1] >= sampled[2:]))[0] + 1
        assert inner.size >= 1  # the found peak itself
        assert np.abs(times[inner] - t).min() >= distance - 1e-3, (t, peak, times[inner])


# ---------------------------------------------------------------------------------------------------------
# Landing on a tilted deck.
# ---------------------------------------------------------------------------------------------------------


def _rao_scenario(sea) -> Scenario:
    return Scenario(sea=sea, vessel=MOVING, start=StartState(position=(-3.0, 2.0, 7.0)), reference_altitude=6.0,
                    deck_model=RaoDeck())


def _rotated_towards_vertical(normal: np.ndarray, angle: float) -> np.ndarray:
    """``normal`` turned by ``angle`` about ``normal x e_z`` (Rodrigues), i.e. towards the vertical."""
    axis = np.cross(normal, [0.0, 0.0, 1.0])
    axis /= np.linalg.norm(axis)
    return (normal * math.cos(angle) + np.cross(axis, normal) * math.sin(angle)
            + axis * np.dot(axis, normal) * (1.0 - math.cos(angle)))


def test_landing_figures_on_a_tilted_deck(code3_sea):
    """A synthetic touchdown on a rolling and pitching RAO deck (as ``test_evaluate``'s flat one).

    The gear is put on the hull-fixed deck point ``P(t) = C(t) + R(t) (s, u, L)`` (``C`` the centre of
    rotation, ``R = R(heading, pitch, roll)``); its velocity is a central difference of that rigid-body
    point, independent of ``landing.py``'s own finite difference at a fixed offset from the pad (both lie on
    the plane at all times, so their velocities along the normal agree).
    """
    scenario = _rao_scenario(code3_sea)
    deck = scenario.deck
    grid = np.arange(10.0, 25.0, 0.25)
    t_c = float(grid[np.argmax([min(abs(r), abs(p)) for r, p in map(deck.attitude, grid)])])
    roll, pitch = deck.attitude(t_c)
    assert min(abs(roll), abs(pitch)) > math.radians(0.3)
    body = np.array([0.2, -0.15, scenario.vessel.deck_offset])

    def hull_point(t: float) -> np.ndarray:
        x, y, z, *normal = W.deck_plane(deck.world, t)
        r, p = deck.attitude(t)
        centre = np.array([x, y, z]) - scenario.vessel.deck_offset * np.array(normal)
        return centre + rotation_matrix(r, p, scenario.vessel.heading) @ body

    h = 1e-6
    point = hull_point(t_c)
    point_velocity = (hull_point(t_c + h) - hull_point(t_c - h)) / (2.0 * h)
    normal = deck.normal(t_c)
    assert W.deck_surface(deck.world, t_c, *(point[:2] - deck.pad_position(t_c))) == pytest.approx(point[2], abs=1e-12)
    tangent = np.cross(normal, [1.0, 0.0, 0.0])
    velocity = point_velocity - 0.4 * normal + 0.3 * tangent / np.linalg.norm(tangent)
    state = quad_state(point, (roll, pitch, scenario.vessel.heading), velocity)
    params = QuadrotorParams()
    landing = landing_report(state, t_c, scenario, params, ROLLING_DECK_THRESHOLDS)

    assert landing.relative_tilt == pytest.approx(0.0, abs=1e-7)
    assert landing.tilt == pytest.approx(math.acos(normal[2]), abs=1e-9)
    assert landing.tilt == pytest.approx(tilt_angle(roll, pitch), abs=1e-12)
    assert landing.impact_velocity == pytest.approx(-0.4, abs=1e-6)
    assert landing.impact_velocity == pytest.approx(float(np.dot(velocity - point_velocity, normal)), abs=1e-6)
    expected = deck.motion(t_c)
    assert landing.deck_roll == expected[3] and landing.deck_pitch == expected[4]
    assert landing.deck_heave_rate == expected[1]
    assert landing.deck_tilt_rate == pytest.approx(math.hypot(expected[5], expected[6]), abs=1e-15)
    assert landing.offset == pytest.approx(float(np.hypot(*(point[:2] - expected[7:9]))), abs=1e-12)
    assert landing.horizontal_speed == pytest.approx(float(np.hypot(*(velocity[:2] - expected[9:11]))), abs=1e-12)
    assert landing.peak_time_error == pytest.approx(t_c - deck.nearest_peak_time(t_c), abs=1e-12)
    assert landing.on_pad and landing.success

    # 12 deg off the deck normal (towards the vertical, so the tilt from the vertical stays under 15 deg).
    body_z = _rotated_towards_vertical(normal, math.radians(12.0))
    tilted = quad_state(point, attitude_with_body_z(body_z, 0.4), velocity)
    np.testing.assert_allclose(rotation_matrix(*tilted[6:9])[:, 2], body_z, atol=1e-14)
    off = landing_report(tilted, t_c, scenario, params, ROLLING_DECK_THRESHOLDS)
    assert off.relative_tilt == pytest.approx(math.radians(12.0), abs=1e-9)
    assert off.tilt == pytest.approx(abs(math.radians(12.0) - landing.tilt), abs=1e-9) and off.tilt < math.radians(15)
    assert off.impact_velocity == pytest.approx(landing.impact_velocity, abs=1e-12)  # same gear point and velocity
    assert off.on_pad and not off.success  # the 10 deg limit of the rolling-deck ids
    assert landing_report(tilted, t_c, scenario, params).success  # no relative-tilt limit: passes
    looser = SuccessThresholds(max_relative_tilt=math.radians(13.0))
    assert landing_report(tilted, t_c, scenario, params, looser).success


@pytest.mark.parametrize("sampler", ["paper", "sea-states", "sea-state-wave-slope", "tier-severe"])
def test_a_landing_reported_from_the_world_alone_is_the_scenarios(sampler):
    """The native vector env reports a touchdown from the running world (``DeckMotion.of_world``) when the episode's
    Scenario was never built: the same Landing, field for field, as the Scenario's deck gives."""
    from shiplanding_env.landing import deck_landing
    from shiplanding_env.samplers import SeaStateSampler, make_sampler

    sampler = SeaStateSampler(deck="wave_slope") if sampler == "sea-state-wave-slope" else make_sampler(sampler)
    rng = np.random.default_rng(5)
    params = QuadrotorParams()
    for _ in range(4):
        scenario = sampler.sample(rng)
        t = float(rng.uniform(1.0, 20.0))
        pad = np.array(scenario.deck.pad_position(t))
        state = np.zeros(STATE_SIZE)
        state[:3] = (*(pad + rng.uniform(-0.3, 0.3, 2)), scenario.deck.height(t) + params.gear_height)
        state[3:9] = rng.uniform(-0.5, 0.5, 3).tolist() + rng.uniform(-0.1, 0.1, 3).tolist()
        expected = landing_report(state, t, scenario, params, ROLLING_DECK_THRESHOLDS)
        world = DeckMotion.of_world(scenario.world_array(params.gear_height))
        assert deck_landing(state, t, world, scenario.vessel.pad_radius, params, ROLLING_DECK_THRESHOLDS) == expected
    with pytest.raises(ValueError, match="world alone"):
        assert world.wave is None  # raises before


# ---------------------------------------------------------------------------------------------------------
# Round trip and bad input.
# ---------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("deck", LINEAR_DECKS)
def test_scenario_round_trip_reproduces_the_world_exactly(code3_sea, deck):
    scenario = Scenario(sea=code3_sea, vessel=MOVING, start=StartState(position=(-3.0, 2.0, 7.0)),
                        reference_altitude=6.0, deck_model=deck)
    back = Scenario.from_dict(json.loads(json.dumps(scenario.to_dict())))
    assert back == scenario and back.deck_model == deck and back.sea.spectrum == code3_sea.spectrum
    np.testing.assert_array_equal(back.world_array(GEAR), scenario.world_array(GEAR))
    out = np.full(W.world_size(64) + 5, np.nan)
    np.testing.assert_array_equal(back.world_array(GEAR, out)[:W.world_size(64)], scenario.world_array(GEAR))


@pytest.mark.parametrize("bad, named", [
    ("hull", "'hull'"),
    ({"name": "pointfloat"}, "'pointfloat'"),
    (7, "7"),
    ({"name": "rao", "table": "missing.npz"}, "missing.npz"),
    ({"name": "rao", "hull": "catamaran_9m"}, "catamaran_9m"),
    ({"name": "rao", "tabel": "x.npz"}, r"no field\(s\) \['tabel'\]"),
    ({"name": "wave_slope", "table": None}, r"no field\(s\) \['table'\]"),
])
def test_bad_deck_model_in_a_scenario_dict_raises_naming_the_value(code3_sea, bad, named):
    data = _rao_scenario(code3_sea).to_dict()
    data["deck_model"] = bad
    with pytest.raises(ValueError, match=named):
        Scenario.from_dict(data)


def test_bad_deck_model_dicts_and_a_missing_table_raise_value_error():
    for bad, named in (("hull", "'hull'"), ({"name": None}, "None"), ({"name": "rao", "table": "missing.npz"},
                                                                        "missing.npz")):
        with pytest.raises(ValueError, match=named):
            deck_model_from_dict(bad)
    with pytest.raises(ValueError, match="missing.npz"):
        RaoDeck(table="missing.npz")
    assert deck_model_from_dict(RaoDeck().to_dict()) == RaoDeck()
    assert deck_model_from_dict("wave_slope") == WaveSlopeDeck()


def test_deck_model_from_dict_with_an_unknown_field_raises_value_error():
    with pytest.raises(ValueError, match="tabel"):
        deck_model_from_dict({"name": "rao", "tabel": "x.npz"})


def test_deck_model_from_dict_with_an_unhashable_name_raises_value_error():
    with pytest.raises(ValueError, match="rao"):
        deck_model_from_dict({"name": ["rao"]})


def test_rao_deck_with_a_non_path_table_raises_value_error():
    with pytest.raises(ValueError, match="3"):
        RaoDeck(table=3)
