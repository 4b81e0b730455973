"""Physics of the quadrotor model, the rotor saturation and the sea/deck functions."""

import math

import numpy as np
import pytest
from conftest import HOVER, level_scenario, make_raw_env

from shiplanding_env import DeckMotion, MonochromaticWave, QuadrotorParams, Vessel
from shiplanding_env.dynamics import (
    casadi_state_derivative,
    euler_rate_matrix,
    numpy_rk4_step,
    rotation_matrix,
    state_derivative,
)
from shiplanding_env.simulator import _derivative, model_array, saturate_input

G = 9.81


def _random_states(rng, n):
    x = rng.normal(size=(n, 12))
    x[:, 6:8] = rng.uniform(-1.2, 1.2, size=(n, 2))
    x[:, 8] = rng.uniform(-math.pi, math.pi, size=n)
    u = np.column_stack([rng.uniform(0, 25, n), rng.uniform(-1.3, 1.3, (n, 2)), rng.uniform(-0.15, 0.15, n)])
    return x, u


def test_compiled_and_casadi_derivative_equal_the_python_definition():
    import casadi as ca

    c = QuadrotorParams().dynamics_constants()
    xs, us = ca.SX.sym("x", 12), ca.SX.sym("u", 4)
    f = ca.Function("f", [xs, us], [casadi_state_derivative(xs, us, c)])
    x, u = _random_states(np.random.default_rng(1), 200)
    for xi, ui in zip(x, u):
        reference = np.array(state_derivative(xi, ui, c))
        np.testing.assert_allclose(np.array(_derivative(xi, ui, c, np.zeros(6))), reference, rtol=0, atol=1e-10)
        np.testing.assert_allclose(np.array(f(xi, ui)).ravel(), reference, rtol=0, atol=1e-10)


def test_derivative_matches_matrix_form_of_equations():
    """Eqs. (1)-(5) written with R, T and cross products agree with the scalar code."""
    p = QuadrotorParams()
    c = p.dynamics_constants()
    inertia = np.diag([p.inertia_xx, p.inertia_yy, p.inertia_zz])
    x, u = _random_states(np.random.default_rng(2), 50)
    for xi, ui in zip(x, u):
        v, rpy, w = xi[3:6], xi[6:9], xi[9:12]
        acc = np.array([0, 0, -G]) + (rotation_matrix(*rpy) @ np.array([0, 0, ui[0]])
                                     - np.diag(p.linear_drag) @ v) / p.mass
        rpy_dot = euler_rate_matrix(rpy[0], rpy[1]) @ w
        w_dot = np.linalg.solve(inertia, ui[1:] - np.diag(p.angular_drag) @ w - np.cross(w, inertia @ w))
        expected = np.concatenate([v, acc, rpy_dot, w_dot])
        np.testing.assert_allclose(state_derivative(xi, ui, c), expected, atol=1e-10)


def test_rotation_matrix_is_orthonormal():
    r = rotation_matrix(0.3, -0.7, 2.0)
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(r) == pytest.approx(1.0)


def test_hover_is_an_equilibrium():
    env = make_raw_env()
    env.reset(options={"scenario": level_scenario()})
    start = env.state.copy()
    for _ in range(50):
        env.step(HOVER)
    np.testing.assert_allclose(env.state, start, atol=1e-9)


def _vertical_analytic(thrust, t, z0, p):
    """z(t), vz(t) from rest with m dv/dt = f - m g - k v."""
    k, m = p.linear_drag[2], p.mass
    a = thrust / m - p.gravity
    if k == 0:
        return z0 + 0.5 * a * t**2, a * t
    tau = m / k
    v_inf = a * tau
    vz = v_inf * (1 - math.exp(-t / tau))
    z = z0 + v_inf * (t - tau * (1 - math.exp(-t / tau)))
    return z, vz


@pytest.mark.parametrize("thrust", [0.0, 5.0, 15.0])
def test_free_fall_and_vertical_thrust_match_analytic_solution(thrust):
    env = make_raw_env()
    p = env.quadrotor
    env.reset(options={"scenario": level_scenario(quad_position=(0.0, 0.0, 10.0))})
    for k in range(1, 11):
        _, _, terminated, _, _ = env.step(np.array([thrust, 0.0, 0.0, 0.0]))
        assert not terminated
        z, vz = _vertical_analytic(thrust, 0.1 * k, 10.0, p)
        assert env.state[2] == pytest.approx(z, abs=1e-8)
        assert env.state[5] == pytest.approx(vz, abs=1e-8)
    np.testing.assert_allclose(env.state[[0, 1, 3, 4, 6, 7, 8, 9, 10, 11]], 0.0, atol=1e-12)


@pytest.mark.parametrize("axis, inertia", [(0, 0.01), (1, 0.01), (2, 0.02)])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_each_torque_gives_expected_angular_acceleration(axis, inertia, sign):
    env = make_raw_env()
    env.reset(options={"scenario": level_scenario()})
    torque = 0.01 * sign
    action = HOVER.copy()
    action[1 + axis] = torque
    _, _, _, _, info = env.step(action)
    np.testing.assert_allclose(info["applied_action"], action, atol=1e-12)  # feasible: not saturated
    k = env.quadrotor.angular_drag[axis]
    t = 0.1
    rate = (torque / k) * (1 - math.exp(-k * t / inertia))  # I dw/dt = tau - k w about one axis
    assert env.state[9 + axis] == pytest.approx(rate, rel=1e-9)
    assert math.copysign(1.0, env.state[9 + axis]) == sign
    assert env.state[9 + axis] / t == pytest.approx(torque / inertia, rel=0.01)


