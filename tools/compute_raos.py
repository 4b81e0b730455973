"""Compute the response amplitude operators (RAOs) of the shipped hulls with Capytaine.

Run from the repository root, in an environment that has Capytaine (it is not a dependency of
the package; see ``docs/hull.md``)::

    OMP_NUM_THREADS=1 /work/capyvenv/bin/python tools/compute_raos.py                    # the 4 m USV
    OMP_NUM_THREADS=1 /work/capyvenv/bin/python tools/compute_raos.py --hull workboat12  # the 12 m workboat

It writes ``shiplanding_env/data/usv_box_rao.npz`` (or ``workboat_box_rao.npz``), the table that
:mod:`shiplanding_env.rao` loads with numpy only. This script never imports ``shiplanding_env``
(that would pull in numba and gymnasium); the hulls are the :data:`HULLS` dicts below.

The hulls
---------
Box hulls, freely floating (mass = displacement), centre of gravity on the waterline above the
centre of the waterplane: ``usv4``, a box barge USV 4.0 m long, 3.0 m beam, 0.40 m draft, and
``workboat12``, a box with the main dimensions of a 12 m survey or patrol workboat (12.0 m long,
4.0 m beam, 0.60 m draft) for the rough seas in which a 4 m hull is not a credible platform. The
mass is spread as a homogeneous solid box of the hull's length and beam from the keel (z = -T)
to the deck (z = +T), so the CoG is on the waterline and the inertia follows from the cuboid
formulas.

Frames and conventions (Capytaine's, checked against its source, and the project's)
-----------------------------------------------------------------------------------
* Body frame: origin at the centre of the waterplane (= the CoG and the rotation centre),
  x towards the bow, y to port, z up. Roll is a right-handed rotation about +x (positive
  lowers the starboard side), pitch about +y (positive lowers the bow), yaw about +z. For a
  z-up frame these are the small-angle Z-Y-X Euler roll and pitch.
* Time dependence ``exp(-i omega t)``: a complex amplitude X means the real motion
  ``Re(X exp(-i omega t))`` (Capytaine's convention; its impedance is
  ``-omega^2 (M + A) - i omega B + C``).
* Incoming wave of relative direction ``beta`` (``wave_direction`` in Capytaine: the direction
  the wave travels TO, rad from the body's +x axis; 0 = following seas, waves travelling
  towards the bow; pi = head seas): elevation ``Re(exp(i k (x cos beta + y sin beta))
  exp(-i omega t))``, i.e. unit amplitude and zero phase at the origin. Deep water,
  ``omega^2 = g k``.
* The project's component ``a cos(k . r - omega t + phi)`` is ``Re(a e^{i phi} e^{i k . r}
  e^{-i omega t})``: the same convention, so a vessel at rest at the origin moves as
  ``Re(RAO a e^{i phi} e^{-i omega t}) = a |RAO| cos(omega t - phi - arg RAO)``; the RAO is
  per unit wave amplitude and referred to the wave phase at the CoG.
* Heave in m/m; roll and pitch in rad/m; surge and sway in m/m; yaw in rad/m.

Method
------
Radiation (6 rigid dofs) and diffraction problems in infinite depth with Capytaine's default
solver (Delhommeau Green function, indirect method), on a mesh with the hull's two symmetry
planes (Capytaine solves the four symmetric blocks separately) and an interior lid at
``LID_Z`` that removes the irregular frequencies (the first one of this box is near
5.2 rad/s). Motions solve ``[-omega^2 (M + A) - i omega (B + B_visc) + C] X = F_exc`` per
frequency and direction (``capytaine.post_pro.rao``), with ``B_visc`` a linear viscous roll
damping of ``ROLL_DAMPING_FRACTION`` of critical, ``2 zeta sqrt(C44 (I44 + A44(omega_roll)))``,
because potential flow misses the eddy damping of the sharp bilges.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shlex
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

HULL = {
    "hull_id": "usv_box_L4.0_B3.0_T0.40",
    "description": "box barge USV, 4.0 m x 3.0 m, 0.40 m draft, freely floating, CoG on the waterline",
    "length": 4.0,  # m, along x
    "beam": 3.0,  # m, along y
    "draft": 0.40,  # m
    "rho": 1025.0,  # kg/m^3, sea water
    "g": 9.81,  # m/s^2, as shiplanding_env.params.GRAVITY
    # Panels along (length, beam, draft): production panels are 0.125 m x 0.125 m on the bottom, 0.10 m deep.
    "resolutions": {"coarse": (16, 12, 2), "production": (32, 24, 4), "fine": (48, 36, 6)},
    "output": "shiplanding_env/data/usv_box_rao.npz",
    # The frequency grid, (start, stop, step) rad/s: every 0.05 rad/s across the resonances (2.5-3.6).
    "omega_parts": ((0.2, 2.41, 0.2), (2.5, 3.601, 0.05), (3.7, 5.01, 0.1), (5.25, 8.01, 0.25)),
    "resonance_band": (2.4, 4.0),  # where interpolation_check() takes its midpoints along omega
    "check_omegas": (1.0, 2.0, 2.8, 3.1, 3.4, 4.5, 6.5),  # the mesh-convergence check's (the coarse mesh: to 6.6)
    "direction_check_omegas": (1.0, 2.8, 3.1, 3.4, 4.5),
    "direction_step_deg": 15.0,
}
WORKBOAT = {
    "hull_id": "workboat_box_L12.0_B4.0_T0.60",
    "description": "box hull with a 12 m survey/patrol workboat's main dimensions, 12.0 m x 4.0 m, 0.60 m draft, "
                   "freely floating, CoG on the waterline",
    "length": 12.0,
    "beam": 4.0,
    "draft": 0.60,
    "rho": 1025.0,
    "g": 9.81,
    # Production panels 0.25 m x 0.25 m on the bottom, 0.20 m deep: waves down to about 1.4 m (6.6 rad/s),
    # where this hull's heave, roll and pitch RAOs are below 1 % of their peaks.
    "resolutions": {"coarse": (24, 8, 2), "production": (48, 16, 3), "fine": (72, 24, 4)},
    "output": "shiplanding_env/data/workboat_box_rao.npz",
    # Heave, pitch and roll resonances at about 2.3, 2.4 and 2.5 rad/s: the 0.05 rad/s band over 1.7-3.2.
    "omega_parts": ((0.2, 1.61, 0.2), (1.7, 3.201, 0.05), (3.3, 5.01, 0.1), (5.25, 8.01, 0.25)),
    "resonance_band": (1.6, 3.3),
    "check_omegas": (1.0, 1.8, 2.2, 2.4, 2.6, 3.5, 5.0),  # the coarse mesh (0.5 m panels) is valid to about 4.7
    "direction_check_omegas": (1.0, 2.2, 2.4, 2.6, 3.5),
    # A 12 m hull in waves of 5-10 m answers sharply to direction: at 15 deg linear interpolation lost up to 8 %
    # of the yaw peak and 4.6 % of roll's between grid directions; 7.5 deg quarters that.
    "direction_step_deg": 7.5,
}
HULLS = {"usv4": HULL, "workboat12": WORKBOAT}
"""The hulls this script computes, by the name ``--hull`` takes."""


def mass_box_height(hull: dict) -> float:
    """Height of the homogeneous mass box, keel to deck; centred on the waterline, so the CoG is at z = 0."""
    return 2.0 * hull["draft"]


DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
LID_Z = -0.01
"""Lid for irregular-frequency removal, 1 cm below the free surface (a lid at z = 0 agrees within 0.3 %)."""
ROLL_DAMPING_FRACTION = 0.05
"""Viscous roll damping, fraction of critical; potential flow gives about 0.055 more at the roll resonance."""
def directions_deg(hull: dict = HULL) -> np.ndarray:
    """The hull's grid of relative wave directions, deg: every ``direction_step_deg`` from 0."""
    return np.arange(0.0, 360.0, hull["direction_step_deg"])


