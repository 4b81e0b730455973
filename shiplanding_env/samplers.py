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
from typing import NamedTuple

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

TWO_PI = 2.0 * math.pi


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

    The sections below are what the id pages of the docs take from this sampler (``docs/hooks/env_pages.py``).

    ## Description

    The paper's sea and deck, their parameters drawn per episode (the table under Starting State): one
    monochromatic deep-water wave, and a vessel at constant horizontal velocity whose deck is a point float
    (:class:`~shiplanding_env.sea.PointFloatDeck`): the deck's height is the wave's at the vessel's position,
    so it heaves and never rolls or pitches. The deck is a disc of 1.5 m radius about the vessel with the
    landing pad, 0.5 m in radius, at its centre; landing gear that meets the sea beyond the disc touches water.

    ## Starting State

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
    return _hover_start_from(rng.random(6))


def _hover_start_from(u, distance=(2.0, 4.0)) -> dict:
    """:func:`_hover_start` from its 6 U(0, 1) draws ``u``: ``rng.uniform(low, high)`` is
    ``low + (high - low) * rng.random()``, so the numbers are the same. ``distance``: the range of the
    horizontal distance from the vessel, m (the paper suites' 2-4 m by default)."""
    x, y, altitude, roll, pitch, yaw = _hover_start_numbers(u, distance)
    return {"quad_position": (x, y, altitude), "quad_attitude": (roll, pitch, yaw)}


def _hover_start_numbers(u, distance) -> tuple[float, ...]:
    """``(x, y, altitude, roll, pitch, yaw)`` of :func:`_hover_start_from` (what the batched resets pack)."""
    near, far = distance
    distance, bearing, altitude = near + (far - near) * u[0], 2 * math.pi * u[1], 2.0 + (3.0 - 2.0) * u[2]
    roll, pitch = -0.05 + (0.05 - -0.05) * u[3], -0.05 + (0.05 - -0.05) * u[4]
    yaw = -math.pi / 6 + (math.pi / 6 - -math.pi / 6) * u[5]
    return (float(distance * math.cos(bearing)), float(distance * math.sin(bearing)), float(altitude), float(roll),
            float(pitch), float(yaw))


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
"""Wave components of the sea-state ids: the least the irregular-sea issue allows (the speed floors' M)."""
MIN_SEA_STATE_COMPONENTS = 4
"""Fewest components a :class:`SeaStateSampler` takes: with fewer, one component can carry so much of the
sea's energy that it is steeper than breaking (H / lambda > 1/7) and the draw fails at reset. The bound is
the steepest draw the band allows (every other component at its bin's lowest density, the worst at its
steepest frequency) at the steepest preset corner (sea state 4: Hs 2.5 m at Tp 6.1 s): 0.49 for M = 1 or 2,
0.22 for 3, 0.137 < 1/7 for 4 (``tests/test_hostile_inputs.py`` checks 3 and 4 at every preset's corner)."""


