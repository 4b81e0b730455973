"""Sensors, wind and airframe mismatch: Dryden turbulence against MIL-F-8785C, the drag it pushes with,
the mismatched airframe and lagging rotors against closed forms, the counter-based noise, the sensor
observation against the truth, single env == native vector env, the sensor-mode briefing, bad input."""

import dataclasses
import math

import gymnasium as gym
import numpy as np
import pytest
from conftest import HOVER, level_scenario, make_raw_env
from scipy import signal, stats

import shiplanding_env
from shiplanding_env import ROLLING_DECK_THRESHOLDS, QuadrotorParams
from shiplanding_env import simulator as sim
from shiplanding_env import wind as wind_module
from shiplanding_env.disturbances import AirframeMismatch, Disturbance, Disturbances, airframe_deviations
from shiplanding_env.dynamics import numpy_rk4_step
from shiplanding_env.observation import PRIVILEGED_DECK, SENSORS
from shiplanding_env.sensors import KEY_LIMIT, MAX_LATENCY, SENSOR_FIELDS, SensorModel
from shiplanding_env.wind import (
    AIR_DENSITY,
    GUST_STEP,
    DrydenWind,
    drag_force,
    dryden_parameters,
    dryden_psd,
    forming_filter,
)
from shiplanding_env.world import AIRFRAME_SLOTS, W_SENSOR_KEY

FT = 0.3048
G = 9.81
LINEAR_DRAG = 0.05  # QuadrotorParams.linear_drag, N s/m per axis
ZERO_SENSORS = SensorModel.exact()


class GivenAirframe(Disturbance):
    """The airframe of every episode fixed: (mass, inertia, thrust, torque deviations, rotor time constant)."""

    def __init__(self, mass=0.0, inertia=0.0, thrust=0.0, torque=0.0, tau=0.0):
        self.drawn = (mass, inertia, thrust, torque, tau)

    def airframe(self, index):
        return self.drawn


def _sea_state_kwargs(**extra):
    return dict(scenario_sampler="sea-states", thresholds=ROLLING_DECK_THRESHOLDS, **extra)


def _wind_and_mismatch():
    return Disturbances(DrydenWind(), AirframeMismatch())


def _torque_actions(rng, n, sink=0.0):
    """Torque-mode actions about hover (sink > 0: less thrust, the quadrotor comes down)."""
    a = np.tile(HOVER * (1.0 - sink), (n, 1)) + rng.normal(0.0, 1.0, (n, 4)) * [0.3, 0.004, 0.004, 0.001]
    return a


# --- 1. Dryden turbulence ----------------------------------------------------------------------


@pytest.mark.parametrize("h_ft", [10.0, 100.0, 1000.0])
def test_dryden_parameters_are_mil_f_8785c_low_altitude(h_ft):
    w20 = 7.0
    sigma, scale = dryden_parameters(w20, h_ft * FT)
    # MIL-F-8785C 3.7.2.3 low altitude, h in ft: L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
    # sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4.
    sigma_w = 0.1 * w20
    sigma_u = sigma_w / (0.177 + 0.000823 * h_ft) ** 0.4
    length_u = h_ft / (0.177 + 0.000823 * h_ft) ** 1.2 * FT
    np.testing.assert_allclose(sigma, [sigma_u, sigma_u, sigma_w], rtol=1e-12)
    np.testing.assert_allclose(scale, [length_u, length_u, h_ft * FT], rtol=1e-12)
    if h_ft == 1000.0:  # the top of the low-altitude model meets the medium/high one: isotropic, L = 1000 ft
        np.testing.assert_allclose(sigma, [sigma_w] * 3, rtol=1e-12)
        np.testing.assert_allclose(scale, [1000 * FT] * 3, rtol=1e-12)
    if h_ft == 10.0:  # hand figures: 0.18523^-0.4 = 1.963, 10 ft / 0.18523^1.2 = 75.6 ft
        np.testing.assert_allclose(sigma[0] / sigma_w, 1.9631, rtol=1e-4)
        np.testing.assert_allclose(scale[0] / FT, 75.65, rtol=1e-3)


def test_dryden_altitude_is_clamped_to_the_low_altitude_range():
    at_10ft = dryden_parameters(4.0, 10 * FT)
    for altitude in (0.01, 1.0, 3.0, 10 * FT - 1e-9):  # the landing's 3 m is 9.84 ft: the 10 ft values
        np.testing.assert_array_equal(np.concatenate(dryden_parameters(4.0, altitude)), np.concatenate(at_10ft))
    np.testing.assert_array_equal(np.concatenate(dryden_parameters(4.0, 2000 * FT)),
                                  np.concatenate(dryden_parameters(4.0, 1000 * FT)))
    assert dryden_parameters(4.0, 20 * FT)[1][2] == pytest.approx(20 * FT)  # inside the range: not clamped


def dryden_spec(w20: float, h_ft: float = 10.0) -> tuple[np.ndarray, np.ndarray]:
    """MIL-F-8785C 3.7.2.3 low altitude, written out here: (sigma_u, sigma_v, sigma_w) in m/s and (L_u, L_v, L_w) in
    m at ``h_ft`` (the landing's 3 m = 9.84 ft is below the spec's 10 ft floor: 10 ft)."""
    base = 0.177 + 0.000823 * h_ft
    sigma_w = 0.1 * w20
    sigma_u = sigma_w / base**0.4
    length_u = h_ft / base**1.2 * FT
    return np.array([sigma_u, sigma_u, sigma_w]), np.array([length_u, length_u, h_ft * FT])


def dryden_closed_form(omega, sigma: float, length: float, airspeed: float, axis: int) -> np.ndarray:
    """The Dryden PSD of MIL-F-8785C / MIL-HDBK-1797 in spatial frequency ``Omega`` (rad/m), one-sided (it
    integrates to sigma^2 over [0, inf)): ``Phi_u = sigma^2 (2 L / pi) / (1 + (L Omega)^2)``, ``Phi_v = Phi_w =
    sigma^2 (L / pi) (1 + 3 (L Omega)^2) / (1 + (L Omega)^2)^2``; in temporal frequency ``omega = V Omega`` (rad/s)
    by Taylor's hypothesis, ``Phi(omega) = Phi(Omega) / V``, (m/s)^2 / (rad/s)."""
    big = length * np.asarray(omega, dtype=float) / airspeed
    if axis == 0:
        spatial = sigma**2 * 2.0 * length / math.pi / (1.0 + big**2)
    else:
        spatial = sigma**2 * length / math.pi * (1.0 + 3.0 * big**2) / (1.0 + big**2) ** 2
    return spatial / airspeed


def test_dryden_psd_is_the_closed_form_and_integrates_to_the_variance():
    from scipy.integrate import quad

    omega = np.geomspace(1e-3, 1e3, 50)
    for axis in range(3):
        np.testing.assert_allclose(dryden_psd(omega, 1.3, 20.0, 4.0, axis == 0),
                                   dryden_closed_form(omega, 1.3, 20.0, 4.0, axis), rtol=1e-12)
    for longitudinal in (True, False):
        total, _ = quad(dryden_psd, 0.0, np.inf, args=(1.3, 20.0, 4.0, longitudinal), limit=200)
        assert total == pytest.approx(1.3**2, rel=1e-6)


NYQUIST = math.pi / GUST_STEP  # 62.8 rad/s