CHECK_DIRECTIONS_DEG = (0.0, 45.0, 90.0, 135.0, 180.0)


def omega_grid(hull: dict = HULL) -> np.ndarray:
    """Frequencies (rad/s): 0.2-8, every 0.05 rad/s across the hull's heave, pitch and roll resonances.

    At 0.05 rad/s the RAO phase turns by at most about 13 degrees between grid points at the
    USV's pitch resonance, so linear interpolation of real and imaginary parts loses < 1 % of the
    amplitude there (each table's ``interpolation_error`` says how much it loses).
    """
    return np.round(np.concatenate([np.arange(*part) for part in hull["omega_parts"]]), 6)


def rigid_inertia(mass: float, hull: dict = HULL) -> np.ndarray:
    """6x6 inertia about the CoG of a homogeneous box ``L x B x mass_box_height`` of ``mass``."""
    length, beam, height = hull["length"], hull["beam"], mass_box_height(hull)
    ixx = mass * (beam**2 + height**2) / 12.0
    iyy = mass * (length**2 + height**2) / 12.0
    izz = mass * (length**2 + beam**2) / 12.0
    return np.diag([mass, mass, mass, ixx, iyy, izz])


def build_body(resolution: tuple[int, int, int], hull: dict = HULL):
    """The immersed hull (open at the waterline), its lid, rigid dofs about the CoG, mass = displacement."""
    import capytaine as cpt

    length, beam, draft = hull["length"], hull["beam"], hull["draft"]
    mesh = cpt.mesh_parallelepiped(size=(length, beam, draft), center=(0.0, 0.0, -draft / 2.0),
                                   resolution=resolution, missing_sides={"top"}, reflection_symmetry=True,
                                   name=hull["hull_id"])
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=mesh.generate_lid(z=LID_Z),
                            dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, 0.0)),
                            center_of_mass=(0.0, 0.0, 0.0), name=hull["hull_id"])
    body.mass = body.disp_mass(rho=hull["rho"])
    body.hull = hull  # the dict it was built from, for solve() and hull_properties()
    return body