class SeaStateSampler(UniformScenarioSampler):
    """Irregular seas of WMO sea-state codes on a deck that heaves, rolls and pitches.

    Arguments: ``codes`` (default 2, 3 and 4), ``components`` (default :data:`SEA_STATE_COMPONENTS`, 32:
    the issue's least; the cost per component is in ``python -m bench.sea_state_step``; at least
    :data:`MIN_SEA_STATE_COMPONENTS`, 4, so that no draw is steeper than breaking) and ``deck`` (``"rao"``:
    the box-barge USV's RAOs in heave, roll and pitch, the default; ``"rao6"``: its six dofs, surge, sway and yaw
    too (:class:`~shiplanding_env.sea.RaoDeck` ``dofs=6``); ``"wave_slope"``).

    A scenario is made from ``draws = 13 + 3 components`` U(0, 1) variates, in the order of the
    generator calls it replaced: the code, the mean direction, the spectrum's three (Hs, Tp, one
    unused), the components' frequencies, directions and phases, the vessel's speed and heading,
    the start's six. :meth:`fill` makes the worlds of many scenarios at once (the native vector
    env's resets): the spectrum's numpy arithmetic once for all of them
    (:func:`~shiplanding_env.spectra.components_from_uniform_rows`), then the RAO lookup, the
    packing and the crest search compiled, in parallel. :meth:`from_uniforms` (and so ``sample``)
    runs the same code for one scenario and builds its :class:`Scenario`, so the single env, the
    vector env and the Scenario share one world bit for bit.

    The sections below are what the id pages of the docs take from this sampler (``docs/hooks/env_pages.py``).

    ## Description

    An irregular sea, drawn per episode: a WMO sea-state code uniformly from ``codes``, then the significant
    wave height Hs and the peak period Tp uniformly in the code's ranges
    (:data:`shiplanding_env.spectra.SEA_STATES`; for codes 2, 3 and 4: Hs 0.1-0.5 m, 0.5-1.25 m and
    1.25-2.5 m, Tp 3.3-12.8 s, 5.0-14.8 s and 6.1-15.2 s). The sea is a JONSWAP spectrum (gamma 3.3) with
    cos-2s directional spreading (s = 10) about a mean direction U(0, 360) deg, synthesised as
    ``components`` deep-water wave components (32 by default): one random frequency inside each of as many
    equal bins over [0.5, 4] omega_p, one direction drawn from the spreading, a random phase, the
    amplitudes rescaled so that the elevation's variance is Hs^2 / 16.

    The vessel moves at a constant U(0, 1) m/s at a heading U(0, 360) deg. With ``deck="rao"`` (and ``hull``
    ``"usv4"``, the default; ``"workboat12"`` is the 12 m hull of :data:`shiplanding_env.hulls.HULLS`) its deck
    heaves, rolls and pitches as the shipped hull does (the box-barge USV ``usv_box_L4.0_B3.0_T0.40``:
    4.0 m x 3.0 m, 0.40 m draft, its RAOs computed with capytaine; ``docs/hull.md``), each wave component
    taken at its encounter frequency and its direction relative to the heading; with ``"wave_slope"`` the
    deck heaves with the sea surface at the vessel and tilts with its slope. The deck is a disc of 1.5 m
    radius with the landing pad, 0.5 m in radius, at its centre, 0.40 m (:data:`DECK_HEIGHT`) above the
    hull's centre of rotation along the deck normal, so the pad also moves sideways as the deck tilts.

    ## Starting State

    The quadrotor hovers (zero velocity and body rates) 2-4 m from the vessel at any bearing, U(0.5, 1.5) m
    above the reference altitude, which is 1 m above the episode's crest (``Scenario.crest``: the highest
    the pad centre reaches in the first 30 s, on a 0.05 s grid refined around its largest); roll and pitch
    U(-0.05, 0.05) rad, yaw U(-30, 30) deg.

    ## Rewards

    With the ``"deck"`` and ``"sensors"`` observations (every registered id with this sampler) the shaping
    is taken relative to the moving pad centre (``d_xy``, ``v_rel_xy``) and against the episode's crest
    (``Scenario.crest``, the pad centre's highest in the first 30 s): ``h_crest`` is the
    centroid's height above it, and ``low`` is measured from 0.3 m (``safe_margin``) above the larger of
    it and 0 (the mean sea level), not above the sea's highest crest. At touchdown ``peak_height_error``
    is taken at the nearest local maximum of the true deck heave and ``v_xy`` relative to the pad;
    ``RewardWeights().tilt_penalty`` is 0, so the relative tilt counts only through the success bonus.

    ## Episode End

    Touchdown is the first contact of the landing-gear point with the tilted deck plane (through the pad
    centre, normal to the deck) within 1.5 m, horizontally, of the pad centre; beyond that disc the gear
    meets the water (``"water"``). In ``info["landing"]``, ``impact_velocity`` is taken along the deck
    normal, relative to the deck point under the gear, ``horizontal_speed`` relative to the pad,
    ``peak_time_error`` and ``peak_height_error`` against the nearest local maximum of the true deck
    heave (found after the fact from the known sea), and ``deck_roll``, ``deck_pitch``,
    ``deck_heave_rate``, ``deck_tilt_rate`` (how quiescent the deck was) and ``relative_tilt`` (body z
    axis to deck normal) describe the rolling deck at touchdown.
    """

    queue_block = 8
    """Scenarios the vector env prepares ahead per env: 8, so that a fill's fixed cost (about 0.3 ms of numpy calls,
    whatever its rows) is shared by 8 resets, while the queue stays 8 worlds of 40 + 18 M floats per env (40 MB at
    N = 1024 and M = 32)."""

    def __init__(self, codes=(2, 3, 4), components: int = SEA_STATE_COMPONENTS, deck: str = "rao",
                 hull: str = "usv4") -> None:
        from shiplanding_env.hulls import hull as shipped_hull
        from shiplanding_env.spectra import SEA_STATES

        given = codes
        codes = tuple(codes) if isinstance(codes, (list, tuple)) else (codes,)
        # Integers only: 3.0 == 3 would pass the lookup here and fail in sea_state() at reset.
        unknown = [c for c in codes if isinstance(c, bool) or not isinstance(c, (int, np.integer))
                   or c not in SEA_STATES]
        if not codes or unknown:
            raise ValueError(f"SeaStateSampler codes must be WMO sea-state codes (integers) from {sorted(SEA_STATES)}, "
                             f"got {given!r}")
        codes = tuple(int(c) for c in codes)
        low = MIN_SEA_STATE_COMPONENTS
        if not (isinstance(components, int) and not isinstance(components, bool) and low <= components <= 1024):
            raise ValueError(f"SeaStateSampler components must be an integer in [{low}, 1024] (default "
                             f"{SEA_STATE_COMPONENTS}; fewer than {low} can draw a component steeper than breaking), "
                             f"got {components!r}")
        if deck not in ("rao", "rao6", "wave_slope"):
            raise ValueError(f"SeaStateSampler deck must be 'rao' or 'wave_slope' (or 'rao6', the RAO deck of six "
                             f"dofs), got {deck!r}")
        self.hull = shipped_hull(hull)
        self.codes, self.components, self.deck = codes, components, deck
        self.max_components = components
        self.draws = 13 + 3 * components
        # The USV's RaoDeck names no hull (its scenario dicts stay as they were written before there were two).
        hull_id = None if self.hull.name == "usv4" else self.hull.hull_id
        self._deck_model = (RaoDeck(dofs=6, hull=hull_id) if deck == "rao6" else RaoDeck(hull=hull_id)
                            if deck == "rao" else WaveSlopeDeck())
        self._rao_tables = None  # the RAO table's arrays for the compiled lookup, on first use

    def __repr__(self) -> str:
        hull = "" if self.hull.name == "usv4" else f", hull={self.hull.name!r}"
        return f"SeaStateSampler(codes={self.codes}, components={self.components}, deck={self.deck!r}{hull})"

    def _vessel(self, vx: float, vy: float) -> Vessel:
        """The vessel at the velocity (vx, vy) m/s, with the pad and deck of :attr:`hull`."""
        return Vessel(velocity=(vx, vy), deck_offset=self.hull.deck_height, deck_radius=self.hull.deck_radius,
                      pad_radius=self.hull.pad_radius)

    def _motion_rows(self, speeds, headings, starts, distance=(2.0, 4.0)) -> tuple[np.ndarray, np.ndarray]:
        """The ``(n, 8)`` vessels (x0, y0, vx, vy, deck offset, deck radius, pad radius, heading) at ``speeds`` m/s
        on ``headings`` rad, and the ``(n, 6)`` starts (x, y, lift, roll, pitch, yaw) of the six draws of each row
        of ``starts``: the numbers of :class:`~shiplanding_env.sea.Vessel` (its velocity ``speed (cos, sin)
        heading``, its :attr:`heading <shiplanding_env.sea.Vessel.heading>` the atan2 of it) and of
        :func:`_hover_start_from`, in Python floats per row, as the objects compute them."""
        hull = self.hull
        vessels, out = np.empty((len(speeds), 8)), np.empty((len(speeds), 6))
        for r, (speed, heading) in enumerate(zip(speeds.tolist(), headings.tolist())):
            vx, vy = float(speed * math.cos(heading)), float(speed * math.sin(heading))
            vessels[r] = (0.0, 0.0, vx, vy, hull.deck_height, hull.deck_radius, hull.pad_radius, math.atan2(vy, vx))
            x, y, altitude, roll, pitch, yaw = _hover_start_numbers(starts[r], distance)
            out[r] = (x, y, altitude - 2.0, roll, pitch, yaw)
        return vessels, out

    def from_uniforms(self, u) -> Scenario:
        from shiplanding_env.spectra import SpectralComponents

        u = np.asarray(u, dtype=np.float64).reshape(1, self.draws)
        world, state = np.zeros((1, world_size(self.components))), np.zeros((1, 12))
        draws = self._parts(u)
        # The world (gear height 0, as DeckMotion packs it) and crest by the compiled code fill() runs.
        crest = self._fill_rows(draws, 0.0, world, state, np.zeros(1, dtype=np.int64))[0]
        world = world[0]
        world[W_EPISODE_CREST] = 0.0
        vessel = self._vessel(float(draws.vessels[0, 2]), float(draws.vessels[0, 3]))
        sea, weather = self._sea(u[0], draws.labels[0], SpectralComponents(*(a[0] for a in draws.components)))
        remember_deck(sea, vessel, self._deck_model, DeckMotion.from_world(sea, vessel, self._deck_model, world),
                      crest)
        x, y, lift, roll, pitch, yaw = draws.starts[0].tolist()  # lift U(0, 1)
        reference = crest + 1.0
        return Scenario(sea=sea, vessel=vessel, deck_model=self._deck_model, reference_altitude=reference,
                        start=StartState(position=(x, y, reference + 0.5 + lift), attitude=(roll, pitch, yaw)),
                        weather=weather)

    def _sea(self, u, label, components):
        """``(sea, weather)`` of a scenario of draws ``u`` with its ``label`` (:meth:`_parts`) and drawn
        ``components``: the spectral sea of the label's code, Hs, Tp and mean direction, and no weather."""
        from shiplanding_env.spectra import SpectralSea, sea_state

        code, hs, tp, drawn_direction = label
        return SpectralSea(components, sea_state(code).spectrum(hs, tp, mean_direction=drawn_direction)), None

    def fill(self, uniforms, worlds, states, gear_height, indices) -> None:
        from shiplanding_env.simulator import WORLD

        indices = np.asarray(indices, dtype=np.int64)
        if not len(indices):
            return
        crests = self._fill_rows(self._parts(uniforms[indices]), float(gear_height), worlds, states, indices)
        period = worlds[indices, W_PERIOD]
        fine = np.isfinite(period) & (period <= 60.0) & (crests + 1.0 <= 15.0)
        for row, i in enumerate(indices):  # a draw the Scenario would refuse is refused with its message
            if not (fine[row] and WORLD["peak_heave_rate"](worlds[i]) <= 20.0):
                self.from_uniforms(uniforms[i])

    def _parts(self, u: np.ndarray) -> _Draws:
        """The scenarios of the rows of ``u`` (n, draws) as arrays (:class:`_Draws`; a row's label is its code, Hs,
        Tp and drawn mean direction), with the arithmetic of the generator calls and objects they replace
        (``SeaStatePreset.sample_spectrum``, ``SeaSpectrum``, :func:`_hover_start`)."""
        from shiplanding_env.spectra import (
            DEFAULT_GAMMA,
            DEFAULT_SPREADING,
            SEA_STATES,
            components_from_uniform_rows,
            wrap_angle,
        )

        m, count = self.components, len(self.codes)
        labels, seas = [], []
        drawn = 0.0 + (2 * math.pi - 0.0) * u[:, 1]  # rng.uniform(0, 2 pi): the mean direction
        wrapped = wrap_angle(drawn)  # what SeaSpectrum stores
        for r in range(u.shape[0]):
            code = self.codes[min(int(u[r, 0] * count), count - 1)]
            preset = SEA_STATES[code]
            hs = float(preset.hs_range[0] + u[r, 2] * (preset.hs_range[1] - preset.hs_range[0]))
            tp = float(preset.tp_range[0] + u[r, 3] * (preset.tp_range[1] - preset.tp_range[0]))
            labels.append((code, hs, tp, float(drawn[r])))
            seas.append((hs, tp, float(wrapped[r])))
        phase = 0.0 + (TWO_PI - 0.0) * u[:, 5 + 2 * m:5 + 3 * m]
        arrays = components_from_uniform_rows(seas, "jonswap", DEFAULT_GAMMA, DEFAULT_SPREADING, u[:, 5:5 + m],
                                              u[:, 5 + m:5 + 2 * m], phase)
        speeds, headings = 0.0 + (1.0 - 0.0) * u[:, 5 + 3 * m], 0.0 + (2 * math.pi - 0.0) * u[:, 6 + 3 * m]
        vessels, starts = self._motion_rows(speeds, headings, u[:, 7 + 3 * m:])
        return _Draws(labels, np.array([s[:2] for s in seas]), vessels, starts, arrays)

    def _fill_rows(self, draws: _Draws, gear_height: float, worlds: np.ndarray, states: np.ndarray,
                   indices: np.ndarray) -> np.ndarray:
        """Write ``worlds[indices[r]]`` (with ``gear_height``) and ``states[indices[r]]`` of the scenario of row ``r``
        of ``draws`` (:meth:`_parts`), compiled and in parallel (:mod:`shiplanding_env.sea_state_reset`); return
        the crests."""
        from shiplanding_env import sea_state_reset as fast

        kx, ky, amplitude, phase = draws.components
        rao = self.deck != "wave_slope"
        if rao and self._rao_tables is None:
            self._rao_tables = fast.response_tables(self._deck_model.rao_table(), dofs=self._deck_model.dofs)
        tables = self._rao_tables or fast.NO_TABLES
        n = len(draws.labels)
        crests = np.empty(n)
        fill = fast.compiled_rows(n)
        fill(indices, kx, ky, amplitude, phase, draws.vessels, draws.sea, draws.starts, rao, *tables,
             float(gear_height), CREST_HORIZON, 0.05, np.empty((n, self.components, fast.response_width(tables))),
             worlds, states, crests)
        return crests


