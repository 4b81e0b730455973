"""Irregular seas from spectra (shiplanding_env.spectra), tested as an oceanographer would test a wave
generator: the spectra against closed forms and a second published parameterisation, the spreading
function against its integral and moments, and synthesised records through the usual analysis (4 std
for Hs, a Welch PSD for the peak period, the energy-weighted circular mean for the direction)."""

import math

import numpy as np
import pytest
from scipy import integrate, signal, stats
from scipy.special import gamma as gamma_function

from shiplanding_env.params import GRAVITY
from shiplanding_env.sea import MonochromaticWave, PointFloatDeck, Vessel, WaveComponents, pack_world
from shiplanding_env.spectra import (
    BREAKING_STEEPNESS,
    KINDS,
    SEA_STATES,
    SeaSpectrum,
    SpectralComponents,
    SpectralSea,
    components_from_uniform_rows,
    cos2s_normalisation,
    cos2s_spreading,
    density_rows,
    dnv_gamma,
    jonswap,
    pierson_moskowitz,
    sea_state,
)

HS, TP = 1.0, 8.0
WP = 2 * math.pi / TP


def record(c: SpectralComponents, t: np.ndarray, x: float = 0.0, y: float = 0.0) -> np.ndarray:
    """Elevation at a wave staff at (x, y), straight from the component arrays (not the module's own code)."""
    return np.cos(np.outer(t, -c.omega) + (c.kx * x + c.ky * y + c.phase)) @ c.amplitude


def m0(density, *args) -> float:
    return integrate.quad(density, 0.0, 60.0 * WP, args=args, points=[0.5 * WP, WP, 2 * WP], limit=400)[0]


# --- spectral densities -------------------------------------------------------------------------------------

def test_pierson_moskowitz_closed_forms():
    assert m0(pierson_moskowitz, HS, TP) == pytest.approx(HS**2 / 16, rel=1e-3)
    w = np.linspace(0.3 * WP, 3 * WP, 200001)
    assert w[np.argmax(pierson_moskowitz(w, HS, TP))] == pytest.approx(WP, rel=1e-4)
    # the cumulative energy below omega is exactly exp(-5/4 (omega_p / omega)^4)
    cum = integrate.quad(pierson_moskowitz, 0.0, 1.3 * WP, args=(HS, TP))[0] / (HS**2 / 16)
    assert cum == pytest.approx(math.exp(-1.25 / 1.3**4), rel=1e-6)
    assert pierson_moskowitz(0.0, HS, TP) == 0.0 and pierson_moskowitz(1e-300, HS, TP) == 0.0


def test_pierson_moskowitz_matches_the_ittc_two_parameter_form():
    """ITTC (1978) two-parameter spectrum, 173 Hs^2 T1^-4 w^-5 exp(-691 T1^-4 w^-4) with T1 = 0.772 Tp: an
    independent, rounded-coefficient writing of the same spectrum."""
    t1 = 0.772 * TP
    w = np.linspace(0.5 * WP, 4 * WP, 2000)
    ittc = 173 * HS**2 / t1**4 * w**-5 * np.exp(-691 / (t1**4 * w**4))
    ours = pierson_moskowitz(w, HS, TP)
    assert np.max(np.abs(ours - ittc)) < 3e-3 * ours.max()


@pytest.mark.parametrize("gamma, tolerance", [(1.0, 1e-3), (2.0, 3e-3), (3.3, 3e-3), (5.0, 3e-3), (7.0, 2e-2)])
def test_jonswap_m0_with_the_dnv_normalisation(gamma, tolerance):
    """A_gamma = 1 - 0.287 ln gamma is approximate: m0/(Hs^2/16) is 0.998 at 2, 1.0022 at 3.3, 0.982 at 7."""
    assert m0(jonswap, HS, TP, gamma) == pytest.approx(HS**2 / 16, rel=tolerance)