def _release_matrix_cache() -> None:
    """Free the influence matrices of the last frequency.

    Capytaine 3.0.0 caches ``NestedBlockCirculantMatrix.to_BlockCirculantMatrix`` with
    ``functools.lru_cache`` (128 entries), which keeps every frequency's matrices alive: about
    80 MB a frequency on the production mesh, 7.9 GB peak for this script. Solving one frequency
    at a time and clearing that cache in between keeps the peak at 0.9 GB (the fine mesh).
    """
    try:
        from capytaine.tools.block_circulant_matrices import NestedBlockCirculantMatrix
    except ImportError:  # another Capytaine version: nothing to release
        return
    cached = getattr(NestedBlockCirculantMatrix.to_BlockCirculantMatrix, "cache_clear", None)
    if cached is not None:
        cached()


def solve(body, omegas, directions_rad):
    """Radiation and diffraction over ``omegas`` x ``directions_rad``; the dataset with inertia and stiffness."""
    import capytaine as cpt
    import xarray as xr

    solver, parts = cpt.BEMSolver(), []
    for omega in np.asarray(omegas, dtype=float):
        problems = xr.Dataset(coords={"omega": [omega], "wave_direction": np.asarray(directions_rad, dtype=float),
                                      "radiating_dof": list(DOFS), "water_depth": np.inf,
                                      "rho": body.hull["rho"], "g": body.hull["g"]})
        parts.append(solver.fill_dataset(problems, body, progress_bar=False))
        _release_matrix_cache()
    data = xr.concat(parts, dim="omega", data_vars="minimal", coords="minimal", compat="override")
    data["inertia_matrix"] = xr.DataArray(rigid_inertia(body.mass, body.hull), dims=("influenced_dof", "radiating_dof"),
                                          coords={"influenced_dof": list(DOFS), "radiating_dof": list(DOFS)})
    data["hydrostatic_stiffness"] = body.compute_hydrostatic_stiffness(rho=body.hull["rho"], g=body.hull["g"])
    return data


def diagonal(data, name: str, dof: str) -> np.ndarray:
    return np.asarray(data[name].sel(influenced_dof=dof, radiating_dof=dof).values, dtype=float)


