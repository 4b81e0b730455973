"""The deck-motion predictor: exact on the paper's sinusoid, useful on an irregular sea, strict on input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shiplanding.controllers.deck_predictor import DeckPredictor
from shiplanding.evaluate.suites import make_suite
from shiplanding_env import Scenario

TS, LATENCY = 0.1, 0.1


def _feed(predictor, deck, offset, times, rng=None, noise=(0.0, 0.0, 0.0)):
    for t in times:
        motion = deck.motion(t - LATENCY)
        jitter = np.zeros(4) if rng is None else rng.standard_normal(4) * [noise[0], noise[1], noise[2], noise[2]]
        predictor.update(*(motion[[0, 1, 3, 4]] + jitter))


def test_the_paper_sinusoid_is_forecast_exactly_and_its_next_peak_found():
    scenario = Scenario.paper()
    deck = scenario.deck
    predictor = DeckPredictor(TS, LATENCY)
    times = TS * np.arange(80)
    _feed(predictor, deck, scenario.vessel.deck_offset, times)
    now = times[-1]
    assert predictor.ready
    truth = deck.heights(now + np.array([0.5, 1.0, 2.0])) - scenario.vessel.deck_offset
    np.testing.assert_allclose(predictor.forecast([0.5, 1.0, 2.0])[:, 0], truth, atol=0.01)
    lead, height = predictor.next_peak(0.0, 5.0)
    assert lead == pytest.approx(deck.next_peak_time(now) - now, abs=0.05)
    assert height == pytest.approx(deck.crest_height - scenario.vessel.deck_offset, abs=0.01)
    rate = predictor.heave_rate_forecast([1.0])[0]
    assert rate == pytest.approx(deck.heave_rate(now + 1.0), abs=0.05)


def test_an_irregular_sea_state_3_is_forecast_far_better_than_holding_the_last_sample():
    rng = np.random.default_rng(30_000)
    errors, held = [], []
    for scenario in make_suite("sea-state-3", 3, 30_000):
        deck, offset = scenario.deck, scenario.vessel.deck_offset
        predictor = DeckPredictor(TS, LATENCY)
        for k in range(300):
            t = TS * k
            _feed(predictor, deck, offset, [t], rng, (0.02, 0.05, 0.0035))
            if t >= 10.0 and k % 5 == 0:
                truth = deck.height(t + 1.0) - offset
                errors.append(predictor.forecast([1.0])[0, 0] - truth)
                held.append(deck.height(t - LATENCY) - offset - truth)
    rmse, persistence = np.sqrt(np.mean(np.square(errors))), np.sqrt(np.mean(np.square(held)))
    assert rmse < 0.10  # measured 7.7 cm over 8 episodes (bench.deck_prediction); the floor is 5 cm
    assert rmse < 0.6 * persistence


def test_before_a_fit_it_holds_the_latest_sample_and_finds_no_peak():
    predictor = DeckPredictor(TS, LATENCY)
    assert predictor.forecast([1.0]).tolist() == [[0.0, 0.0, 0.0]]
    predictor.update(0.2, 0.0, 0.01, -0.02)
    assert not predictor.ready
    np.testing.assert_allclose(predictor.forecast([0.5, 1.0]), [[0.2, 0.01, -0.02]] * 2)
    assert all(math.isnan(v) for v in predictor.next_peak())


def test_same_readings_same_forecast_and_reset_forgets():
    readings = np.random.default_rng(1).normal(size=(120, 4)) * 0.1
    a, b = DeckPredictor(), DeckPredictor()
    for r in readings:
        a.update(*r)
        b.update(*r)
    np.testing.assert_array_equal(a.forecast([0.3, 1.7]), b.forecast([0.3, 1.7]))
    a.reset()
    assert not a.ready


@pytest.mark.parametrize("kwargs, name", [({"sample_time": 0.0}, "sample_time"), ({"latency": -0.1}, "latency"),
                                          ({"order": 1}, "order"), ({"window": 20}, "window"),
                                          ({"blend": 1.5}, "blend"), ({"horizon": math.inf}, "horizon")])
def test_bad_arguments_are_named(kwargs, name):
    with pytest.raises(ValueError, match=f"DeckPredictor.{name}"):
        DeckPredictor(**kwargs)


def test_bad_readings_and_horizons_are_refused():
    predictor = DeckPredictor()
    with pytest.raises(ValueError, match="finite"):
        predictor.update(math.nan, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="horizons"):
        predictor.forecast([100.0])
    with pytest.raises(ValueError, match="min_lead"):
        predictor.next_peak(3.0, 1.0)