def test_jonswap_shape():
    w = np.linspace(0.3 * WP, 3 * WP, 200001)
    assert w[np.argmax(jonswap(w, HS, TP))] == pytest.approx(WP, rel=1e-4)
    np.testing.assert_allclose(jonswap(w, HS, TP, 1.0), pierson_moskowitz(w, HS, TP), rtol=1e-12)
    # gamma is the peak ratio to the PM of the same scale, sigma 0.07 below and 0.09 above the peak
    scale = 1 - 0.287 * math.log(3.3)
    ratio = [jonswap(x * WP, HS, TP) / (scale * pierson_moskowitz(x * WP, HS, TP)) for x in (1.0, 0.93, 1.09)]
    np.testing.assert_allclose(ratio, [3.3, 3.3 ** math.exp(-0.5), 3.3 ** math.exp(-0.5)], rtol=1e-12)
    assert SeaSpectrum(HS, TP).density(w[::1000]) == pytest.approx(jonswap(w[::1000], HS, TP))
    assert SeaSpectrum(HS, TP, kind="pierson-moskowitz").density(WP) == pierson_moskowitz(WP, HS, TP)


def test_dnv_gamma():
    assert dnv_gamma(1.0, 3.0) == 5.0 and dnv_gamma(1.0, 8.0) == 1.0
    assert dnv_gamma(1.0, 3.6) == 5.0 and dnv_gamma(1.0, 3.61) == pytest.approx(5.0, rel=2e-2)
    assert dnv_gamma(1.0, 4.3) == pytest.approx(math.exp(5.75 - 1.15 * 4.3))
    assert dnv_gamma(4.0, 10.0) == pytest.approx(1.0)


# --- directional spreading ----------------------------------------------------------------------------------

@pytest.mark.parametrize("s", [0.5, 1.0, 2.5, 10.0, 75.0, 1000.0])
def test_cos2s_integrates_to_one(s):
    total = integrate.quad(cos2s_spreading, -math.pi, math.pi, args=(0.3, s), points=[0.3], limit=200)[0]
    assert total == pytest.approx(1.0, rel=1e-9)
    if s < 100:  # the closed form, straight from gamma functions
        assert cos2s_normalisation(s) == pytest.approx(
            gamma_function(s + 1) ** 2 * 2 ** (2 * s - 1) / (math.pi * gamma_function(2 * s + 1)), rel=1e-12)


def test_cos2s_draws_follow_the_density():
    """Offsets drawn by inverse CDF: KS against the closed-form CDF of s = 2, and the first circular moment
    E[cos(theta - theta_mean)] = s / (s + 1) of the default s = 10."""
    c = SeaSpectrum(HS, TP, spreading=2.0, mean_direction=0.0).draw_components(4096, np.random.default_rng(3))

    def cdf(d):
        return 4 / (3 * math.pi) * (1.5 * (d + math.pi) + 2 * np.sin(d) + np.sin(2 * d) / 4) / 4

    assert stats.kstest(c.direction, cdf).pvalue > 0.01
    c = SeaSpectrum(HS, TP, mean_direction=1.0).draw_components(4096, np.random.default_rng(4))
    assert np.mean(np.cos(c.direction - 1.0)) == pytest.approx(10 / 11, abs=0.01)


@pytest.mark.parametrize("mean_deg", [170.0, -170.0, 180.0, 35.0])
def test_energy_weighted_mean_direction(mean_deg):
    rng = np.random.default_rng(11)
    spectrum = SeaSpectrum(HS, TP, mean_direction=math.radians(mean_deg))
    draws = [spectrum.draw_components(64, rng) for _ in range(30)]
    theta = np.concatenate([c.direction for c in draws])
    energy = np.concatenate([c.amplitude**2 for c in draws])
    mean = math.atan2(np.sum(energy * np.sin(theta)), np.sum(energy * np.cos(theta)))
    error = math.degrees((mean - math.radians(mean_deg) + math.pi) % (2 * math.pi) - math.pi)
    assert abs(error) < 3.0
    assert np.all((theta >= -math.pi) & (theta <= math.pi))