def natural_frequency(data, dof: str) -> float:
    """Undamped, uncoupled natural frequency: the fixed point of ``omega^2 = C / (M + A(omega))``."""
    omegas = np.asarray(data["omega"].values, dtype=float)
    added = diagonal(data, "added_mass", dof)
    mass = float(data["inertia_matrix"].sel(influenced_dof=dof, radiating_dof=dof))
    stiffness = float(data["hydrostatic_stiffness"].sel(influenced_dof=dof, radiating_dof=dof))
    omega = np.sqrt(stiffness / mass)
    for _ in range(200):
        omega = np.sqrt(stiffness / (mass + np.interp(omega, omegas, added)))
    return float(omega)


def viscous_damping(data, omega_roll: float) -> np.ndarray:
    """6x6 linear damping with only B44 = ``ROLL_DAMPING_FRACTION`` of critical roll damping."""
    omegas = np.asarray(data["omega"].values, dtype=float)
    i44 = float(data["inertia_matrix"].sel(influenced_dof="Roll", radiating_dof="Roll"))
    c44 = float(data["hydrostatic_stiffness"].sel(influenced_dof="Roll", radiating_dof="Roll"))
    a44 = float(np.interp(omega_roll, omegas, diagonal(data, "added_mass", "Roll")))
    damping = np.zeros((6, 6))
    damping[3, 3] = 2.0 * ROLL_DAMPING_FRACTION * np.sqrt(c44 * (i44 + a44))
    return damping


def motions(data, damping: np.ndarray) -> np.ndarray:
    """Complex RAOs, shape (n_omega, n_direction, 6), dofs in :data:`DOFS` order."""
    import xarray as xr
    from capytaine.post_pro import rao

    dissipation = xr.DataArray(damping, dims=("influenced_dof", "radiating_dof"),
                               coords={"influenced_dof": list(DOFS), "radiating_dof": list(DOFS)})
    result = rao(data, dissipation=dissipation).transpose("omega", "wave_direction", "radiating_dof")
    return np.asarray(result.sel(radiating_dof=list(DOFS)).values, dtype=complex)


def potential_damping_ratio(data, dof: str, omega_n: float) -> float:
    omegas = np.asarray(data["omega"].values, dtype=float)
    mass = float(data["inertia_matrix"].sel(influenced_dof=dof, radiating_dof=dof))
    stiffness = float(data["hydrostatic_stiffness"].sel(influenced_dof=dof, radiating_dof=dof))
    added = float(np.interp(omega_n, omegas, diagonal(data, "added_mass", dof)))
    damping = float(np.interp(omega_n, omegas, diagonal(data, "radiation_damping", dof)))
    return damping / (2.0 * np.sqrt(stiffness * (mass + added)))


def convergence(damping: np.ndarray, hull: dict = HULL) -> dict:
    """Coarse and production meshes against the fine one at the hull's ``check_omegas`` x :data:`CHECK_DIRECTIONS_DEG`.

    Figures per dof: the largest ``|RAO_mesh - RAO_fine|`` over the check points divided by the
    largest ``|RAO_fine|`` there, and the relative change of the natural frequency (from the
    added mass at the check frequencies). The viscous roll damping is the production one, so
    the differences are the BEM discretisation alone.
    """
    directions = np.radians(CHECK_DIRECTIONS_DEG)
    results = {}
    for name in ("coarse", "production", "fine"):
        start = time.perf_counter()
        body = build_body(hull["resolutions"][name], hull)
        data = solve(body, hull["check_omegas"], directions)
        results[name] = {"rao": motions(data, damping),
                         "omega_n": {dof: natural_frequency(data, dof) for dof in ("Heave", "Roll", "Pitch")},
                         "panels": int(body.mesh.nb_faces), "lid_panels": int(body.lid_mesh.nb_faces),
                         "seconds": time.perf_counter() - start}
    fine = results["fine"]
    report = {"check_omegas_rad_s": list(hull["check_omegas"]), "check_directions_deg": list(CHECK_DIRECTIONS_DEG),
              "reference": "fine", "meshes": {}}
    for name, result in results.items():
        entry = {"resolution": list(hull["resolutions"][name]), "hull_panels": result["panels"],
                 "lid_panels": result["lid_panels"], "seconds": round(result["seconds"], 1)}
        if name != "fine":
            for i, dof in enumerate(DOFS):
                peak = np.abs(fine["rao"][..., i]).max()
                entry[f"{dof.lower()}_max_abs_diff_over_peak"] = float(
                    np.abs(result["rao"][..., i] - fine["rao"][..., i]).max() / peak)
                if dof in result["omega_n"]:
                    entry[f"{dof.lower()}_natural_frequency_rel_diff"] = float(
                        result["omega_n"][dof] / fine["omega_n"][dof] - 1.0)
        report["meshes"][name] = entry
    return report


