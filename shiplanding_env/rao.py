"""Vessel response amplitude operators (RAOs): a table computed offline, loaded and interpolated with numpy.

The shipped table (``data/usv_box_rao.npz``) is the 4 m x 3 m box-barge USV of ``docs/hull.md``,
computed by ``tools/compute_raos.py`` with the Capytaine BEM solver. Loading and evaluating it
needs numpy only; Capytaine is needed only to regenerate it.

Conventions
-----------
* Hull frame: origin at the centre of the waterplane, which is the centre of gravity and the
  rotation centre; x to the bow, y to port, z up. Roll is right-handed about +x (positive
  lowers the starboard side), pitch about +y (positive lowers the bow): the small-angle Z-Y-X
  Euler roll and pitch of a z-up frame. A point of the deck at hull offset ``(dx, dy)`` rises
  by ``heave + roll dy - pitch dx`` (small angles).
* Relative wave direction ``beta``: where the wave travels TO, rad from the hull's +x axis.
  ``beta = 0``: the waves travel towards the bow, i.e. they come from astern (following seas);
  ``beta = pi``: head seas; ``beta = pi / 2``: beam seas travelling to port (from starboard).
  In the world, ``beta = wave direction - vessel heading`` (:func:`relative_direction`).
* RAO ``H``: complex, per unit wave amplitude (heave, surge, sway in m/m; roll, pitch, yaw in
  rad/m), with the time dependence ``exp(-i omega t)`` and the phase of the wave at the CoG:
  a vessel at rest at ``r0`` in the component ``a cos(k . r - omega t + phi)`` moves as
  ``Re(H a exp(i (k . r0 - omega t + phi))) = a |H| cos(k . r0 - omega t + phi + arg H)``.
  Long waves: ``heave -> 1``, ``pitch -> -i k cos(beta)``, ``roll -> i k sin(beta)``
  (the hull follows the surface and its slope).

A moving vessel: the encounter-frequency approximation
------------------------------------------------------
The table holds zero-speed RAOs. For a vessel with velocity ``v`` (low Froude number; the
default 0.5 m/s is Fn = 0.08 for this 4 m hull) each component is evaluated at its encounter
frequency ``omega_e = |omega - k . v|`` (Fossen, *Handbook of Marine Craft Hydrodynamics and
Motion Control*, 2nd ed., Wiley 2021, the chapter on environmental forces: zero-speed motion
RAOs evaluated at the encounter frequency; Faltinsen, *Sea Loads on Ships and Offshore
Structures*, CUP 1990, for the encounter frequency of a ship at forward speed). The wave
phase at the vessel is ``theta(t) = k . p(t) - omega t + phi`` (``world.component_phase``), whose
rate ``k . v - omega`` (``world``'s ``rate``) is negative in the usual case: the vessel sees
``exp(-i omega_e t)`` and moves as ``a Re(H(omega_e, beta) exp(i theta(t)))``. When the vessel
overtakes the waves (``k . v > omega``, following seas) the rate is positive: the crests pass
the hull from bow to stern, as waves of direction ``beta + pi`` would, and the time dependence is
reversed, so the multiplier of ``exp(i theta(t))`` is ``conj(H(omega_e, beta + pi))``. This keeps
the response causal (it lags the wave by ``arg H / omega_e`` for either sign) and continuous
through ``omega_e = 0``. :meth:`RaoTable.world_response` applies the rule. The approximation
uses the wavenumber ``omega_e^2 / g`` of the table instead of the wave's own ``k``; it degrades
as the speed grows and is crude in overtaking seas.

Interpolation
-------------
Bilinear in (omega, beta) on the real and imaginary parts, periodic in beta. Amplitude and
unwrapped phase would keep the modulus between grid points near a resonance, but they invent a
non-zero amplitude wherever the RAO passes through zero and changes sign: pitch across beam
seas, roll across head and following seas, heave at its cancellation frequencies. Real and
imaginary parts pass through those zeros exactly, and the grid is dense (0.05 rad/s) across the
resonances, so their chord error stays small there (the table's ``metadata["interpolation_error"]``
quotes both, measured against BEM solutions at the grid midpoints).

Outside the grid: below the lowest frequency ``omega_0`` each dof blends from the long-wave
limit ``L`` (heave 1, surge ``i cos beta``, sway ``i sin beta``, roll, pitch and yaw 0) to the
table as ``L + (H(omega_0) - L) (omega / omega_0)^2``, so roll and pitch scale like the wave
slope ``k = omega^2 / g``. Above the highest frequency the response is 0: such waves are much
shorter than the hull; on the shipped table heave, roll and pitch are below 0.1 % of their peaks
at its last frequency (8 rad/s), surge and sway 3 %, yaw 7 %.
"""