def test_long_crested_sea():
    c = SeaSpectrum(HS, TP, mean_direction=2.0, spreading=None).draw_components(64, np.random.default_rng(0))
    np.testing.assert_allclose(c.direction, 2.0, rtol=0, atol=1e-12)


# --- synthesis ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("kind", KINDS)
def test_record_hs_is_four_std(kind):
    """One realisation, M = 64, 3 h at 0.5 s at a wave staff off the origin: 4 std = Hs (rescaled amplitudes;
    measured error < 0.3 %), and within 1 % without the rescaling (truncation and the in-bin draw)."""
    spectrum = SeaSpectrum(HS, TP, kind=kind, mean_direction=0.7)
    t = np.arange(0.0, 3 * 3600.0, 0.5)
    c = spectrum.draw_components(64, np.random.default_rng(21))
    assert c.hs == pytest.approx(HS, rel=1e-12)
    assert 4 * record(c, t, 12.0, -5.0).std() == pytest.approx(HS, rel=0.03)
    assert 4 * record(c, t, 12.0, -5.0).std() == pytest.approx(HS, rel=0.005)
    raw = spectrum.draw_components(64, np.random.default_rng(21), rescale=False)
    assert 4 * record(raw, t).std() == pytest.approx(HS, rel=0.01)
    np.testing.assert_allclose(c.amplitude / raw.amplitude, c.amplitude[0] / raw.amplitude[0], rtol=1e-12)
    np.testing.assert_allclose(c.elevation(t[:50], 12.0, -5.0), record(c, t[:50], 12.0, -5.0), atol=1e-12)


@pytest.mark.parametrize("kind", KINDS)
def test_welch_peak_is_tp(kind):
    """Welch PSD of 64 realisations (M = 64, 400 s each at Tp/16, segments of 25 Tp: resolution 4 % of f_p),
    averaged; the peak is the vertex of a parabola through log PSD vs log f where the PSD is over 70 % of its
    maximum (a single realisation is a line spectrum, and the PM peak is so flat that the raw maximum of even a
    smooth estimate wanders by a bin or two). Measured: -1.1 % for both (raw maximum: 0 % JONSWAP, -3.9 % PM)."""
    spectrum = SeaSpectrum(HS, TP, kind=kind)
    fs = 16 / TP
    t = np.arange(0.0, 50 * TP, 1 / fs)
    rng = np.random.default_rng(1000)
    psd = 0.0
    for _ in range(64):
        f, p = signal.welch(record(spectrum.draw_components(64, rng), t), fs=fs, nperseg=25 * 16)
        psd = psd + p / 64
    top = psd > 0.7 * psd.max()
    c2, c1, _ = np.polyfit(np.log(f[top]), np.log(psd[top]), 2)
    peak_period = 1 / math.exp(-c1 / (2 * c2))
    assert peak_period == pytest.approx(TP, rel=0.05)
    # and the level: the PSD (per Hz) is 2 pi S(omega) near the peak, within the estimate's noise
    near = (f > 0.8 / TP) & (f < 1.25 / TP)
    np.testing.assert_allclose(psd[near], 2 * math.pi * spectrum.density(2 * math.pi * f[near]), rtol=0.25)


def test_frequencies_are_random_inside_their_bins():
    spectrum = SeaSpectrum(HS, TP)
    a = spectrum.draw_components(64, np.random.default_rng(1))
    b = spectrum.draw_components(64, np.random.default_rng(2))
    edges = np.linspace(0.5 * WP, 4.0 * WP, 65)
    for c in (a, b):
        assert np.all((c.omega >= edges[:-1]) & (c.omega <= edges[1:]))
        np.testing.assert_allclose(c.wavenumber, c.omega**2 / GRAVITY, rtol=1e-12)
    assert np.all(a.omega != b.omega)