@pytest.mark.parametrize("speed", [1.0, 3.0, 5.0, 10.0, 30.0])
def test_forming_filters_have_the_dryden_spectrum_below_an_eighth_of_nyquist(speed):
    """``wind.forming_filter`` is a discrete filter: the bilinear transform at GUST_STEP = 0.05 s of the continuous
    Dryden forming filters (``H_u = sigma sqrt(2 T / dt) / (1 + T s)``, ``H_v = H_w = sigma sqrt(T / dt) (1 + sqrt3
    T s) / (1 + T s)^2``, ``T = L / V``), driven by unit white noise, whose one-sided PSD is ``dt / pi`` per rad/s on
    [0, pi / dt]; its gain is then scaled so that the output variance is sigma^2. Its output PSD, ``(dt / pi)
    |H(e^{i omega dt})|^2``, against the closed form with the spec's sigma and L, from 0.01 / T to Nyquist / 8
    (7.9 rad/s, 1.25 Hz):

    * u and v: within 2.5 % up to 10 m/s and 5 % at 30 m/s (asserted: 7 %);
    * w: within 1.2, 3.7 and 6.2 % at 1, 3 and 5 m/s, the sensor worlds' winds (asserted: 7 %). At 10 and 30 m/s
      (T_w = 0.31 and 0.10 s) 5 % and 15 % of the Dryden w variance lies above Nyquist; the gain scaling puts it
      back below, so the w spectrum there is 1.12 and 1.38 x the closed form (a figure, printed; not asserted);
    * every axis has the Dryden shape times a constant below min(1 / T, Nyquist / 8): flat within 0.4 %
      (asserted: 1 %).

    Above Nyquist / 8 the bilinear map compresses frequencies: u is 10 % low at Nyquist / 4 and 38 % at Nyquist / 2.
    """
    sigma, length = dryden_spec(speed)
    for axis in range(3):
        b, a = forming_filter(sigma[axis], length[axis], speed, axis == 0)
        t = length[axis] / speed
        omega = np.geomspace(0.01 / t, NYQUIST / 8.0, 200)
        _, response = signal.freqz(b, a, worN=omega * GUST_STEP)
        ratio = GUST_STEP / math.pi * np.abs(response) ** 2 / dryden_closed_form(omega, sigma[axis], length[axis],
                                                                                 speed, axis)
        low = omega <= min(1.0 / t, NYQUIST / 8.0)
        assert ratio[low].max() / ratio[low].min() - 1.0 < 0.01, ("uvw"[axis], speed)
        if axis < 2 or speed <= 5.0:
            np.testing.assert_allclose(ratio, 1.0, atol=0.07, err_msg=f"{'uvw'[axis]} at {speed} m/s")
        else:
            print(f"w at {speed} m/s: filter PSD / Dryden PSD = {ratio.min():.3f}-{ratio.max():.3f} below Nyquist/8")


def test_gust_filter_variance_and_state_covariance_are_the_closed_forms():
    """``wind.gust_filter``'s closed forms against what they stand for: the output variance against the sum of the
    squared impulse response (``scipy.signal.lfilter``) to 1e-9, and the state covariance against the discrete
    Lyapunov equation ``P = A P A^T + B B^T`` of lfilter's transposed direct form (``scipy.linalg``) to 1e-7,
    from the shortest time constant a 30 m/s wind gives (L_w / V = 0.1 s) to the longest (L_u at 1 m/s, 23 s)."""
    from scipy.linalg import solve_discrete_lyapunov

    for sigma, scale, airspeed in ((0.98, 23.05, 5.0), (0.5, 3.05, 5.0), (2.0, 3.05, 30.0), (0.2, 23.05, 1.0)):
        for longitudinal in (True, False):
            b0, b1, b2, a1, a2, p11, p12, p22 = wind_module.gust_filter(sigma, scale, airspeed, longitudinal,
                                                                         GUST_STEP)
            b, a = np.array([b0, b1, b2]), np.array([1.0, a1, a2])
            impulse = np.zeros(int(60.0 * scale / airspeed / GUST_STEP) + 64)
            impulse[0] = 1.0
            assert np.sum(signal.lfilter(b, a, impulse) ** 2) == pytest.approx(sigma**2, rel=1e-9)
            transition = np.array([[-a1, 1.0], [-a2, 0.0]])
            drive = np.array([b1 - a1 * b0, b2 - a2 * b0])
            expected = solve_discrete_lyapunov(transition, np.outer(drive, drive))
            # scipy's numerical solution loses digits as the poles near 1 (23 s at 0.05 s: c = 920): 4e-9 there
            np.testing.assert_allclose([[p11, p12], [p12, p22]], expected, rtol=1e-7, atol=1e-12 * sigma**2)
            fb, fa = forming_filter(sigma, scale, airspeed, longitudinal)
            np.testing.assert_array_equal(fb, b[:len(fb)])
            np.testing.assert_array_equal(fa, a[:len(fa)])


def test_compiled_gusts_are_lfilter_of_the_counter_noise_from_the_stationary_draw():
    """The step's gusts are ``scipy.signal.lfilter`` of the counter-based normals (sample n's axis a: index 3 n + a
    of the gust key) through ``forming_filter``, started from ``zi = L z`` (``L`` the Cholesky factor of
    ``gust_filter``'s stationary covariance, ``z`` two normals of the key's start stream per axis): to 1e-12."""
    sigma, scale = dryden_parameters(4.0, 3.0)
    key, count = 123456789, 400
    record = wind_module.gust_samples(sigma, scale, 4.0, key, count)
    noise = np.array([[sim.noise_normal(np.uint64(key), np.uint64(3 * n + a)) for a in range(3)] for n in range(count)])
    start_key = np.uint64(key) ^ sim._GUST_START_SALT
    for axis in range(3):
        *_, p11, p12, p22 = wind_module.gust_filter(sigma[axis], scale[axis], 4.0, axis == 0, GUST_STEP)
        z = [sim.noise_normal(start_key, np.uint64(2 * axis + i)) for i in range(2)]
        l11 = math.sqrt(p11)
        l21 = p12 / l11
        zi = np.array([l11 * z[0], l21 * z[0] + math.sqrt(max(p22 - l21**2, 0.0)) * z[1]])
        b, a = forming_filter(sigma[axis], scale[axis], 4.0, axis == 0)
        expected, _ = signal.lfilter(b, a, noise[:, axis], zi=zi[:len(a) - 1])
        np.testing.assert_allclose(record[:, axis], expected, rtol=0, atol=1e-12 * sigma[axis])