from __future__ import annotations

import json
import math
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from shiplanding_env.params import GRAVITY

DEFAULT_TABLE = Path(__file__).resolve().parent / "data" / "usv_box_rao.npz"
"""The shipped table: the box-barge USV of ``docs/hull.md``."""
DEFAULT_HULL = "usv_box_L4.0_B3.0_T0.40"
MOTION_DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
"""Dofs a table may hold, in the order of the 6x6 hydrodynamic matrices."""
REQUIRED_DOFS = ("heave", "roll", "pitch")
TWO_PI = 2.0 * math.pi


def relative_direction(wave_direction, heading) -> np.ndarray:
    """Wave direction relative to the hull, ``(wave_direction - heading) mod 2 pi``, rad.

    Both angles are where-to directions from the world +x axis (the vessel's heading is where
    its bow points); the result is the table's ``beta`` (0 following seas, pi head seas).
    """
    return np.mod(np.asarray(wave_direction, dtype=float) - np.asarray(heading, dtype=float), TWO_PI)


def encounter(wave_vector, vessel_velocity) -> tuple[np.ndarray, np.ndarray]:
    """``(omega_e, rate)`` of deep-water components ``wave_vector`` (..., 2) seen from ``vessel_velocity``.

    ``rate = k . v - omega`` is the signed rate of the wave phase at the vessel (as in
    :mod:`shiplanding_env.world`), ``omega = sqrt(g |k|)``, and ``omega_e = |rate|``.
    """
    k = np.asarray(wave_vector, dtype=float)
    v = np.asarray(vessel_velocity, dtype=float)
    if k.shape[-1:] != (2,) or v.shape != (2,):
        raise ValueError(f"wave_vector must have shape (..., 2) and vessel_velocity (2,), got {k.shape} and {v.shape}")
    rate = k[..., 0] * v[0] + k[..., 1] * v[1] - np.sqrt(GRAVITY * np.hypot(k[..., 0], k[..., 1]))
    return np.abs(rate), rate


def _long_wave_limit(dof: str, beta: np.ndarray) -> np.ndarray:
    """Response to an infinitely long wave: the hull rides the surface (heave 1, the orbit for surge and sway)."""
    if dof == "heave":
        return np.ones(beta.shape, dtype=complex)
    if dof == "surge":
        return 1j * np.cos(beta)
    if dof == "sway":
        return 1j * np.sin(beta)
    return np.zeros(beta.shape, dtype=complex)


def _hydro_shapes(n_omega: int, n_direction: int) -> dict[str, tuple[int, ...]]:
    return {"excitation": (n_omega, n_direction, 6), "added_mass": (n_omega, 6, 6),
            "radiation_damping": (n_omega, 6, 6), "inertia_matrix": (6, 6), "hydrostatic_stiffness": (6, 6),
            "viscous_damping": (6, 6)}