def test_same_seed_same_sea_other_seed_other_sea():
    spectrum = SeaSpectrum(0.3, 4.0, mean_direction=-2.0)  # Tp 4 s: |k| >= 0.063 rad/m, inside today's bound
    a, b = (SpectralSea.draw(spectrum, 64, np.random.default_rng(7)) for _ in range(2))
    assert a == b and a.components() == b.components()
    for name, value in a.arrays.as_dict().items():
        np.testing.assert_array_equal(value, b.arrays.as_dict()[name])
    assert SpectralSea.draw(spectrum, 64, 7) == a  # a seed is a fresh default_rng(seed)
    other = SpectralSea.draw(spectrum, 64, np.random.default_rng(8))
    assert other != a and not np.any(other.arrays.phase == a.arrays.phase)


@pytest.mark.parametrize("kind, spreading", [("jonswap", 10.0), ("pierson-moskowitz", 25.0), ("jonswap", None)])
def test_many_seas_at_once_are_each_sea_drawn_alone(kind, spreading):
    """The native vector env draws the seas of all the envs that restart in a step in one call; each row is the
    sea ``draw_components`` makes from the same draws alone, bit for bit (so the vector env's seas are the single
    env's), whatever the other rows."""
    rng = np.random.default_rng(3)
    m, n = 32, 25
    spectra = [SeaSpectrum(rng.uniform(0.5, 2.5), rng.uniform(6.0, 15.0), kind=kind,
                           mean_direction=rng.uniform(-4.0, 4.0), spreading=spreading) for _ in range(n)]
    u_frequency, u_direction = rng.random((n, m)), rng.random((n, m))
    phase = rng.uniform(0.0, 2 * math.pi, (n, m))
    gamma = spectra[0].gamma
    rows = components_from_uniform_rows([(s.hs, s.tp, s.mean_direction) for s in spectra], kind, gamma, spreading,
                                        u_frequency, u_direction, phase)
    for i, spectrum in enumerate(spectra):
        alone = spectrum.components_from_uniforms(u_frequency[i].copy(), u_direction[i].copy(), phase[i].copy())
        for batched, single in zip(rows, alone):
            np.testing.assert_array_equal(batched[i], single)
    one = spectra[0].draw_components(m, np.random.default_rng(9))
    again = np.random.default_rng(9)
    u = again.random(m), again.random(m), again.uniform(0.0, 2 * math.pi, m)
    np.testing.assert_array_equal(one.kx, spectra[0].components_from_uniforms(*u)[0])



def test_a_gamma_per_row_is_the_formula_with_that_gamma_bit_for_bit():
    """JONSWAP with one gamma per row is ``(1 - 0.287 ln gamma) S_PM gamma^r`` of that row's gamma as a float, to the
    last bit (the expression every sea was drawn with before the rows took a gamma each), on the machine's own
    numpy: what keeps every sea-state and weather sea the same."""
    rng = np.random.default_rng(8)
    n, m = 40, 33
    seas = [(rng.uniform(0.3, 5.0), rng.uniform(2.0, 16.0)) for _ in range(n)]
    gammas = rng.uniform(1.0, 7.0, n).tolist()
    omega = np.array([[2 * math.pi / tp] for _, tp in seas]) * rng.uniform(0.3, 5.0, (n, m))
    rows = density_rows(omega, seas, "jonswap", gammas)
    pm = density_rows(omega, seas, "pierson-moskowitz", 1.0)
    for i, ((hs, tp), gamma) in enumerate(zip(seas, gammas)):
        wp = 2 * math.pi / tp
        r = np.exp(-0.5 * ((omega[i] - wp) / (np.where(omega[i] <= wp, 0.07, 0.09) * wp)) ** 2)
        np.testing.assert_array_equal(rows[i], (1.0 - 0.287 * math.log(gamma)) * pm[i] * gamma**r)
        np.testing.assert_array_equal(rows[i], jonswap(omega[i], hs, tp, gamma))