def test_gust_record_has_the_dryden_variance_and_spectrum():
    """A 60 000 s record of the compiled gusts (``wind.gust_samples``) at W20 = V = 5 m/s (the sensor world's
    strongest) at the landing's 3 m: sigma_u = sigma_v = 0.98 m/s, sigma_w = 0.50 m/s, T_u = 4.6 s, T_w = 0.61 s.

    Its variance against the spec's sigma^2 (the std of that estimate is 1.1 % for u, 0.3 % for w): within 5 %.
    Its spectrum, Welch (Hann, 4096-sample = 205 s segments, half overlapping: 584 of them), against the closed-form
    Dryden PSD averaged in 4 log bands per axis from 0.3 / T to Nyquist / 8 (5-178 frequency bins each): within
    12 %. Key 2024: variance 1.007, 1.001, 1.002 sigma^2; every band within 8 % (w's lowest band carries the +6 %
    of the filter at 5 m/s, above); the key is fixed.
    """
    airspeed = 5.0
    sigma, length = dryden_spec(airspeed)
    n = int(60_000.0 / GUST_STEP)
    record = wind_module.gust_samples(sigma, length, airspeed, 2024, n)
    np.testing.assert_allclose(record.var(axis=0) / sigma**2, 1.0, atol=0.05)
    np.testing.assert_allclose(record.mean(axis=0) / sigma, 0.0, atol=0.05)
    f, psd_hz = signal.welch(record, fs=1.0 / GUST_STEP, nperseg=4096, axis=0)
    omega, psd = 2.0 * np.pi * f, psd_hz / (2.0 * np.pi)  # one-sided per Hz -> per rad/s
    for axis in range(3):
        edges = np.geomspace(0.3 * airspeed / length[axis], NYQUIST / 8.0, 5)
        ratios = []
        for lo, hi in zip(edges[:-1], edges[1:]):
            band = (omega >= lo) & (omega < hi)
            assert band.sum() >= 5
            closed = dryden_closed_form(omega[band], sigma[axis], length[axis], airspeed, axis)
            ratios.append(psd[band, axis].mean() / closed.mean())
        np.testing.assert_allclose(ratios, 1.0, atol=0.12, err_msg=f"axis {'uvw'[axis]}")
    # The three components are independent.
    corr = np.corrcoef(record.T)
    assert np.abs(corr[np.triu_indices(3, 1)]).max() < 0.02


def test_gust_record_is_stationary_from_its_first_sample():
    """The filters start from a draw of their stationary state: no ramp-up of the gusts (a record started from
    rest would reach only about 40 % of sigma_u^2 over its first 2 s)."""
    airspeed = 6.0
    sigma, scale = dryden_parameters(airspeed, 3.0)  # T_u = 3.8 s
    first = np.array([wind_module.gust_samples(sigma, scale, airspeed, key, 41) for key in range(1, 1201)])
    variance = (first**2).mean(axis=0)  # zero-mean process: E[x^2] across keys at each time
    np.testing.assert_allclose(variance[0] / sigma**2, 1.0, atol=0.15)  # at t = 0 already
    np.testing.assert_allclose(variance.mean(axis=0) / sigma**2, 1.0, atol=0.1)


def test_gust_is_interpolated_linearly_between_samples_and_rotated_into_the_wind_axes():
    wind = DrydenWind(mean_speed=4.0, direction=math.pi / 2)
    wind.reset(0, np.random.default_rng(1), None)
    np.testing.assert_allclose(wind.mean_wind(0), [0.0, 4.0, 0.0], atol=1e-12)  # blows towards +y
    slots = wind.wind_slots(0)
    sigma, scale = dryden_parameters(4.0, 3.0)
    samples = wind_module.gust_samples(sigma, scale, 4.0, int(slots[11]), 40)
    k = 17
    for frac in (0.0, 0.25, 0.7):
        u, v, w = (1.0 - frac) * samples[k] + frac * samples[k + 1]
        # u along +y, v along -x
        np.testing.assert_allclose(wind.wind(0, (k + frac) * GUST_STEP), [-v, 4.0 + u, w], atol=1e-12)
    # Later times are computed on from the earlier ones; an earlier time starts the record again.
    world, work = np.zeros(wind_module.HEADER_SIZE), np.zeros(sim.WORK_SIZE)
    world[wind_module.WIND_SLOTS] = slots
    sim.start_episode(work)
    out = np.empty(3)
    for t in (0.0, 1.3, 0.4):
        sim.wind_velocity(t, world, work, out)
        np.testing.assert_array_equal(out, wind.wind(0, t))


# --- 2. Quadratic drag ---------------------------------------------------------------------------


def test_steady_wind_pushes_a_hovering_quad_with_half_rho_cda_v_squared():
    wind = DrydenWind(mean_speed=5.0, direction=0.0, turbulence=False)
    wind.reset(0, np.random.default_rng(0), None)
    assert 0.5 * 1.225 * 0.04 * 25 == pytest.approx(0.6125)
    np.testing.assert_allclose(wind.drag(0, 3.0, np.zeros(12)), [0.6125, 0, 0], atol=1e-12)
    moving_with_it = np.zeros(12)
    moving_with_it[3] = 5.0
    np.testing.assert_array_equal(wind.drag(0, 3.0, moving_with_it), np.zeros(3))
    crosswind = DrydenWind(mean_speed=5.0, direction=-math.pi / 2, turbulence=False)
    crosswind.reset(0, np.random.default_rng(0), None)
    np.testing.assert_allclose(crosswind.drag(0, 0.0, np.zeros(12)), [0, -0.6125, 0], atol=1e-12)
    # The compiled drag is drag_force of the air-relative velocity, gusts included.
    gusty = DrydenWind(mean_speed=5.0, direction=0.4)
    gusty.reset(0, np.random.default_rng(5), None)
    state = np.zeros(12)
    state[3:6] = [1.0, -0.5, 0.3]
    for t in (0.0, 0.87, 12.3):
        np.testing.assert_allclose(gusty.drag(0, t, state), drag_force(state[3:6] - gusty.wind(0, t), gusty.cda),
                                   rtol=1e-12, atol=1e-15)


def test_drag_opposes_the_air_relative_velocity():
    rng = np.random.default_rng(3)
    cda = np.array([0.04, 0.04, 0.08])
    for _ in range(50):
        relative = rng.normal(0.0, 4.0, 3)
        force = drag_force(relative, cda)
        np.testing.assert_allclose(force, -0.5 * AIR_DENSITY * cda * np.linalg.norm(relative) * relative, rtol=1e-12)
        assert np.all(force * relative <= 0.0) and force @ relative < 0.0
    # Sinking at 1 m/s in calm air: pushed up with the vertical area.
    assert drag_force([0.0, 0.0, -1.0], cda)[2] == pytest.approx(0.5 * 1.225 * 0.08)


# --- 3. Wind in the env ---------------------------------------------------------------------------


def test_steady_wind_accelerates_the_hovering_quad_downwind_with_drag_over_mass():
    """Over each period the wind's drag is held from the state at its start, with the model's linear
    drag 0.05 N s/m on top: dv/dt = (F_k - c v) / m, solved in closed form period by period."""
    env = make_raw_env(disturbance=DrydenWind(mean_speed=5.0, direction=0.0, turbulence=False))
    env.reset(options={"scenario": level_scenario()})
    x = v = 0.0
    period, m, c = 0.1, 1.0, LINEAR_DRAG
    for _ in range(20):
        force = 0.5 * 1.225 * 0.04 * (5.0 - v) ** 2
        v_inf, decay = force / c, math.exp(-c * period / m)
        x += v_inf * period + (v - v_inf) * m / c * (1.0 - decay)
        v = v_inf + (v - v_inf) * decay
        env.step(HOVER)
        state = env.unwrapped.state
        assert state[0] == pytest.approx(x, rel=1e-9, abs=1e-12)
        assert state[3] == pytest.approx(v, rel=1e-9)
        np.testing.assert_allclose(state[[1, 2, 4, 5]], [0.0, 5.0, 0.0, 0.0], atol=1e-12)
    assert v > 0.9  # 2 s at about 0.6 m/s^2


