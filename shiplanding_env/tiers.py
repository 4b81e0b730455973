"""The benchmark's difficulty tiers: each a world of weather, hull and sensing, easiest first.

A tier is hard because of its physics, never a handicap: the weather fixes the wind and the sea it raises
(:mod:`shiplanding_env.weather`: Beaufort force, fetch, the CEM's wind-wave relation, DNV's gamma, the Frøya
wind profile and Dryden gusts), the hull fixes how the deck answers (:mod:`shiplanding_env.hulls`, six degrees of
freedom from capytaine RAOs), and touchdowns are judged by the contact phase (:mod:`shiplanding_env.contact`:
held, tipped, slid, bounced, hard). Every tier sees the world through the default sensors
(:class:`~shiplanding_env.sensors.SensorModel`: datasheet noise, the vessel's deck broadcast 0.1 s late) with
the sensor world's airframe mismatch. ``docs/benchmark.md`` gives each tier's sources.

:data:`TIERS` maps each tier's name to its registered id in the paper's torque action mode
(``ShipLanding-Calm-v1``); :func:`tier_id` gives the other modes' (``ShipLanding-Calm-Attitude-v1``,
``ShipLanding-Calm-Normalized-v1``). The ids' ``v1`` is the benchmark's version: a tier whose world changes gets a
new one.

Seeds, for every tier (``docs/benchmark.md``, *Protocol*):

* train on ``env.reset(seed=s)`` with ``s`` in :data:`TRAIN_SEEDS` (or any seeds below :data:`DEV_SEED`);
* tune and select on the evaluation suite of seed :data:`DEV_SEED` (``shiplanding-benchmark --seed 1000000``);
* report on the suite of seed :data:`REPORT_SEED`, the benchmark's default, which nothing the project ships was
  trained, tuned or selected on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from shiplanding_env.landing import ROLLING_DECK_THRESHOLDS

TRAIN_SEEDS = range(0, 1_000_000)
"""``env.reset`` seeds for training on a tier id (the first scenario of ``reset(seed=s)`` is the first of suite
``s``, so training stays below the dev and report suites' seeds)."""
DEV_SEED = 1_000_000
"""Suite seed of the tiers' development episodes: tune and select here."""
REPORT_SEED = 2_000_000
"""Suite seed of the tiers' report episodes: the leaderboard's; never trained, tuned or selected on."""
TIER_DISTURBANCE = "weather-sensor-world"
"""The tiers' disturbance: the weather's mean wind at flight height with its Dryden gusts, and the sensor world's
airframe drawn per episode (``shiplanding_env.__init__``)."""
TIER_EPISODE_STEPS = 600
"""Time limit of every tier: 600 control periods of 0.1 s = 60 s, twice the paper's, so that a controller can
wait out a lively stretch of deck motion for a quiescent one (the score charges the time it takes)."""


@dataclass(frozen=True)
class Tier:
    """One tier's world: the weather (Beaufort ``forces`` over ``fetch``, an optional swell), the ``hull`` and how
    far from it the quadrotor starts; ``why`` says what makes it the difficulty it is."""

    name: str
    forces: tuple[int, ...]
    fetch: float | None
    hull: str
    start_distance: tuple[float, float]
    why: str
    swell: tuple[float, float] | None = None  # (hs, tp) of a swell crossing the wind sea, or None
    vessel_speed: tuple[float, float] = (0.0, 1.0)
    components: int = 32  # wave components of the sea; a swell beside the wind sea needs more (WeatherSampler)

    @property
    def sampler_name(self) -> str:
        """The registered scenario sampler of the tier (``make_sampler``)."""
        return f"tier-{self.name}"

    def sampler(self):
        """The tier's :class:`~shiplanding_env.samplers.WeatherSampler` (six-dof deck, 32 components)."""
        from shiplanding_env.samplers import WeatherSampler
        from shiplanding_env.weather import Swell

        swell = None if self.swell is None else Swell(*self.swell)
        offset = None if swell is None else SWELL_CROSSING
        return WeatherSampler(forces=self.forces, fetch=self.fetch, swell=swell, swell_offset=offset, deck="rao6",
                              hull=self.hull, start_distance=self.start_distance, vessel_speed=self.vessel_speed,
                              components=self.components)

    def env_kwargs(self) -> dict:
        """The :class:`~shiplanding_env.env.ShipLandingEnv` arguments of the tier's torque id (plain data)."""
        return {"scenario_sampler": self.sampler_name, "observation": "sensors", "disturbance": TIER_DISTURBANCE,
                "touchdown": "contact", "thresholds": ROLLING_DECK_THRESHOLDS}

    def world_kwargs(self) -> dict:
        """What the tier adds to a scenario's world in an evaluation (the sampler is the suite's)."""
        return {k: v for k, v in self.env_kwargs().items() if k != "scenario_sampler"}


SWELL_CROSSING = (math.pi / 3.0, 2.0 * math.pi / 3.0)
"""A swell crossing the wind sea at 60-120 deg to the wind (the severe tier's): a coast open to an ocean swell that
a local wind does not follow."""

TIER_LIST = (
    Tier("calm", forces=(3,), fetch=None, hull="usv4", start_distance=(2.0, 4.0),
         why="Beaufort 3 (gentle breeze, U10 3.4-5.4 m/s) over the open sea: its fully developed wind sea (Hs "
             "0.3-0.8 m) is sea state 2-3, where the 4 m USV is a credible platform; the floor every method "
             "should clear."),
    Tier("moderate", forces=(4, 5), fetch=10_000.0, hull="usv4", start_distance=(2.0, 6.0),
         why="Beaufort 4-5 (U10 5.5-10.7 m/s) in coastal waters (10 km fetch): the short wind sea (Tp 1.8-2.3 s) "
             "rolls and pitches the 4 m USV fast and the wind makes the quadrotor lean 4-13 deg, so its touchdowns "
             "meet a tilting deck at a tilt of their own."),
    Tier("rough", forces=(6,), fetch=10_000.0, hull="workboat12", start_distance=(5.0, 15.0),
         why="Beaufort 6 (strong breeze, U10 10.8-13.8 m/s) in coastal waters on the 12 m workboat (a 4 m hull is "
             "no platform there): its wind sea (Hs 0.55-0.72 m, Tp 2.3-2.5 s) sits on the workboat's 2.44 s roll "
             "period, and the quadrotor starts 5-15 m away, upwind or down."),
    Tier("severe", forces=(7,), fetch=10_000.0, hull="workboat12", start_distance=(5.0, 15.0),
         swell=(1.5, 11.0), components=48,
         why="Beaufort 7 (near gale, U10 13.9-17.1 m/s) in coastal waters with an ocean swell (Hs 1.5 m, Tp 11 s) "
             "crossing the wind sea at 60-120 deg: the workboat heaves with the swell and rolls with the wind sea, "
             "and the wind is at the edge of what a small quadrotor flies in."),
)
"""The tiers, easiest first."""
TIER_BY_NAME = {tier.name: tier for tier in TIER_LIST}

ACTION_MODES = {"torques": "", "normalized": "-Normalized", "attitude": "-Attitude"}
"""The id suffix of each action mode (the paper's torques have none)."""


def tier_id(name: str, mode: str = "torques") -> str:
    """The registered id of tier ``name`` in action ``mode`` (``torques``, ``normalized`` or ``attitude``)."""
    if name not in TIER_BY_NAME:
        raise ValueError(f"unknown tier {name!r}; expected one of {list(TIER_BY_NAME)}")
    if mode not in ACTION_MODES:
        raise ValueError(f"unknown action mode {mode!r}; expected one of {list(ACTION_MODES)}")
    return f"ShipLanding-{name.capitalize()}{ACTION_MODES[mode]}-v1"


TIERS = {tier.name: tier_id(tier.name) for tier in TIER_LIST}
"""Tier name -> its registered id in the paper's torque action mode, easiest first."""


def tier_env_ids() -> dict[str, dict]:
    """Every tier id in every action mode -> the env arguments it fixes."""
    extra = {"torques": {}, "normalized": {"normalize_actions": True}, "attitude": {"action_mode": "attitude"}}
    return {tier_id(tier.name, mode): {**tier.env_kwargs(), **extra[mode]} for tier in TIER_LIST for mode in extra}


__all__ = ["DEV_SEED", "REPORT_SEED", "TIERS", "TIER_BY_NAME", "TIER_EPISODE_STEPS", "TIER_LIST", "TRAIN_SEEDS",
           "Tier", "tier_env_ids", "tier_id"]