def test_many_seas_with_a_gamma_and_band_each_are_each_sea_drawn_alone():
    """A weather's seas differ in gamma and band row by row: with one of each per row, a row is still the sea its
    own gamma and band make alone, bit for bit."""
    rng = np.random.default_rng(4)
    m, n = 24, 30
    spectra = [SeaSpectrum(rng.uniform(0.5, 2.5), rng.uniform(6.0, 15.0), gamma=rng.uniform(1.0, 5.0),
                           mean_direction=rng.uniform(-4.0, 4.0)) for _ in range(n)]
    bands = [(0.5, rng.uniform(2.0, 4.0)) for _ in range(n)]
    u_frequency, u_direction, phase = rng.random((n, m)), rng.random((n, m)), rng.uniform(0.0, 2 * math.pi, (n, m))
    rows = components_from_uniform_rows([(s.hs, s.tp, s.mean_direction) for s in spectra], "jonswap",
                                        [s.gamma for s in spectra], 10.0, u_frequency, u_direction, phase, bands)
    for i, spectrum in enumerate(spectra):
        alone = spectrum.components_from_uniforms(u_frequency[i].copy(), u_direction[i].copy(), phase[i].copy(),
                                                  bands[i])
        for batched, single in zip(rows, alone):
            np.testing.assert_array_equal(batched[i], single)
    with pytest.raises(ValueError, match="one per row, got 2 bands"):
        components_from_uniform_rows([(1.0, 7.0, 0.0)] * 3, "jonswap", 3.3, 10.0, u_frequency[:3], u_direction[:3],
                                     phase[:3], bands[:2])
    with pytest.raises(ValueError, match="one per row"):
        components_from_uniform_rows([(1.0, 7.0, 0.0)] * 3, "jonswap", [3.3, 2.0], 10.0, u_frequency[:3],
                                     u_direction[:3], phase[:3])
    assert not np.array_equal(rows[2][0], components_from_uniform_rows(
        [(spectra[0].hs, spectra[0].tp, 0.0)], "jonswap", 3.3, 10.0, u_frequency[:1], u_direction[:1], phase[:1])[2][0])

def test_breaking_check_per_component():
    spectrum = SeaSpectrum(4.0, 6.0)  # Hs / lambda_p = 0.071, a steep but possible sea
    assert spectrum.steepness < BREAKING_STEEPNESS
    assert spectrum.draw_components(64, np.random.default_rng(0)).steepness.max() < BREAKING_STEEPNESS
    with pytest.raises(ValueError, match=r"component 0 is steeper than breaking: H/lambda = 0\.\d+ > 1/7"):
        spectrum.draw_components(1, np.random.default_rng(0), band=(3.0, 4.0))


# --- the Sea seam ---------------------------------------------------------------------------------------------

def test_one_component_is_the_papers_wave():
    paper = WaveComponents.monochromatic()
    sea = SpectralSea.from_arrays(kx=[1.0], ky=[1.0], amplitude=[0.5], phase=[0.0])
    assert sea.components() == paper.components()
    assert sea.arrays.steepness[0] == pytest.approx(0.5 * math.sqrt(2) / math.pi)  # 0.23 > 1/7: paper only
    vessel = Vessel()
    np.testing.assert_array_equal(pack_world(sea, vessel, PointFloatDeck(), 0.1),
                                  pack_world(paper, vessel, PointFloatDeck(), 0.1))
    for x, y, t in [(0.0, 0.0, 0.0), (1.3, -0.4, 2.7)]:
        assert sea.elevation(x, y, t) == paper.elevation(x, y, t)
    assert sea.arrays.omega[0] == pytest.approx(math.sqrt(GRAVITY * math.sqrt(2)))


def test_spectral_sea_components_match_the_arrays():
    sea = SpectralSea.draw(SeaSpectrum(0.3, 4.0), 64, np.random.default_rng(5))
    waves, a = sea.components(), sea.arrays
    assert len(waves) == 64 and all(isinstance(w, MonochromaticWave) for w in waves)
    assert [w.wave_vector for w in waves] == list(zip(a.kx.tolist(), a.ky.tolist()))
    np.testing.assert_allclose([w.angular_frequency for w in waves], a.omega, rtol=1e-12)
    for x, y, t in [(0.0, 0.0, 0.0), (3.0, 1.0, 17.5)]:
        assert sea.elevation(x, y, t) == pytest.approx(float(a.elevation(t, x, y)), abs=1e-12)
    assert sea.crest_height == pytest.approx(a.amplitude.sum())
    with pytest.raises(ValueError, match="read-only"):
        a.kx[0] = 1.0