def test_gusty_wind_wrench_is_held_from_the_state_at_the_period_start():
    """Reference: 5 numpy RK4 substeps with the drag of the wind at the period's start (gusts included)."""
    env = make_raw_env(disturbance=DrydenWind(mean_speed=6.0, direction=1.0))
    env.reset(seed=4, options={"scenario": level_scenario()})
    wind = env.unwrapped.disturbance
    constants = QuadrotorParams().dynamics_constants()
    forces = []
    for _ in range(15):
        x, t = env.unwrapped.state.copy(), env.unwrapped.time
        force = wind.drag(0, t, x)
        np.testing.assert_allclose(force, drag_force(x[3:6] - wind.wind(0, t), wind.cda), rtol=1e-12)
        forces.append(force)
        for _ in range(5):
            x = numpy_rk4_step(x, HOVER, constants, 0.02, (*force, 0.0, 0.0, 0.0))
        env.step(HOVER)
        np.testing.assert_allclose(env.unwrapped.state, x, rtol=1e-10, atol=1e-12)
    assert np.ptp(np.array(forces)[:, 2]) > 1e-3  # the gusts (vertical included) changed the force


# --- 4. Airframe mismatch and rotor lag ------------------------------------------------------------


def test_airframe_mismatch_draws_inside_its_ranges():
    mismatch = AirframeMismatch(mass=0.15, inertia=0.1, thrust=0.05, torque=0.02, rotor_time_constant=(0.01, 0.04))
    rng = np.random.default_rng(9)
    draws = []
    for _ in range(3000):
        mismatch.reset(0, rng, None)
        draws.append(airframe_deviations(mismatch, 0))
    draws = np.array(draws)
    bounds = np.array([0.15, 0.1, 0.05, 0.02])
    assert np.all(np.abs(draws[:, :4]) <= bounds)
    assert np.all((draws[:, 4] >= 0.01) & (draws[:, 4] <= 0.04))
    # Uniform in [-r, r] (std r / sqrt 3) and in [lo, hi]; the ends are reached.
    np.testing.assert_allclose(draws[:, :4].std(axis=0) / (bounds / math.sqrt(3)), 1.0, atol=0.05)
    np.testing.assert_allclose(draws[:, :4].mean(axis=0) / bounds, 0.0, atol=0.05)
    np.testing.assert_allclose(np.abs(draws[:, :4]).max(axis=0) / bounds, 1.0, atol=0.01)
    assert draws[:, 4].mean() == pytest.approx(0.025, abs=0.001)
    assert np.all(np.abs(np.corrcoef(draws.T)[np.triu_indices(5, 1)]) < 0.06)


def _vertical_closed_form(thrust, mass, t, z0=5.0):
    """z(t) from rest under a constant thrust, gravity and the linear drag: a0 = thrust / m - g, tau = m / c."""
    a0, tau = thrust / mass - G, mass / LINEAR_DRAG
    return z0 + a0 * tau * (t - tau * (1.0 - math.exp(-t / tau)))


@pytest.mark.parametrize("deviations, thrust_factor, mass", [
    ({"mass": 0.15}, 1.0, 1.15),  # heavier: falls with a = -g 0.15 / 1.15
    ({"thrust": 0.05}, 1.05, 1.0),  # stronger rotors: climbs with a = 0.05 g
])
def test_mismatched_airframe_hovering_at_nominal_thrust_moves_as_the_closed_form(deviations, thrust_factor, mass):
    env = make_raw_env(disturbance=GivenAirframe(**deviations))
    env.reset(options={"scenario": level_scenario()})
    np.testing.assert_array_equal(env.unwrapped._world[AIRFRAME_SLOTS],
                                  [deviations.get(k, 0.0) for k in ("mass", "inertia", "thrust", "torque")] + [0.0])
    for _ in range(5):  # 0.5 s
        _, _, _, _, info = env.step(HOVER)
        t = env.unwrapped.time
        z = env.unwrapped.state[2]
        expected = _vertical_closed_form(G * thrust_factor, mass, t)
        assert z - 5.0 == pytest.approx(expected - 5.0, rel=1e-9)
        assert info["applied_action"][0] == pytest.approx(G * thrust_factor, rel=1e-12)
    acceleration = G * thrust_factor / mass - G
    assert acceleration == pytest.approx(-G * 0.15 / 1.15 if mass > 1 else 0.05 * G)
    assert z - 5.0 == pytest.approx(0.5 * acceleration * 0.5**2, rel=0.01)  # drag costs under 1 % in 0.5 s


def test_library_fixed_airframe_flies_the_given_airframe():
    from shiplanding_env.disturbances import FixedAirframe

    env = make_raw_env(disturbance=FixedAirframe(mass=0.15, rotor_time_constant=0.03))
    env.reset(options={"scenario": level_scenario()})
    np.testing.assert_array_equal(env.unwrapped._world[AIRFRAME_SLOTS], [0.15, 0.0, 0.0, 0.0, 0.03])
    for _ in range(5):
        env.step(HOVER)  # a constant command: the settled rotors deliver it, the lag never shows
    assert env.unwrapped.state[2] - 5.0 == pytest.approx(_vertical_closed_form(G, 1.15, 0.5) - 5.0, rel=1e-9)
    for bad in ({"mass": 0.6}, {"thrust": math.nan}, {"inertia": True}, {"rotor_time_constant": 0.3}):
        with pytest.raises(ValueError, match="FixedAirframe." + next(iter(bad))):
            FixedAirframe(**bad)


def test_inertia_thrust_and_torque_deviations_scale_the_rotations():
    k = 1e-3  # QuadrotorParams.angular_drag
    for axis, torque, deviations, factor, inertia in (
        (1, 0.01, {"inertia": 0.15, "thrust": 0.05}, 1.05, 0.01 * 1.15),  # roll: thrust factor b, inertia
        (3, 0.004, {"inertia": -0.1, "torque": 0.04}, 1.04, 0.02 * 0.9),  # yaw: drag factor d, inertia
    ):
        env = make_raw_env(disturbance=GivenAirframe(**deviations))
        env.reset(options={"scenario": level_scenario()})
        command = HOVER.copy()
        command[axis] = torque
        for _ in range(3):
            _, _, _, _, info = env.step(command)
        applied = torque * factor
        assert info["applied_action"][axis] == pytest.approx(applied, rel=1e-9)
        rate = applied / k * (1.0 - math.exp(-k * env.unwrapped.time / inertia))
        assert env.unwrapped.state[8 + axis] == pytest.approx(rate, rel=1e-7)


def test_rotor_saturation_uses_the_nominal_mixer():
    """The mixer (and its rotor-speed limits) is the nominal one; the true rotors then give 1 + thrust dev."""
    env = make_raw_env(disturbance=GivenAirframe(thrust=0.05))
    env.reset(options={"scenario": level_scenario()})
    _, _, _, _, info = env.step(np.array([100.0, 0.0, 0.0, 0.0]))
    nominal_max = QuadrotorParams().input_box()[1][0]
    assert info["applied_action"][0] == pytest.approx(nominal_max * 1.05, rel=1e-12)


def _lag_means(commands, tau, period=0.1):
    """Closed-form mean of a first-order lag over each period, the command held over it, starting at rest
    on the first command: u + (r0 - u) tau / T (1 - e^(-T / tau)), ending at u + (r0 - u) e^(-T / tau)."""
    r, means = commands[0], []
    for u in commands:
        means.append(u + (r - u) * tau / period * (1.0 - math.exp(-period / tau)))
        r = u + (r - u) * math.exp(-period / tau)
    return np.array(means)


