"""Scenario suites: every controller is evaluated on exactly the same list of Scenarios."""

from __future__ import annotations

import math
from collections.abc import Iterator
from functools import partial

import gymnasium as gym
import numpy as np

import shiplanding_env  # noqa: F401  (registers ShipLanding-v0)
from shiplanding_env import Scenario
from shiplanding_env.samplers import PaperSeaSampler, RandomSeaSampler, SeaStateSampler
from shiplanding_env.tiers import TIER_LIST

SUITES = {"paper": PaperSeaSampler, "random": RandomSeaSampler, "sea-states": SeaStateSampler,
          **{f"sea-state-{code}": partial(SeaStateSampler, codes=(code,)) for code in (2, 3, 4, 5)}}
"""Evaluation suites by name: each a scenario sampler (``shiplanding_env.samplers``) drawn in sequence; the
benchmark tiers' (``tier-calm``, ...) are their samplers (:mod:`shiplanding_env.tiers`)."""
SUITES.update({tier.sampler_name: tier.sampler for tier in TIER_LIST})


def register_suite(name: str, factory) -> None:
    """Make ``make_suite(name, ...)`` and ``shiplanding-evaluate --suite name`` draw from ``factory()``."""
    SUITES[name] = factory


def make_suite(name: str, episodes: int, seed: int = 0) -> list[Scenario]:
    """The first ``episodes`` scenarios of suite ``name`` for ``seed`` (:func:`iter_suite` as a list)."""
    return list(iter_suite(name, episodes, seed))


def iter_suite(name: str, episodes: int, seed: int = 0) -> Iterator[Scenario]:
    """The first ``episodes`` scenarios of suite ``name`` for ``seed``, each drawn when it is reached (a run of a
    million episodes holds none it has not started).

    Scenarios are drawn one after another from ``numpy.random.default_rng(seed)``, so a
    longer suite starts with the scenarios of a shorter one. The arguments are checked at the call.
    """
    if name not in SUITES:
        raise ValueError(f"unknown suite {name!r}; expected one of {sorted(SUITES)}")
    if not (isinstance(episodes, int) and episodes > 0):
        raise ValueError(f"episodes must be a positive integer, got {episodes!r}")
    return _draws(SUITES[name](), np.random.default_rng(seed), episodes)


def _draws(sampler, rng: np.random.Generator, episodes: int) -> Iterator[Scenario]:
    for _ in range(episodes):
        yield sampler.sample(rng)


WEATHER_COLUMNS = ("u10", "wind_direction_deg")
"""The weather's columns of ``episodes.csv`` (:meth:`Weather.describe <shiplanding_env.weather.Weather.describe>`):
the mean wind at 10 m [m/s] and the direction it blows towards [deg]; nan for a scenario without a weather."""


def scenario_parameters(scenario: Scenario) -> dict:
    """The scenario's columns of ``episodes.csv``: :meth:`Scenario.describe`, then :data:`WEATHER_COLUMNS`."""
    weather = scenario.weather.describe() if scenario.weather is not None else {}
    return {**scenario.describe(), **{key: weather.get(key, math.nan) for key in WEATHER_COLUMNS}}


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
