"""Sea state and vessel: monochromatic wave (paper eqs. (6)-(10)), vessel (11), deck (13).

Everything here is an exact function of time: heave, heave rate, heave acceleration and
the time of the next deck peak need no integration and no sampling.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from shiplanding_env.params import GRAVITY

TWO_PI = 2.0 * math.pi


def _check_finite(owner: str, name: str, values) -> tuple[float, ...]:
    try:
        out = tuple(map(float, values))
    except (TypeError, ValueError):
        raise ValueError(f"{owner}.{name} must be a sequence of numbers, got {values!r}") from None
    if not all(map(math.isfinite, out)):
        raise ValueError(f"{owner}.{name} must be finite, got {values!r}")
    return out


@dataclass(frozen=True)
class MonochromaticWave:
    """``h(r, t) = A cos(k . r - omega(k) t + phi)``, eq. (6), in deep water.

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
        k = _check_finite("MonochromaticWave", "wave_vector", self.wave_vector)
        if len(k) != 2:
            raise ValueError(f"MonochromaticWave.wave_vector must have 2 entries, got {self.wave_vector!r}")
        object.__setattr__(self, "wave_vector", k)
        norm = math.hypot(*k)
        if not 0.05 <= norm <= 10.0:
            raise ValueError(f"|wave_vector| must be in [0.05, 10] rad/m, got {norm:.4g} from {k!r}")
        (amplitude,) = _check_finite("MonochromaticWave", "amplitude", (self.amplitude,))
        if not 0.0 < amplitude <= 3.0:
            raise ValueError(f"MonochromaticWave.amplitude must be in (0, 3] m, got {self.amplitude!r}")
        object.__setattr__(self, "amplitude", amplitude)
        (phase,) = _check_finite("MonochromaticWave", "phase", (self.phase,))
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
        """Wave period seen by a fixed observer, eq. (9): ``2 pi / (k . v_sea) = 2 pi / omega``."""
        return TWO_PI / self.angular_frequency

    def height(self, x: float, y: float, t: float) -> float:
        """Sea surface height at horizontal position (x, y) and time t, eq. (6)."""
        kx, ky = self.wave_vector
        return self.amplitude * math.cos(kx * x + ky * y - self.angular_frequency * t + self.phase)

    def encounter_rate(self, velocity: tuple[float, float]) -> float:
        """Signed rate ``k . v - omega`` at which the wave phase changes for a moving observer."""
        kx, ky = self.wave_vector
        return kx * velocity[0] + ky * velocity[1] - self.angular_frequency

    def encounter_period(self, velocity: tuple[float, float]) -> float:
        """Time between two crests seen from a vessel with ``velocity``, eq. (13).

        ``T_max = 2 pi / |k . v_diff|`` with ``v_diff = v_sea - v_vessel``, i.e.
        ``2 pi / |omega - k . v|``. Infinite when the vessel surfs at the wave's speed.
        """
        rate = abs(self.encounter_rate(velocity))
        return math.inf if rate == 0.0 else TWO_PI / rate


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
            value = _check_finite("Vessel", name, getattr(self, name))
            if len(value) != 2:
                raise ValueError(f"Vessel.{name} must have 2 entries, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        speed = math.hypot(*self.velocity)
        if speed > 10.0:
            raise ValueError(f"vessel speed must be <= 10 m/s, got {speed:.4g} from {self.velocity!r}")
        for name in ("deck_offset", "deck_radius", "pad_radius"):
            (value,) = _check_finite("Vessel", name, (getattr(self, name),))
            object.__setattr__(self, name, value)
        if not -5.0 <= self.deck_offset <= 5.0:
            raise ValueError(f"Vessel.deck_offset must be in [-5, 5] m, got {self.deck_offset!r}")
        if not 0.0 < self.pad_radius <= self.deck_radius <= 20.0:
            raise ValueError(
                "need 0 < pad_radius <= deck_radius <= 20 m, got "
                f"pad_radius={self.pad_radius!r}, deck_radius={self.deck_radius!r}"
            )

    def horizontal_position(self, t: float) -> tuple[float, float]:
        """Vessel (x, y) at time t."""
        return (self.position[0] + self.velocity[0] * t, self.position[1] + self.velocity[1] * t)


@dataclass(frozen=True)
class DeckMotion:
    """Vertical motion of the deck of ``vessel`` riding ``wave``: all exact in time.

    The deck height is ``deck_offset + A cos(theta(t))`` with the encounter phase
    ``theta(t) = k . p_vessel(0) + phi + (k . v - omega) t``. Peaks are where
    ``theta = 2 pi n``; they are ``T_max`` (eq. (13)) apart.
    """

    wave: MonochromaticWave
    vessel: Vessel

    def __post_init__(self) -> None:
        period = self.encounter_period
        if not period <= 60.0:
            raise ValueError(
                f"encounter period {period:.4g} s is too long (vessel velocity {self.vessel.velocity!r} "
                f"nearly matches the wave's phase speed {self.wave.phase_speed:.4g} m/s); expected <= 60 s"
            )

    @property
    def rate(self) -> float:
        """Signed encounter rate ``d theta / dt = k . v - omega`` in rad/s."""
        return self.wave.encounter_rate(self.vessel.velocity)

    @property
    def encounter_period(self) -> float:
        """``T_max`` of eq. (13), in s."""
        return self.wave.encounter_period(self.vessel.velocity)

    @property
    def crest_height(self) -> float:
        """Maximum deck height ``deck_offset + A`` (the MWH plus the deck offset)."""
        return self.vessel.deck_offset + self.wave.amplitude

    def encounter_phase(self, t: float) -> float:
        kx, ky = self.wave.wave_vector
        px, py = self.vessel.position
        return kx * px + ky * py + self.wave.phase + self.rate * t

    def height(self, t: float) -> float:
        """Deck height at time t."""
        return self.vessel.deck_offset + self.wave.amplitude * math.cos(self.encounter_phase(t))

    def heave(self, t: float) -> float:
        """Deck height relative to its mean, ``A cos(theta)``."""
        return self.wave.amplitude * math.cos(self.encounter_phase(t))

    def heave_rate(self, t: float) -> float:
        return -self.wave.amplitude * self.rate * math.sin(self.encounter_phase(t))

    def heave_acceleration(self, t: float) -> float:
        return -self.wave.amplitude * self.rate**2 * math.cos(self.encounter_phase(t))

    def time_to_next_peak(self, t: float) -> float:
        """Time from t to the next deck maximum, in [0, T_max)."""
        theta = self.encounter_phase(t)
        sign = 1.0 if self.rate > 0 else -1.0
        return math.fmod(math.fmod(-sign * theta, TWO_PI) + TWO_PI, TWO_PI) / abs(self.rate)

    def next_peak_time(self, t: float) -> float:
        return t + self.time_to_next_peak(t)

    def nearest_peak_time(self, t: float) -> float:
        """The deck-maximum time closest to t (the previous or the next one)."""
        following = self.next_peak_time(t)
        previous = following - self.encounter_period
        return previous if t - previous < following - t else following