@pytest.mark.parametrize("substeps", [1, 5, 13])
def test_rotor_lag_mean_over_the_period_is_the_exact_first_order_mean(substeps):
    tau = 0.04
    env = make_raw_env(disturbance=GivenAirframe(tau=tau), substeps=substeps)
    env.reset(options={"scenario": level_scenario()})
    thrusts = [9.81, 12.0, 12.0, 8.0, 8.0, 10.0]
    roll_torques = [0.0, 0.01, 0.01, -0.01, 0.0, 0.0]
    applied = []
    for f, tx in zip(thrusts, roll_torques):
        _, _, _, _, info = env.step(np.array([f, tx, 0.0, 0.0]))
        applied.append(info["applied_action"])
    applied = np.array(applied)
    # The first period of an episode delivers the command at once (the rotors start settled on it).
    np.testing.assert_allclose(applied[:, 0], _lag_means(thrusts, tau), rtol=1e-12)
    np.testing.assert_allclose(applied[:, 1], _lag_means(roll_torques, tau), rtol=1e-9, atol=1e-15)
    assert applied[1, 0] == pytest.approx(12.0 + (9.81 - 12.0) * 0.4 * (1.0 - math.exp(-2.5)), rel=1e-12)
    # A new episode starts with settled rotors again (nothing carries over from the last one).
    env.reset(options={"scenario": level_scenario()})
    _, _, _, _, info = env.step(np.array([9.81, 0.0, 0.0, 0.0]))
    assert info["applied_action"][0] == pytest.approx(9.81, rel=1e-12)


def test_instant_rotors_deliver_the_command_exactly():
    env = make_raw_env(disturbance=GivenAirframe(tau=0.0))
    env.reset(options={"scenario": level_scenario()})
    for f in (9.81, 12.0, 8.0):
        _, _, _, _, info = env.step(np.array([f, 0.0, 0.0, 0.0]))
        assert info["applied_action"][0] == pytest.approx(f, rel=1e-14)


def test_shiplanding_v0_has_the_nominal_airframe_and_no_sensor_key():
    env = gym.make("ShipLanding-v0")
    env.reset(seed=0)
    np.testing.assert_array_equal(env.unwrapped._world[AIRFRAME_SLOTS], np.zeros(5))
    assert env.unwrapped._world[W_SENSOR_KEY] == 0.0
    _, _, _, _, info = env.step(HOVER)
    np.testing.assert_allclose(info["applied_action"], HOVER, rtol=1e-14, atol=1e-15)
    native = gym.make_vec("ShipLanding-v0", num_envs=2, vectorization_mode="vector_entry_point")
    native.reset(seed=0)
    np.testing.assert_array_equal(native.unwrapped._worlds[:, AIRFRAME_SLOTS], np.zeros((2, 5)))
    np.testing.assert_array_equal(native.unwrapped._worlds[:, W_SENSOR_KEY], np.zeros(2))


def test_sensor_world_writes_the_drawn_airframe_and_a_key():
    env = gym.make("ShipLanding-Sensors-v0")
    keys = set()
    for seed in range(5):
        env.reset(seed=seed)
        world = env.unwrapped._world
        mismatch = env.unwrapped.disturbance.parts[1]
        np.testing.assert_array_equal(world[AIRFRAME_SLOTS], mismatch.airframe(0))
        assert np.all(np.abs(world[AIRFRAME_SLOTS][:4]) <= [0.15, 0.15, 0.05, 0.05])
        assert 0.0 <= world[AIRFRAME_SLOTS][4] <= 0.04
        key = world[W_SENSOR_KEY]
        assert 1 <= key < KEY_LIMIT and key == int(key)
        keys.add(key)
    assert len(keys) == 5


@pytest.mark.parametrize("kwargs, name", [
    ({"mass": -0.1}, "mass"), ({"inertia": 0.6}, "inertia"), ({"thrust": math.nan}, "thrust"),
    ({"torque": True}, "torque"), ({"mass": "0.1"}, "mass"),
    ({"rotor_time_constant": (0.04, 0.0)}, "rotor_time_constant"),
    ({"rotor_time_constant": (-0.01, 0.02)}, "rotor_time_constant"),
    ({"rotor_time_constant": (0.0, math.nan)}, "rotor_time_constant"),
    ({"rotor_time_constant": (0.0, 0.3)}, "rotor_time_constant"),
    ({"rotor_time_constant": 0.02}, "rotor_time_constant"),
])
def test_airframe_mismatch_refuses_bad_ranges(kwargs, name):
    with pytest.raises(ValueError, match=f"AirframeMismatch.{name}"):
        AirframeMismatch(**kwargs)


def test_airframe_hook_refuses_an_impossible_airframe():
    with pytest.raises(ValueError, match="airframe"):
        airframe_deviations(GivenAirframe(mass=-1.0), 0)
    with pytest.raises(ValueError, match="airframe"):
        airframe_deviations(GivenAirframe(tau=-0.01), 0)
    with pytest.raises(ValueError, match="more than one part"):
        Disturbances(GivenAirframe(mass=0.1), GivenAirframe(thrust=0.1)).airframe(0)


# --- 5. Counter-based noise ---------------------------------------------------------------------


def _normals(key, count, start=0):
    key = np.uint64(key)
    return np.array([sim.noise_normal(key, np.uint64(i)) for i in range(start, start + count)])


def test_counter_based_normal_noise_is_standard_normal_white_and_keyed():
    n = 200_000
    a = _normals(0x1234_5678_9ABC, n)
    assert abs(a.mean()) < 0.01
    assert a.std() == pytest.approx(1.0, rel=0.01)
    assert stats.kstest(a, "norm").pvalue > 1e-3
    assert abs(np.corrcoef(a[:-1], a[1:])[0, 1]) < 0.01
    assert abs(np.corrcoef(a[:-64], a[64:])[0, 1]) < 0.01  # NOISE_STRIDE apart: the same field, next sample
    assert stats.kurtosis(a) == pytest.approx(0.0, abs=0.05)
    for other in (0x1234_5678_9ABD, 0x1234_5678_9ABC ^ 0xB1A5B1A5B1A5B1A5, 7):  # next key, the bias key, another
        b = _normals(other, n)
        assert abs(np.corrcoef(a, b)[0, 1]) < 0.01
    # Deterministic: the same key and index give the same number, wherever it is asked for.
    again = _normals(0x1234_5678_9ABC, 100, start=5000)
    np.testing.assert_array_equal(again, a[5000:5100])
    u = np.array([sim.noise_uniform(np.uint64(99), np.uint64(i)) for i in range(50_000)])
    assert u.min() > 0.0 and u.max() < 1.0
    assert stats.kstest(u, "uniform").pvalue > 1e-3


# --- 6. The sensor observation --------------------------------------------------------------------

# Sensor fields that are the deck observation's fields (sensor index -> deck index).
SAME_AS_DECK = {**{i: i for i in range(12)}, 16: 12, 17: 13, 18: 14, 19: 15, 20: 22}


def test_sensor_layout():
    assert SENSORS.size == SENSOR_FIELDS == 21
    for s, d in SAME_AS_DECK.items():
        assert SENSORS.fields[s].name == PRIVILEGED_DECK.fields[d].name
    assert SENSORS.names[12:16] == ("vx", "vy", "vz", "altitude")
    assert len(SensorModel().noise_array()) == len(SensorModel().bias_array()) == SENSOR_FIELDS
    assert "time_to_peak" not in SENSORS.names and "hs" not in SENSORS.names


