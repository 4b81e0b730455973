"""Scenario samplers: the one seam between a random stream and the scenarios episodes start from.

A :class:`ScenarioSampler` turns a ``numpy.random.Generator`` into a :class:`Scenario`. The
single env calls ``sample(env.np_random)`` at each reset; the native vector env calls the same
method on each sub-env's generator in the same order, so both see the same scenarios. A
:class:`UniformScenarioSampler` draws a fixed number of U(0, 1) variates per scenario
(``rng.random(draws)``); the vector env then draws them in blocks and can fill many worlds at
once (:meth:`UniformScenarioSampler.fill`), which the paper sampler does in compiled code.

Samplers are registered by name (:func:`register_sampler`, :func:`make_sampler`); the env's
``scenario_sampler`` argument takes a name, a sampler or a plain ``rng -> Scenario`` callable.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from shiplanding_env.dynamics import PITCH, ROLL, YAW, X, Y, Z
from shiplanding_env.scenario import CREST_HORIZON, Scenario, StartState, remember_deck
from shiplanding_env.sea import DeckMotion, RaoDeck, Vessel, WaveSlopeDeck
from shiplanding_env.world import (
    HEADER_SIZE,
    W_CREST,
    W_DECK_OFFSET,
    W_EPISODE_CREST,
    W_HEADING,
    W_PERIOD,
    W_VESSEL_VX,
    W_VESSEL_VY,
    finish_header,
    set_component,
    world_size,
)


class ScenarioSampler:
    """Draws one :class:`Scenario` from ``rng`` per call (the seam for new scenario distributions).

    ``max_components`` is the most wave components a drawn sea can have (the vector env sizes its
    world arrays by it).
    """

    max_components: int = 1

    def sample(self, rng: np.random.Generator) -> Scenario:
        raise NotImplementedError

    def __call__(self, rng: np.random.Generator) -> Scenario:
        return self.sample(rng)


class CallableSampler(ScenarioSampler):
    """A plain ``rng -> Scenario`` function as a sampler."""

    def __init__(self, function: Callable[[np.random.Generator], Scenario], max_components: int = 1) -> None:
        if not callable(function):
            raise ValueError(f"a scenario sampler must be callable(rng) -> Scenario, got {function!r}")
        self.function = function
        self.max_components = int(max_components)

    def sample(self, rng: np.random.Generator) -> Scenario:
        scenario = self.function(rng)
        if not isinstance(scenario, Scenario):
            raise ValueError(f"scenario sampler {self.function!r} returned {type(scenario).__name__}, "
                             "expected a shiplanding_env.Scenario")
        return scenario


class UniformScenarioSampler(ScenarioSampler):
    """A sampler that makes each scenario from ``draws`` U(0, 1) variates, ``from_uniforms(u)``."""

    draws: int = 0

    def from_uniforms(self, u) -> Scenario:
        raise NotImplementedError

    def sample(self, rng: np.random.Generator) -> Scenario:
        return self.from_uniforms(rng.random(self.draws).tolist())

    def fill(self, uniforms: np.ndarray, worlds: np.ndarray, states: np.ndarray, gear_height: float,
             indices: np.ndarray) -> None:
        """For each row ``i`` of ``indices``: the world array ``worlds[i]`` and initial state ``states[i]``
        of the scenario made from ``uniforms[i]``, in place.

        The default builds each :class:`Scenario` in Python; a sampler with compiled formulas
        overrides it (the results must be the same).
        """
        for i in indices:
            scenario = self.from_uniforms(uniforms[i].tolist())
            scenario.world_array(gear_height, worlds[i])
            states[i] = scenario.initial_state()


def paper_parameters(u):
    """The paper distribution's scenario parameters from 12 U(0, 1) draws (written once: the Python
    sampler and the compiled one both call this).

    Returns ``(kx, ky, amplitude, phase, vessel_vx, vessel_vy, x, y, z, roll, pitch, yaw)``.
    """
    k_norm = math.sqrt(2.0) * (0.8 + 0.4 * u[0])
    k_dir = (45.0 - 15.0 + 30.0 * u[1]) * (math.pi / 180.0)
    speed = 0.3 + 0.4 * u[4]
    heading = (-15.0 + 30.0 * u[5]) * (math.pi / 180.0)
    distance = 2.0 + 2.0 * u[6]
    bearing = 2.0 * math.pi * u[7]
    return (k_norm * math.cos(k_dir), k_norm * math.sin(k_dir), 0.4 + 0.2 * u[2], 2.0 * math.pi * u[3],
            speed * math.cos(heading), speed * math.sin(heading), distance * math.cos(bearing),
            distance * math.sin(bearing), 2.0 + u[8], -0.05 + 0.1 * u[9], -0.05 + 0.1 * u[10],
            (math.pi / 6) * (2.0 * u[11] - 1.0))


def _fill_paper(uniforms, template, worlds, states, indices):
    """Compiled :meth:`PaperSampler.fill`: the default Scenario's world (``template``) with the drawn fields."""
    for i in indices:
        kx, ky, amplitude, phase, vvx, vvy, x, y, z, roll, pitch, yaw = paper_parameters(uniforms[i])
        world, state = worlds[i], states[i]
        world[:] = 0.0
        world[: template.shape[0]] = template
        world[W_VESSEL_VX] = vvx
        world[W_VESSEL_VY] = vvy
        world[W_HEADING] = math.atan2(vvy, vvx)
        set_component(world, 0, kx, ky, amplitude, phase)
        finish_header(world)
        world[W_EPISODE_CREST] = world[W_DECK_OFFSET] + world[W_CREST]  # the crest of one wave on the float
        state[:] = 0.0
        state[X], state[Y], state[Z] = x, y, z
        state[ROLL], state[PITCH], state[YAW] = roll, pitch, yaw


