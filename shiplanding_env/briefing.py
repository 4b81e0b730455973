"""What a controller may know at the start of an episode, apart from what it observes."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from shiplanding_env.params import QuadrotorParams
from shiplanding_env.scenario import Scenario
from shiplanding_env.sensors import SensorModel


@dataclass(frozen=True)
class Briefing:
    """Handed to ``controller.reset`` by the env (``env.unwrapped.briefing()``).

    Always: the pad and deck geometry, the nominal quadrotor parameters and the control period;
    the reference altitude except in the sensor mode (``None`` there). ``scenario`` is the whole true
    scenario (sea, vessel motion, start) only in the privileged mode of ShipLanding-v0, where the paper assumes a
    known sea; a sensor-only mode hands ``None`` and the controller must estimate the rest.
    ``action_mode`` and ``normalize_actions`` are the env's action space and ``observation`` its
    observation mode (``None``: not told, as for a briefing built from a bare scenario), so that a
    controller made for another space refuses at reset instead of flying the wrong units.
    ``sensors`` is the sensor model of the ``"sensors"`` observation (its noise levels and the deck
    broadcast's latency are datasheet facts a controller may use). ``deck_history`` (sensor mode) is the
    vessel's log of that broadcast before the episode: ``(n, 4)`` rows of heave, heave rate, roll, pitch, row
    ``j`` received at ``t = -(n - j) * control_period``, each as the observation gives it (latency, noise);
    ``None`` in the privileged modes, an empty log when ``SensorModel.deck_history`` is 0.
    """

    pad_radius: float
    deck_radius: float
    quadrotor: QuadrotorParams
    reference_altitude: float | None
    control_period: float
    scenario: Scenario | None = None
    action_mode: str | None = None
    normalize_actions: bool | None = None
    observation: str | None = None
    sensors: SensorModel | None = None
    deck_history: np.ndarray | None = field(default=None, compare=False, repr=False)

    @classmethod
    def public(cls, scenario: Scenario, quadrotor: QuadrotorParams | None = None, control_period: float = 0.1,
               action_mode: str | None = None, normalize_actions: bool | None = None,
               sensors: SensorModel | None = None, deck_history: np.ndarray | None = None) -> Briefing:
        """The sensor mode's briefing: the pad and deck geometry, the nominal quadrotor and the sensors; not the
        sea, the vessel's motion, the start or the reference altitude (a sampler may derive that from the
        episode's crest, an oracle): ``reference_altitude`` is ``None`` and the controller picks its own."""
        if not isinstance(scenario, Scenario):
            raise ValueError(f"Briefing.public needs a shiplanding_env.Scenario, got {type(scenario).__name__}")
        return cls(pad_radius=scenario.vessel.pad_radius, deck_radius=scenario.vessel.deck_radius,
                   quadrotor=quadrotor or QuadrotorParams(), reference_altitude=None,
                   control_period=float(control_period), scenario=None, action_mode=action_mode,
                   normalize_actions=normalize_actions, observation="sensors", sensors=sensors or SensorModel(),
                   deck_history=_deck_log(deck_history))

    @classmethod
    def privileged(cls, scenario: Scenario, quadrotor: QuadrotorParams | None = None,
                   control_period: float = 0.1, action_mode: str | None = None,
                   normalize_actions: bool | None = None, observation: str | None = None) -> Briefing:
        """The paper's briefing: everything, the true scenario included."""
        if not isinstance(scenario, Scenario):
            raise ValueError(f"Briefing.privileged needs a shiplanding_env.Scenario, got {type(scenario).__name__}")
        return cls(pad_radius=scenario.vessel.pad_radius, deck_radius=scenario.vessel.deck_radius,
                   quadrotor=quadrotor or QuadrotorParams(), reference_altitude=scenario.reference_altitude,
                   control_period=float(control_period), scenario=scenario, action_mode=action_mode,
                   normalize_actions=normalize_actions, observation=observation)

    def require_observation(self, who: str, observation: str) -> None:
        """Raise ``ValueError`` when the env's observation mode is known and is not ``observation``."""
        if self.observation is not None and self.observation != observation:
            raise ValueError(f"{who} reads the {observation!r} observation; this env gives {self.observation!r} "
                             "(another layout): make the env with the controller's env_kwargs")

    def require_action_space(self, who: str, env_kwargs: dict) -> None:
        """Raise ``ValueError`` when the env's action space is known and is not the one ``env_kwargs`` make.

        ``env_kwargs`` are the controller's (``{}``: the paper's input in N and N m); the attitude
        mode is always normalised.
        """
        mode = env_kwargs.get("action_mode", "torques")
        normalized = bool(env_kwargs.get("normalize_actions", False)) or mode == "attitude"
        if self.action_mode is None or (self.action_mode, self.normalize_actions) == (mode, normalized):
            return
        raise ValueError(
            f"{who} acts for an env with action_mode={mode!r}, normalize_actions={normalized} (env_kwargs "
            f"{env_kwargs}); this env has action_mode={self.action_mode!r}, normalize_actions="
            f"{self.normalize_actions}: its actions would mean other units. Make the env with the controller's "
            "env_kwargs (controller.make_env() where it has one)")

    def require_scenario(self, who: str) -> Scenario:
        """The true scenario, or a clear error for a controller that needs it and was not given it."""
        if self.scenario is None:
            raise ValueError(f"{who} needs the true scenario (the privileged briefing of ShipLanding-v0); "
                             "this env's briefing withholds it")
        return self.scenario


def _deck_log(value) -> np.ndarray:
    """A read-only ``(n, 4)`` float copy of a deck-motion log (``None``: an empty one)."""
    log = np.zeros((0, 4)) if value is None else np.array(value, dtype=float)
    if log.ndim != 2 or log.shape[1] != 4 or not np.all(np.isfinite(log)):
        raise ValueError(f"Briefing.deck_history must be a finite (n, 4) array, got shape {log.shape}")
    log.setflags(write=False)
    return log


def as_briefing(value) -> Briefing:
    """A :class:`Briefing`, or a :class:`Scenario` taken as the privileged briefing (default quadrotor, 0.1 s)."""
    if isinstance(value, Briefing):
        return value
    if isinstance(value, Scenario):
        return Briefing.privileged(value)
    raise ValueError(f"reset() needs a shiplanding_env.Briefing (or a Scenario), got {type(value).__name__}")