def test_every_preset_makes_a_sea():
    for code, preset in SEA_STATES.items():
        for tp in preset.tp_range:
            sea = SpectralSea.draw(preset.spectrum(preset.hs_range[1], tp), 64, np.random.default_rng(code))
            assert len(sea.components()) == 64


# --- presets --------------------------------------------------------------------------------------------------

def test_wmo_table():
    hs = {code: p.hs_range for code, p in SEA_STATES.items()}
    assert hs == {2: (0.1, 0.5), 3: (0.5, 1.25), 4: (1.25, 2.5), 5: (2.5, 4.0), 6: (4.0, 6.0)}
    for p in SEA_STATES.values():
        assert p.hs_range[0] <= p.hs_mean <= p.hs_range[1]
        assert p.tp_range[0] <= p.tp_most_probable <= p.tp_range[1]
        assert p.hs_range[1] / (GRAVITY * p.tp_range[0] ** 2 / (2 * math.pi)) < 1 / 15  # below DNV's limit too
    assert sea_state(4) is SEA_STATES[4] and sea_state(np.int64(3)).description == "slight"


def test_sample_spectrum():
    preset = sea_state(3)
    spectra = [preset.sample_spectrum(np.random.default_rng(seed)) for seed in range(200)]
    hs, tp = np.array([s.hs for s in spectra]), np.array([s.tp for s in spectra])
    assert np.all((hs >= 0.5) & (hs <= 1.25)) and np.all((tp >= 5.0) & (tp <= 14.8))
    assert np.ptp(hs) > 0.6 and np.ptp(tp) > 8.0
    assert len({s.mean_direction for s in spectra}) == 200
    assert preset.sample_spectrum(np.random.default_rng(9)) == preset.sample_spectrum(np.random.default_rng(9))
    rng_a, rng_b = np.random.default_rng(9), np.random.default_rng(9)
    given = preset.sample_spectrum(rng_a, mean_direction=0.25)
    free = preset.sample_spectrum(rng_b)
    assert given.mean_direction == 0.25 and (given.hs, given.tp) == (free.hs, free.tp)
    assert rng_a.random() == rng_b.random()  # same stream consumed either way
    pm = preset.sample_spectrum(np.random.default_rng(1), kind="pierson-moskowitz")
    assert pm.gamma == 1.0
    dnv = preset.spectrum(1.0, 5.0, gamma="dnv")
    assert dnv.gamma == pytest.approx(math.exp(5.75 - 1.15 * 5.0))