_fill_paper_compiled = None


class PaperSampler(UniformScenarioSampler):
    """Scenarios around the paper's setting (ShipLanding-v0's ``reset`` distribution).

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

    draws = 12
    max_components = 1

    def __init__(self) -> None:
        self._templates: dict[float, np.ndarray] = {}

    def from_uniforms(self, u) -> Scenario:
        kx, ky, amplitude, phase, vvx, vvy, x, y, z, roll, pitch, yaw = paper_parameters(u)
        return Scenario.monochromatic(wave_vector=(kx, ky), amplitude=amplitude, phase=phase,
                                      vessel_velocity=(vvx, vvy), quad_position=(x, y, z),
                                      quad_attitude=(roll, pitch, yaw))

    def fill(self, uniforms, worlds, states, gear_height, indices) -> None:
        global _fill_paper_compiled
        if _fill_paper_compiled is None:
            from shiplanding_env.simulator import compile_with_world

            _fill_paper_compiled = compile_with_world(_fill_paper, paper_parameters)
        if gear_height not in self._templates:  # the default Scenario's header (vessel start, deck, gear)
            self._templates[gear_height] = Scenario().world_array(gear_height)[:HEADER_SIZE].copy()
        _fill_paper_compiled(uniforms, self._templates[gear_height], worlds, states, indices)


def sample_paper_scenario(rng: np.random.Generator) -> Scenario:
    """Draw a scenario of the paper distribution (see :class:`PaperSampler`)."""
    return PaperSampler().sample(rng)


def _hover_start(rng: np.random.Generator) -> dict:
    """Quadrotor start: hovering 2-4 m from the vessel at any bearing, 2-3 m up."""
    distance, bearing, altitude = rng.uniform(2.0, 4.0), rng.uniform(0.0, 2 * math.pi), rng.uniform(2.0, 3.0)
    roll, pitch = rng.uniform(-0.05, 0.05, size=2)
    return {
        "quad_position": (distance * math.cos(bearing), distance * math.sin(bearing), altitude),
        "quad_attitude": (float(roll), float(pitch), float(rng.uniform(-math.pi / 6, math.pi / 6))),
    }


class PaperSeaSampler(ScenarioSampler):
    """The paper's own sea and vessel (k = [1, 1] rad/m, A = 0.5 m, vessel 0.5 m/s along x); wave
    phase U(0, 2 pi) and the hovering start vary (the ``paper`` evaluation suite)."""

    def sample(self, rng: np.random.Generator) -> Scenario:
        return Scenario.monochromatic(phase=float(rng.uniform(0.0, 2 * math.pi)), **_hover_start(rng))


class RandomSeaSampler(ScenarioSampler):
    """A wider sea (the ``random`` evaluation suite): wave direction U(0, 360) deg, |k| U(0.5, 2.0)
    rad/m (wavelength 3.1-12.6 m), amplitude U(0.2, 0.8) m, vessel speed U(0, 1.5) m/s at a heading
    U(0, 360) deg, phase U(0, 2 pi); the hovering start as in the paper suite."""

    def sample(self, rng: np.random.Generator) -> Scenario:
        direction, k = rng.uniform(0.0, 2 * math.pi), rng.uniform(0.5, 2.0)
        amplitude = rng.uniform(0.2, 0.8)
        speed, heading = rng.uniform(0.0, 1.5), rng.uniform(0.0, 2 * math.pi)
        phase = rng.uniform(0.0, 2 * math.pi)
        return Scenario.monochromatic(
            wave_vector=(k * math.cos(direction), k * math.sin(direction)), amplitude=float(amplitude),
            phase=float(phase), vessel_velocity=(speed * math.cos(heading), speed * math.sin(heading)),
            **_hover_start(rng))


SEA_STATE_COMPONENTS = 32
"""Wave components of the sea-state ids: the most that keeps a single env above 50,000 steps/s here."""


class SeaStateSampler(ScenarioSampler):
    """Irregular seas of WMO sea-state codes on a deck that heaves, rolls and pitches.

    Per episode: a code drawn uniformly from ``codes``; Hs and Tp uniform in its preset's ranges
    (:func:`shiplanding_env.spectra.sea_state`), a JONSWAP spectrum (gamma 3.3) with cos-2s spreading
    (s = 10) about a mean direction U(0, 360) deg, ``components`` components drawn from it (default 32:
    ``python -m bench.sea_state_step`` measured 65,000 single-env steps/s at 32, 46,000 at 64); the vessel at
    U(0, 1) m/s at a heading U(0, 360) deg, its pad 0.40 m above the centre of rotation (the shipped
    hull's deck height) on the ``deck`` model (``"rao"``: the box-barge USV's RAOs; ``"wave_slope"``);
    the quadrotor hovering 2-4 m from the vessel at any bearing, 0.5-1.5 m above the reference
    altitude, which is 1 m above the highest the pad reaches in the episode (``Scenario.crest``).
    """

    def __init__(self, codes=(2, 3, 4), components: int = SEA_STATE_COMPONENTS, deck: str = "rao") -> None:
        from shiplanding_env.spectra import SEA_STATES

        codes = tuple(codes) if isinstance(codes, (list, tuple)) else (codes,)
        unknown = [c for c in codes if c not in SEA_STATES]
        if not codes or unknown:
            raise ValueError(f"SeaStateSampler codes must be WMO sea-state codes from {sorted(SEA_STATES)}, "
                             f"got {codes!r}")
        if not (isinstance(components, int) and not isinstance(components, bool) and 1 <= components <= 1024):
            raise ValueError(f"SeaStateSampler components must be an integer in [1, 1024] "
                             f"(default {SEA_STATE_COMPONENTS}), got {components!r}")
        if deck not in ("rao", "wave_slope"):
            raise ValueError(f"SeaStateSampler deck must be 'rao' or 'wave_slope', got {deck!r}")
        self.codes, self.components, self.deck = codes, components, deck
        self.max_components = components
        self._deck_model = RaoDeck() if deck == "rao" else WaveSlopeDeck()
        self._rao_tables = None  # the RAO table's arrays for prepare(), on first use

    def __repr__(self) -> str:
        return f"SeaStateSampler(codes={self.codes}, components={self.components}, deck={self.deck!r})"

    def sample(self, rng: np.random.Generator) -> Scenario:
        from shiplanding_env.spectra import SpectralComponents, SpectralSea

        spectrum, arrays, vessel, start = self._draw(rng)
        sea = SpectralSea(SpectralComponents(*arrays), spectrum)  # SpectralSea.draw(spectrum, m, rng)
        # The world (gear height 0, as DeckMotion packs it) and crest by the compiled code prepare() runs, so
        # the single env, the vector env and the Scenario share one world, bit for bit.
        world, state = np.zeros(world_size(self.components)), np.zeros(12)
        crest = self._fill(arrays, vessel, spectrum, 0.0, start, world, state)
        world[W_EPISODE_CREST] = 0.0
        remember_deck(sea, vessel, self._deck_model, DeckMotion.from_world(sea, vessel, self._deck_model, world),
                      crest)
        x, y, lift = *start["quad_position"][:2], start["quad_position"][2] - 2.0  # U(0, 1)
        reference = crest + 1.0
        return Scenario(sea=sea, vessel=vessel, deck_model=self._deck_model, reference_altitude=reference,
                        start=StartState(position=(x, y, reference + 0.5 + lift), attitude=start["quad_attitude"]))

    def _draw(self, rng: np.random.Generator):
        """Everything a scenario draws from ``rng``, in order: ``(spectrum, (kx, ky, amplitude, phase), vessel,
        start)``; the components as :meth:`SeaSpectrum.draw_components` makes them (its draws, then its
        arithmetic)."""
        from shiplanding_env.spectra import TWO_PI, sea_state

        code = self.codes[min(int(rng.random() * len(self.codes)), len(self.codes) - 1)]
        spectrum = sea_state(code).sample_spectrum(rng, mean_direction=float(rng.uniform(0.0, 2 * math.pi)))
        m = self.components
        u_frequency, u_direction, phase = rng.random(m), rng.random(m), rng.uniform(0.0, TWO_PI, m)
        arrays = spectrum.components_from_uniforms(u_frequency, u_direction, phase)
        speed, heading = rng.uniform(0.0, 1.0), rng.uniform(0.0, 2 * math.pi)
        vessel = Vessel(velocity=(float(speed * math.cos(heading)), float(speed * math.sin(heading))),
                        deck_offset=DECK_HEIGHT)
        return spectrum, arrays, vessel, _hover_start(rng)

    def _fill(self, arrays, vessel: Vessel, spectrum, gear_height: float, start: dict, world: np.ndarray,
              state: np.ndarray) -> float:
        """Write the world array (with ``gear_height``) and the initial state of these parts (``arrays`` =
        ``(kx, ky, amplitude, phase)``) in place, compiled (:mod:`shiplanding_env.sea_state_reset`); return the
        episode's crest."""
        from shiplanding_env import sea_state_reset as fast

        rao_response, fill_world, _ = fast.compiled()
        kx, ky, amplitude, phase = arrays
        if self.deck == "rao":
            if self._rao_tables is None:
                self._rao_tables = fast.response_tables(self._deck_model.rao_table())
            response = np.empty((kx.shape[0], 6))
            rao_response(kx, ky, *vessel.velocity, vessel.heading, *self._rao_tables, response)
        else:
            response = fast.wave_slope_response(kx, ky, vessel.heading)
        (x, y, altitude), attitude = start["quad_position"], start["quad_attitude"]
        return fill_world(world, state, kx, ky, amplitude, phase,
                          np.array([*vessel.position, *vessel.velocity, vessel.deck_offset, vessel.deck_radius,
                                    vessel.pad_radius, vessel.heading]),
                          response, spectrum.hs, spectrum.tp, float(gear_height), CREST_HORIZON, 0.05,
                          np.array([x, y, altitude - 2.0, *attitude]))

    def prepare(self, rng: np.random.Generator, gear_height: float, world: np.ndarray, state: np.ndarray):
        """The next scenario's world array (``Scenario.world_array(gear_height)``) and initial state, in place,
        drawing from ``rng`` exactly what :meth:`sample` draws; returns a :class:`PreparedScenario` that builds
        the :class:`Scenario` itself when asked (``scenario()``).

        The native vector env's resets: the same draws as :meth:`sample` (:meth:`_draw`) with no object per
        component; the RAO lookup, the packing and the crest search by the same compiled code, so the world is
        the Scenario's bit for bit. A draw that :meth:`sample` would refuse is refused the same way.
        """
        from shiplanding_env import sea_state_reset as fast

        token = PreparedScenario(self, rng)
        spectrum, arrays, vessel, start = self._draw(rng)
        crest = self._fill(arrays, vessel, spectrum, gear_height, start, world, state)
        if not (np.isfinite(world[W_PERIOD]) and world[W_PERIOD] <= 60.0 and crest + 1.0 <= 15.0
                and fast.compiled()[2](world) <= 20.0):
            token.scenario()  # sample()'s refusal, with its message
        return token


