"""The shipped RAO table (``shiplanding_env/data/usv_box_rao.npz``) and its numpy loader.

Physics the field tests RAOs by: long waves (the hull follows the surface and its slope), the
hull's two symmetry planes, short waves (no response), the equation of motion the table solves,
and references independent of the BEM: the box's hydrostatics and inertia in closed form, the
natural frequencies from them with the table's added mass, the added mass against Lamb's
elliptical plate, the radiation damping against the Haskind relation of the excitation. One
test recomputes a grid point with Capytaine when it is importable (the ``hydro`` extra, not a
dependency; ``.ci/hydro`` runs this file with it).
"""

from __future__ import annotations

import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import integrate, optimize, special

from shiplanding_env.hulls import HULLS
from shiplanding_env.params import GRAVITY
from shiplanding_env.rao import (
    DEFAULT_HULL,
    DEFAULT_TABLE,
    MOTION_DOFS,
    RaoTable,
    encounter,
    relative_direction,
)

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def table() -> RaoTable:
    return RaoTable.load()


@pytest.fixture(scope="module", params=sorted(HULLS))
def any_table(request) -> RaoTable:
    """Each shipped hull's table, for the checks that hold for any hull (tests/test_workboat.py: the 12 m one's own)."""
    return RaoTable.load(hull=HULLS[request.param].hull_id)


def column(table: RaoTable, degrees: float) -> int:
    """Index of the table direction ``degrees``."""
    index = int(np.argmin(np.abs(np.degrees(table.direction) - degrees)))
    assert math.isclose(math.degrees(table.direction[index]), degrees, abs_tol=1e-9)
    return index


def test_shipped_table_loads(table):
    assert table.hull_id == DEFAULT_HULL
    assert RaoTable.load(hull=DEFAULT_HULL).hull_id == DEFAULT_HULL
    assert table.dofs == MOTION_DOFS
    assert table.omega[0] == pytest.approx(0.2) and table.omega[-1] == pytest.approx(8.0)
    np.testing.assert_allclose(np.degrees(table.direction), np.arange(0.0, 360.0, 15.0), atol=1e-9)
    for dof in MOTION_DOFS:
        assert table.motions[dof].shape == (table.omega.size, table.direction.size)
        assert not table.motions[dof].flags.writeable
    meta = table.metadata
    assert meta["GM_T_m"] > 0.0 and meta["GM_L_m"] > 0.0
    assert meta["mass_kg"] == pytest.approx(meta["rho_kg_m3"] * meta["length_m"] * meta["beam_m"] * meta["draft_m"])
    assert DEFAULT_TABLE.stat().st_size < 400_000
    assert "RaoTable(hull_id='usv_box" in repr(table)


def test_long_waves_heave_rides_the_surface(any_table):
    table = any_table
    heave = table.heave[0]  # omega = 0.2 rad/s: wavelength 1.5 km, 385 hull lengths
    np.testing.assert_allclose(np.abs(heave), 1.0, atol=1e-4)
    np.testing.assert_allclose(np.angle(heave), 0.0, atol=1e-3)
    (below,) = table.evaluate(0.05, table.direction, dofs="heave")
    np.testing.assert_allclose(below, 1.0, atol=1e-5)
    (zero,) = table.evaluate(0.0, 1.0, dofs="heave")
    assert zero == 1.0


@pytest.mark.parametrize("omega", [0.2, 0.1])  # on the grid's first point, and below the grid
def test_long_waves_pitch_and_roll_follow_the_wave_slope(any_table, omega):
    """Pitch = -d(eta)/dx (bow down when the surface falls ahead): -i k cos(beta); roll = +i k sin(beta)."""
    table = any_table
    k = omega**2 / GRAVITY
    beta = np.radians([0.0, 45.0, 90.0, 135.0, 180.0, 270.0])
    heave, roll, pitch = table.evaluate(omega, beta)
    np.testing.assert_allclose(pitch, -1j * k * np.cos(beta), rtol=2e-3, atol=1e-3 * k)
    np.testing.assert_allclose(roll, 1j * k * np.sin(beta), rtol=1e-2, atol=1e-3 * k)
    # phases: following seas pitch -90 deg, head seas +90 deg; beam seas roll +90 deg
    assert np.degrees(np.angle(pitch[0])) == pytest.approx(-90.0, abs=0.5)
    assert np.degrees(np.angle(pitch[4])) == pytest.approx(90.0, abs=0.5)
    assert np.degrees(np.angle(roll[2])) == pytest.approx(90.0, abs=0.5)