# --- bad input ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("make, match", [
    (lambda: SeaSpectrum(0.0, 8.0), r"hs must be a finite number > 0 m, got 0\.0"),
    (lambda: SeaSpectrum(-1.0, 8.0), r"hs must be .* got -1\.0"),
    (lambda: SeaSpectrum(float("nan"), 8.0), r"hs must be .* got nan"),
    (lambda: SeaSpectrum(1.0, float("inf")), r"tp must be a finite number > 0 s, got inf"),
    (lambda: SeaSpectrum(1.0, None), r"tp must be .* got None"),
    (lambda: SeaSpectrum(1.0, 8.0, gamma=0.9), r"gamma must be in \[1, 7\] \(DNV-RP-C205\), got 0\.9"),
    (lambda: SeaSpectrum(1.0, 8.0, gamma=8.0), r"gamma must be in \[1, 7\].*got 8\.0"),
    (lambda: SeaSpectrum(1.0, 8.0, gamma=3.3, kind="pierson-moskowitz"), r"gamma must be 1 .* got 3\.3"),
    (lambda: SeaSpectrum(1.0, 8.0, kind="bretschneider"), r"kind must be one of .* got 'bretschneider'"),
    (lambda: SeaSpectrum(1.0, 8.0, spreading=0.0), r"spreading .* must be in \(0, 1000\] .* got 0\.0"),
    (lambda: SeaSpectrum(1.0, 8.0, spreading=-2.0), r"spreading .* got -2\.0"),
    (lambda: SeaSpectrum(1.0, 8.0, spreading=5000.0), r"spreading .* got 5000\.0"),
    (lambda: SeaSpectrum(1.0, 8.0, mean_direction=float("nan")), r"mean_direction must be .* got nan"),
    (lambda: SeaSpectrum(5.0, 2.0), r"Hs/lambda_p = 0\.801 .* must be < 1/7 \(breaking\); need tp > 4\.73 s"),
    (lambda: SeaSpectrum(1.0, 8.0).draw_components(0, np.random.default_rng(0)), r"m must be an int >= 1, got 0"),
    (lambda: SeaSpectrum(1.0, 8.0).draw_components(2.5, np.random.default_rng(0)), r"got 2\.5"),
    (lambda: SeaSpectrum(1.0, 8.0).draw_components(True, np.random.default_rng(0)), r"got True"),
    (lambda: SeaSpectrum(1.0, 8.0).draw_components(64), r"needs rng"),
    (lambda: SeaSpectrum(1.0, 8.0).draw_components(64, "seed"), r"rng must be .* got 'seed'"),
    (lambda: SeaSpectrum(1.0, 8.0).draw_components(64, 0, band=(0.0, 4.0)), r"band .* got \(0\.0, 4\.0\)"),
    (lambda: SeaSpectrum(1.0, 8.0).draw_components(64, 0, band=(4.0, 1.0)), r"band .* got \(4\.0, 1\.0\)"),
    (lambda: SeaSpectrum(1.0, 8.0).draw_components(64, 0, band=(1.0,)), r"band .* got \(1\.0,\)"),
    (lambda: SeaSpectrum(1.0, 8.0).draw_components(8, 0, band=(0.001, 0.01)), r"band \(0\.001, 0\.01\) .* to 0"),
    (lambda: SpectralSea.draw("jonswap", 64, 0), r"needs a SeaSpectrum, got str"),
    (lambda: SpectralSea.from_arrays([1.0, 2.0], [1.0], [0.1], [0.0]), r"one length, got sizes"),
    (lambda: SpectralSea.from_arrays([1.0], [1.0], [0.0], [0.0]), r"amplitude must be > 0 m"),
    (lambda: SpectralSea.from_arrays([0.0], [0.0], [0.1], [0.0]), r"non-zero"),
    (lambda: SpectralSea.from_arrays([20.0], [0.0], [0.1], [0.0]), r"component 0 .* \|wave_vector\|"),
    (lambda: pierson_moskowitz([-1.0, 1.0], 1.0, 8.0), r"omega must be finite numbers >= 0"),
    (lambda: jonswap(1.0, 1.0, 8.0, gamma=0.5), r"gamma must be in \[1, 7\].*got 0\.5"),
    (lambda: cos2s_normalisation(0.0), r"spreading must be a finite number > 0"),
    (lambda: sea_state(1), r"no sea-state preset for code 1; valid WMO codes: \[2, 3, 4, 5, 6\]"),
    (lambda: sea_state(7), r"code 7; valid WMO codes: \[2, 3, 4, 5, 6\]"),
    (lambda: sea_state("3"), r"code '3'; valid"),
    (lambda: sea_state(3).spectrum(hs=2.0), r"hs = 2\.0 m is outside sea state 3's range \[0\.5, 1\.25\] m"),
    (lambda: sea_state(3).spectrum(tp=20.0), r"tp = 20\.0 s is outside sea state 3's range \[5, 14\.8\] s"),
    (lambda: sea_state(3).spectrum(tp=float("nan")), r"tp must be a finite number in \[5, 14\.8\] s, got nan"),
    (lambda: sea_state(3).spectrum(gamma="goda"), r"gamma must be a number in \[1, 7\], None or 'dnv'"),
])
def test_bad_input_raises_naming_the_value(make, match):
    with pytest.raises(ValueError, match=match):
        make()