def test_saturation_clips_squared_rotor_speeds():
    p = QuadrotorParams()
    mix = p.mixing_matrix()
    mix_inv = np.linalg.inv(mix)
    w_lo, w_hi = p.squared_rotor_speed_bounds()
    applied = np.empty(4)
    rng = np.random.default_rng(3)
    low, high = p.input_box()
    model = model_array(p, 0.1, 5, 0, (0.0, 0.0, 0.0), (1.0,) * 5, np.zeros(6))
    for _ in range(200):
        request = rng.uniform(low * 1.5, high * 1.5)
        saturate_input(request, model, applied, np.empty(4))
        w = mix_inv @ applied
        assert np.all(w >= w_lo - 1e-6) and np.all(w <= w_hi + 1e-6)
        np.testing.assert_allclose(w, np.clip(mix_inv @ request, w_lo, w_hi), atol=1e-6)
    saturate_input(HOVER, model, applied, np.empty(4))
    np.testing.assert_allclose(applied, HOVER, atol=1e-12)
    assert high[0] == pytest.approx(4 * p.thrust_factor * p.rotor_speed_max**2)
    assert 2.4 < high[0] / p.hover_thrust < 2.8


def test_numpy_reference_rk4_matches_the_compiled_step():
    env = make_raw_env(substeps=1, control_period=0.01)
    env.reset(options={"scenario": level_scenario(quad_velocity=(0.3, -0.2, 0.1),
                                                  quad_attitude=(0.1, -0.2, 0.3))})
    x0 = env.state.copy()
    u = np.array([10.0, 0.01, -0.02, 0.003])
    env.step(u)
    expected = numpy_rk4_step(x0, u, env.quadrotor.dynamics_constants(), 0.01)
    np.testing.assert_allclose(env.state, expected, atol=1e-12)


def test_wave_dispersion_and_periods():
    wave = MonochromaticWave((1.0, 1.0), 0.5, 0.0)
    assert wave.wavenumber == pytest.approx(math.sqrt(2))
    assert wave.angular_frequency == pytest.approx(math.sqrt(G * math.sqrt(2)))
    assert wave.wavelength == pytest.approx(2 * math.pi / math.sqrt(2))
    assert wave.period == pytest.approx(2 * math.pi / wave.angular_frequency)
    v_sea = wave.phase_speed * np.array([1, 1]) / math.sqrt(2)
    v = np.array([0.5, 0.0])
    expected = 2 * math.pi / abs(np.dot([1, 1], v_sea - v))  # eq. (13)
    assert wave.encounter_period(tuple(v)) == pytest.approx(expected)


@pytest.mark.parametrize("velocity", [(0.5, 0.0), (-1.0, 0.7), (3.0, 2.5)])
def test_measured_deck_heave_period_equals_eq13(velocity):
    wave = MonochromaticWave((1.0, 1.0), 0.5, 0.3)
    vessel = Vessel((2.0, -1.0), velocity)
    deck = DeckMotion(wave, vessel)
    t = np.arange(0.0, 40.0, 1e-3)
    # Deck height measured as the wave height at the moving vessel's position (eq. (6), (11)).
    z = np.array([wave.height(*vessel.horizontal_position(ti), ti) for ti in t])
    np.testing.assert_allclose(z, [deck.height(ti) for ti in t], atol=1e-12)
    peaks = t[1:-1][(z[1:-1] > z[:-2]) & (z[1:-1] >= z[2:])]
    measured = np.mean(np.diff(peaks))
    assert measured == pytest.approx(deck.encounter_period, rel=1e-3)


def test_next_peak_time_is_the_next_deck_maximum():
    deck = DeckMotion(MonochromaticWave((0.7, 1.1), 0.6, 1.0), Vessel((0.0, 0.0), (0.4, -0.3)))
    for t in np.linspace(0.0, 7.0, 37):
        t_peak = deck.next_peak_time(t)
        assert t <= t_peak < t + deck.encounter_period
        assert deck.height(t_peak) == pytest.approx(deck.crest_height, abs=1e-12)
        assert deck.heave_rate(t_peak) == pytest.approx(0.0, abs=1e-9)
        grid = np.linspace(t, t_peak, 200)[:-1]
        assert all(deck.height(s) < deck.crest_height - 1e-12 for s in grid[1:])
        nearest = deck.nearest_peak_time(t)
        assert abs(nearest - t) <= deck.encounter_period / 2 + 1e-12


def test_heave_rate_and_acceleration_are_derivatives():
    deck = DeckMotion(MonochromaticWave((1.0, 1.0), 0.5, 0.2), Vessel())
    h = 1e-5
    for t in (0.1, 1.3, 2.9):
        assert deck.heave_rate(t) == pytest.approx((deck.height(t + h) - deck.height(t - h)) / (2 * h), abs=1e-6)
        assert deck.heave_acceleration(t) == pytest.approx(
            (deck.heave_rate(t + h) - deck.heave_rate(t - h)) / (2 * h), abs=1e-5)