def test_exact_sensors_observe_the_truth_of_the_deck_observation():
    """Same seed and actions, wind and mismatch included: the exact sensors give the deck observation's
    values, and the flights are identical (the sensor stream moves neither scenario nor disturbance)."""
    deck = make_raw_env(**_sea_state_kwargs(disturbance=_wind_and_mismatch(), observation="deck"))
    exact = make_raw_env(**_sea_state_kwargs(disturbance=_wind_and_mismatch(), observation="sensors",
                                             sensors=SensorModel.exact()))
    rng = np.random.default_rng(0)
    compared = 0
    for episode in range(3):
        seed = 21 if episode == 0 else None
        o_d, i_d = deck.reset(seed=seed)
        o_s, i_s = exact.reset(seed=seed)
        assert i_d["scenario"] == i_s["scenario"]
        for _ in range(40):
            state = exact.unwrapped.state
            for s, d in SAME_AS_DECK.items():
                assert o_s[s] == pytest.approx(o_d[d], abs=1e-6), SENSORS.names[s]
            np.testing.assert_allclose(o_s[12:15], state[3:6].astype(np.float32), atol=1e-6)
            assert o_s[15] == pytest.approx(np.float32(state[2]), abs=1e-6)
            compared += 1
            action = _torque_actions(rng, 1)[0]
            o_d, _, te_d, _, _ = deck.step(action)
            o_s, _, te_s, _, _ = exact.step(action)
            np.testing.assert_array_equal(exact.unwrapped.state, deck.unwrapped.state)
            assert te_d == te_s
            if te_d:
                break
    assert compared > 60


def test_deck_broadcast_is_late_by_the_latency():
    latency = 0.25  # not a multiple of the control period
    env = make_raw_env(**_sea_state_kwargs(observation="sensors",
                                           sensors=dataclasses.replace(SensorModel.exact(), deck_latency=latency)))
    obs, _ = env.reset(seed=5)
    deck = env.unwrapped.scenario.deck
    assert not deck.is_single_wave_float  # an RAO deck: it rolls and pitches too
    lag_shows = 0
    for _ in range(30):
        t = env.unwrapped.time
        late, now = deck.motion(t - latency), deck.motion(t)
        np.testing.assert_allclose(obs[16:20], late[[0, 1, 3, 4]], atol=1e-6)
        # The pad-relative position and velocity are measured now, not broadcast.
        assert obs[2] == pytest.approx(env.unwrapped.state[2] - deck.height(t), abs=1e-5)
        lag_shows += abs(late[0] - now[0]) > 1e-3
        obs, *_ = env.step(HOVER)
    assert lag_shows > 10


def _hover_residuals(sensors, episodes, steps, scenario):
    """Noisy minus exact observations of a quad hovering over a still vessel, per episode."""
    truth_model = dataclasses.replace(SensorModel.exact(), deck_latency=sensors.deck_latency)
    noisy, truth = make_raw_env(observation="sensors", sensors=sensors), make_raw_env(observation="sensors",
                                                                                      sensors=truth_model)
    noisy.reset(seed=8, options={"scenario": scenario})
    truth.reset(seed=8, options={"scenario": scenario})
    residuals = []
    for episode in range(episodes):
        if episode:
            noisy.reset(options={"scenario": scenario})
            truth.reset(options={"scenario": scenario})
        rows = []
        for _ in range(steps):
            o_n, *_ = noisy.step(HOVER)
            o_t, *_ = truth.step(HOVER)
            rows.append(o_n.astype(np.float64) - o_t)
        residuals.append(rows)
    return np.array(residuals)  # (episodes, steps, fields)