def interpolation_check(omegas: np.ndarray, directions: np.ndarray, rao: np.ndarray, damping: np.ndarray,
                        hull: dict = HULL) -> dict:
    """Error of linear interpolation in the table, against BEM solutions between its grid points.

    Along omega: every midpoint of the grid in the hull's ``resonance_band`` at 0, 45 and 90
    degrees, interpolating real and imaginary parts (what :mod:`shiplanding_env.rao` does) and,
    for comparison, amplitude and unwrapped phase. Along direction: the midpoints after 0, 45, 90 and 135
    degrees (7.5, 52.5, 97.5 and 142.5 on a 15 deg grid) at a few grid frequencies. Figures: the largest error over the
    points divided by the dof's largest ``|RAO|`` on the grid.
    """
    body = build_body(hull["resolutions"]["production"], hull)
    low, high = hull["resonance_band"]
    in_band = (omegas >= low) & (omegas <= high)
    band = omegas[in_band]
    mid_omegas = 0.5 * (band[1:] + band[:-1])
    grid_directions = np.radians([0.0, 45.0, 90.0])
    columns = [int(np.argmin(np.abs(directions - d))) for d in grid_directions]
    exact = motions(solve(body, mid_omegas, grid_directions), damping)
    report: dict = {"omega_midpoints_rad_s": [float(mid_omegas[0]), float(mid_omegas[-1]), int(mid_omegas.size)],
                    "omega_directions_deg": [0.0, 45.0, 90.0]}
    for i, dof in enumerate(DOFS):
        peak = np.abs(rao[..., i]).max()
        err_reim = err_ampphase = 0.0
        for n, column in enumerate(columns):
            values = rao[:, column, i]
            reim = np.interp(mid_omegas, omegas, values.real) + 1j * np.interp(mid_omegas, omegas, values.imag)
            amplitude = np.interp(mid_omegas, omegas, np.abs(values))
            phase = np.interp(mid_omegas, omegas, np.unwrap(np.angle(values)))
            err_reim = max(err_reim, float(np.abs(reim - exact[:, n, i]).max() / peak))
            polar = amplitude * np.exp(1j * phase)
            err_ampphase = max(err_ampphase, float(np.abs(polar - exact[:, n, i]).max() / peak))
        report[f"{dof.lower()}_omega_re_im"] = err_reim
        report[f"{dof.lower()}_omega_amplitude_phase"] = err_ampphase
    check_omegas = np.array(hull["direction_check_omegas"])
    rows = [int(np.argmin(np.abs(omegas - w))) for w in check_omegas]
    middles = [d + 0.5 * hull["direction_step_deg"] for d in (0.0, 45.0, 90.0, 135.0)]
    mid_directions = np.radians(middles)
    exact = motions(solve(body, omegas[rows], mid_directions), damping)
    report["direction_midpoints_deg"] = middles
    report["direction_omegas_rad_s"] = [float(w) for w in omegas[rows]]
    closed = np.append(directions, directions[0] + 2.0 * np.pi)
    for i, dof in enumerate(DOFS):
        peak = np.abs(rao[..., i]).max()
        worst = 0.0
        for n, row in enumerate(rows):
            values = np.append(rao[row, :, i], rao[row, 0, i])
            interp = (np.interp(mid_directions, closed, values.real)
                      + 1j * np.interp(mid_directions, closed, values.imag))
            worst = max(worst, float(np.abs(interp - exact[n, :, i]).max() / peak))
        report[f"{dof.lower()}_direction_re_im"] = worst
    return report


