"""The interface every policy implements, and the registry behind ``controllers.make``."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol, runtime_checkable

import numpy as np

from shiplanding_env import Scenario


@runtime_checkable
class Controller(Protocol):
    """A policy for ShipLanding-v0.

    ``reset(scenario)`` is called once at the start of each episode with the episode's
    :class:`~shiplanding_env.Scenario` (a model-based controller knows the sea state, as
    in the paper); ``act(observation)`` is then called once per control period with the
    env's observation and returns the env's action (shape (4,)).

    A controller may have an ``env_kwargs`` dict naming the env options its actions are
    for (the PPO agent: ``{"action_mode": "attitude"}``); without one, actions are the
    paper's input in physical units. The physical scenario is the same either way.
    """

    def reset(self, scenario: Scenario) -> None: ...

    def act(self, observation: np.ndarray) -> np.ndarray: ...


_REGISTRY: dict[str, Callable[..., Controller]] = {}


def register(name: str, factory: Callable[..., Controller]) -> None:
    """Make ``controllers.make(name, **kwargs)`` call ``factory(**kwargs)``."""
    _REGISTRY[name] = factory


def available() -> list[str]:
    """Names ``make`` accepts."""
    return sorted(_REGISTRY)


def make(name: str, **kwargs: Any) -> Controller:
    """Build the controller registered as ``name`` (see :func:`available`)."""
    if name not in _REGISTRY:
        raise ValueError(f"unknown controller {name!r}; expected one of {available()}")
    return _REGISTRY[name](**kwargs)
