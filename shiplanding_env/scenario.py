"""Scenario: everything that defines one episode, and the distribution ``reset`` samples."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from shiplanding_env.sea import DeckMotion, MonochromaticWave, Vessel, _check_finite

MAX_INITIAL_TILT = 1.0
"""Largest |roll| or |pitch| a scenario may start with, in rad."""


@dataclass(frozen=True)
class Scenario:
    """Sea state, vessel and quadrotor initial state of one episode (SI units, z up).

    The defaults are the paper's section 4: ``k = [1, 1]`` rad/m, MWH ``A = 0.5`` m,
    vessel at 0.5 m/s along x, ``A_ref = 1.5`` m, with the quadrotor starting away from
    the vessel and above ``A_ref``. Construction validates every field and raises
    ``ValueError`` naming the field, its value and the allowed range.
    """

    wave_vector: tuple[float, float] = (1.0, 1.0)
    amplitude: float = 0.5
    phase: float = 0.0
    vessel_position: tuple[float, float] = (0.0, 0.0)
    vessel_velocity: tuple[float, float] = (0.5, 0.0)
    deck_offset: float = 0.0
    deck_radius: float = 1.5
    pad_radius: float = 0.5
    quad_position: tuple[float, float, float] = (-3.0, 2.0, 3.0)
    quad_velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    quad_attitude: tuple[float, float, float] = (0.0, 0.0, 0.0)
    quad_body_rates: tuple[float, float, float] = (0.0, 0.0, 0.0)
    reference_altitude: float = 1.5
    wave: MonochromaticWave = field(init=False, repr=False, compare=False)
    vessel: Vessel = field(init=False, repr=False, compare=False)
    deck: DeckMotion = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        wave = MonochromaticWave(self.wave_vector, self.amplitude, self.phase)
        vessel = Vessel(self.vessel_position, self.vessel_velocity, self.deck_offset,
                        self.deck_radius, self.pad_radius)
        deck = DeckMotion(wave, vessel)
        # Store the validated, normalised values (tuples of floats) back on the scenario.
        normalised = {
            "wave_vector": wave.wave_vector, "amplitude": wave.amplitude, "phase": wave.phase,
            "vessel_position": vessel.position, "vessel_velocity": vessel.velocity,
            "deck_offset": vessel.deck_offset, "deck_radius": vessel.deck_radius,
            "pad_radius": vessel.pad_radius,
        }
        for name, value in normalised.items():
            object.__setattr__(self, name, value)
        for name in ("quad_position", "quad_velocity", "quad_attitude", "quad_body_rates"):
            value = _check_finite("Scenario", name, getattr(self, name))
            if len(value) != 3:
                raise ValueError(f"Scenario.{name} must have 3 entries, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        (a_ref,) = _check_finite("Scenario", "reference_altitude", (self.reference_altitude,))
        object.__setattr__(self, "reference_altitude", a_ref)
        if not deck.crest_height < a_ref <= 15.0:
            raise ValueError(
                f"Scenario.reference_altitude must be in ({deck.crest_height:.4g}, 15] m "
                f"(above the deck crest), got {self.reference_altitude!r}"
            )
        roll, pitch, _ = self.quad_attitude
        if max(abs(roll), abs(pitch)) > MAX_INITIAL_TILT:
            raise ValueError(
                f"Scenario.quad_attitude roll and pitch must be within +-{MAX_INITIAL_TILT} rad, "
                f"got {self.quad_attitude!r}"
            )
        if not self.quad_position[2] > deck.crest_height:
            raise ValueError(
                f"Scenario.quad_position z must be > {deck.crest_height:.4g} m (above the highest "
                f"deck and wave crest), got {self.quad_position!r}"
            )
        peak_deck_speed = wave.amplitude * abs(deck.rate)
        if peak_deck_speed > 20.0:
            raise ValueError(f"deck heave rate amplitude {peak_deck_speed:.4g} m/s exceeds 20 m/s")
        object.__setattr__(self, "wave", wave)
        object.__setattr__(self, "vessel", vessel)
        object.__setattr__(self, "deck", deck)

    @classmethod
    def paper(cls) -> Scenario:
        """The paper's section-4 setting (the defaults)."""
        return cls()

    def initial_state(self) -> np.ndarray:
        """The 12-dimensional quadrotor state at t = 0."""
        return np.array(self.quad_position + self.quad_velocity + self.quad_attitude
                        + self.quad_body_rates, dtype=np.float64)

    def to_dict(self) -> dict:
        """Plain-JSON form (lists and floats); ``Scenario(**d)`` rebuilds it."""
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(self).items()
                if k not in ("wave", "vessel", "deck")}


def sample_paper_scenario(rng: np.random.Generator) -> Scenario:
    """Draw a scenario around the paper's setting (``reset``'s default distribution).

    ============================  ==============================================
    wave vector magnitude          sqrt(2) * U(0.8, 1.2) rad/m
    wave direction                 45 deg + U(-15, 15) deg
    amplitude (MWH)                U(0.4, 0.6) m
    phase                          U(0, 2 pi)
    vessel speed / heading         U(0.3, 0.7) m/s / U(-15, 15) deg from +x
    quadrotor horizontal offset    U(2, 4) m from the vessel at a bearing U(0, 2 pi)
    quadrotor altitude             U(2.0, 3.0) m (above A_ref = 1.5 m)
    roll, pitch / yaw              U(-0.05, 0.05) rad each / U(-pi/6, pi/6) rad
    velocity and body rates        zero
    ============================  ==============================================
    """
    return paper_scenario_from_uniforms(rng.random(PAPER_SAMPLE_SIZE).tolist())


PAPER_SAMPLE_SIZE = 12
"""Uniform draws per scenario of :func:`sample_paper_scenario` (one ``rng.random(12)`` call)."""


def paper_scenario_from_uniforms(u) -> Scenario:
    """The scenario :func:`sample_paper_scenario` makes from its 12 U(0, 1) draws ``u``.

    The native vector env computes the same formulas in compiled code; a test holds both equal.
    """
    k_norm = math.sqrt(2.0) * (0.8 + 0.4 * u[0])
    k_dir = math.radians(45.0 - 15.0 + 30.0 * u[1])
    amplitude = 0.4 + 0.2 * u[2]
    phase = 2.0 * math.pi * u[3]
    speed = 0.3 + 0.4 * u[4]
    heading = math.radians(-15.0 + 30.0 * u[5])
    distance = 2.0 + 2.0 * u[6]
    bearing = 2.0 * math.pi * u[7]
    altitude = 2.0 + u[8]
    roll, pitch = -0.05 + 0.1 * u[9], -0.05 + 0.1 * u[10]
    yaw = (math.pi / 6) * (2.0 * u[11] - 1.0)
    return Scenario(
        wave_vector=(k_norm * math.cos(k_dir), k_norm * math.sin(k_dir)),
        amplitude=amplitude,
        phase=phase,
        vessel_velocity=(speed * math.cos(heading), speed * math.sin(heading)),
        quad_position=(distance * math.cos(bearing), distance * math.sin(bearing), altitude),
        quad_attitude=(roll, pitch, yaw),
    )
