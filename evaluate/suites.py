"""Scenario suites: every controller is evaluated on exactly the same list of Scenarios."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

import shiplanding_env  # noqa: F401  (registers ShipLanding-v0)
from shiplanding_env import Scenario

SUITES = ("paper", "random")


def _initial_state(rng: np.random.Generator) -> dict:
    """Quadrotor start: hovering 2-4 m from the vessel at any bearing, 2-3 m up."""
    distance, bearing, altitude = rng.uniform(2.0, 4.0), rng.uniform(0.0, 2 * math.pi), rng.uniform(2.0, 3.0)
    roll, pitch = rng.uniform(-0.05, 0.05, size=2)
    return {
        "quad_position": (distance * math.cos(bearing), distance * math.sin(bearing), altitude),
        "quad_attitude": (float(roll), float(pitch), float(rng.uniform(-math.pi / 6, math.pi / 6))),
    }


def paper_scenario(rng: np.random.Generator) -> Scenario:
    """The paper's sea and vessel (k = [1, 1] rad/m, A = 0.5 m, vessel 0.5 m/s along x);
    wave phase U(0, 2 pi) and the initial state vary."""
    return Scenario(phase=float(rng.uniform(0.0, 2 * math.pi)), **_initial_state(rng))


def random_scenario(rng: np.random.Generator) -> Scenario:
    """A wider sea: wave direction U(0, 360) deg, |k| U(0.5, 2.0) rad/m (wavelength 3.1-12.6 m),
    amplitude U(0.2, 0.8) m, vessel speed U(0, 1.5) m/s at a heading U(0, 360) deg, phase
    U(0, 2 pi); the initial state as in the paper suite."""
    direction, k = rng.uniform(0.0, 2 * math.pi), rng.uniform(0.5, 2.0)
    amplitude = rng.uniform(0.2, 0.8)
    speed, heading = rng.uniform(0.0, 1.5), rng.uniform(0.0, 2 * math.pi)
    phase = rng.uniform(0.0, 2 * math.pi)
    return Scenario(
        wave_vector=(k * math.cos(direction), k * math.sin(direction)), amplitude=float(amplitude),
        phase=float(phase), vessel_velocity=(speed * math.cos(heading), speed * math.sin(heading)),
        **_initial_state(rng),
    )


def make_suite(name: str, episodes: int, seed: int = 0) -> list[Scenario]:
    """The first ``episodes`` scenarios of suite ``name`` for ``seed``.

    Scenarios are drawn one after another from ``numpy.random.default_rng(seed)``, so a
    longer suite starts with the scenarios of a shorter one.
    """
    if name not in SUITES:
        raise ValueError(f"unknown suite {name!r}; expected one of {list(SUITES)}")
    if not (isinstance(episodes, int) and episodes > 0):
        raise ValueError(f"episodes must be a positive integer, got {episodes!r}")
    draw = paper_scenario if name == "paper" else random_scenario
    rng = np.random.default_rng(seed)
    return [draw(rng) for _ in range(episodes)]


def scenario_parameters(scenario: Scenario) -> dict:
    """The scenario figures the report breaks success down by."""
    kx, ky = scenario.wave_vector
    vx, vy = scenario.vessel_velocity
    return {
        "amplitude": scenario.amplitude,
        "wavenumber": math.hypot(kx, ky),
        "wave_direction_deg": math.degrees(math.atan2(ky, kx)) % 360.0,
        "vessel_speed": math.hypot(vx, vy),
        "vessel_heading_deg": math.degrees(math.atan2(vy, vx)) % 360.0,
        "encounter_period": scenario.deck.encounter_period,
        "phase": scenario.phase,
        "peak_deck_speed": scenario.amplitude * abs(scenario.deck.rate),
    }


def seeded_scenarios(count: int, first_seed: int = 0, env_id: str = "ShipLanding-v0",
                     **env_kwargs) -> list[Scenario]:
    """The scenarios ``env.reset(seed=s)`` draws for s = first_seed, ..., first_seed + count - 1."""
    env = gym.make(env_id, **env_kwargs)
    scenarios = []
    for seed in range(first_seed, first_seed + count):
        env.reset(seed=seed)
        scenarios.append(env.unwrapped.scenario)
    env.close()
    return scenarios
