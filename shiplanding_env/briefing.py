"""What a controller may know at the start of an episode, apart from what it observes."""

from __future__ import annotations

from dataclasses import dataclass

from shiplanding_env.params import QuadrotorParams
from shiplanding_env.scenario import Scenario


@dataclass(frozen=True)
class Briefing:
    """Handed to ``controller.reset`` by the env (``env.unwrapped.briefing()``).

    Always: the pad and deck geometry, the nominal quadrotor parameters, the reference
    altitude and the control period. ``scenario`` is the whole true scenario (sea, vessel
    motion, start) only in the privileged mode of ShipLanding-v0, where the paper assumes a
    known sea; a sensor-only mode hands ``None`` and the controller must estimate the rest.
    """

    pad_radius: float
    deck_radius: float
    quadrotor: QuadrotorParams
    reference_altitude: float
    control_period: float
    scenario: Scenario | None = None

    @classmethod
    def privileged(cls, scenario: Scenario, quadrotor: QuadrotorParams | None = None,
                   control_period: float = 0.1) -> Briefing:
        """The paper's briefing: everything, the true scenario included."""
        if not isinstance(scenario, Scenario):
            raise ValueError(f"Briefing.privileged needs a shiplanding_env.Scenario, got {type(scenario).__name__}")
        return cls(pad_radius=scenario.vessel.pad_radius, deck_radius=scenario.vessel.deck_radius,
                   quadrotor=quadrotor or QuadrotorParams(), reference_altitude=scenario.reference_altitude,
                   control_period=float(control_period), scenario=scenario)

    def require_scenario(self, who: str) -> Scenario:
        """The true scenario, or a clear error for a controller that needs it and was not given it."""
        if self.scenario is None:
            raise ValueError(f"{who} needs the true scenario (the privileged briefing of ShipLanding-v0); "
                             "this env's briefing withholds it")
        return self.scenario


def as_briefing(value) -> Briefing:
    """A :class:`Briefing`, or a :class:`Scenario` taken as the privileged briefing (default quadrotor, 0.1 s)."""
    if isinstance(value, Briefing):
        return value
    if isinstance(value, Scenario):
        return Briefing.privileged(value)
    raise ValueError(f"reset() needs a shiplanding_env.Briefing (or a Scenario), got {type(value).__name__}")