def hull_properties(body, data) -> dict:
    """Hydrostatics, mass properties and natural periods of the production body."""
    length, beam, draft = body.hull["length"], body.hull["beam"], body.hull["draft"]
    stiffness = np.asarray(data["hydrostatic_stiffness"].values, dtype=float)
    inertia = np.asarray(data["inertia_matrix"].values, dtype=float)
    mass = float(body.mass)
    z_b = float(body.center_of_buoyancy[2])
    bm_t = beam**2 / (12.0 * draft)
    bm_l = length**2 / (12.0 * draft)
    natural = {}
    omegas = np.asarray(data["omega"].values, dtype=float)
    for dof in ("Heave", "Roll", "Pitch"):
        omega_n = natural_frequency(data, dof)
        natural[dof.lower()] = {
            "omega_rad_s": omega_n, "period_s": 2.0 * np.pi / omega_n,
            "added_mass": float(np.interp(omega_n, omegas, diagonal(data, "added_mass", dof))),
            "potential_damping_ratio": potential_damping_ratio(data, dof, omega_n),
        }
    return {
        "mass_kg": mass, "displacement_m3": float(body.disp_volume),
        "centre_of_gravity_m": [0.0, 0.0, 0.0], "rotation_centre_m": [0.0, 0.0, 0.0],
        "centre_of_buoyancy_m": [float(c) for c in body.center_of_buoyancy],
        "waterplane_area_m2": float(body.waterplane_area),
        "mass_distribution": f"homogeneous solid box {length} x {beam} x {mass_box_height(body.hull)} m centred on the "
                             "waterline (keel at z = -T, deck at z = +T)",
        "inertia_kg_m2": {"Ixx": inertia[3, 3], "Iyy": inertia[4, 4], "Izz": inertia[5, 5]},
        "radii_of_gyration_m": {"kxx": float(np.sqrt(inertia[3, 3] / mass)),
                                "kyy": float(np.sqrt(inertia[4, 4] / mass)),
                                "kzz": float(np.sqrt(inertia[5, 5] / mass))},
        "KB_m": draft + z_b, "KG_m": draft, "BM_T_m": bm_t, "BM_L_m": bm_l,
        "GM_T_m": float(body.transversal_metacentric_height), "GM_L_m": float(body.longitudinal_metacentric_height),
        "C33_N_m": stiffness[2, 2], "C44_N_m_rad": stiffness[3, 3], "C55_N_m_rad": stiffness[4, 4],
        "natural": natural,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hull", choices=sorted(HULLS), default="usv4", help="the hull to compute (default usv4)")
    parser.add_argument("--output", type=Path, default=None,
                        help="npz to write (default: the hull's table in shiplanding_env/data)")
    parser.add_argument("--skip-convergence", action="store_true", help="skip the coarse/fine mesh comparison")
    args = parser.parse_args(argv)
    hull = HULLS[args.hull]
    output = args.output if args.output is not None else Path(hull["output"])

    import capytaine as cpt

    start = time.perf_counter()
    omegas, directions = omega_grid(hull), np.radians(directions_deg(hull))
    body = build_body(hull["resolutions"]["production"], hull)
    data = solve(body, omegas, directions)
    properties = hull_properties(body, data)
    if not (properties["GM_T_m"] > 0.0 and properties["GM_L_m"] > 0.0):
        raise SystemExit(f"hull is unstable: GM_T = {properties['GM_T_m']:.3f} m, GM_L = {properties['GM_L_m']:.3f} m")
    damping = viscous_damping(data, properties["natural"]["roll"]["omega_rad_s"])
    rao = motions(data, damping)
    bem_seconds = time.perf_counter() - start
    report = None if args.skip_convergence else convergence(damping, hull)
    interpolation = None if args.skip_convergence else interpolation_check(omegas, directions, rao, damping, hull)

    threads = f"OMP_NUM_THREADS={os.environ['OMP_NUM_THREADS']} " if "OMP_NUM_THREADS" in os.environ else ""
    metadata = {
        "hull_id": hull["hull_id"], "description": hull["description"],
        "length_m": hull["length"], "beam_m": hull["beam"], "draft_m": hull["draft"],
        "deck_height_above_waterline_m": mass_box_height(hull) - hull["draft"], "rho_kg_m3": hull["rho"],
        "g": hull["g"],
        **properties,
        "roll_viscous_damping": {"fraction_of_critical": ROLL_DAMPING_FRACTION, "B44_N_m_s_rad": float(damping[3, 3]),
                                 "definition": "2 zeta sqrt(C44 (I44 + A44(omega_roll))), added to the potential "
                                               "radiation damping; heave and pitch: potential damping only"},
        "mesh": {"resolution_length_beam_draft": list(hull["resolutions"]["production"]),
                 "hull_panels": int(body.mesh.nb_faces), "lid_panels": int(body.lid_mesh.nb_faces), "lid_z_m": LID_Z,
                 "symmetry": "xOz and yOz reflection", "max_panel_radius_m": float(body.mesh.faces_radiuses.max()),
                 "minimal_computable_wavelength_m": float(body.minimal_computable_wavelength)},
        "convergence": report, "interpolation_error": interpolation,
        "omega_range_rad_s": [float(omegas[0]), float(omegas[-1])], "n_omega": int(omegas.size),
        "direction_step_deg": hull["direction_step_deg"], "n_direction": int(directions.size),
        "dofs": [d.lower() for d in DOFS],
        "conventions": {
            "frame": "origin at the centre of the waterplane = CoG = rotation centre; x to the bow, y to port, z up",
            "rotations": "right-handed about +x (roll: positive lowers starboard) and +y "
                         "(pitch: positive lowers the bow)",
            "time": "complex amplitude X means Re(X exp(-i omega t))",
            "wave": "relative direction beta = where the wave travels TO, rad from body +x "
                    "(0 following, pi head seas); incoming elevation "
                    "Re(exp(i k (x cos beta + y sin beta)) exp(-i omega t)), deep water",
            "project": "a cos(k.r - omega t + phi) = Re(a e^{i phi} e^{i k.r} e^{-i omega t}): motion = "
                       "Re(RAO a e^{i phi} e^{-i omega t}) for a vessel at rest at r = 0",
            "units": "heave, surge, sway in m per m of wave amplitude; roll, pitch, yaw in rad per m",
        },
        "solver": {"capytaine_version": cpt.__version__, "green_function": "Delhommeau (default)",
                   "method": "indirect", "water_depth": "infinite", "bem_seconds": round(bem_seconds, 1)},
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "command": threads + shlex.join([Path(sys.executable).as_posix(), *sys.argv]),
        "python": platform.python_version(), "numpy": np.__version__,
    }
    output.parent.mkdir(parents=True, exist_ok=True)
    arrays = {dof.lower(): rao[..., i] for i, dof in enumerate(DOFS)}
    np.savez_compressed(
        output, omega=omegas, direction=directions, **arrays,
        excitation=np.asarray(data["excitation_force"].transpose("omega", "wave_direction", "influenced_dof")
                              .sel(influenced_dof=list(DOFS)).values, dtype=complex),
        added_mass=np.asarray(data["added_mass"].transpose("omega", "influenced_dof", "radiating_dof")
                              .sel(influenced_dof=list(DOFS), radiating_dof=list(DOFS)).values, dtype=float),
        radiation_damping=np.asarray(data["radiation_damping"].transpose("omega", "influenced_dof", "radiating_dof")
                                     .sel(influenced_dof=list(DOFS), radiating_dof=list(DOFS)).values, dtype=float),
        inertia_matrix=np.asarray(data["inertia_matrix"].values, dtype=float),
        hydrostatic_stiffness=np.asarray(data["hydrostatic_stiffness"].sel(influenced_dof=list(DOFS),
                                                                           radiating_dof=list(DOFS)).values,
                                         dtype=float),
        viscous_damping=damping, metadata=np.array(json.dumps(metadata, default=float)),
    )
    print(json.dumps({k: metadata[k] for k in ("hull_id", "mass_kg", "GM_T_m", "GM_L_m", "natural",
                                               "roll_viscous_damping", "mesh", "convergence", "interpolation_error",
                                               "solver")},
                     indent=1, default=float))
    print(f"wrote {output} ({output.stat().st_size / 1024:.0f} KiB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