def test_symmetry_of_the_hull(any_table):
    """Port/starboard (beta -> -beta) and fore/aft (beta -> pi - beta) mirror planes of the box."""
    table = any_table
    n = table.direction.size
    mirror_y = [(-j) % n for j in range(n)]
    mirror_x = [(n // 2 - j) % n for j in range(n)]
    tol = 1e-9
    np.testing.assert_allclose(table.heave, table.heave[:, mirror_y], atol=tol)
    np.testing.assert_allclose(table.pitch, table.pitch[:, mirror_y], atol=tol)
    np.testing.assert_allclose(table.roll, -table.roll[:, mirror_y], atol=tol)
    np.testing.assert_allclose(table.heave, table.heave[:, mirror_x], atol=tol)
    np.testing.assert_allclose(table.pitch, -table.pitch[:, mirror_x], atol=tol)
    np.testing.assert_allclose(table.roll, table.roll[:, mirror_x], atol=tol)
    for degrees in (0.0, 180.0):  # head and following seas: no roll
        assert np.abs(table.roll[:, column(table, degrees)]).max() < tol
    for degrees in (90.0, 270.0):  # beam seas: no pitch
        assert np.abs(table.pitch[:, column(table, degrees)]).max() < tol
    omega = np.linspace(0.1, 7.9, 40)
    h_port, r_port, p_port = table.evaluate(omega, 0.3)
    h_stbd, r_stbd, p_stbd = table.evaluate(omega, -0.3)
    np.testing.assert_allclose(h_port, h_stbd, atol=tol)
    np.testing.assert_allclose(p_port, p_stbd, atol=tol)
    np.testing.assert_allclose(r_port, -r_stbd, atol=tol)


def test_short_waves_do_not_move_the_hull(any_table):
    table = any_table
    for dof in ("heave", "roll", "pitch"):
        rao = table.motions[dof]
        assert np.abs(rao[-1]).max() < 5e-3 * np.abs(rao).max(), dof  # at 8 rad/s (wavelength 0.96 m)
    for omega in (8.01, 12.0, 100.0):  # above the grid: 0
        assert all(np.all(v == 0.0) for v in table.evaluate(omega, table.direction))


# The hull as docs/hull.md describes it, written out here: the closed forms below use these numbers, never
# the table's matrices or tools/compute_raos.py.
RHO, G = 1025.0, 9.81  # sea water; the g of the table (shiplanding_env.params.GRAVITY)
LENGTH, BEAM, DRAFT = 4.0, 3.0, 0.40  # m: a box barge
MASS_HEIGHT = 0.80  # m: the mass is a homogeneous solid box from the keel (z = -T) to the deck (z = +T)
VOLUME = LENGTH * BEAM * DRAFT  # 4.8 m^3
MASS = RHO * VOLUME  # freely floating: 4920 kg
KB, KG = DRAFT / 2.0, DRAFT  # centre of buoyancy; CoG on the waterline
BM_T = (LENGTH * BEAM**3 / 12.0) / VOLUME  # waterplane second moment over the volume: B^2 / (12 T) = 1.875 m
BM_L = (BEAM * LENGTH**3 / 12.0) / VOLUME  # L^2 / (12 T) = 3.333 m
CLOSED_FORM = {  # dof: (stiffness C, rigid inertia M, dof index in MOTION_DOFS)
    "heave": (RHO * G * LENGTH * BEAM, MASS, 2),  # rho g A_wp = 120 663 N/m
    "roll": (RHO * G * VOLUME * (KB + BM_T - KG), MASS * (BEAM**2 + MASS_HEIGHT**2) / 12.0, 3),  # GM_T = 1.675 m
    "pitch": (RHO * G * VOLUME * (KB + BM_L - KG), MASS * (LENGTH**2 + MASS_HEIGHT**2) / 12.0, 4),  # GM_L = 3.133 m
}
PERIODS = {"heave": 2.23, "roll": 1.98, "pitch": 2.01}  # s, the natural periods docs/hull.md quotes


def test_hull_mass_and_hydrostatic_stiffness_are_the_box_closed_forms(table):
    """C33 = rho g L B, C44 = rho g V GM_T, C55 = rho g V GM_L (GM = KB + BM - KG, BM = I_wp / V) and the box's
    inertia, from the hull's dimensions.

    C33 and the inertia agree to round-off. Capytaine takes C44 and C55 from the mesh, whose waterplane second
    moments miss A_wp h^2 / 12 (h = 0.125 m panels, 1/64 m^4): C44 = 80 687 N m/rad is 0.19 % below the closed
    form's 80 844 and C55 = 151 074 N m/rad 0.10 % below 151 231 (GM_T 1.672 m against 1.675 m, GM_L 3.130 m
    against 3.133 m).
    """
    hydro = table.hydrodynamics
    stiffness, inertia = hydro["hydrostatic_stiffness"], hydro["inertia_matrix"]
    for dof, (c, m, n) in CLOSED_FORM.items():
        assert stiffness[n, n] == pytest.approx(c, rel=1e-9 if dof == "heave" else 3e-3), dof
        assert inertia[n, n] == pytest.approx(m, rel=1e-9), dof
    np.testing.assert_allclose(np.diag(inertia)[[0, 1, 5]], [MASS, MASS, MASS * (LENGTH**2 + BEAM**2) / 12.0],
                               rtol=1e-9)
    # the two symmetry planes and the CoG on the waterplane's centre uncouple heave, roll and pitch
    assert np.abs(stiffness[2:5, 2:5] - np.diag(np.diag(stiffness)[2:5])).max() < 1e-6 * stiffness[2, 2]
    assert table.metadata["mass_kg"] == pytest.approx(MASS, rel=1e-9)


@pytest.mark.parametrize("dof", ["heave", "roll", "pitch"])
def test_natural_frequencies_are_stiffness_over_mass_plus_the_tables_added_mass(table, dof):
    """``omega_n^2 (M + A(omega_n)) = C`` with C and M the closed forms above and A the table's added mass: the
    only input taken from the table. Solved here by Brent's method (the table's own is a fixed-point iteration):
    heave agrees to round-off; the table's roll and pitch omega_n sit 0.11 % and 0.06 % below, from its mesh
    stiffness (the test above)."""
    stiffness, rigid, n = CLOSED_FORM[dof]
    added = table.hydrodynamics["added_mass"][:, n, n]
    omega_n = optimize.brentq(lambda w: w**2 * (rigid + np.interp(w, table.omega, added)) - stiffness, 0.5, 7.5,
                              xtol=1e-12)
    rel = 1e-9 if dof == "heave" else 2e-3
    assert table.natural_frequency(dof) == pytest.approx(omega_n, rel=rel)
    assert table.metadata["natural"][dof]["omega_rad_s"] == pytest.approx(omega_n, rel=rel)
    assert 2.0 * math.pi / omega_n == pytest.approx(PERIODS[dof], abs=0.01)


def test_heave_resonance_peaks_at_the_natural_frequency(table):
    """Beam seas: heave is uncoupled there (the hull is symmetric port/starboard), so the dynamic
    amplification ``|X3| C33 / |F3|`` peaks at ``omega_n sqrt(1 - 2 zeta^2)`` with the potential
    damping ratio zeta = 0.15: within 3 % (the grid is 0.05 rad/s = 1.8 % there). The raw
    ``|X3|`` peak sits lower (8 %), because the heave excitation falls with frequency: within 10 %.
    """
    stiffness, rigid, _ = CLOSED_FORM["heave"]
    added = table.hydrodynamics["added_mass"][:, 2, 2]
    omega_n = optimize.brentq(lambda w: w**2 * (rigid + np.interp(w, table.omega, added)) - stiffness, 0.5, 7.5)
    beam = column(table, 90.0)
    amplification = np.abs(table.heave[:, beam]) * stiffness / np.abs(table.hydrodynamics["excitation"][:, beam, 2])
    assert table.omega[np.argmax(amplification)] == pytest.approx(omega_n, rel=0.03)
    assert table.omega[np.argmax(np.abs(table.heave[:, beam]))] == pytest.approx(omega_n, rel=0.10)


def half_ellipsoid_heave_added_mass(a: float, b: float, c: float, rho: float = RHO) -> float:
    """Infinite-frequency heave added mass of a floating half ellipsoid, semi-axes ``a``, ``b`` in the waterplane and
    ``c`` down: half the added mass of the whole ellipsoid moving along ``c`` in an infinite fluid (at infinite
    frequency the free surface is ``phi = 0``, so the image body moves with it). Lamb, *Hydrodynamics*, sec. 373:
    ``k = alpha / (2 - alpha)``, ``alpha = a b c int_0^inf dl / ((c^2 + l)^3/2 (a^2 + l)^1/2 (b^2 + l)^1/2)``
    ``= (2/3) a b c R_D(a^2, b^2, c^2)`` (Carlson's integral); ``c -> 0`` is the elliptical plate."""
    alpha = 2.0 / 3.0 * a * b * c * special.elliprd(a * a, b * b, c * c)
    return 0.5 * alpha / (2.0 - alpha) * rho * 4.0 / 3.0 * math.pi * a * b * c


def test_added_mass_is_positive_and_heave_has_the_size_of_a_floating_elliptical_plate(table):
    """Lamb's closed form against the BEM heave added mass A33.

    The reference is the elliptical plate (the limit c -> 0 of the half ellipsoid) with the box's waterplane area
    and aspect ratio, semi-axes L / sqrt(pi) and B / sqrt(pi): A33(inf) = 10 047 kg (a disk of that area: 10 203 kg;
    a half ellipsoid that also has the box's displacement, c = 1.5 T: 9 248 kg, as tapering sheds added mass). The
    box's square bilges and flat bottom hold more: the table's A33 is 1.06-1.14 x the plate's at 6-8 rad/s (kB =
    11-20, where A33 has nearly reached its infinite-frequency value), 1.02 x at the heave resonance (10 238 kg,
    2.1 x the mass) and between 0.95 and 1.94 x the plate's over the whole grid (the most in long waves, 0.2-1
    rad/s, where the free surface acts as a wall). Roll and pitch added inertia and every diagonal radiation
    damping are positive too.
    """
    hydro = table.hydrodynamics
    added, damping = hydro["added_mass"], hydro["radiation_damping"]
    # the closed form itself: a sphere has k = 1/2, the circular disk (8/3) rho a^3 (Lamb), and a quadrature agrees
    assert half_ellipsoid_heave_added_mass(1.0, 1.0, 1.0) == pytest.approx(0.25 * RHO * 4.0 / 3.0 * math.pi)
    assert half_ellipsoid_heave_added_mass(1.0, 1.0, 1e-7) == pytest.approx(0.5 * 8.0 / 3.0 * RHO, rel=1e-6)
    a, b, c = LENGTH / math.sqrt(math.pi), BEAM / math.sqrt(math.pi), 0.3
    quad, _ = integrate.quad(lambda s: 1.0 / ((c * c + s) ** 1.5 * math.sqrt((a * a + s) * (b * b + s))), 0, np.inf)
    alpha = a * b * c * quad
    assert half_ellipsoid_heave_added_mass(a, b, c) == pytest.approx(
        0.5 * alpha / (2.0 - alpha) * RHO * 4.0 / 3.0 * math.pi * a * b * c, rel=1e-8)
    plate = half_ellipsoid_heave_added_mass(a, b, 1e-9)
    assert plate == pytest.approx(10_047.0, rel=1e-3)
    a33 = added[:, 2, 2]
    short = table.omega >= 6.0
    assert np.all((a33[short] > 1.0 * plate) & (a33[short] < 1.3 * plate))
    assert np.all((a33 > 0.8 * plate) & (a33 < 2.5 * plate))
    for n in (2, 3, 4):  # heave, roll, pitch
        assert np.all(added[:, n, n] > 0.0) and np.all(damping[:, n, n] >= 0.0), MOTION_DOFS[n]


def test_radiation_damping_is_the_haskind_relation_of_the_excitation(any_table):
    """Haskind-Newman in deep water (Newman, *Marine Hydrodynamics*, 1977, sec. 6.19):
    ``B_jj = k / (8 pi rho g V_g) int_0^2pi |X_j(beta)|^2 d beta`` with the group velocity ``V_g = g / (2 omega)``:
    the radiation problems (B) against the diffraction ones (the excitation X), through energy conservation.
    The integral over the table's directions (trapezoid rule on the full circle, exact for the low harmonics
    |X|^2 has at these frequencies). Measured on the USV: within 0.2-0.8 % of the table's B for heave, roll and
    pitch up to 4 rad/s (BEM discretisation); above, 15 degrees no longer resolve |X(beta)|^2 (3 % at 5 rad/s,
    6 % at 5.5). On the 12 m workboat: within 0.8 % up to 3 rad/s (waves of 6.8 m, 0.57 of its length);
    above, the production mesh's B of this long hull in short waves departs (-1.8 % at 3.3 rad/s, -5.6 % at 4),
    a discretisation error that the fine mesh reduces (-4.4 % at 4 rad/s) and 144 directions do not change
    (docs/hull.md); from 4 rad/s on its heave, roll and pitch RAOs are below 5 % of their peaks.
    """
    table = any_table
    hydro = table.hydrodynamics
    omega = table.omega
    k = omega**2 / G
    band = omega <= (4.0 if table.hull_id == DEFAULT_HULL else 3.0)
    for n in (2, 3, 4):
        integral = 2.0 * math.pi * np.mean(np.abs(hydro["excitation"][:, :, n]) ** 2, axis=1)
        haskind = k / (8.0 * math.pi * RHO * G * (G / (2.0 * omega))) * integral
        np.testing.assert_allclose(haskind[band], hydro["radiation_damping"][band, n, n], rtol=0.01,
                                   err_msg=MOTION_DOFS[n])


def test_table_solves_the_equation_of_motion(any_table):
    """``[-omega^2 (M + A) - i omega (B + B_visc) + C] X = F`` at every grid point (exp(-i omega t) convention)."""
    table = any_table
    hydro = table.hydrodynamics
    w = table.omega[:, None, None]
    impedance = (-w**2 * (hydro["inertia_matrix"] + hydro["added_mass"])
                 - 1j * w * (hydro["radiation_damping"] + hydro["viscous_damping"]) + hydro["hydrostatic_stiffness"])
    motions = np.stack([table.motions[dof] for dof in MOTION_DOFS], axis=-1)
    forces = np.einsum("wij,wdj->wdi", impedance, motions)
    scale = np.abs(hydro["excitation"]).max(axis=(0, 1))
    np.testing.assert_allclose(forces / scale, hydro["excitation"] / scale, atol=1e-9)
    assert hydro["viscous_damping"][3, 3] > 0.0 and np.count_nonzero(hydro["viscous_damping"]) == 1


def test_interpolation_is_exact_on_nodes_linear_between_and_periodic(table):
    grid_w, grid_b = np.meshgrid(table.omega, table.direction, indexing="ij")
    for value, dof in zip(table.evaluate(grid_w, grid_b), ("heave", "roll", "pitch")):
        np.testing.assert_allclose(value, table.motions[dof], rtol=1e-12, atol=1e-15)
    i, j = 20, 5
    mid_w = 0.5 * (table.omega[i] + table.omega[i + 1])
    (heave,) = table.evaluate(mid_w, table.direction[j], dofs="heave")
    assert heave == pytest.approx(0.5 * (table.heave[i, j] + table.heave[i + 1, j]))
    (roll,) = table.evaluate(table.omega[i], math.radians(352.5), dofs="roll")  # between 345 and 360 = 0 deg
    assert roll == pytest.approx(0.5 * (table.roll[i, -1] + table.roll[i, 0]))
    a = table.evaluate(3.03, 1.0)
    for shift in (2.0 * math.pi, -4.0 * math.pi):
        for x, y in zip(a, table.evaluate(3.03, 1.0 + shift)):
            assert x == pytest.approx(y, rel=1e-12)
    shaped = table.evaluate(np.full((3, 1), 2.0), np.zeros((1, 4)))
    assert all(v.shape == (3, 4) and v.dtype == complex for v in shaped)


def test_encounter_and_relative_direction():
    omega_e, rate = encounter([[1.0, 0.0], [-1.0, 0.0]], (0.5, 0.0))
    w = math.sqrt(GRAVITY)
    np.testing.assert_allclose(rate, [0.5 - w, -0.5 - w])
    np.testing.assert_allclose(omega_e, [w - 0.5, w + 0.5])
    assert relative_direction(0.0, math.pi / 2) == pytest.approx(1.5 * math.pi)
    assert relative_direction(math.pi, 0.0) == pytest.approx(math.pi)  # waves against the bow: head seas
    with pytest.raises(ValueError, match="wave_vector"):
        encounter([1.0, 0.0, 0.0], (0.5, 0.0))


@pytest.mark.parametrize("speed", [0.5, 6.0])  # waves pass the vessel; the vessel overtakes them
def test_world_response_lags_the_wave_for_either_sign_of_the_encounter_rate(table, speed):
    """Following seas, omega = 2 rad/s (phase speed 4.9 m/s): at 6 m/s the vessel overtakes the crests.

    The heave then is ``|H| cos(theta(t - tau))`` with ``tau = arg H(omega_e) / omega_e``: the
    same delay behind the wave at the vessel whether theta runs forwards or backwards in time.
    """
    k = 2.0**2 / GRAVITY
    wave_vector = np.array([k * math.cos(0.4), k * math.sin(0.4)])
    velocity = (speed * math.cos(0.4), speed * math.sin(0.4))  # heading 0.4 rad: following seas, beta = 0
    omega_e, rate = encounter(wave_vector, velocity)
    assert (rate > 0.0) == (speed > 4.905)
    (g,) = table.world_response(wave_vector, velocity, dofs="heave")
    (h,) = table.evaluate(omega_e, 0.0, dofs="heave")
    expected = np.conj(table.evaluate(omega_e, math.pi, dofs="heave")[0]) if rate > 0 else h
    assert g == pytest.approx(expected, rel=1e-12)
    tau = np.angle(h) / omega_e
    t = np.linspace(0.0, 20.0, 201)
    theta = 0.3 + rate * t
    np.testing.assert_allclose(np.real(g * np.exp(1j * theta)), np.abs(h) * np.cos(0.3 + rate * (t - tau)),
                               atol=1e-12)


def test_world_response_beam_and_head_seas(any_table):
    table = any_table
    k, speed = 1.0, 0.5
    omega = math.sqrt(GRAVITY * k)
    heave, roll, pitch = table.world_response(np.array([[0.0, k], [-k, 0.0]]), (speed, 0.0))
    # waves travelling to +y at a vessel heading +x: beta = 90 deg (beam seas), omega_e = omega
    np.testing.assert_allclose([heave[0], roll[0], pitch[0]], table.evaluate(omega, math.pi / 2), rtol=1e-12)
    # waves against the bow: head seas, encountered faster
    np.testing.assert_allclose([heave[1], roll[1], pitch[1]], table.evaluate(omega + k * speed, math.pi), rtol=1e-12)
    # an explicit heading: the bow pointing along +y turns the first wave into following seas
    (pitch,) = table.world_response(np.array([0.0, k]), (0.0, 0.0), heading=math.pi / 2, dofs="pitch")
    assert pitch == pytest.approx(table.evaluate(omega, 0.0, dofs="pitch")[0], rel=1e-12)


def test_evaluate_rejects_bad_input(table):
    with pytest.raises(ValueError, match="omega_encounter must be finite and >= 0"):
        table.evaluate(-1.0, 0.0)
    with pytest.raises(ValueError, match="relative_direction must be finite"):
        table.evaluate(1.0, np.nan)
    with pytest.raises(ValueError, match=r"unknown dof\(s\) \['bank'\]"):
        table.evaluate(1.0, 0.0, dofs=("bank",))
    with pytest.raises(ValueError, match="dof must be 'heave', 'roll' or 'pitch'"):
        table.natural_frequency("surge")


def write_copy(tmp_path: Path, **changes) -> Path:
    """The shipped table with some arrays replaced (``None``: removed)."""
    with np.load(DEFAULT_TABLE) as archive:
        arrays = {name: archive[name] for name in archive.files}
    for name, value in changes.items():
        if value is None:
            arrays.pop(name)
        else:
            arrays[name] = value
    path = tmp_path / "table.npz"
    np.savez(path, **arrays)
    return path


def test_loader_errors_name_the_file_and_the_problem(tmp_path, table):
    missing = tmp_path / "nowhere.npz"
    with pytest.raises(ValueError, match=r"nowhere\.npz: no such file"):
        RaoTable.load(missing)
    garbage = tmp_path / "garbage.npz"
    garbage.write_text("not an archive")
    with pytest.raises(ValueError, match=r"garbage\.npz: not a readable \.npz archive"):
        RaoTable.load(garbage)
    single = tmp_path / "single.npy"
    np.save(single, np.zeros(3))
    with pytest.raises(ValueError, match="expected an .npz archive"):
        RaoTable.load(single)
    with pytest.raises(ValueError, match=r"table\.npz: missing array\(s\) \['roll'\]"):
        RaoTable.load(write_copy(tmp_path, roll=None))
    with pytest.raises(ValueError, match=r"table\.npz: pitch has shape \(61, 23\), expected \(61, 24\)"):
        RaoTable.load(write_copy(tmp_path, pitch=table.pitch[:, :-1]))
    bad = table.heave.copy()
    bad[3, 2] = np.nan
    with pytest.raises(ValueError, match="heave has 1 non-finite value"):
        RaoTable.load(write_copy(tmp_path, heave=bad))
    with pytest.raises(ValueError, match="omega must be positive and strictly increasing"):
        RaoTable.load(write_copy(tmp_path, omega=table.omega[::-1]))
    with pytest.raises(ValueError, match=r"direction must be strictly increasing in \[0, 2 pi\)"):
        RaoTable.load(write_copy(tmp_path, direction=np.degrees(table.direction)))
    with pytest.raises(ValueError, match="added_mass has shape"):
        RaoTable.load(write_copy(tmp_path, added_mass=np.zeros((61, 3, 3))))
    with pytest.raises(ValueError, match="metadata is not a JSON string"):
        RaoTable.load(write_copy(tmp_path, metadata=np.array("{not json")))
    with pytest.raises(ValueError, match="string 'hull_id'"):
        RaoTable.load(write_copy(tmp_path, metadata=np.array(json.dumps({"draft_m": 0.4}))))
    with pytest.raises(ValueError, match=r"is for hull 'usv_box_L4\.0_B3\.0_T0\.40', not the requested 'catamaran'"):
        RaoTable.load(DEFAULT_TABLE, hull="catamaran")
    with pytest.raises(ValueError, match=r"no shipped RAO table for hull 'catamaran'; the shipped hulls are \['usv"):
        RaoTable.load(hull="catamaran")
    with pytest.raises(ValueError, match=r"motions must hold \['heave', 'roll', 'pitch'\]"):
        RaoTable(omega=table.omega, direction=table.direction, motions={"heave": table.heave})


def _compute_raos_module():
    spec = importlib.util.spec_from_file_location("compute_raos", REPO / "tools" / "compute_raos.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.skipif(importlib.util.find_spec("capytaine") is None,
                    reason="capytaine is not installed (not a dependency of shiplanding; install it, e.g. "
                           "pip install 'capytaine>=3.0', to recompute a table point with the BEM solver)")
@pytest.mark.parametrize("name, omega", [("usv4", 2.85), ("workboat12", 2.3)])
def test_table_matches_a_fresh_capytaine_solve(name, omega):
    """Near each hull's heave resonance, bow-quartering following seas (45 deg): the production mesh again."""
    tools = _compute_raos_module()
    hull = tools.HULLS[name]
    table = RaoTable.load(hull=hull["hull_id"])
    i, j = int(np.argmin(np.abs(table.omega - omega))), column(table, 45.0)
    body = tools.build_body(hull["resolutions"]["production"], hull)
    data = tools.solve(body, [table.omega[i]], [table.direction[j]])
    fresh = tools.motions(data, table.hydrodynamics["viscous_damping"])[0, 0]
    for n, dof in enumerate(MOTION_DOFS):
        assert fresh[n] == pytest.approx(table.motions[dof][i, j], rel=1e-6, abs=1e-9), dof
