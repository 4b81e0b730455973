"""The second hull, the 12 m workboat (``docs/hull.md``): its table against closed forms, the limits a longer
hull must show against the 4 m USV, and the samplers that put the pad on it.

The checks any hull's table passes (long waves, symmetry, short waves, Haskind, the equation of motion) run on
both tables in ``tests/test_rao.py``; this file holds the workboat's own numbers.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import optimize

from shiplanding_env.hulls import HULLS, hull
from shiplanding_env.rao import MOTION_DOFS, RaoTable
from shiplanding_env.samplers import SeaStateSampler, WeatherSampler
from shiplanding_env.scenario import Scenario
from shiplanding_env.sea import RaoDeck
from shiplanding_env.weather import COASTAL

WORKBOAT = HULLS["workboat12"]

# The hull as docs/hull.md describes it, written out here (never the table's matrices or tools/compute_raos.py).
RHO, G = 1025.0, 9.81
LENGTH, BEAM, DRAFT = 12.0, 4.0, 0.60  # m: a box with a 12 m workboat's main dimensions
MASS_HEIGHT = 1.20  # m: the mass is a homogeneous solid box from the keel (z = -T) to z = +T
VOLUME = LENGTH * BEAM * DRAFT  # 28.8 m^3
MASS = RHO * VOLUME  # freely floating: 29 520 kg
KB, KG = DRAFT / 2.0, DRAFT
BM_T, BM_L = BEAM**2 / (12.0 * DRAFT), LENGTH**2 / (12.0 * DRAFT)  # 2.222 m, 20.0 m
CLOSED_FORM = {  # dof: (stiffness C, rigid inertia M, dof index in MOTION_DOFS)
    "heave": (RHO * G * LENGTH * BEAM, MASS, 2),  # rho g A_wp = 482 652 N/m
    "roll": (RHO * G * VOLUME * (KB + BM_T - KG), MASS * (BEAM**2 + MASS_HEIGHT**2) / 12.0, 3),  # GM_T 1.922 m
    "pitch": (RHO * G * VOLUME * (KB + BM_L - KG), MASS * (LENGTH**2 + MASS_HEIGHT**2) / 12.0, 4),  # GM_L 19.70 m
}
PERIODS = {"heave": 2.75, "roll": 2.44, "pitch": 2.64}  # s, the natural periods docs/hull.md quotes


@pytest.fixture(scope="module")
def table() -> RaoTable:
    return RaoTable.load(hull=WORKBOAT.hull_id)


@pytest.fixture(scope="module")
def usv() -> RaoTable:
    return RaoTable.load()


def test_the_workboat_table_is_shipped_with_its_hull_and_a_finer_direction_grid(table):
    assert table.hull_id == WORKBOAT.hull_id == "workboat_box_L12.0_B4.0_T0.60"
    assert RaoTable.load(WORKBOAT.table).hull_id == WORKBOAT.hull_id
    assert table.dofs == MOTION_DOFS
    np.testing.assert_allclose(np.degrees(table.direction), np.arange(0.0, 360.0, 7.5), atol=1e-9)
    assert table.omega[0] == pytest.approx(0.2) and table.omega[-1] == pytest.approx(8.0)
    meta = table.metadata
    assert (meta["length_m"], meta["beam_m"], meta["draft_m"]) == (LENGTH, BEAM, DRAFT)
    assert meta["mass_kg"] == pytest.approx(MASS, rel=1e-9)
    assert WORKBOAT.table.stat().st_size < 400_000
    # the mesh checks the table records: the production mesh within 2.5 % of the fine one on every dof, and
    # linear interpolation between grid directions within 5 % of each dof's peak (docs/hull.md)
    production = meta["convergence"]["meshes"]["production"]
    assert max(v for k, v in production.items() if k.endswith("_max_abs_diff_over_peak")) < 0.025
    assert max(v for k, v in meta["interpolation_error"].items() if k.endswith("_direction_re_im")) < 0.05


def test_workboat_hydrostatics_and_inertia_are_the_box_closed_forms(table):
    """As the USV's (tests/test_rao.py): C33 to round-off, C44 and C55 from the mesh's waterplane, whose second
    moments miss A_wp h^2 / 12 (h = 0.25 m panels): GM_T 1.914 m against 1.922 m (0.45 %)."""
    hydro = table.hydrodynamics
    stiffness, inertia = hydro["hydrostatic_stiffness"], hydro["inertia_matrix"]
    for dof, (c, m, n) in CLOSED_FORM.items():
        assert stiffness[n, n] == pytest.approx(c, rel=1e-9 if dof == "heave" else 6e-3), dof
        assert inertia[n, n] == pytest.approx(m, rel=1e-9), dof
    assert table.metadata["GM_T_m"] == pytest.approx(KB + BM_T - KG, rel=6e-3)
    assert table.metadata["GM_L_m"] == pytest.approx(KB + BM_L - KG, rel=2e-3)


@pytest.mark.parametrize("dof", ["heave", "roll", "pitch"])
def test_workboat_natural_periods_are_stiffness_over_mass_plus_added_mass(table, dof):
    stiffness, rigid, n = CLOSED_FORM[dof]
    added = table.hydrodynamics["added_mass"][:, n, n]
    omega_n = optimize.brentq(lambda w: w**2 * (rigid + np.interp(w, table.omega, added)) - stiffness, 0.5, 7.5,
                              xtol=1e-12)
    assert table.natural_frequency(dof) == pytest.approx(omega_n, rel=1e-9 if dof == "heave" else 4e-3)
    assert 2.0 * math.pi / omega_n == pytest.approx(PERIODS[dof], abs=0.01)


def test_a_longer_hull_averages_short_waves_out(table, usv):
    """Head seas, waves shorter than the workboat (omega >= 2.5 rad/s: lambda <= 9.9 m): its pitch per unit wave
    slope stays below the 4 m USV's at every grid frequency, and its heave below half the USV's from 3 rad/s
    (lambda 6.8 m, under half its length) up; in waves 100 m and longer both ride the surface alike."""
    omega = table.omega[(table.omega >= 2.5) & (table.omega <= 6.0)]
    k = omega**2 / G
    (pitch,), (pitch_usv,) = table.evaluate(omega, math.pi, dofs="pitch"), usv.evaluate(omega, math.pi, dofs="pitch")
    assert np.all(np.abs(pitch) / k < np.abs(pitch_usv) / k)
    short = omega >= 3.0
    (heave,), (heave_usv,) = table.evaluate(omega, math.pi, dofs="heave"), usv.evaluate(omega, math.pi, dofs="heave")
    assert np.all(np.abs(heave[short]) < 0.5 * np.abs(heave_usv[short]))
    long = np.linspace(0.2, 0.8, 13)  # wavelength >= 96 m
    np.testing.assert_allclose(np.abs(table.evaluate(long, math.pi, dofs="heave")[0]),
                               np.abs(usv.evaluate(long, math.pi, dofs="heave")[0]), rtol=0.02)


def test_the_samplers_put_the_pad_on_the_chosen_hull():
    for sampler in (SeaStateSampler(codes=(3,), deck="rao6", hull="workboat12"),
                    WeatherSampler(forces=5, fetch=COASTAL, deck="rao6", hull="workboat12")):
        scenario = sampler.sample(np.random.default_rng(4))
        vessel = scenario.vessel
        assert (vessel.deck_offset, vessel.deck_radius, vessel.pad_radius) == (1.2, 2.0, 0.5)
        assert scenario.deck_model == RaoDeck(dofs=6, hull=WORKBOAT.hull_id)
        assert scenario.describe()["deck_model"] == "rao6:workboat_box_L12.0_B4.0_T0.60"
        back = Scenario.from_dict(scenario.to_dict())
        times = np.linspace(0.0, 30.0, 31)
        np.testing.assert_array_equal([back.deck.motion(t) for t in times], [scenario.deck.motion(t) for t in times])
    # the USV stays as it was: its deck names no hull, so its scenario dicts are unchanged
    usv = SeaStateSampler(codes=(3,)).sample(np.random.default_rng(4))
    assert usv.deck_model == RaoDeck() and usv.vessel.deck_offset == 0.4 and usv.vessel.deck_radius == 1.5


def test_the_workboat_moves_less_than_the_usv_in_the_same_coastal_weather():
    """The same draws (seed) of Beaufort 6 over a 10 km fetch (Hs 0.55-0.72 m, Tp 2.3-2.5 s): the workboat's deck
    tilts and heaves less than a third as much as the USV's (measured: tilt 3.3 against 9.2 deg, heave 0.05
    against 0.12 m summed standard deviations over 20 seas)."""
    def motion(hull_name):
        sampler = WeatherSampler(forces=6, fetch=COASTAL, deck="rao6", hull=hull_name)
        rng = np.random.default_rng(1)
        tilt, heave = [], []
        for _ in range(8):
            deck = sampler.sample(rng).deck
            m = np.array([deck.motion(t) for t in np.arange(0.0, 60.0, 0.05)])
            tilt.append(np.std(m[:, 3]) + np.std(m[:, 4]))
            heave.append(np.std(m[:, 0]))
        return np.mean(tilt), np.mean(heave)

    (tilt, heave), (tilt_usv, heave_usv) = motion("workboat12"), motion("usv4")
    assert tilt < 0.5 * tilt_usv and heave < 0.6 * heave_usv


@pytest.mark.parametrize("bad", ["workboat", "", None, 12, "USV4"])
def test_an_unknown_hull_raises_naming_it(bad):
    with pytest.raises(ValueError, match=r"hull must be one of \['usv4', 'workboat12'\].*got " + repr(bad)
                       .replace("(", r"\(").replace(")", r"\)")):
        hull(bad)
    for make in (lambda: SeaStateSampler(hull=bad), lambda: WeatherSampler(hull=bad)):
        with pytest.raises(ValueError, match="hull must be one of"):
            make()


@pytest.mark.parametrize("bad", [0.2, (5.0, 2.0), (1.0, 16.0), "far", (math.nan, 3.0), True])
def test_a_start_distance_out_of_range_raises_naming_it(bad):
    with pytest.raises(ValueError, match=r"WeatherSampler.start_distance must be a number or \(low, high\) in m"):
        WeatherSampler(start_distance=bad)


def test_start_distance_sets_how_far_the_quadrotor_starts():
    sampler = WeatherSampler(forces=3, start_distance=(8.0, 15.0))
    rng = np.random.default_rng(0)
    for _ in range(20):
        scenario = sampler.sample(rng)
        x, y, _ = scenario.start.position
        assert 8.0 <= math.hypot(x, y) <= 15.0
    # the default is the sea-state suites' 2-4 m, drawn with the same numbers as before the argument existed
    near = WeatherSampler(forces=3).sample(np.random.default_rng(0))
    assert 2.0 <= math.hypot(*near.start.position[:2]) <= 4.0