class _Draws(NamedTuple):
    """The scenarios of a block of draws, as :meth:`SeaStateSampler._parts` makes them for the compiled fill."""

    labels: list
    """Per row, what the row's sea is built from (:meth:`SeaStateSampler._sea`)."""
    sea: np.ndarray
    """(n, 2): Hs and Tp of each row (the world's slots), m and s."""
    vessels: np.ndarray
    """(n, 8): x0, y0, vx, vy, deck offset, deck radius, pad radius, heading."""
    starts: np.ndarray
    """(n, 6): the quadrotor's x, y, lift above the start height, roll, pitch, yaw."""
    components: tuple
    """(kx, ky, amplitude, phase), (n, m) each."""


DECK_HEIGHT = 0.40
"""Height of the pad above the hull's centre of rotation in the sea-state suites on the USV (its deck above its
waterline, where its centre of gravity is; docs/hull.md); other hulls: :attr:`Hull.deck_height
<shiplanding_env.hulls.Hull.deck_height>`."""

WEATHER_MAX_WAVENUMBER = 9.9
"""Shortest waves of a :class:`WeatherSampler`'s sea, rad/m (0.63 m long): just under the 10 rad/m a
:class:`~shiplanding_env.sea.MonochromaticWave` takes, so that no rounding at the top of a band crosses it. A
sea whose default band (0.5-4 omega_p) reaches past it, a wind sea under Tp = 2.55 s (the young seas of the
coastal fetch), has the band's top lowered to it (:meth:`~shiplanding_env.weather.Weather.band`) and its
amplitudes rescaled to its ``m0``, so its Hs is kept; every open-ocean Beaufort 3-7 sea keeps the default band."""

