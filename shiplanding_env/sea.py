"""Sea, vessel and deck: the Python view of the world (paper eqs. (6)-(13)).

A :class:`Sea` is a sum of deep-water wave components (:class:`MonochromaticWave`); the
paper's sea is one component. A :class:`DeckModel` says how the deck moves on that sea (the
paper's :class:`PointFloatDeck` heaves with the sea at the vessel and never tilts). Every
formula lives in :mod:`shiplanding_env.world`; :class:`DeckMotion` evaluates it on the packed
world array, the same array the compiled simulator reads.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from dataclasses import fields as dataclass_fields
from typing import ClassVar

import numpy as np

from shiplanding_env import world as W
from shiplanding_env.params import GRAVITY

TWO_PI = 2.0 * math.pi


def check_finite(owner: str, name: str, values) -> tuple[float, ...]:
    """``values`` as floats, or ``ValueError`` naming ``owner.name`` and the value (the scenario's parts share it)."""
    try:
        out = tuple(map(float, values))
    except (TypeError, ValueError):
        raise ValueError(f"{owner}.{name} must be a sequence of numbers, got {values!r}") from None
    if not all(map(math.isfinite, out)):
        raise ValueError(f"{owner}.{name} must be finite, got {values!r}")
    return out


@dataclass(frozen=True)
class MonochromaticWave:
    """One wave component ``h(r, t) = A cos(k . r - omega(k) t + phi)``, eq. (6), in deep water.

    Parameters
    ----------
    wave_vector : (k_x, k_y) in rad/m, pointing where the wave travels; ``|k| = 2 pi / lambda``.
    amplitude : A in m, the crest height above the mean sea level (the paper's MWH).
    phase : phi in rad.
    """

    wave_vector: tuple[float, float] = (1.0, 1.0)
    amplitude: float = 0.5
    phase: float = 0.0

    def __post_init__(self) -> None:
        k = check_finite("MonochromaticWave", "wave_vector", self.wave_vector)
        if len(k) != 2:
            raise ValueError(f"MonochromaticWave.wave_vector must have 2 entries, got {self.wave_vector!r}")
        object.__setattr__(self, "wave_vector", k)
        norm = math.hypot(*k)
        if not 0.001 <= norm <= 10.0:
            raise ValueError(f"|wave_vector| must be in [0.001, 10] rad/m (wavelengths 0.63 m to 6.3 km), "
                             f"got {norm:.4g} from {k!r}")
        (amplitude,) = check_finite("MonochromaticWave", "amplitude", (self.amplitude,))
        if not 0.0 < amplitude <= 3.0:
            raise ValueError(f"MonochromaticWave.amplitude must be in (0, 3] m, got {self.amplitude!r}")
        object.__setattr__(self, "amplitude", amplitude)
        (phase,) = check_finite("MonochromaticWave", "phase", (self.phase,))
        object.__setattr__(self, "phase", phase)

    @property
    def wavenumber(self) -> float:
        """``|k|`` in rad/m."""
        return math.hypot(*self.wave_vector)

    @property
    def wavelength(self) -> float:
        """``lambda = 2 pi / |k|``, eq. (7)."""
        return TWO_PI / self.wavenumber

    @property
    def angular_frequency(self) -> float:
        """Deep-water dispersion ``omega^2 = g |k|``, eq. (8)."""
        return math.sqrt(GRAVITY * self.wavenumber)

    @property
    def phase_speed(self) -> float:
        """``|v_sea| = omega / |k|``, eq. (10)."""
        return self.angular_frequency / self.wavenumber

    @property
    def period(self) -> float:
        """Wave period seen by a fixed observer, eq. (9): ``2 pi / omega``."""
        return TWO_PI / self.angular_frequency

    @property
    def direction(self) -> float:
        """Direction the wave travels to, rad from +x."""
        return math.atan2(self.wave_vector[1], self.wave_vector[0])

    def height(self, x: float, y: float, t: float) -> float:
        """Sea surface height of this component at (x, y) and time t, eq. (6)."""
        kx, ky = self.wave_vector
        return self.amplitude * math.cos(kx * x + ky * y - self.angular_frequency * t + self.phase)

    def encounter_rate(self, velocity: tuple[float, float]) -> float:
        """Signed rate ``k . v - omega`` at which the wave phase changes for a moving observer."""
        kx, ky = self.wave_vector
        return kx * velocity[0] + ky * velocity[1] - self.angular_frequency

    def encounter_period(self, velocity: tuple[float, float]) -> float:
        """Time between two crests seen from a vessel with ``velocity``, eq. (13): ``2 pi / |omega - k . v|``."""
        rate = abs(self.encounter_rate(velocity))
        return math.inf if rate == 0.0 else TWO_PI / rate


class Sea:
    """A sea: the sum of the wave components :meth:`components` returns (the seam for new seas).

    Subclasses only say which components they are made of (a spectrum, a preset, a test's own
    two-wave sea); elevation, packing and the deck motion follow from the components.
    """

    def components(self) -> tuple[MonochromaticWave, ...]:
        raise NotImplementedError

    def elevation(self, x: float, y: float, t: float) -> float:
        """Sea surface height at (x, y) and time t."""
        return sum(c.height(x, y, t) for c in self.components())

    @property
    def crest_height(self) -> float:
        """Highest elevation the sea can reach, ``sum_j A_j`` (the MWH for one component)."""
        return sum(c.amplitude for c in self.components())

    @property
    def sea_state(self) -> tuple[float, float]:
        """``(Hs, Tp)`` of a spectral sea, in m and s; ``(0, 0)`` for a sea not drawn from a spectrum."""
        return 0.0, 0.0

    def dominant(self) -> MonochromaticWave:
        """The largest component (the first of equal ones)."""
        return max(self.components(), key=lambda c: c.amplitude)

    def describe(self) -> dict:
        """Flat figures for tables: the dominant component, the number of components and the crest."""
        d = self.dominant()
        hs, tp = self.sea_state
        return {"components": len(self.components()), "amplitude": d.amplitude, "wavenumber": d.wavenumber,
                "wave_direction_deg": math.degrees(d.direction) % 360.0, "phase": d.phase,
                "crest_height": self.crest_height, "hs": hs, "tp": tp}


@dataclass(frozen=True)
class WaveComponents(Sea):
    """A sea given by its components explicitly; ``WaveComponents.monochromatic()`` is the paper's sea."""

    waves: tuple[MonochromaticWave, ...] = (MonochromaticWave(),)

    def __post_init__(self) -> None:
        waves = tuple(self.waves) if isinstance(self.waves, (list, tuple)) else None
        if not waves or not all(isinstance(w, MonochromaticWave) for w in waves):
            raise ValueError(f"WaveComponents.waves must be a non-empty sequence of MonochromaticWave, "
                             f"got {self.waves!r}")
        object.__setattr__(self, "waves", waves)

    @classmethod
    def monochromatic(cls, wave_vector=(1.0, 1.0), amplitude: float = 0.5, phase: float = 0.0) -> WaveComponents:
        return cls((MonochromaticWave(wave_vector, amplitude, phase),))

    def components(self) -> tuple[MonochromaticWave, ...]:
        return self.waves


@dataclass(frozen=True)
class Vessel:
    """Kinematic point vessel, eq. (11), with a circular deck and landing pad.

    Parameters
    ----------
    position : (x, y) at t = 0, in m.
    velocity : constant horizontal velocity (v_x, v_y), in m/s.
    deck_offset : height of the deck above the local wave surface, in m (0: the deck
        heaves exactly with the paper's wave, so its maximum is the MWH).
    deck_radius : radius of the deck, in m; landing gear that meets the sea farther than
        this from the vessel touches water.
    pad_radius : radius of the landing pad, in m (<= deck_radius).
    """

    position: tuple[float, float] = (0.0, 0.0)
    velocity: tuple[float, float] = (0.5, 0.0)
    deck_offset: float = 0.0
    deck_radius: float = 1.5
    pad_radius: float = 0.5

    def __post_init__(self) -> None:
        for name in ("position", "velocity"):
            value = check_finite("Vessel", name, getattr(self, name))
            if len(value) != 2:
                raise ValueError(f"Vessel.{name} must have 2 entries, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        speed = math.hypot(*self.velocity)
        if speed > 10.0:
            raise ValueError(f"vessel speed must be <= 10 m/s, got {speed:.4g} from {self.velocity!r}")
        for name in ("deck_offset", "deck_radius", "pad_radius"):
            (value,) = check_finite("Vessel", name, (getattr(self, name),))
            object.__setattr__(self, name, value)
        if not -5.0 <= self.deck_offset <= 5.0:
            raise ValueError(f"Vessel.deck_offset must be in [-5, 5] m, got {self.deck_offset!r}")
        if not 0.0 < self.pad_radius <= self.deck_radius <= 20.0:
            raise ValueError(
                "need 0 < pad_radius <= deck_radius <= 20 m, got "
                f"pad_radius={self.pad_radius!r}, deck_radius={self.deck_radius!r}"
            )

    @property
    def speed(self) -> float:
        return math.hypot(*self.velocity)

    @property
    def heading(self) -> float:
        """Course over ground, rad from +x."""
        return math.atan2(self.velocity[1], self.velocity[0])

    def horizontal_position(self, t: float) -> tuple[float, float]:
        """Vessel (x, y) at time t."""
        return (self.position[0] + self.velocity[0] * t, self.position[1] + self.velocity[1] * t)


class DeckModel:
    """How the deck moves on the sea: the seam for new decks (see ``docs/extending.md``).

    ``kind`` is the world array's ``W_DECK_KIND``; a linear-response deck also gives, per wave
    component, the complex heave, roll and pitch per unit amplitude (:meth:`response`) that
    :func:`shiplanding_env.world.deck_motion` sums, and with ``dofs`` 6 (the world's ``W_DECK_DOFS``) surge,
    sway and yaw too.
    """

    kind: ClassVar[int] = W.DECK_POINT_FLOAT
    name: ClassVar[str] = ""
    dofs = W.DECK_THREE_DOFS

    def response(self, waves, vessel: Vessel) -> np.ndarray | None:
        """``(M, 3)`` complex heave (m/m), roll and pitch (rad/m) per component; ``(M, 6)`` with surge, sway (m/m)
        and yaw (rad/m) after them for a deck of six dofs; or ``None`` (no response table)."""
        return None

    def describe(self) -> dict:
        return {"deck_model": self.name}

    def to_dict(self) -> dict:
        return {"name": self.name}


@dataclass(frozen=True)
class PointFloatDeck(DeckModel):
    """The paper's deck: heave = sea elevation at the vessel plus the deck offset; no roll, no pitch."""

    kind: ClassVar[int] = W.DECK_POINT_FLOAT
    name: ClassVar[str] = "point_float"


@dataclass(frozen=True)
class WaveSlopeDeck(DeckModel):
    """A deck that follows the sea surface at the vessel: heave with the elevation, roll and pitch with its
    slope (small angles: ``pitch = -slope along the bow``, ``roll = slope towards port``).

    The limit of any hull in waves much longer than itself, and of the RAOs at low frequency.
    The pad is ``Vessel.deck_offset`` above the centre of rotation along the deck normal. Three dofs: the
    follower does not surge, sway or yaw (``RaoDeck(dofs=6)`` does).
    """

    kind: ClassVar[int] = W.DECK_LINEAR_RESPONSE
    name: ClassVar[str] = "wave_slope"

    def response(self, waves, vessel: Vessel) -> np.ndarray:
        k = np.array([w.wave_vector for w in waves], dtype=float).reshape(-1, 2)
        c, s = math.cos(vessel.heading), math.sin(vessel.heading)
        along, across = c * k[:, 0] + s * k[:, 1], -s * k[:, 0] + c * k[:, 1]
        return np.stack([np.ones(len(k), dtype=complex), 1j * across, -1j * along], axis=1)


@dataclass(frozen=True)
class RaoDeck(DeckModel):
    """A hull's deck from its response amplitude operators (:class:`shiplanding_env.rao.RaoTable`).

    ``table`` is the path of an RAO table (``None``: the shipped box-barge USV of ``docs/hull.md``),
    ``hull`` the hull id it must hold (``None``: any). Each component is taken at its encounter
    frequency and direction relative to the vessel's heading (the encounter-frequency
    approximation of :mod:`shiplanding_env.rao`). The pad is ``Vessel.deck_offset`` above the
    centre of rotation along the deck normal (0.40 m for the shipped hull: its deck height above
    the waterline, where its centre of gravity is).

    ``dofs`` 3 (the default): the hull heaves, rolls and pitches about the vessel's track. 6: it also
    surges, sways and yaws, from the table's surge, sway and yaw RAOs (the table must hold them): the
    centre of rotation moves ``R(heading) (surge, sway)`` off the track, and the deck turns by the yaw
    about the heading (``shiplanding_env.world``).
    """

    table: str | None = None
    hull: str | None = None
    dofs: int = W.DECK_THREE_DOFS
    kind: ClassVar[int] = W.DECK_LINEAR_RESPONSE
    name: ClassVar[str] = "rao"

    def __post_init__(self) -> None:
        dofs = self.dofs
        if isinstance(dofs, (bool, np.bool_)) or not isinstance(dofs, (int, np.integer)) or dofs not in (3, 6):
            raise ValueError(f"RaoDeck.dofs must be 3 (heave, roll, pitch) or 6 (also surge, sway, yaw), "
                             f"got {dofs!r}")
        object.__setattr__(self, "dofs", int(dofs))
        table = self.rao_table()  # a missing table or another hull fails here, where the deck is made
        missing = [dof for dof in self.response_dofs if dof not in table.motions]
        if missing:
            raise ValueError(f"RaoDeck(dofs={self.dofs}) needs the {', '.join(self.response_dofs)} RAOs; the RAO "
                             f"table {table.source} (hull {table.hull_id!r}) has no {missing}")

    @property
    def response_dofs(self) -> tuple[str, ...]:
        """The table's dofs this deck reads, in :meth:`response`'s column order."""
        return W.RESPONSE_DOFS[:self.dofs]

    def rao_table(self):
        from shiplanding_env.rao import RaoTable

        return _load_rao_table(self.table, self.hull, RaoTable)

    def response(self, waves, vessel: Vessel) -> np.ndarray:
        k = np.array([w.wave_vector for w in waves], dtype=float).reshape(-1, 2)
        if self.dofs == W.DECK_SIX_DOFS:
            gains = self.rao_table().world_response(k, vessel.velocity, vessel.heading, dofs=self.response_dofs)
        else:
            gains = self.rao_table().world_response(k, vessel.velocity, vessel.heading)
        return np.stack(gains, axis=1)

    def describe(self) -> dict:
        prefix = "rao6" if self.dofs == W.DECK_SIX_DOFS else "rao"
        return {"deck_model": f"{prefix}:{self.rao_table().hull_id}"}

    def to_dict(self) -> dict:
        data = {"name": self.name, "table": self.table, "hull": self.hull}
        if self.dofs != W.DECK_THREE_DOFS:  # three-dof dicts stay as they were written before the field
            data["dofs"] = self.dofs
        return data


_RAO_TABLES: dict = {}


def _load_rao_table(path, hull, loader):
    key = (path, hull)
    if key not in _RAO_TABLES:
        _RAO_TABLES[key] = loader.load(path, hull=hull)
    return _RAO_TABLES[key]


DECK_MODELS = {"point_float": PointFloatDeck, "wave_slope": WaveSlopeDeck, "rao": RaoDeck}
"""Deck models by name (``Scenario.to_dict`` stores the name and the model's fields)."""


def deck_model_from_dict(data) -> DeckModel:
    """Inverse of :meth:`DeckModel.to_dict` (a bare name is taken as ``{"name": name}``)."""
    if isinstance(data, str):
        data = {"name": data}
    name = data.get("name") if isinstance(data, dict) else None
    if not isinstance(name, str) or name not in DECK_MODELS:
        raise ValueError(f"unknown deck_model {data!r}; expected one of {sorted(DECK_MODELS)}")
    model = DECK_MODELS[name]
    fields = {k: v for k, v in data.items() if k != "name"}
    known = {f.name for f in dataclass_fields(model)}
    unknown = sorted(set(fields) - known)
    if unknown:
        raise ValueError(f"deck_model {name!r} has no field(s) {unknown}; expected fields from {sorted(known)}")
    return model(**fields)


def pack_world(sea: Sea, vessel: Vessel, deck: DeckModel, gear_height: float,
               out: np.ndarray | None = None) -> np.ndarray:
    """The world array (layout in :mod:`shiplanding_env.world`) of ``sea``, ``vessel`` and ``deck``.

    Filled as a Python list (the world functions are plain scalar code) and converted once: a
    list takes element writes several times faster than an array, and resets pack a world each.
    """
    waves = sea.components()
    size = W.world_size(len(waves))
    if out is not None and out.shape[0] < size:
        raise ValueError(f"world array of {out.shape[0]} floats cannot hold {len(waves)} components ({size})")
    world = [0.0] * size
    world[W.W_SEA_KIND] = W.SEA_SUM_OF_COMPONENTS
    world[W.W_COMPONENTS] = len(waves)
    world[W.W_DECK_KIND] = deck.kind
    world[W.W_VESSEL_X0], world[W.W_VESSEL_Y0] = vessel.position
    world[W.W_VESSEL_VX], world[W.W_VESSEL_VY] = vessel.velocity
    world[W.W_DECK_OFFSET] = vessel.deck_offset
    world[W.W_DECK_RADIUS] = vessel.deck_radius
    world[W.W_PAD_RADIUS] = vessel.pad_radius
    world[W.W_GEAR_HEIGHT] = gear_height
    world[W.W_HEADING] = vessel.heading
    world[W.W_HS], world[W.W_TP] = sea.sea_state
    world[W.W_DECK_DOFS] = deck.dofs
    for j, wave in enumerate(waves):
        W.set_component(world, j, wave.wave_vector[0], wave.wave_vector[1], wave.amplitude, wave.phase)
    response = deck.response(waves, vessel)
    if response is not None:
        if response.shape[1] != (6 if deck.dofs == W.DECK_SIX_DOFS else 3):
            raise ValueError(f"{type(deck).__name__} of {deck.dofs} dofs gave a response of {response.shape[1]} "
                             "columns per component")
        for j, (heave, roll, pitch, *horizontal) in enumerate(response.tolist()):
            W.set_response(world, j, heave.real, heave.imag, roll.real, roll.imag, pitch.real, pitch.imag)
            if horizontal:
                surge, sway, yaw = horizontal
                W.set_horizontal_response(world, j, surge.real, surge.imag, sway.real, sway.imag, yaw.real, yaw.imag)
    W.finish_header(world)
    if out is None:
        return np.array(world, dtype=np.float64)
    out[:] = 0.0
    out[:size] = world
    return out


class DeckMotion:
    """Motion of the pad centre of ``vessel`` riding ``sea``: all exact functions of time.

    ``sea`` may be a :class:`Sea` or a single :class:`MonochromaticWave`. One component: the
    deck height is ``deck_offset + A cos(theta(t))``, with peaks ``T_max`` (eq. (13)) apart.
    """

    def __init__(self, sea: Sea | MonochromaticWave, vessel: Vessel, deck: DeckModel | None = None) -> None:
        if isinstance(sea, MonochromaticWave):
            sea = WaveComponents((sea,))
        if not isinstance(sea, Sea):
            raise ValueError(f"DeckMotion needs a Sea or MonochromaticWave, got {type(sea).__name__}")
        deck = deck or PointFloatDeck()
        self._set(sea, vessel, deck, pack_world(sea, vessel, deck, 0.0))

    @classmethod
    def from_world(cls, sea: Sea, vessel: Vessel, deck: DeckModel, world: np.ndarray) -> DeckMotion:
        """The deck motion of these parts with their world array already packed (gear height 0), e.g. by the
        compiled sea-state sampler (:mod:`shiplanding_env.sea_state_reset`), which packs what
        :func:`pack_world` would to round-off."""
        motion = cls.__new__(cls)
        motion._set(sea, vessel, deck, world)
        return motion

    @classmethod
    def of_world(cls, world: np.ndarray) -> DeckMotion:
        """The deck motion of a packed world alone, with no Sea, Vessel or DeckModel objects (``sea``, ``vessel``
        and ``deck`` are None): every evaluation reads only the world, so it gives the numbers of the deck motion
        the world was packed from; :attr:`wave` and :attr:`rate` need the sea and raise. What the native vector
        env reports a touchdown with when the episode's Scenario was never built."""
        motion = cls.__new__(cls)
        motion.sea = motion.vessel = motion.deck = None
        motion.world, motion._motion, motion._functions = world, np.zeros(W.DECK_MOTION_SIZE), None
        return motion

    def _set(self, sea: Sea, vessel: Vessel, deck: DeckModel, world: np.ndarray) -> None:
        self.sea, self.vessel, self.deck, self.world = sea, vessel, deck, world
        self._motion = np.zeros(W.DECK_MOTION_SIZE)
        self._functions = None
        period = self.encounter_period
        if not period <= 60.0:
            raise ValueError(
                f"encounter period {period:.4g} s is too long (vessel velocity {vessel.velocity!r} nearly "
                f"matches the phase speed {sea.dominant().phase_speed:.4g} m/s of the dominant wave); "
                "expected <= 60 s"
            )

    @property
    def wave(self) -> MonochromaticWave:
        """The dominant wave component (the only one in the paper's sea)."""
        if self.sea is None:
            raise ValueError("this DeckMotion was made from a world alone (DeckMotion.of_world): it has no Sea")
        return self.sea.dominant()

    @property
    def rate(self) -> float:
        """Signed encounter rate ``k . v - omega`` of the dominant component, rad/s."""
        return self.wave.encounter_rate(self.vessel.velocity)

    @property
    def encounter_period(self) -> float:
        """``T_max`` of eq. (13) for the dominant component, in s."""
        return float(self.world[W.W_PERIOD])

    @property
    def crest_height(self) -> float:
        """Highest deck height, ``deck_offset + sum_j A_j`` (the MWH plus the deck offset)."""
        return float(self.world[W.W_DECK_OFFSET]) + float(self.world[W.W_CREST])

    def __getstate__(self) -> dict:
        return {**self.__dict__, "_functions": None}  # a module does not pickle; found again on first use

    @property
    def _world_functions(self):
        """The world functions this deck is evaluated with: the plain Python ones for the paper's deck (as
        the golden outputs were recorded), the compiled ones (``simulator.WORLD``, the same code) for any
        other, whose 64-component sums and peak searches would cost milliseconds a call in Python."""
        if self._functions is None:
            if self.is_single_wave_float:
                self._functions = W
            else:
                from types import SimpleNamespace

                from shiplanding_env.simulator import WORLD

                self._functions = SimpleNamespace(**WORLD)
        return self._functions

    @property
    def is_single_wave_float(self) -> bool:
        """One component on the point float: the paper's deck, whose every peak is at the crest height."""
        return int(self.world[W.W_COMPONENTS]) == 1 and self.kind == W.DECK_POINT_FLOAT

    @property
    def kind(self) -> int:
        """The deck model's kind (``world.DECK_POINT_FLOAT`` or ``world.DECK_LINEAR_RESPONSE``), as packed."""
        return int(self.world[W.W_DECK_KIND])

    def highest(self, duration: float, step: float = 0.05) -> float:
        """Highest pad-centre height over [0, duration] s, sampled every ``step`` s and refined around the
        largest (compiled, :func:`shiplanding_env.world.highest_pad`).

        For the paper's deck it is the crest, ``deck_offset + A``, exactly; an irregular sea's crest
        bound ``sum_j a_j`` is far above what one episode sees (about 1.9 Hs for 64 components).
        """
        if self.is_single_wave_float:
            return self.crest_height
        from shiplanding_env.simulator import WORLD

        return float(WORLD["highest_pad"](self.world, float(duration), float(step)))

    def heights(self, times) -> np.ndarray:
        """Pad-centre heights at the given times (vectorised over times and components)."""
        w, m = self.world, int(self.world[W.W_COMPONENTS])
        t = np.asarray(times, dtype=float)[:, None]
        comps = w[W.HEADER_SIZE:W.HEADER_SIZE + W.COMPONENT_SIZE * m].reshape(m, W.COMPONENT_SIZE)
        px, py = w[W.W_VESSEL_X0] + w[W.W_VESSEL_VX] * t, w[W.W_VESSEL_Y0] + w[W.W_VESSEL_VY] * t
        theta = comps[:, W.C_KX] * px + comps[:, W.C_KY] * py - comps[:, W.C_OMEGA] * t + comps[:, W.C_PHASE]
        a = comps[:, W.C_AMPLITUDE]
        if self.kind == W.DECK_POINT_FLOAT:
            return w[W.W_DECK_OFFSET] + np.cos(theta) @ a
        # Re(G a e^{i theta}) = a (G_re cos - G_im sin), for heave, roll and pitch at once.
        re, im = comps[:, W.C_HEAVE_RE:W.C_PITCH_IM + 1:2], comps[:, W.C_HEAVE_IM:W.C_PITCH_IM + 2:2]
        heave, roll, pitch = (np.cos(theta) @ (a[:, None] * re) - np.sin(theta) @ (a[:, None] * im)).T
        return heave + w[W.W_DECK_OFFSET] * np.cos(roll) * np.cos(pitch)

    def height(self, t: float) -> float:
        """Deck (pad centre) height at time t."""
        return float(self._world_functions.deck_height(self.world, t))

    def pad_position(self, t: float) -> tuple[float, float]:
        """Horizontal position of the pad centre at t (the vessel's, moved by the deck's tilt on its lever arm)."""
        motion = self.motion(t)
        return float(motion[7]), float(motion[8])

    def pad_velocity(self, t: float) -> tuple[float, float]:
        """Horizontal velocity of the pad centre at t."""
        motion = self.motion(t)
        return float(motion[9]), float(motion[10])

    def attitude(self, t: float) -> tuple[float, float]:
        """Deck (roll, pitch) at t, rad, about the vessel's axes."""
        roll, pitch = self._world_functions.deck_attitude(self.world, t)
        return float(roll), float(pitch)

    def yaw(self, t: float) -> float:
        """Deck yaw at t about the vessel's heading, rad (0 but on a deck of six dofs)."""
        return float(self.motion(t)[11])

    def normal(self, t: float) -> np.ndarray:
        """Unit normal of the deck at t, in the world frame."""
        return np.array(self._world_functions.deck_plane(self.world, t)[3:])

    def motion(self, t: float) -> np.ndarray:
        """heave, heave rate, heave acceleration, roll, pitch, roll rate, pitch rate, pad x, y, vx, vy, yaw, yaw rate
        at t (``world.DECK_MOTION_SIZE``; the yaw about the heading, 0 but on a deck of six dofs)."""
        self._world_functions.deck_motion(self.world, t, self._motion)
        return self._motion.copy()

    def heave(self, t: float) -> float:
        """Deck height relative to its mean."""
        return float(self.motion(t)[0])

    def heave_rate(self, t: float) -> float:
        return float(self.motion(t)[1])

    def heave_acceleration(self, t: float) -> float:
        return float(self.motion(t)[2])

    def time_to_next_peak(self, t: float) -> float:
        """Time from t to the next deck maximum (in [0, T_max) for one component)."""
        return float(self._world_functions.time_to_next_peak(self.world, t))

    def next_peak_time(self, t: float) -> float:
        return t + self.time_to_next_peak(t)

    def previous_peak_time(self, t: float) -> float:
        """The last deck maximum at or before t (one component: exact; more: searched back)."""
        following = self.next_peak_time(t)
        if self.is_single_wave_float:
            return following - self.encounter_period
        step = self.encounter_period / 4.0
        start = t - step
        while start > t - W.PEAK_SEARCH_HORIZON:
            peak = self.next_peak_time(start)
            if peak <= t and peak < following:
                later = peak
                while True:  # the last maximum before t
                    nxt = self.next_peak_time(later + 1e-6)
                    if nxt > t or nxt >= following:
                        return later
                    later = nxt
            start -= step
        return -math.inf

    def nearest_peak_time(self, t: float) -> float:
        """The deck-maximum time closest to t (the previous or the next one)."""
        following = self.next_peak_time(t)
        previous = self.previous_peak_time(t)
        return previous if t - previous < following - t else following