class PreparedScenario:
    """A scenario :meth:`SeaStateSampler.prepare` drew, kept as the generator state it was drawn from: the
    :class:`Scenario` (what ``sample`` returns for that state) is built on the first ``scenario()`` call."""

    def __init__(self, sampler: SeaStateSampler, generator: np.random.Generator) -> None:
        self.sampler, self._scenario = sampler, None
        self.bit_generator, self.generator_state = type(generator.bit_generator), generator.bit_generator.state

    def scenario(self) -> Scenario:
        if self._scenario is None:
            rng = np.random.Generator(self.bit_generator(0))
            rng.bit_generator.state = self.generator_state
            self._scenario = self.sampler.sample(rng)
        return self._scenario


DECK_HEIGHT = 0.40
"""Height of the pad above the hull's centre of rotation in the sea-state suites (the shipped hull's deck
above its waterline, where its centre of gravity is; docs/hull.md)."""

_SAMPLERS: dict[str, Callable[[], ScenarioSampler]] = {}


def register_sampler(name: str, factory: Callable[[], ScenarioSampler]) -> None:
    """Make ``make_sampler(name)`` (and ``scenario_sampler=name``) build ``factory()``."""
    _SAMPLERS[name] = factory


def available_samplers() -> list[str]:
    return sorted(_SAMPLERS)