def test_sensor_noise_has_the_model_levels_and_a_constant_bias_per_episode():
    model = SensorModel()
    episodes, steps = 6, 400
    res = _hover_residuals(model, episodes, steps, level_scenario(vessel_velocity=(0.0, 0.0)))
    bias = res.mean(axis=1)  # (episodes, fields)
    noise = (res - bias[:, None, :]).reshape(-1, SENSOR_FIELDS)
    np.testing.assert_allclose(noise.std(axis=0) / model.noise_array(), 1.0, atol=0.1)
    tolerance = 4.5 * model.noise_array() / math.sqrt(steps)
    # No bias on the position, velocity, altitude, deck and rangefinder readings.
    unbiased = np.r_[0:6, 12:21]
    assert np.all(np.abs(bias[:, unbiased]) < tolerance[unbiased])
    # Attitude and rates: a bias that is the same over an episode (both halves agree) and new in the next one.
    halves = res[:, : steps // 2].mean(axis=1), res[:, steps // 2:].mean(axis=1)
    biased = np.r_[6:12]
    assert np.all(np.abs(halves[0][:, biased] - halves[1][:, biased]) < 1.5 * tolerance[biased])
    assert np.all(np.ptp(bias[:, biased], axis=0) > 3 * tolerance[biased])
    assert np.abs(bias[:, biased]).max() < 5 * 0.005


def test_sensor_bias_level_over_many_episodes():
    """At reset the level quad's true attitude and rates are zero: the reading is bias + noise, whose std
    over episodes is sqrt(bias^2 + noise^2); the other readings have the noise alone."""
    model = SensorModel()
    scenario = level_scenario(vessel_velocity=(0.0, 0.0))
    env = make_raw_env(observation="sensors")
    truth = make_raw_env(observation="sensors", sensors=dataclasses.replace(ZERO_SENSORS, deck_latency=0.1))
    o_t, _ = truth.reset(options={"scenario": scenario})
    env.reset(seed=3, options={"scenario": scenario})
    readings = np.array([env.reset(options={"scenario": scenario})[0] for _ in range(1500)], dtype=np.float64)
    expected = np.sqrt(model.noise_array() ** 2 + model.bias_array() ** 2)
    np.testing.assert_allclose((readings - o_t).std(axis=0) / expected, 1.0, atol=0.08)
    np.testing.assert_allclose(o_t[6:12], 0.0, atol=0.0)


def test_sensor_observation_is_the_keyed_counter_noise():
    """Sample n's field j is truth + noise_j N(key, 64 n + j) + bias_j N(key ^ salt, j), key the world's."""
    model = SensorModel()
    noise, bias = model.noise_array(), model.bias_array()
    env = make_raw_env(observation="sensors")
    truth = make_raw_env(observation="sensors", sensors=dataclasses.replace(ZERO_SENSORS, deck_latency=0.1))
    env.reset(seed=1, options={"scenario": level_scenario()})
    key = np.uint64(env.unwrapped._world[W_SENSOR_KEY])
    bias_key = key ^ np.uint64(0xB1A5B1A5B1A5B1A5)
    # The same seed again, the true yaw put where the biased reading sits 0.5 mrad below pi: the noise wraps it
    # (the true yaw itself may be past pi and read wrapped to about -pi).
    yaw = math.pi - 0.0005 - bias[8] * sim.noise_normal(bias_key, np.uint64(8))
    scenario = level_scenario(vessel_velocity=(0.0, 0.0), quad_attitude=(0.0, 0.0, yaw))
    o_n, _ = env.reset(seed=1, options={"scenario": scenario})
    assert env.unwrapped._world[W_SENSOR_KEY] == float(key)
    o_t, _ = truth.reset(options={"scenario": scenario})
    wrapped = 0
    for sample in range(12):
        for j in range(SENSOR_FIELDS):
            value = (float(o_t[j]) + noise[j] * sim.noise_normal(key, np.uint64(sim.NOISE_STRIDE * sample + j))
                     + bias[j] * sim.noise_normal(bias_key, np.uint64(j)))
            if j == 8:
                wrapped += abs(value) >= math.pi
                value = (value + math.pi) % (2 * math.pi) - math.pi
            assert o_n[j] == pytest.approx(value, abs=2e-6), (sample, SENSORS.names[j])
        o_n, *_ = env.step(HOVER)
        o_t, *_ = truth.step(HOVER)
    assert 0 < wrapped < 12  # the yaw reading was wrapped after the noise, and not always


def test_same_seed_same_sensor_readings_and_other_seeds_other_noise():
    def run(seed):
        env = gym.make("ShipLanding-Sensors-v0")
        rng = np.random.default_rng(0)
        out = [env.reset(seed=seed)[0]]
        for _ in range(60):
            obs, _, terminated, truncated, _ = env.step(_torque_actions(rng, 1, sink=0.2)[0])
            out.append(obs)
            if terminated or truncated:
                out.append(env.reset()[0])
        return np.array(out)

    first = run(12)
    np.testing.assert_array_equal(first, run(12))
    other = run(13)
    assert not np.array_equal(first[0], other[0])


@pytest.mark.parametrize("plain, sensed", [("ShipLanding-v0", "ShipLanding-Sensors-v0"),
                                           ("ShipLanding-SeaState-v0", "ShipLanding-SeaState-Sensors-v0")])
def test_sensors_do_not_change_the_scenarios_drawn(plain, sensed):
    envs = {name: gym.make(name) for name in (plain, sensed)}
    exact_deck = make_raw_env(**(_sea_state_kwargs() if "SeaState" in plain else {}), observation="sensors",
                              sensors=SensorModel.exact())
    for seed in (0, 5):
        scenarios = {name: [env.reset(seed=seed)[1]["scenario"]] + [env.reset()[1]["scenario"] for _ in range(2)]
                     for name, env in envs.items()}
        no_wind = [exact_deck.reset(seed=seed)[1]["scenario"]] + [exact_deck.reset()[1]["scenario"] for _ in range(2)]
        assert scenarios[plain] == scenarios[sensed] == no_wind


# --- 7. Single env == native vector env ---------------------------------------------------------


@pytest.mark.parametrize("env_id", ["ShipLanding-SeaState-Sensors-v0", "ShipLanding-Sensors-v0"])
def test_native_vector_env_equals_single_envs_bitwise(env_id):
    n, seed = 3, 40
    singles = [gym.make(env_id) for _ in range(n)]
    native = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point")
    obs = np.array([env.reset(seed=seed + i)[0] for i, env in enumerate(singles)])
    obs_n, _ = native.reset(seed=seed)
    np.testing.assert_array_equal(obs_n, obs)
    restart = np.zeros(n, dtype=bool)
    rng = np.random.default_rng(6)
    ends = np.zeros(n, dtype=int)
    for _ in range(120):
        actions = _torque_actions(rng, n, sink=0.35)
        rows = []
        for i, env in enumerate(singles):
            if restart[i]:  # next-step autoreset, as Gymnasium's vector envs do
                rows.append((env.reset()[0], 0.0, False, False))
            else:
                o, r, te, tr, _ = env.step(actions[i])
                rows.append((o, r, te, tr))
        o_n, r_n, te_n, tr_n, _ = native.step(actions)
        np.testing.assert_array_equal(o_n, np.array([r[0] for r in rows]))
        np.testing.assert_array_equal(r_n, np.array([r[1] for r in rows]))
        np.testing.assert_array_equal(te_n, [r[2] for r in rows])
        np.testing.assert_array_equal(tr_n, [r[3] for r in rows])
        np.testing.assert_array_equal(native.unwrapped.states, np.array([e.unwrapped.state for e in singles]))
        restart = te_n | tr_n
        ends += restart
    assert ends.min() >= 2  # every env went through autoresets
    for i, env in enumerate(singles):
        np.testing.assert_array_equal(native.unwrapped._worlds[i, AIRFRAME_SLOTS],
                                      env.unwrapped._world[AIRFRAME_SLOTS])
        assert native.unwrapped._worlds[i, W_SENSOR_KEY] == env.unwrapped._world[W_SENSOR_KEY]
        assert native.unwrapped.scenario(i) == env.unwrapped.scenario


# --- 8. Briefing and bad input ------------------------------------------------------------------


def test_sensor_mode_briefing_withholds_the_sea():
    model = SensorModel(deck_latency=0.2)
    env = make_raw_env(observation="sensors", sensors=model)
    with pytest.raises(RuntimeError, match="reset"):
        env.briefing()
    env.reset(seed=0)
    briefing = env.briefing()
    assert briefing.scenario is None and briefing.reference_altitude is None
    assert briefing.sensors is env.sensors and briefing.sensors == model
    assert briefing.observation == "sensors"
    assert briefing.quadrotor == QuadrotorParams()  # the nominal one, whatever flies
    assert briefing.pad_radius == env.scenario.vessel.pad_radius
    with pytest.raises(ValueError, match="true scenario"):
        briefing.require_scenario("NMPC")
    registered = gym.make("ShipLanding-SeaState-Sensors-v0")
    registered.reset(seed=1)
    assert registered.unwrapped.briefing().sensors == SensorModel()
    assert gym.make("ShipLanding-SeaState-v0").unwrapped.sensors is None


def test_the_briefing_hands_over_the_vessels_log_of_its_broadcast():
    """300 s of the deck broadcast before t = 0, as the observation gives it: row j arrived at -(n - j) Ts,
    ``deck_latency`` old, with the broadcast's noise; its own stream, so the episode is the same without it."""
    sensors = SensorModel(deck_latency=0.2)
    env = make_raw_env(observation="sensors", sensors=sensors, scenario_sampler="sea-states")
    obs, _ = env.reset(seed=4)
    log = env.briefing().deck_history
    assert log.shape == (3000, 4) and not log.flags.writeable
    deck = env.scenario.deck
    truth = np.array([deck.motion(-(3000 - j) * 0.1 - 0.2)[[0, 1, 3, 4]] for j in range(3000)])
    error = log - truth
    np.testing.assert_allclose(error.std(axis=0), [0.02, 0.05, 0.0035, 0.0035], rtol=0.06)
    assert np.all(np.abs(error.mean(axis=0)) < 4 * error.std(axis=0) / np.sqrt(3000))
    assert abs(np.corrcoef(error[:-1, 0], error[1:, 0])[0, 1]) < 0.06  # white
    np.testing.assert_array_equal(env.briefing().deck_history, log)  # the same log on every call
    exact = make_raw_env(observation="sensors", sensors=dataclasses.replace(ZERO_SENSORS, deck_latency=0.2),
                         scenario_sampler="sea-states")
    exact.reset(seed=4)
    np.testing.assert_allclose(exact.briefing().deck_history, truth, atol=1e-12)
    short = make_raw_env(observation="sensors", sensors=dataclasses.replace(sensors, deck_history=0.0),
                         scenario_sampler="sea-states")
    short_obs, _ = short.reset(seed=4)
    assert short.briefing().deck_history.shape == (0, 4)
    np.testing.assert_array_equal(short_obs, obs)  # the log draws no number of the episode's streams
    env.reset(seed=5)
    assert not np.array_equal(env.briefing().deck_history, log)
    privileged = make_raw_env()
    privileged.reset(seed=0)
    assert privileged.briefing().deck_history is None


def test_sensor_world_ids():
    for name in ("ShipLanding-Sensors-v0", "ShipLanding-Sensors-Attitude-v0", "ShipLanding-SeaState-Sensors-v0",
                 "ShipLanding-SeaState-Sensors-Attitude-v0"):
        kwargs = shiplanding_env.ENV_IDS[name]
        assert kwargs["observation"] == "sensors"
        env = gym.make(name)
        assert env.observation_space.shape == (21,)
        parts = env.unwrapped.disturbance.parts
        assert isinstance(parts[0], DrydenWind) and isinstance(parts[1], AirframeMismatch)
        assert parts[0].mean_speed == (0.0, 5.0) and parts[0].turbulence
        assert parts[1].ranges == {"mass": 0.15, "inertia": 0.15, "thrust": 0.05, "torque": 0.05}
        assert parts[1].rotor_time_constant == (0.0, 0.04)
        assert ("SeaState" in name) == (kwargs.get("scenario_sampler") == "sea-states")
        assert ("Attitude" in name) == (kwargs.get("action_mode") == "attitude")


@pytest.mark.parametrize("kwargs, match", [
    ({"attitude": -1}, "SensorModel.attitude"), ({"velocity": math.nan}, "SensorModel.velocity"),
    ({"altitude": math.inf}, "SensorModel.altitude"), ({"body_rate": "0.1"}, "SensorModel.body_rate"),
    ({"deck_latency": 1.5}, "SensorModel.deck_latency"), ({"deck_latency": -0.1}, "SensorModel.deck_latency"),
    ({"gear_clearance": True}, "SensorModel.gear_clearance"), ({"deck_history": -1.0}, "SensorModel.deck_history"),
    ({"deck_history": 4000.0}, "SensorModel.deck_history"), ({"deck_history": math.nan}, "SensorModel.deck_history"),
])
def test_sensor_model_refuses_bad_values(kwargs, match):
    with pytest.raises(ValueError, match=match):
        SensorModel(**kwargs)


def test_sensor_model_edges_and_env_arguments():
    assert SensorModel(deck_latency=MAX_LATENCY).deck_latency == 1.0
    doubled = SensorModel().scaled(2.0)
    np.testing.assert_allclose(doubled.noise_array(), 2 * SensorModel().noise_array())
    assert doubled.deck_latency == SensorModel().deck_latency
    with pytest.raises(ValueError, match="factor"):
        SensorModel().scaled(-1.0)
    np.testing.assert_array_equal(SensorModel.exact().noise_array(), np.zeros(SENSOR_FIELDS))
    with pytest.raises(ValueError, match="'paper'"):
        make_raw_env(sensors=SensorModel())
    with pytest.raises(ValueError, match="'deck'"):
        make_raw_env(observation="deck", sensors=SensorModel())
    with pytest.raises(ValueError, match="SensorModel"):
        make_raw_env(observation="sensors", sensors={"attitude": 0.1})
    with pytest.raises(ValueError, match="observation"):
        make_raw_env(observation="camera")


@pytest.mark.parametrize("kwargs, name", [
    ({"mean_speed": -1.0}, "mean_speed"), ({"mean_speed": (4.0, 2.0)}, "mean_speed"),
    ({"mean_speed": 31.0}, "mean_speed"), ({"mean_speed": math.nan}, "mean_speed"),
    ({"mean_speed": "calm"}, "mean_speed"), ({"mean_speed": (1.0, 2.0, 3.0)}, "mean_speed"),
    ({"direction": math.nan}, "direction"), ({"direction": "north"}, "direction"),
    ({"cda": (0.04, 0.04)}, "cda"), ({"cda": (0.04, -0.01, 0.08)}, "cda"), ({"cda": (0.04, 0.04, math.nan)}, "cda"),
    ({"cda": 2.0}, "cda"),
    ({"altitude": 0.0}, "altitude"), ({"altitude": -3.0}, "altitude"), ({"altitude": 400.0}, "altitude"),
    ({"altitude": math.nan}, "altitude"), ({"turbulence": "yes"}, "turbulence"),
])
def test_dryden_wind_refuses_bad_arguments(kwargs, name):
    with pytest.raises(ValueError, match=f"DrydenWind.{name}"):
        DrydenWind(**kwargs)


@pytest.mark.parametrize("kwargs, name", [
    ({"cda": None}, "cda"), ({"cda": "abc"}, "cda"), ({"cda": [[0.04, 0.04, 0.08]]}, "cda"),
    ({"mean_speed": True}, "mean_speed"), ({"direction": True}, "direction"),
])
def test_dryden_wind_refuses_malformed_arguments_by_name(kwargs, name):
    with pytest.raises(ValueError, match=f"DrydenWind.{name}"):
        DrydenWind(**kwargs)


def test_sensor_model_is_where_the_env_error_points():
    assert shiplanding_env.SensorModel is SensorModel


def test_dryden_wind_draws_speed_and_direction_per_episode():
    wind = DrydenWind(mean_speed=(1.0, 3.0), direction=None, turbulence=False)
    rng = np.random.default_rng(0)
    speeds, headings = [], []
    for _ in range(400):
        wind.reset(0, rng, None)
        mean = wind.wind(0, 1.0)
        speeds.append(np.hypot(*mean[:2]))
        headings.append(math.atan2(mean[1], mean[0]))
        assert mean[2] == 0.0
    assert 1.0 <= min(speeds) and max(speeds) <= 3.0
    assert np.mean(speeds) == pytest.approx(2.0, abs=0.1)
    assert np.histogram(headings, bins=4, range=(-math.pi, math.pi))[0].min() > 70  # all directions
    calm = DrydenWind(mean_speed=0.0)
    calm.reset(0, rng, None)
    np.testing.assert_array_equal(calm.wind(0, 2.0), np.zeros(3))


def test_numpy_numbers_are_numbers():
    assert SensorModel(attitude=np.float32(0.01), deck_latency=np.int64(0)).attitude == pytest.approx(0.01)
    assert DrydenWind(mean_speed=np.float64(3.0), altitude=np.float32(3.0), direction=np.int64(1)).direction == 1.0


def test_the_sensor_and_tier_worlds_call_no_disturbance_hook_per_step():
    """The wind, its gusts and the airframe are world data the compiled step reads: a Sensors id and a tier id call
    no disturbance hook per step, while a disturbance of one's own is called for the hooks it overrides (and its
    wrench adds to the wind's drag)."""
    from shiplanding_env.disturbances import ConstantWind, ObservationNoise

    for env_id in ("ShipLanding-Sensors-v0", "ShipLanding-Calm-v1"):
        assert gym.make(env_id).unwrapped._per_step == frozenset()
    assert Disturbances(DrydenWind(), AirframeMismatch()).per_step() == frozenset()
    assert Disturbances(DrydenWind(), ConstantWind((0.3, 0.0, 0.0))).per_step() == {"wrench"}
    assert ObservationNoise(0.1).per_step() == {"observation"}
    # A steady push on top of a steady wind: the two forces add (a hovering quad at rest, the first period).
    for push in ((0.0, 0.0, 0.0), (0.3, -0.2, 0.0)):
        env = make_raw_env(disturbance=Disturbances(DrydenWind(mean_speed=5.0, direction=0.0, turbulence=False),
                                                    ConstantWind(push)))
        env.reset(options={"scenario": level_scenario()})
        env.step(HOVER)
        np.testing.assert_allclose(env.unwrapped._wrench[:3], np.array([0.6125, 0.0, 0.0]) + push, atol=1e-12)