HYDRODYNAMIC_ARRAYS = tuple(_hydro_shapes(0, 0))
"""Optional arrays of a table: excitation force (N or N m per m), added mass, radiation damping, mass and
stiffness matrices, viscous damping; dofs in :data:`MOTION_DOFS` order, about the CoG."""


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.array(array, copy=True)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class RaoTable:
    """Complex RAOs of one hull on a grid of frequency and relative wave direction.

    Parameters
    ----------
    omega : (n_omega,) frequencies in rad/s, positive and strictly increasing.
    direction : (n_direction,) relative wave directions ``beta`` in rad, strictly increasing in
        [0, 2 pi): where the waves travel to, from the hull's +x axis (0 following, pi head seas).
    motions : dof name -> (n_omega, n_direction) complex RAO; must hold heave, roll and pitch
        (surge, sway and yaw are optional), units and phase as in the module docstring.
    metadata : the hull and how the table was made (``hull_id``, dimensions, mass, ...).
    hydrodynamics : optional arrays named in :data:`HYDRODYNAMIC_ARRAYS` (needed for
        :meth:`natural_frequency`).
    source : where the table came from, for error messages.
    """

    omega: np.ndarray = field(repr=False)
    direction: np.ndarray = field(repr=False)
    motions: Mapping[str, np.ndarray] = field(repr=False)
    metadata: Mapping[str, object] = field(default_factory=dict, repr=False)
    hydrodynamics: Mapping[str, np.ndarray] = field(default_factory=dict, repr=False)
    source: str = "<in memory>"

    def __post_init__(self) -> None:
        where = f"RAO table {self.source}"
        omega = self._vector("omega", self.omega)
        if np.any(omega <= 0.0) or np.any(np.diff(omega) <= 0.0):
            raise ValueError(f"{where}: omega must be positive and strictly increasing, got {omega!r}")
        direction = self._vector("direction", self.direction)
        if np.any(direction < 0.0) or np.any(direction >= TWO_PI) or np.any(np.diff(direction) <= 0.0):
            raise ValueError(f"{where}: direction must be strictly increasing in [0, 2 pi) rad, got {direction!r}")
        if not isinstance(self.motions, Mapping):
            raise ValueError(f"{where}: motions must map dof names to arrays, got {type(self.motions).__name__}")
        missing = [dof for dof in REQUIRED_DOFS if dof not in self.motions]
        unknown = [dof for dof in self.motions if dof not in MOTION_DOFS]
        if missing or unknown:
            raise ValueError(f"{where}: motions must hold {list(REQUIRED_DOFS)} (optional: surge, sway, yaw); "
                             f"missing {missing}, unknown {unknown}")
        shape = (omega.size, direction.size)
        motions = {dof: self._array(dof, self.motions[dof], shape, complex) for dof in MOTION_DOFS
                   if dof in self.motions}
        if not isinstance(self.metadata, Mapping):
            raise ValueError(f"{where}: metadata must be a mapping, got {type(self.metadata).__name__}")
        hull_id = self.metadata.get("hull_id")
        if hull_id is not None and not isinstance(hull_id, str):
            raise ValueError(f"{where}: metadata hull_id must be a string, got {hull_id!r}")
        shapes = _hydro_shapes(*shape)
        unknown = [name for name in self.hydrodynamics if name not in shapes]
        if unknown:
            raise ValueError(f"{where}: unknown hydrodynamic array(s) {unknown}; expected some of {list(shapes)}")
        hydro = {name: self._array(name, self.hydrodynamics[name], shapes[name],
                                   complex if name == "excitation" else float)
                 for name in shapes if name in self.hydrodynamics}
        object.__setattr__(self, "omega", omega)
        object.__setattr__(self, "direction", direction)
        object.__setattr__(self, "motions", MappingProxyType(motions))
        object.__setattr__(self, "metadata", MappingProxyType(dict(self.metadata)))
        object.__setattr__(self, "hydrodynamics", MappingProxyType(hydro))

    def _vector(self, name: str, values) -> np.ndarray:
        array = self._array(name, values, None, float)
        if array.ndim != 1 or array.size < 2:
            raise ValueError(f"RAO table {self.source}: {name} must be 1-D with at least 2 entries, "
                             f"got shape {array.shape}")
        return array

    def _array(self, name: str, values, shape: tuple[int, ...] | None, dtype) -> np.ndarray:
        where = f"RAO table {self.source}"
        try:
            array = np.asarray(values)
        except (TypeError, ValueError):
            raise ValueError(f"{where}: {name} is not an array, got {type(values).__name__}") from None
        if array.dtype.kind not in "biufc" or (dtype is float and array.dtype.kind == "c"):
            raise ValueError(f"{where}: {name} must be {'complex' if dtype is complex else 'real'} numbers, "
                             f"got dtype {array.dtype}")
        if shape is not None and array.shape != shape:
            raise ValueError(f"{where}: {name} has shape {array.shape}, expected {shape}")
        array = array.astype(dtype)
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{where}: {name} has {int(np.sum(~np.isfinite(array)))} non-finite value(s)")
        return _frozen(array)

    def __repr__(self) -> str:
        return (f"RaoTable(hull_id={self.hull_id!r}, omega={self.omega[0]:g}..{self.omega[-1]:g} rad/s "
                f"x {self.omega.size}, direction x {self.direction.size}, dofs={self.dofs}, source={self.source!r})")

    @classmethod
    def load(cls, path: str | Path | None = None, hull: str | None = None) -> RaoTable:
        """Read a table written by ``tools/compute_raos.py`` (default: the shipped one).

        Parameters
        ----------
        path : the ``.npz`` file; None for the shipped table of ``hull`` (:data:`shiplanding_env.hulls.HULLS`),
            or :data:`DEFAULT_TABLE` when ``hull`` is None too.
        hull : if given, the ``hull_id`` the table must be for (a table of another hull raises).

        Raises
        ------
        ValueError
            naming the file and what is wrong: missing or unreadable file, missing array, bad
            metadata, wrong shape, non-finite values, another hull.
        """
        if path is not None and not isinstance(path, (str, Path)):
            raise ValueError(f"RAO table path must be a str or a Path (or None for the shipped table), got {path!r}")
        if path is None and hull is not None:
            from shiplanding_env.hulls import HULLS, shipped_table

            path = shipped_table(hull)
            if path is None:
                raise ValueError(f"no shipped RAO table for hull {hull!r}; the shipped hulls are "
                                 f"{sorted(h.hull_id for h in HULLS.values())} (or give the table's path)")
        path = DEFAULT_TABLE if path is None else Path(path)
        if not path.is_file():
            raise ValueError(f"RAO table {path}: no such file")
        try:
            archive = np.load(path, allow_pickle=False)
        except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
            raise ValueError(f"RAO table {path}: not a readable .npz archive ({exc})") from None
        if not isinstance(archive, np.lib.npyio.NpzFile):
            raise ValueError(f"RAO table {path}: expected an .npz archive of named arrays, got a single array")
        with archive:
            names = set(archive.files)
            missing = [name for name in ("omega", "direction", *REQUIRED_DOFS, "metadata") if name not in names]
            if missing:
                raise ValueError(f"RAO table {path}: missing array(s) {missing}; it has {sorted(names)}")

            def read(name: str) -> np.ndarray:
                try:
                    return archive[name]
                except (ValueError, OSError, zipfile.BadZipFile) as exc:
                    raise ValueError(f"RAO table {path}: cannot read array {name!r} ({exc})") from None

            raw = read("metadata")
            try:
                metadata = json.loads(str(raw[()]))
            except (json.JSONDecodeError, TypeError, ValueError, IndexError):
                raise ValueError(f"RAO table {path}: metadata is not a JSON string") from None
            if not isinstance(metadata, dict) or not isinstance(metadata.get("hull_id"), str):
                raise ValueError(f"RAO table {path}: metadata must be a JSON object with a string 'hull_id'")
            table = cls(omega=read("omega"), direction=read("direction"),
                        motions={dof: read(dof) for dof in MOTION_DOFS if dof in names}, metadata=metadata,
                        hydrodynamics={name: read(name) for name in HYDRODYNAMIC_ARRAYS if name in names},
                        source=str(path))
        if hull is not None and table.hull_id != hull:
            raise ValueError(f"RAO table {path} is for hull {table.hull_id!r}, not the requested {hull!r}")
        return table

    @property
    def hull_id(self) -> str | None:
        return self.metadata.get("hull_id")

    @property
    def dofs(self) -> tuple[str, ...]:
        """The dofs this table holds, in :data:`MOTION_DOFS` order."""
        return tuple(self.motions)

    @property
    def heave(self) -> np.ndarray:
        return self.motions["heave"]

    @property
    def roll(self) -> np.ndarray:
        return self.motions["roll"]

    @property
    def pitch(self) -> np.ndarray:
        return self.motions["pitch"]

    def evaluate(self, omega_encounter, relative_direction, dofs: Sequence[str] = REQUIRED_DOFS
                 ) -> tuple[np.ndarray, ...]:
        """RAOs at frequencies ``omega_encounter`` (rad/s, >= 0) and directions ``relative_direction`` (rad).

        The two arguments broadcast against each other (one entry per wave component, say).
        Returns one complex array per entry of ``dofs`` (default: heave, roll, pitch), of the
        broadcast shape. Interpolation and the behaviour outside the grid are described in the
        module docstring. For a moving vessel pass the encounter frequency, or use
        :meth:`world_response`, which also handles waves that the vessel overtakes.
        """
        where = f"RaoTable({self.hull_id!r}).evaluate"
        omega = np.asarray(omega_encounter, dtype=float)
        beta = np.asarray(relative_direction, dtype=float)
        if not np.all(np.isfinite(omega)) or np.any(omega < 0.0):
            raise ValueError(f"{where}: omega_encounter must be finite and >= 0 rad/s, got {omega_encounter!r}")
        if not np.all(np.isfinite(beta)):
            raise ValueError(f"{where}: relative_direction must be finite, got {relative_direction!r}")
        if isinstance(dofs, str):
            dofs = (dofs,)
        unknown = [dof for dof in dofs if dof not in self.motions]
        if unknown:
            raise ValueError(f"{where}: unknown dof(s) {unknown}; this table has {list(self.dofs)}")
        omega, beta = np.broadcast_arrays(omega, beta)

        w, d = self.omega, self.direction
        clamped = np.clip(omega, w[0], w[-1])
        i = np.clip(np.searchsorted(w, clamped, side="right") - 1, 0, w.size - 2)
        s = (clamped - w[i]) / (w[i + 1] - w[i])
        closed = np.append(d, d[0] + TWO_PI)
        b = d[0] + np.mod(beta - d[0], TWO_PI)
        j = np.clip(np.searchsorted(closed, b, side="right") - 1, 0, d.size - 1)
        t = (b - closed[j]) / (closed[j + 1] - closed[j])
        j1 = (j + 1) % d.size
        below, above = omega < w[0], omega > w[-1]
        blend = (omega / w[0]) ** 2

        out = []
        for dof in dofs:
            table = self.motions[dof]
            value = ((1.0 - s) * ((1.0 - t) * table[i, j] + t * table[i, j1])
                     + s * ((1.0 - t) * table[i + 1, j] + t * table[i + 1, j1]))
            if np.any(below):
                limit = _long_wave_limit(dof, beta)
                value = np.where(below, limit + (value - limit) * blend, value)
            out.append(np.where(above, 0.0 + 0.0j, value))
        return tuple(out)

    def world_response(self, wave_vector, vessel_velocity, heading: float | None = None,
                       dofs: Sequence[str] = REQUIRED_DOFS) -> tuple[np.ndarray, ...]:
        """Multipliers ``G`` of the wave phase at the vessel, per component, for a vessel moving in the world.

        Component ``j`` (``a_j cos(theta_j(t))`` at the vessel, ``theta_j = k_j . p(t) - omega_j t
        + phi_j``) moves the hull by ``a_j Re(G_j exp(i theta_j(t))) = a_j |G_j| cos(theta_j(t) +
        arg G_j)``; its rate is ``a_j Re(i rate_j G_j exp(i theta_j))``.

        Parameters
        ----------
        wave_vector : (..., 2) wave vectors (rad/m) in the world, pointing where the waves travel.
        vessel_velocity : (2,) vessel velocity in the world, m/s.
        heading : where the bow points, rad from world +x; default: the course over ground
            ``atan2(v_y, v_x)`` (as :attr:`shiplanding_env.Vessel.heading`; 0 at rest).
        dofs : which dofs (default heave, roll, pitch).

        ``G = H(omega_e, beta)`` when the waves pass the vessel as usual (``k . v < omega``) and
        ``conj(H(omega_e, beta + pi))`` when the vessel overtakes them (``k . v > omega``): see
        the module docstring for the encounter-frequency approximation behind both.
        """
        v = np.asarray(vessel_velocity, dtype=float)
        omega_e, rate = encounter(wave_vector, v)
        if heading is None:
            heading = math.atan2(float(v[1]), float(v[0]))
        k = np.asarray(wave_vector, dtype=float)
        beta = relative_direction(np.arctan2(k[..., 1], k[..., 0]), heading)
        overtaken = rate > 0.0
        values = self.evaluate(omega_e, np.where(overtaken, beta + math.pi, beta), dofs)
        return tuple(np.where(overtaken, np.conj(h), h) for h in values)

    def natural_frequency(self, dof: str) -> float:
        """Undamped, uncoupled natural frequency (rad/s): the fixed point of ``omega^2 = C / (M + A(omega))``.

        Needs the table's ``added_mass``, ``inertia_matrix`` and ``hydrostatic_stiffness``; only
        heave, roll and pitch have a restoring stiffness.
        """
        where = f"RaoTable({self.hull_id!r}).natural_frequency"
        if dof not in ("heave", "roll", "pitch"):
            raise ValueError(f"{where}: dof must be 'heave', 'roll' or 'pitch', got {dof!r}")
        missing = [n for n in ("added_mass", "inertia_matrix", "hydrostatic_stiffness") if n not in self.hydrodynamics]
        if missing:
            raise ValueError(f"{where}: the table {self.source} has no {missing}")
        n = MOTION_DOFS.index(dof)
        added = self.hydrodynamics["added_mass"][:, n, n]
        mass = float(self.hydrodynamics["inertia_matrix"][n, n])
        stiffness = float(self.hydrodynamics["hydrostatic_stiffness"][n, n])
        omega = math.sqrt(stiffness / mass)
        for _ in range(200):
            omega = math.sqrt(stiffness / (mass + float(np.interp(omega, self.omega, added))))
        return omega