def make_sampler(sampler) -> ScenarioSampler:
    """A sampler from a registered name, a :class:`ScenarioSampler` or an ``rng -> Scenario`` callable."""
    if isinstance(sampler, ScenarioSampler):
        return sampler
    if isinstance(sampler, str):
        if sampler not in _SAMPLERS:
            raise ValueError(f"unknown scenario sampler {sampler!r}; expected one of {available_samplers()}")
        return _SAMPLERS[sampler]()
    if sampler is sample_paper_scenario:
        return PaperSampler()
    if callable(sampler):
        return CallableSampler(sampler)
    raise ValueError(f"scenario_sampler must be a sampler name, a ScenarioSampler or callable(rng) -> Scenario, "
                     f"got {sampler!r}")


register_sampler("paper-distribution", PaperSampler)
register_sampler("paper", PaperSeaSampler)
register_sampler("random", RandomSeaSampler)
register_sampler("sea-states", SeaStateSampler)
for _code in (2, 3, 4, 5):
    register_sampler(f"sea-state-{_code}", lambda code=_code: SeaStateSampler(codes=(code,)))
del _code

__all__ = ["CallableSampler", "PaperSampler", "PaperSeaSampler", "RandomSeaSampler", "ScenarioSampler",
           "SeaStateSampler", "UniformScenarioSampler", "available_samplers", "make_sampler", "register_sampler",
           "sample_paper_scenario"]