WEATHER_MAX_AMPLITUDE = 3.0
"""Highest component a :class:`WeatherSampler` may draw, m: the most a :class:`~shiplanding_env.sea.MonochromaticWave`
takes. Open-ocean Beaufort 7 (Hs up to 10.7 m) needs 11 or more components for no draw to pass it."""
WEATHER_CHECKED_WINDS = 33
"""Winds, evenly spaced over each preset's U10 range ends included, at which a :class:`WeatherSampler` checks
that no draw of the sea can fail (:meth:`WeatherSampler._check_draws`)."""


def _number_pair(name: str, value, expected: str, fits) -> tuple[float, float]:
    """``WeatherSampler.<name>``: a number or ``(low, high)`` of finite numbers for which ``fits(low, high)``."""
    try:
        low, high = (value, value) if isinstance(value, (int, float, np.number)) else value
    except (TypeError, ValueError):
        raise ValueError(f"WeatherSampler.{name} must be {expected}, got {value!r}") from None
    ok = all(isinstance(v, (int, float, np.number)) and not isinstance(v, (bool, np.bool_)) and math.isfinite(v)
             for v in (low, high))
    if not (ok and fits(low, high)):
        raise ValueError(f"WeatherSampler.{name} must be {expected}, got {value!r}")
    return float(low), float(high)


def _speed_range(value) -> tuple[float, float]:
    """``WeatherSampler.vessel_speed``: a number or ``(low, high)`` in [0, 10] m/s (``Vessel``'s most)."""
    return _number_pair("vessel_speed", value, "a number or (low, high) in [0, 10] m/s with low <= high",
                        lambda low, high: 0.0 <= low <= high <= 10.0)


def _angle_range(value) -> tuple[float, float] | None:
    """``WeatherSampler.swell_offset``: None, an angle or ``(low, high)`` finite angles in rad, low <= high."""
    if value is None:
        return None
    return _number_pair("swell_offset", value, "None, an angle or (low, high) finite angles in rad with low <= high",
                        lambda low, high: low <= high)


