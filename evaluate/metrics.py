"""Per-episode figures: landing metrics, time to land, control effort."""

from __future__ import annotations

import math

import numpy as np

from shiplanding.controllers.rollout import Episode
from shiplanding_env import QuadrotorParams

LANDING_FIGURES = ("peak_time_error", "peak_height_error", "impact_velocity", "horizontal_speed", "offset", "tilt",
                   "relative_tilt", "deck_heave_rate", "deck_tilt_rate")
"""Keys of ``info["landing"]`` that go into the episode table."""

SUMMARY_FIGURES = {
    "abs_peak_time_error": "|t_c - t_crest| [s]",
    "peak_height_error": "z_crest - z_deck(t_c) [m]",
    "abs_impact_velocity": "|vz_quad - vz_deck| [m/s]",
    "horizontal_speed": "horizontal speed rel. vessel [m/s]",
    "offset": "offset from pad centre [m]",
    "tilt": "tilt at touchdown [rad]",
    "relative_tilt": "tilt relative to the deck normal [rad]",
    "abs_deck_heave_rate": "|deck heave rate| at touchdown [m/s]",
    "deck_tilt_rate": "deck tilt rate at touchdown [rad/s]",
    "time_to_land": "time to land [s]",
    "control_effort": "control effort [s]",
}
"""Figures summarised per controller (over episodes that touched the deck), with their units."""


FORECAST_LEADS = (0.5, 1.0, 2.0, 3.0)
FORECAST_COLUMNS = tuple(f"forecast_rmse_{lead:g}s" for lead in FORECAST_LEADS)
"""Per-episode RMSE [m] of a controller's own deck-heave forecast at each horizon (``deck_forecasts``)."""


def forecast_errors(forecasts: dict | None, scenario) -> dict:
    """The ``forecast_rmse_*`` columns: a controller's logged deck-heave forecasts (diagnostics
    ``deck_forecasts``: ``leads`` [s], ``times`` [s], ``heave`` per time and lead, about the deck's mean)
    against the true sea's heave at time + lead; nan for a lead not logged or a controller that logs none."""
    out = dict.fromkeys(FORECAST_COLUMNS, math.nan)
    if not forecasts or not forecasts.get("times"):
        return out
    times, heave = np.asarray(forecasts["times"], dtype=float), np.asarray(forecasts["heave"], dtype=float)
    deck = scenario.deck
    for j, lead in enumerate(forecasts["leads"]):
        if float(lead) in FORECAST_LEADS:
            truth = np.array([deck.motion(t + lead)[0] for t in times])
            out[f"forecast_rmse_{float(lead):g}s"] = float(np.sqrt(np.mean(np.square(heave[:, j] - truth))))
    return out


def control_effort(actions: np.ndarray, dt: float, params: QuadrotorParams) -> float:
    """``sum_k dt * sum_i ((u_k,i - u_hover,i) / half_range_i)^2`` over the applied inputs.

    Each input is measured from hover (``[m g, 0, 0, 0]``) in units of half its range
    (the action box), so thrust and torques weigh alike; unit: seconds.
    """
    actions = np.asarray(actions, dtype=float)
    if actions.size == 0:
        return 0.0
    low, high = params.input_box()
    hover = np.array([params.hover_thrust, 0.0, 0.0, 0.0])
    scaled = (actions - hover) / (0.5 * (high - low))
    return float(dt * np.sum(scaled**2))


def episode_figures(episode: Episode, params: QuadrotorParams) -> dict:
    """One row of ``episodes.csv`` (without the bookkeeping columns); control effort at the episode's period."""
    landing = episode.landing
    row = {
        "termination_reason": episode.termination_reason,
        "success": bool(landing and landing.success),
        "touched_deck": landing is not None,
        "on_pad": bool(landing and landing.on_pad),
        # The contact phase's outcome (docs/contact.md) where touchdowns are judged by contact, else "".
        "outcome": (landing.outcome or "") if landing else "",
        "time_to_land": landing.time if landing else math.nan,
        "steps": int(len(episode.actions)),
        "control_effort": control_effort(episode.actions, episode.control_period, params),
    }
    for key in LANDING_FIGURES:
        row[key] = float(getattr(landing, key)) if landing else math.nan
    return row


def landing_summary(episodes: list[Episode]) -> dict:
    """Success rate and median |figure| over the touchdowns of ``episodes`` (nan without any)."""
    touched = [e.landing for e in episodes if e.landing is not None]

    def median_abs(key: str) -> float:
        return float(np.median([abs(getattr(l, key)) for l in touched])) if touched else math.nan

    return {
        "episodes": len(episodes),
        "success_rate": float(np.mean([bool(e.landing and e.landing.success) for e in episodes])),
        "median_abs_peak_height_error": median_abs("peak_height_error"),
        "median_abs_impact_velocity": median_abs("impact_velocity"),
        "median_abs_peak_time_error": median_abs("peak_time_error"),
    }