class WeatherSampler(SeaStateSampler):
    """The sea of one :class:`~shiplanding_env.weather.Weather` per episode, which travels with the scenario
    (``Scenario.weather``) so that the wind (:class:`~shiplanding_env.wind.WeatherWind`) follows it too.

    Arguments:

    * ``forces``: a Beaufort force or a sequence of them (default 3, 4 and 5), each from
      :data:`shiplanding_env.weather.BEAUFORT` (3-7); one is drawn uniformly per episode.
    * ``fetch``, ``duration``: what limits the wind sea, as :class:`~shiplanding_env.weather.Weather` takes
      them: ``None`` (:data:`~shiplanding_env.weather.OPEN_OCEAN`, the default: fully developed),
      :data:`~shiplanding_env.weather.COASTAL` (10 km) or metres (seconds) > 0.
    * ``swell``: a :class:`~shiplanding_env.weather.Swell` in every episode, or ``None`` (the default);
      ``swell_offset``: ``None`` (the default) keeps the swell's own direction (rad from +x: as the wind's is
      uniform, the angle between them is too), an angle or ``(low, high)`` in rad sets it per episode to the
      wind's direction plus ``U(low, high)`` (``math.pi``: a swell against the wind).
    * ``components`` (default 32, at least 4 per sea: 8 with a swell), ``deck`` (``"rao"``, ``"rao6"``,
      ``"wave_slope"``) and ``hull`` (``"usv4"``, the default, or ``"workboat12"``:
      :data:`shiplanding_env.hulls.HULLS`) as :class:`SeaStateSampler`'s; ``vessel_speed``: a number or
      ``(low, high)`` in [0, 10] m/s (default (0, 1), the sea-state suites'); ``start_distance``: a number or
      ``(low, high)`` in [0.5, 15] m (well inside the env's 20 m arena), the quadrotor's horizontal distance from
      the vessel at the start (default (2, 4), the sea-state suites').

    Per episode: the force, then ``U10 ~ U(force's range)`` and the wind direction ``~ U(-pi, pi)``
    (:meth:`WeatherPreset.sample <shiplanding_env.weather.WeatherPreset.sample>`), the swell's direction;
    the sea is :meth:`Weather.draw_components <shiplanding_env.weather.Weather.draw_components>` of the weather
    (the wind sea along the wind, the swell from its own direction, the components split by variance; waves no
    shorter than :data:`WEATHER_MAX_WAVENUMBER`), a :class:`~shiplanding_env.weather.WeatherSea` whose Hs and Tp
    are the weather's; the vessel at ``U(vessel_speed)`` and a heading U(0, 360) deg on the ``deck``, and the
    quadrotor's start, as :class:`SeaStateSampler`'s.

    A scenario is made from ``draws = 12 + 3 components`` U(0, 1) variates: the force, U10, the wind direction,
    the swell offset (drawn with no swell too), the components' ``3 M`` in
    :meth:`Weather.components_from_uniforms <shiplanding_env.weather.Weather.components_from_uniforms>`' order,
    the vessel's speed and heading, the start's six. :meth:`fill` is :class:`SeaStateSampler`'s: the worlds of
    the native vector env's resets compiled, and the single env's the same bit for bit.

    Every argument is checked here and raises ``ValueError`` naming the value: a force outside the presets, a
    fetch or duration that is not None or > 0, a preset whose wind sea cannot be drawn over the fetch
    (:class:`~shiplanding_env.weather.WeatherPreset`), and too few components for a preset's seas (at
    :data:`WEATHER_CHECKED_WINDS` winds across its range): so few that some draw could make a component higher
    than :data:`WEATHER_MAX_AMPLITUDE` or steeper than breaking (:meth:`Weather.component_bounds
    <shiplanding_env.weather.Weather.component_bounds>`; the young coastal seas of forces 4-7 need 5-8
    components, open-ocean force 7 needs 11).

    The sections below are what the id pages of the docs take from this sampler (``docs/hooks/env_pages.py``).

    ## Description

    A sea raised by the weather, drawn per episode: a Beaufort force uniformly from ``forces``, then the mean
    wind at 10 m, U10, uniformly in the force's range of the WMO Beaufort scale
    (:data:`shiplanding_env.weather.BEAUFORT`: force 3 3.4-5.4 m/s, 4 5.5-7.9 m/s, 5 8.0-10.7 m/s, 6
    10.8-13.8 m/s, 7 13.9-17.1 m/s), and the direction it blows towards U(-180, 180) deg. The wind sea follows
    from the wind and the ``fetch`` (``None``: the open ocean, a fully developed sea; 10 km: coastal waters) by
    the CEM wind-wave relation (US Army Corps of Engineers, Coastal Engineering Manual EM 1110-2-1100 Part II-2,
    eqs II-2-36 to II-2-38: the fetch-limited Hs and Tp of the wind's friction velocity, capped at the fully
    developed sea's): a JONSWAP spectrum with DNV's gamma (DNV-RP-C205 3.5.5.5, from Tp / sqrt(Hs): 1, the
    Pierson-Moskowitz spectrum, for a fully developed sea, up to 5 for a young fetch-limited one), the wind sea
    travelling along the wind with cos-2s spreading (s = 10). With a ``swell``
    (:class:`~shiplanding_env.weather.Swell`: its own Hs and Tp, JONSWAP gamma 3.3 and spreading s = 25 unless
    it sets them) a second sea runs beside the wind sea, in its own direction or, with ``swell_offset``, in the
    wind's plus ``U(swell_offset)``. The ``components`` deep-water wave components (32 by default) are shared
    between the seas in proportion to their variance, at least 4 each, and each sea is synthesised as
    :class:`SeaStateSampler`'s is: one random frequency inside each of as many equal bins over [0.5, 4]
    omega_p (the top lowered to the 9.9 rad/m waves of :data:`WEATHER_MAX_WAVENUMBER` where the band would
    pass them: the young coastal seas of Tp under 2.55 s), one direction drawn from its spreading, a random
    phase, the amplitudes rescaled so that its variance is its spectrum's. The episode's Hs is that of all its
    seas together and its Tp that of the sea which dominates their summed spectrum. The weather travels with
    the scenario (``Scenario.weather``), so the wind that blows on the quadrotor
    (:class:`~shiplanding_env.wind.WeatherWind`) is the one that raised the sea.

    The vessel moves at a constant ``U(vessel_speed)`` m/s (U(0, 1) by default) at a heading U(0, 360) deg,
    on the hull ``hull`` of :data:`shiplanding_env.hulls.HULLS`: ``"usv4"`` (the default), the 4 m x 3 m
    box-barge USV, its pad 0.40 m above the waterline on a deck disc of 1.5 m radius, or ``"workboat12"``, a
    12 m x 4 m box hull with a survey/patrol workboat's main dimensions, its pad 1.2 m above the waterline on
    a deck disc of 2 m radius; the pad, 0.5 m in radius, is at the disc's centre, its height taken above the
    hull's centre of rotation (its centre of gravity, on the waterline) along the deck normal, so the pad also
    moves sideways as the deck tilts. With ``deck="rao6"`` (the benchmark tiers') the deck moves in six
    degrees of freedom, surging, swaying, heaving, rolling, pitching and yawing as the hull's RAOs (computed
    with capytaine; ``docs/hull.md``) answer each wave component at its encounter frequency and its direction
    relative to the heading: its centre of rotation moves off the vessel's track and the deck turns with the
    yaw. With ``"rao"`` the deck heaves, rolls and pitches about the track; with ``"wave_slope"`` it heaves
    with the sea surface at the vessel and tilts with its slope.

    ## Starting State

    The quadrotor hovers (zero velocity and body rates) U(``start_distance``) m from the vessel (2-4 m by
    default, as :class:`SeaStateSampler`'s) at any bearing, U(0.5, 1.5) m above the reference altitude, which
    is 1 m above the episode's crest (``Scenario.crest``: the highest the pad centre reaches in the first 30 s,
    on a 0.05 s grid refined around its largest); roll and pitch U(-0.05, 0.05) rad, yaw U(-30, 30) deg. The
    weather is drawn first (the force, U10, the wind's direction, the swell's offset), then the sea's
    components, the vessel's speed and heading and the start: ``12 + 3 components`` U(0, 1) variates in all.

    ## Rewards

    As :class:`SeaStateSampler`'s. With the ``"deck"`` and ``"sensors"`` observations (the tiers observe
    ``"sensors"``) the shaping is taken relative to the moving pad centre (``d_xy``, ``v_rel_xy``) and against
    the episode's crest (``Scenario.crest``, the pad centre's highest in the first 30 s): ``h_crest`` is the
    centroid's height above it, and ``low`` is measured from 0.3 m (``safe_margin``) above the larger of it and
    0 (the mean sea level), not above the sea's highest crest. At touchdown ``peak_height_error`` is taken at
    the nearest local maximum of the true deck heave and ``v_xy`` relative to the pad;
    ``RewardWeights().tilt_penalty`` is 0, so the relative tilt counts only through the success bonus (and so,
    with ``touchdown="contact"``, only as far as it decides the contact phase's outcome).

    ## Episode End

    As :class:`SeaStateSampler`'s, on the hull's deck disc. Touchdown is the first contact of the landing-gear
    point with the tilted deck plane (through the pad centre, normal to the deck) within the disc's radius
    (1.5 m on ``"usv4"``, 2 m on ``"workboat12"``), horizontally, of the pad centre; beyond that disc the gear
    meets the water (``"water"``). In ``info["landing"]``, ``impact_velocity`` is taken along the deck normal,
    relative to the deck point under the gear, ``horizontal_speed`` relative to the pad, ``peak_time_error`` and
    ``peak_height_error`` against the nearest local maximum of the true deck heave (found after the fact from
    the known sea), and ``deck_roll``, ``deck_pitch``, ``deck_heave_rate``, ``deck_tilt_rate`` (how quiescent
    the deck was) and ``relative_tilt`` (body z axis to deck normal) describe the moving deck at touchdown.
    """

    def __init__(self, forces=(3, 4, 5), fetch: float | None = None, duration: float | None = None, swell=None,
                 swell_offset=None, components: int = SEA_STATE_COMPONENTS, deck: str = "rao",
                 vessel_speed=(0.0, 1.0), hull: str = "usv4", start_distance=(2.0, 4.0)) -> None:
        from shiplanding_env.weather import BEAUFORT, Swell, Weather, beaufort

        given = forces
        forces = tuple(forces) if isinstance(forces, (list, tuple, range)) else (forces,)
        unknown = [f for f in forces
                   if isinstance(f, bool) or not isinstance(f, (int, np.integer)) or f not in BEAUFORT]
        if not forces or unknown:
            raise ValueError(f"WeatherSampler forces must be Beaufort forces (integers) from {sorted(BEAUFORT)}, "
                             f"got {given!r}")
        forces = tuple(int(f) for f in forces)
        for name, value, unit in (("fetch", fetch, "m"), ("duration", duration, "s")):
            if value is not None and not (isinstance(value, (int, float, np.number))
                                          and not isinstance(value, (bool, np.bool_))
                                          and math.isfinite(value) and value > 0.0):
                raise ValueError(f"WeatherSampler.{name} must be None (unlimited) or a finite number > 0 {unit}, "
                                 f"got {value!r}")
        if swell is not None and not isinstance(swell, Swell):
            raise ValueError(f"WeatherSampler.swell must be a shiplanding_env.weather.Swell or None, got {swell!r}")
        offset = _angle_range(swell_offset)
        if offset is not None and swell is None:
            raise ValueError(f"WeatherSampler.swell_offset={swell_offset!r} needs a swell (swell=Swell(...))")
        seas = 1 if swell is None else 2
        low = MIN_SEA_STATE_COMPONENTS * seas
        if not (isinstance(components, int) and not isinstance(components, bool) and low <= components <= 1024):
            raise ValueError(f"WeatherSampler components must be an integer in [{low}, 1024] "
                             f"({MIN_SEA_STATE_COMPONENTS} per sea, {seas} seas), got {components!r}")
        try:  # the deck (and the compiled fill's state) exactly as SeaStateSampler takes it
            super().__init__(components=components, deck=deck, hull=hull)
        except ValueError as err:
            raise ValueError(f"WeatherSampler: {err}") from err
        del self.codes  # a weather has no sea-state code
        presets = []
        for force in forces:
            try:
                preset = beaufort(force, fetch, duration)
                for u10 in np.linspace(*preset.u10_range, WEATHER_CHECKED_WINDS):
                    self._check_draws(Weather(float(u10), 0.0, preset.fetch, preset.duration, swell), preset)
            except ValueError as err:
                raise ValueError(f"WeatherSampler(forces={given!r}, fetch={fetch!r}, duration={duration!r}): "
                                 f"{err}") from err
            presets.append(preset)
        self.forces, self.fetch, self.duration, self.swell, self.swell_offset = forces, fetch, duration, swell, offset
        self.presets = tuple(presets)
        self.vessel_speed = _speed_range(vessel_speed)
        self.start_distance = _number_pair("start_distance", start_distance,
                                           "a number or (low, high) in m with 0.5 <= low <= high <= 15 (the "
                                           "episode ends 20 m from the vessel)",
                                           lambda low, high: 0.5 <= low <= high <= 15.0)
        self.draws = 12 + 3 * components

    def _check_draws(self, weather, preset) -> None:
        """ValueError if a draw of ``weather``'s sea could have a component higher than
        :data:`WEATHER_MAX_AMPLITUDE` or steeper than breaking (:meth:`Weather.component_bounds
        <shiplanding_env.weather.Weather.component_bounds>`: too few components for its Hs or steepness)."""
        from shiplanding_env.spectra import BREAKING_STEEPNESS

        bounds = weather.component_bounds(self.components, WEATHER_MAX_WAVENUMBER)
        for sea, name, (amplitude, steepness) in zip(weather.spectra(), ("wind sea", "swell"), bounds):
            where = (f"{preset.name} at u10 = {weather.u10:.3g} m/s: a component of its {name} (hs = {sea.hs:.3g} m, "
                     f"tp = {sea.tp:.3g} s) drawn with {self.components} components in all could be")
            if amplitude > WEATHER_MAX_AMPLITUDE:
                raise ValueError(f"{where} {amplitude:.3g} m high, more than the {WEATHER_MAX_AMPLITUDE:g} m a "
                                 f"MonochromaticWave takes; use more components")
            if not steepness < BREAKING_STEEPNESS:
                raise ValueError(f"{where} steeper than breaking (H/lambda up to {steepness:.3g} >= 1/7); use more "
                                 f"components")

    def __repr__(self) -> str:
        return (f"WeatherSampler(forces={self.forces}, fetch={self.fetch!r}, duration={self.duration!r}, "
                f"swell={self.swell!r}, swell_offset={self.swell_offset!r}, components={self.components}, "
                f"deck={self.deck!r}, vessel_speed={self.vessel_speed}, hull={self.hull.name!r}, "
                f"start_distance={self.start_distance})")

    def weather(self, u):
        """The :class:`~shiplanding_env.weather.Weather` of a scenario's draws ``u`` (its first four)."""
        import dataclasses

        preset = self.presets[min(int(u[0] * len(self.presets)), len(self.presets) - 1)]
        weather = preset.from_uniforms(float(u[1]), float(u[2]))
        if self.swell is None:
            return weather
        swell = self.swell
        if self.swell_offset is not None:
            low, high = self.swell_offset
            swell = dataclasses.replace(swell, direction=weather.direction + low + (high - low) * float(u[3]))
        return dataclasses.replace(weather, swell=swell)

    def _parts(self, u: np.ndarray) -> _Draws:
        """As :meth:`SeaStateSampler._parts` (a row's label is its Beaufort force), Hs and Tp the weather's (the
        world's slots): the numbers of :meth:`weather` and :meth:`Weather.components_from_uniforms
        <shiplanding_env.weather.Weather.components_from_uniforms>` without their objects, bit for bit
        (:meth:`_seas`), the components of every row that splits them alike drawn in one call per sea."""
        from shiplanding_env.spectra import components_from_uniform_rows

        m = self.components
        labels, seas = self._seas(u)
        kx, ky, amplitude, phase = (np.empty((u.shape[0], m)) for _ in range(4))
        for counts in sorted({row[2] for row in seas}):
            rows = [r for r, row in enumerate(seas) if row[2] == counts]
            first, parts = 4, []
            for sea, n in enumerate(counts):
                draws = u[rows, first:first + 3 * n]
                first += 3 * n
                spectra = [seas[r][3][sea] for r in rows]
                parts.append(components_from_uniform_rows(
                    [spectrum[:3] for spectrum in spectra], "jonswap", [spectrum[4] for spectrum in spectra],
                    spectra[0][3], draws[:, :n], draws[:, n:2 * n], TWO_PI * draws[:, 2 * n:],
                    [spectrum[5] for spectrum in spectra]))
            for out, arrays in zip((kx, ky, amplitude, phase), zip(*parts)):
                out[rows] = np.concatenate(arrays, axis=1)
        low, high = self.vessel_speed
        vessels, starts = self._motion_rows(low + (high - low) * u[:, 4 + 3 * m],
                                            0.0 + (2 * math.pi - 0.0) * u[:, 5 + 3 * m], u[:, 6 + 3 * m:],
                                            self.start_distance)
        return _Draws(labels, np.array([row[:2] for row in seas]), vessels, starts, (kx, ky, amplitude, phase))

    def _seas(self, u: np.ndarray) -> tuple[list, list]:
        """Per row of ``u``: its force, and ``(hs, tp, counts, spectra)``: the weather's Hs and Tp, the split of the
        components between its seas (:meth:`Weather.component_counts
        <shiplanding_env.weather.Weather.component_counts>`) and, for each of :meth:`Weather.spectra
        <shiplanding_env.weather.Weather.spectra>`, ``(hs, tp, mean direction, spreading, gamma, band)`` as that
        :class:`~shiplanding_env.spectra.SeaSpectrum` holds them and :meth:`Weather.band
        <shiplanding_env.weather.Weather.band>` gives.

        The same functions in the same order as the objects call them (the CEM relation, DNV's gamma, the
        directions wrapped once by the Weather or Swell and once by the SeaSpectrum), so every number is theirs;
        a scenario's checks were made for the whole range of draws when the sampler was built (the Weather is
        still built, and refuses, for a world :meth:`fill` finds out of range)."""
        from shiplanding_env.spectra import DEFAULT_GAMMA, density_rows, dnv_gamma, wrap_angle
        from shiplanding_env.weather import WIND_SEA_SPREADING, cem_relation, split_components, synthesis_band

        count, m = len(self.presets), self.components
        choice = [min(int(x * count), count - 1) for x in u[:, 0].tolist()]
        wind = wrap_angle(-math.pi + TWO_PI * u[:, 2])  # Weather.direction
        wind_sea = wrap_angle(wind).tolist()  # its wind sea's mean direction
        swell = self.swell
        if swell is not None:
            if self.swell_offset is None:
                swell_direction = [swell.direction] * u.shape[0]
            else:
                offset_low, offset_high = self.swell_offset
                swell_direction = wrap_angle(wind + offset_low + (offset_high - offset_low) * u[:, 3]).tolist()
            swell_direction = wrap_angle(np.array(swell_direction)).tolist()  # the swell SeaSpectrum's
            swell_gamma = DEFAULT_GAMMA if swell.gamma is None else swell.gamma
            swell_band = synthesis_band(swell.tp, WEATHER_MAX_WAVENUMBER)
        labels, seas = [], []
        for r, (p, x) in enumerate(zip(choice, u[:, 1].tolist())):
            preset = self.presets[p]
            low, high = preset.u10_range
            hs, tp = cem_relation(float(low + x * (high - low)), preset.fetch, preset.duration)
            band = synthesis_band(tp, WEATHER_MAX_WAVENUMBER)
            rows = [(hs, tp, wind_sea[r], WIND_SEA_SPREADING, dnv_gamma(hs, tp), band)]
            if swell is not None:
                rows.append((swell.hs, swell.tp, swell_direction[r], swell.spreading, swell_gamma, swell_band))
            labels.append(self.forces[p])
            seas.append(rows)
        # Weather.hs: 4 sqrt(m0), the seas' m0 = Hs^2 / 16 added; Weather.tp: with a swell, that of the sea whose
        # peak frequency has the higher summed density (the wind sea's on a tie), so the densities at both peaks.
        if swell is None:
            return labels, [(4.0 * math.sqrt(row[0][0] ** 2 / 16.0), row[0][1], (m,), tuple(row)) for row in seas]
        peaks = [sum(density_rows(np.array([[TWO_PI / row[p][1]] for row in seas]), [row[s][:2] for row in seas],
                                   "jonswap", [row[s][4] for row in seas])[:, 0] for s in range(2))
                 for p in range(2)]
        out = []
        for row, at_wind, at_swell in zip(seas, *(peak.tolist() for peak in peaks)):
            weights = [sea[0] ** 2 / 16.0 for sea in row]
            out.append((4.0 * math.sqrt(sum(weights)), row[1][1] if at_swell > at_wind else row[0][1],
                        split_components(weights, m), tuple(row)))
        return labels, out

    def _sea(self, u, label, components):
        """The :class:`~shiplanding_env.weather.WeatherSea` of the weather of draws ``u``, and the weather."""
        from shiplanding_env.weather import WeatherSea

        weather = self.weather(u)
        return WeatherSea(components, weather.spectra()[0], weather), weather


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
register_sampler("weather", WeatherSampler)

__all__ = ["CallableSampler", "PaperSampler", "PaperSeaSampler", "RandomSeaSampler", "ScenarioSampler",
           "SeaStateSampler", "UniformScenarioSampler", "WeatherSampler", "available_samplers", "make_sampler",
           "register_sampler", "sample_paper_scenario"]
