"""The weather in the world: one Weather per episode fixes both the sea (WeatherSampler) and the wind
(WeatherWind), through the env, single and vector alike.

The sea is checked against its weather (variance, the relation's Hs and Tp, the wind sea along the wind, the
swell from its own direction, the sea drawn by ``Weather.draw_components`` itself); the wind against the
weather's profile and direction over a long record (within the Dryden record's own sampling error) and
against the Dryden gusts of the weather's W20, exactly; seeds reproduce, the native vector env equals single
envs bit for bit, every bad argument raises ValueError naming it, and the scenarios of the other samplers are
unchanged (no weather, the same describe() keys, the same to_dict()).
"""

import copy
import math
import pickle
import re
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from conftest import HOVER

import shiplanding_env  # noqa: F401  (registers the ids, the samplers and the disturbances)
from shiplanding_env import ROLLING_DECK_THRESHOLDS, Scenario
from shiplanding_env.disturbances import AirframeMismatch, Disturbances, make_disturbance
from shiplanding_env.observation import PRIVILEGED_DECK
from shiplanding_env.samplers import WEATHER_MAX_WAVENUMBER, SeaStateSampler, WeatherSampler, make_sampler
from shiplanding_env.spectra import SpectralComponents, SpectralSea, wrap_angle
from shiplanding_env.weather import (
    BEAUFORT,
    COASTAL,
    OPEN_OCEAN,
    Swell,
    Weather,
    WeatherSea,
    beaufort,
    wind_sea_height_period,
)
from shiplanding_env.wind import GUST_STEP, WeatherWind, dryden_parameters, gust_samples
from shiplanding_env.world import AIRFRAME_SLOTS, W_HS, W_SENSOR_KEY, W_TP, world_size

DOC = Path(__file__).resolve().parents[1] / "docs" / "weather.md"
DECK_WORLD = dict(scenario_sampler="weather", observation="deck", disturbance="weather-wind",
                  thresholds=ROLLING_DECK_THRESHOLDS)
SENSOR_WORLD = dict(scenario_sampler="weather", observation="sensors", disturbance="weather-sensor-world",
                    thresholds=ROLLING_DECK_THRESHOLDS)


def mean_direction(c: SpectralComponents) -> float:
    """Energy-weighted circular mean of the components' directions, rad."""
    w = c.amplitude**2
    return math.atan2(float(np.sum(w * np.sin(c.direction))), float(np.sum(w * np.cos(c.direction))))


def part(c: SpectralComponents, first: int, last: int) -> SpectralComponents:
    return SpectralComponents(c.kx[first:last], c.ky[first:last], c.amplitude[first:last], c.phase[first:last])


def weather_wind(env) -> WeatherWind:
    """The WeatherWind of an env's disturbance ("weather-wind" or "weather-sensor-world")."""
    d = env.disturbance
    return d if isinstance(d, WeatherWind) else d.parts[0]


def angle(a: float, b: float) -> float:
    """|a - b| wrapped, rad."""
    return abs(float(wrap_angle(a - b)))


# --- the sea of the weather -------------------------------------------------------------------------


@pytest.mark.parametrize("fetch", [OPEN_OCEAN, COASTAL], ids=["open-ocean", "coastal"])
@pytest.mark.parametrize("force", sorted(BEAUFORT))
def test_the_sea_is_the_weathers(force, fetch):
    sampler = WeatherSampler(forces=force, fetch=fetch)
    rng = np.random.default_rng(force)
    for _ in range(3):
        scenario = sampler.sample(rng)
        weather, sea = scenario.weather, scenario.sea
        assert isinstance(weather, Weather) and isinstance(sea, WeatherSea) and sea.weather is weather
        low, high = beaufort(force, fetch).u10_range
        assert low <= weather.u10 <= high and weather.fetch == fetch and weather.swell is None
        hs, tp = wind_sea_height_period(weather.u10, fetch)  # the CEM relation
        assert (weather.wind_sea.hs, weather.wind_sea.tp) == (hs, tp) and sea.spectrum == weather.wind_sea
        assert sea.arrays.hs == pytest.approx(weather.hs, rel=1e-12)  # the variance is the weather's
        assert weather.hs == pytest.approx(hs, rel=1e-12) and weather.tp == tp
        assert sea.sea_state == (weather.hs, weather.tp) == (scenario.describe()["hs"], scenario.describe()["tp"])
        world = scenario.world_array(0.1)
        assert (world[W_HS], world[W_TP]) == (weather.hs, weather.tp)  # the deck observation's Hs and Tp
        assert sea.arrays.wavenumber.max() <= WEATHER_MAX_WAVENUMBER
        assert len(sea.components()) == sampler.components


def test_the_sea_is_drawn_by_the_weathers_draw_components():
    """The sampler's sea is ``weather.draw_components`` from the stream after the weather's four draws."""
    for fetch, swell in ((OPEN_OCEAN, None), (COASTAL, Swell(0.6, 9.0, 2.0))):
        sampler = WeatherSampler(forces=(3, 6), fetch=fetch, swell=swell, components=40)
        for seed in range(3):
            scenario = sampler.sample(np.random.default_rng(seed))
            rng = np.random.default_rng(seed)
            assert sampler.weather(rng.random(4)) == scenario.weather
            drawn = scenario.weather.draw_components(40, rng, max_wavenumber=WEATHER_MAX_WAVENUMBER)
            for name in ("kx", "ky", "amplitude", "phase"):
                np.testing.assert_array_equal(getattr(scenario.sea.arrays, name), getattr(drawn, name))
    # The open ocean's seas keep the default band: the same sea as with no wavenumber limit.
    scenario = WeatherSampler(forces=3).sample(np.random.default_rng(0))
    rng = np.random.default_rng(0)
    rng.random(4)
    np.testing.assert_array_equal(scenario.sea.arrays.kx, scenario.weather.draw_components(32, rng).kx)



@pytest.mark.parametrize("sampler", [
    WeatherSampler(forces=(3, 4, 5, 6), fetch=COASTAL, deck="rao6"),
    WeatherSampler(forces=(5, 7), swell=Swell(1.0, 10.0), swell_offset=(0.0, math.pi), components=40),
    WeatherSampler(forces=4, swell=Swell(0.8, 8.0, spreading=None, gamma=2.0), components=24, hull="workboat12"),
], ids=["coastal", "swell-offset", "long-crested-swell"])
def test_a_block_of_weather_draws_is_each_scenario_drawn_alone(sampler):
    """The vector env fills a block of scenarios in one call, the numbers of the Weather and its seas without the
    objects: each row's world is the one its Scenario packs (its weather's Hs and Tp, its sea drawn by the
    weather), bit for bit; with a swell the rows split their components in several ways, and each is kept."""
    rng = np.random.default_rng(11)
    n = 60
    u = rng.random((n, sampler.draws))
    worlds, states = np.zeros((n, world_size(sampler.max_components))), np.zeros((n, 12))
    sampler.fill(u, worlds, states, 0.07, np.arange(n))
    splits = set()
    for r in range(n):
        scenario = sampler.from_uniforms(u[r])
        weather = sampler.weather(u[r])
        assert scenario.weather == weather and (worlds[r, W_HS], worlds[r, W_TP]) == (weather.hs, weather.tp)
        np.testing.assert_array_equal(worlds[r], scenario.world_array(0.07))
        np.testing.assert_array_equal(states[r], scenario.initial_state())
        splits.add(weather.component_counts(sampler.components))
    assert len(splits) > 1 or sampler.swell is None

@pytest.mark.parametrize("direction", [0.0, 2.0, -2.5])
def test_wind_sea_travels_along_the_wind(direction):
    sampler = WeatherSampler(forces=5, components=256)
    rng = np.random.default_rng(3)
    offsets = []
    for _ in range(6):
        u = rng.random(sampler.draws)
        u[2] = (direction + math.pi) / (2.0 * math.pi)  # the wind direction's draw
        scenario = sampler.from_uniforms(u)
        assert scenario.weather.direction == pytest.approx(direction, abs=1e-12)
        offsets.append(float(wrap_angle(mean_direction(scenario.sea.arrays) - direction)))
    assert abs(np.mean(offsets)) < math.radians(2.0) and max(map(abs, offsets)) < math.radians(10.0)


def test_swell_comes_from_its_own_direction():
    swell = Swell(hs=1.2, tp=12.0, direction=1.0)
    fixed = WeatherSampler(forces=4, swell=swell, components=256)
    against = WeatherSampler(forces=4, swell=swell, swell_offset=math.pi, components=256)
    rng = np.random.default_rng(8)
    for _ in range(4):
        u = rng.random(fixed.draws)
        for sampler, expected in ((fixed, lambda w: 1.0), (against, lambda w: w.direction + math.pi)):
            scenario = sampler.from_uniforms(u)
            weather, c = scenario.weather, scenario.sea.arrays
            assert weather.swell.direction == pytest.approx(float(wrap_angle(expected(weather))), abs=1e-12)
            n_wind, n_swell = weather.component_counts(256)
            assert angle(mean_direction(part(c, 0, n_wind)), weather.direction) < math.radians(10.0)
            assert angle(mean_direction(part(c, n_wind, n_wind + n_swell)), expected(weather)) < math.radians(6.0)
            assert c.hs == pytest.approx(math.hypot(weather.wind_sea.hs, 1.2), rel=1e-12) == weather.hs
            assert scenario.sea.sea_state == (weather.hs, weather.tp)
    offsets = WeatherSampler(forces=4, swell=swell, swell_offset=(1.0, 2.0))
    for seed in range(20):
        w = offsets.sample(np.random.default_rng(seed)).weather
        assert 1.0 - 1e-9 <= float(wrap_angle(w.swell.direction - w.direction)) % (2 * math.pi) <= 2.0 + 1e-9


def test_a_young_coastal_sea_is_cut_at_the_worlds_shortest_wave():
    """Coastal Beaufort 3 has Tp 1.5-1.8 s: the default band (4 omega_p) reaches 29 rad/m, past the 10 rad/m a
    MonochromaticWave takes; the band's top is lowered to WEATHER_MAX_WAVENUMBER, Hs and Tp are kept."""
    weather = Weather(3.4, 0.3, COASTAL)
    with pytest.raises(ValueError, match="not a valid MonochromaticWave"):
        SpectralSea(weather.draw_components(32, 0), weather.wind_sea)
    c = weather.draw_components(32, 0, max_wavenumber=WEATHER_MAX_WAVENUMBER)
    assert c.wavenumber.max() <= WEATHER_MAX_WAVENUMBER and c.hs == pytest.approx(weather.hs, rel=1e-12)
    low, high = weather.band(weather.wind_sea, WEATHER_MAX_WAVENUMBER)
    assert low == 0.5 and 1.0 < high < 4.0
    assert math.sqrt(9.81 * WEATHER_MAX_WAVENUMBER) == pytest.approx(high * weather.wind_sea.peak_frequency)
    assert weather.band(Weather(8.0).wind_sea, WEATHER_MAX_WAVENUMBER) == (0.5, 4.0)


LEAST_COMPONENTS = {OPEN_OCEAN: {3: 4, 4: 4, 5: 4, 6: 4, 7: 11}, COASTAL: {3: 4, 4: 5, 5: 6, 6: 7, 7: 8}}
"""The fewest components WeatherSampler takes per fetch and force (Weather.component_bounds)."""


def least_components(force, fetch, swell=None):
    for m in range(4 if swell is None else 8, 257):
        try:
            WeatherSampler(forces=force, fetch=fetch, swell=swell, components=m)
            return m
        except ValueError as err:
            assert "use more components" in str(err)
    raise AssertionError("no number of components is taken")


@pytest.mark.parametrize("fetch", [OPEN_OCEAN, COASTAL], ids=["open-ocean", "coastal"])
def test_too_few_components_are_refused_and_the_fewest_taken_draw_valid_scenarios(fetch):
    """At the fewest components the sampler takes, every preset's draws are valid scenarios (no component
    steeper than breaking or higher than 3 m, the start above the crest) over many seeds, and their components
    stay inside the bounds the sampler checked."""
    for force in sorted(BEAUFORT):
        least = least_components(force, fetch)
        assert least == LEAST_COMPONENTS[fetch][force]
        if least > 4:  # (below 4, the message is the components' range)
            with pytest.raises(ValueError, match=r"could be .*(m high|steeper than breaking).*use more components"):
                WeatherSampler(forces=force, fetch=fetch, components=least - 1)
        sampler = WeatherSampler(forces=force, fetch=fetch, components=least)
        rng = np.random.default_rng(force)
        for _ in range(40):
            scenario = sampler.sample(rng)
            assert scenario.start.position[2] > scenario.crest
            (amplitude, steepness), = scenario.weather.component_bounds(least, WEATHER_MAX_WAVENUMBER)
            assert scenario.sea.arrays.amplitude.max() <= amplitude
            assert scenario.sea.arrays.steepness.max() <= steepness
    swell = Swell(1.0, 12.0)
    sampler = WeatherSampler(forces=(6, 7), fetch=fetch, swell=swell, components=least_components((6, 7), fetch, swell))
    rng = np.random.default_rng(0)
    for _ in range(20):
        assert len(sampler.sample(rng).sea.components()) == sampler.components


# --- the wind of the weather ------------------------------------------------------------------------


def _weather_scenario(seed: int, force: int = 5) -> Scenario:
    return WeatherSampler(forces=force).sample(np.random.default_rng(seed))


def test_wind_is_the_weathers_mean_at_flight_height_and_direction():
    """Over an hour the mean of the wind the airframe meets is the weather's profile at 3 m, towards its
    direction, within four standard errors of the record's mean (sigma sqrt(2 L / (V T)) for the Dryden
    gusts of integral scale L at airspeed V over T s)."""
    duration = 3600.0
    times = np.arange(0.0, duration, 0.25)
    for seed in range(3):
        scenario = _weather_scenario(seed)
        weather = scenario.weather
        wind = WeatherWind()
        wind.reset(0, np.random.default_rng(100 + seed), scenario)
        record = wind.wind_record(0, times)
        mean, speed = record.mean(axis=0), weather.wind_at(3.0)
        (sigma_u, _, sigma_w), (length_u, _, length_w) = weather.dryden(3.0)
        error_u = sigma_u * math.sqrt(2.0 * length_u / (speed * duration))
        error_w = sigma_w * math.sqrt(2.0 * length_w / (speed * duration))
        expected = speed * np.array([math.cos(weather.direction), math.sin(weather.direction)])
        assert np.all(np.abs(mean[:2] - expected) < 4.0 * error_u), (mean, expected, error_u)
        assert abs(mean[2]) < 4.0 * error_w
        assert angle(math.atan2(mean[1], mean[0]), weather.direction) < 4.0 * error_u / speed
        assert error_u / speed < 0.02  # the check resolves 2 % of the mean wind
        # The gusts along the wind have the weather's intensity (sigma_u from W20, not from the wind at 3 m).
        along = record[:, :2] @ (expected / speed) - speed
        assert np.std(along) == pytest.approx(sigma_u, rel=0.15)


def test_wind_gusts_are_the_dryden_gusts_of_the_weathers_w20():
    scenario = _weather_scenario(4, force=6)
    weather = scenario.weather
    for altitude in (3.0, 12.0):
        rng = np.random.default_rng(11)
        key = int(copy.deepcopy(rng).integers(2**63)) >> 11  # the one draw WeatherWind takes: its top 52 bits
        wind = WeatherWind(altitude=altitude)
        wind.reset(2, rng, scenario)
        sigma, scale = dryden_parameters(weather.w20, altitude)
        np.testing.assert_array_equal(sigma, weather.dryden(altitude)[0])
        speed = weather.wind_at(altitude)
        samples = gust_samples(sigma, scale, max(speed, 1.0), key, 1600)
        c, s = math.cos(weather.direction), math.sin(weather.direction)
        axes = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        for t in (0.0, 0.37, 12.0, 75.5):
            k, frac = int(t / GUST_STEP), t / GUST_STEP - int(t / GUST_STEP)
            gust = (1.0 - frac) * samples[k] + frac * samples[k + 1]
            np.testing.assert_allclose(wind.wind(2, t), speed * axes[:, 0] + axes @ gust, rtol=0, atol=1e-12)
        calm = WeatherWind(turbulence=False, altitude=altitude)
        calm.reset(0, np.random.default_rng(0), scenario)
        np.testing.assert_array_equal(calm.wind(0, 5.0), speed * axes[:, 0])
    assert weather.wind_at(12.0) > weather.wind_at(3.0)  # the profile: more wind higher up


def test_weather_wind_on_a_hand_built_scenario_with_a_weather():
    scenario = Scenario(weather=Weather(10.0, direction=1.0))  # the paper's sea, the weather's wind
    wind = WeatherWind(turbulence=False)
    wind.reset(0, np.random.default_rng(0), scenario)
    speed = Weather(10.0).wind_at(3.0)
    np.testing.assert_allclose(wind.wind(0, 1.0), [speed * math.cos(1.0), speed * math.sin(1.0), 0.0], atol=1e-12)


def test_a_disturbance_that_needs_weather_refuses_a_scenario_without_one():
    for scenario, match in ((Scenario(), r"Scenario.weather = None"), (None, r"scenario None")):
        with pytest.raises(ValueError, match=rf"WeatherWind blows the wind of Scenario.weather.*{match}"):
            WeatherWind().reset(0, np.random.default_rng(0), scenario)
    for disturbance in ("weather-wind", "weather-sensor-world"):
        env = gym.make("ShipLanding-SeaState-v0", disturbance=disturbance)
        with pytest.raises(ValueError, match=r"scenario_sampler='weather'"):
            env.reset(seed=0)


def test_registered_disturbances():
    assert isinstance(make_disturbance("weather-wind"), WeatherWind)
    world = make_disturbance("weather-sensor-world")
    assert isinstance(world, Disturbances)
    assert [type(p) for p in world.parts] == [WeatherWind, AirframeMismatch]
    assert repr(world.parts[1]) == repr(make_disturbance("sensor-world").parts[1])  # the same airframe draws
    assert isinstance(make_sampler("weather"), WeatherSampler)


# --- through the env ----------------------------------------------------------------------------------


def test_env_draws_its_weather_with_a_seed_reproducibly():
    env = gym.make("ShipLanding-v0", **DECK_WORLD)
    obs, info = env.reset(seed=5)
    weather = info["scenario"].weather
    assert isinstance(weather, Weather) and beaufort(3).u10_range[0] <= weather.u10 <= beaufort(5).u10_range[1]
    assert obs[PRIVILEGED_DECK.index("hs")] == np.float32(weather.hs)
    assert obs[PRIVILEGED_DECK.index("tp")] == np.float32(weather.tp)
    mean = env.unwrapped.disturbance.mean_wind(0)
    assert np.hypot(*mean[:2]) == pytest.approx(weather.wind_at(3.0))
    assert math.atan2(mean[1], mean[0]) == pytest.approx(weather.direction)

    def run(seed):
        obs, info = env.reset(seed=seed)
        rows = [obs]
        for _ in range(15):
            obs, reward, *_ = env.step(HOVER)
            rows += [obs, np.array([reward], dtype=np.float32)]
        return info["scenario"], np.concatenate(rows)

    first, again, other = run(5), run(5), run(6)
    assert first[0] == again[0] and first[0].weather == again[0].weather
    np.testing.assert_array_equal(first[1], again[1])
    assert other[0].weather != first[0].weather


@pytest.mark.parametrize("world", [DECK_WORLD, SENSOR_WORLD], ids=["deck", "sensors"])
def test_native_vector_env_equals_single_envs_bitwise(world):
    n, seed = 3, 21
    singles = [gym.make("ShipLanding-v0", **world) for _ in range(n)]
    native = gym.make_vec("ShipLanding-v0", num_envs=n, vectorization_mode="vector_entry_point", **world)
    obs = np.array([env.reset(seed=seed + i)[0] for i, env in enumerate(singles)])
    obs_n, _ = native.reset(seed=seed)
    np.testing.assert_array_equal(obs_n, obs)
    restart = np.zeros(n, dtype=bool)
    rng = np.random.default_rng(6)
    ends = np.zeros(n, dtype=int)
    for _ in range(100):
        actions = np.tile(HOVER * 0.65, (n, 1)) + rng.normal(0.0, 1.0, (n, 4)) * [0.3, 0.004, 0.004, 0.001]
        rows = []
        for i, env in enumerate(singles):
            if restart[i]:  # next-step autoreset, as Gymnasium's vector envs do
                rows.append((env.reset()[0], 0.0, False, False))
            else:
                o, r, te, tr, _ = env.step(actions[i])
                rows.append((o, r, te, tr))
        o_n, r_n, te_n, tr_n, _ = native.step(actions)
        np.testing.assert_array_equal(o_n, np.array([r[0] for r in rows]))
        np.testing.assert_array_equal(r_n, np.array([r[1] for r in rows]))
        np.testing.assert_array_equal(te_n, [r[2] for r in rows])
        np.testing.assert_array_equal(native.unwrapped.states, np.array([e.unwrapped.state for e in singles]))
        restart = te_n | tr_n
        ends += restart
    assert ends.min() >= 1  # every env went through an autoreset: a second weather
    for i, env in enumerate(singles):
        scenario = native.unwrapped.scenario(i)
        assert scenario == env.unwrapped.scenario and scenario.weather == env.unwrapped.scenario.weather
        np.testing.assert_array_equal(weather_wind(native.unwrapped).wind(i, 7.3),
                                      weather_wind(env.unwrapped).wind(0, 7.3))
        np.testing.assert_array_equal(native.unwrapped._worlds[i, AIRFRAME_SLOTS], env.unwrapped._world[AIRFRAME_SLOTS])
        assert native.unwrapped._worlds[i, W_SENSOR_KEY] == env.unwrapped._world[W_SENSOR_KEY]


# --- the scenario carries its weather; the others are unchanged -----------------------------------------


def test_scenario_round_trips_with_its_weather():
    sampler = WeatherSampler(forces=(4, 5), fetch=COASTAL, swell=Swell(0.8, 10.0, -2.0), components=48)
    scenario = sampler.sample(np.random.default_rng(2))
    data = scenario.to_dict()
    assert data["weather"] == data["sea_weather"] == scenario.weather.to_dict()
    back = Scenario.from_dict(data)
    assert back == scenario and back.weather == scenario.weather and isinstance(back.sea, WeatherSea)
    assert back.sea.sea_state == scenario.sea.sea_state
    # from_dict packs the world in Python (pack_world), the sampler in compiled code: the same world
    np.testing.assert_allclose(back.world_array(0.1), scenario.world_array(0.1), rtol=0, atol=1e-12)
    unpickled = pickle.loads(pickle.dumps(scenario))
    assert unpickled == scenario and unpickled.weather == scenario.weather
    assert scenario.describe().keys() == Scenario().describe().keys()  # the evaluation's CSV columns


def test_other_scenarios_have_no_weather_and_are_unchanged():
    scenario = SeaStateSampler().sample(np.random.default_rng(0))
    assert scenario.weather is None and type(scenario.sea) is SpectralSea
    for s in (scenario, Scenario()):
        assert s.weather is None
        assert "weather" not in s.to_dict() and "sea_weather" not in s.to_dict()
        assert Scenario.from_dict(s.to_dict()) == s
    assert Scenario(weather=None) == Scenario()
    assert Scenario(weather=Weather(5.0)) != Scenario()


# --- arguments --------------------------------------------------------------------------------------


@pytest.mark.parametrize("call, match", [
    (lambda: WeatherSampler(forces=8), r"WeatherSampler forces must be Beaufort forces .*\[3, 4, 5, 6, 7\], got 8"),
    (lambda: WeatherSampler(forces=(3, 9)), r"forces must be Beaufort forces .*got \(3, 9\)"),
    (lambda: WeatherSampler(forces=2), r"forces .*got 2"),
    (lambda: WeatherSampler(forces=5.0), r"forces .*got 5\.0"),
    (lambda: WeatherSampler(forces=()), r"forces .*got \(\)"),
    (lambda: WeatherSampler(forces=True), r"forces .*got True"),
    (lambda: WeatherSampler(fetch=-1.0), r"WeatherSampler.fetch must be None \(unlimited\) or a finite number > 0 m, "
                                         r"got -1\.0"),
    (lambda: WeatherSampler(fetch=0.0), r"WeatherSampler.fetch .*got 0\.0"),
    (lambda: WeatherSampler(fetch=math.inf), r"WeatherSampler.fetch .*got inf"),
    (lambda: WeatherSampler(fetch="coastal"), r"WeatherSampler.fetch .*got 'coastal'"),
    (lambda: WeatherSampler(duration=-60.0), r"WeatherSampler.duration must be None .* > 0 s, got -60\.0"),
    (lambda: WeatherSampler(forces=7, fetch=5.0), r"WeatherSampler\(forces=7, fetch=5\.0, duration=None\): preset "
                                                  r"'Beaufort 7 \(near gale\)': the wind sea at u10 = 13\.9 m/s"),
    (lambda: WeatherSampler(swell=(1.0, 10.0)), r"WeatherSampler.swell must be a .*Swell or None, got \(1\.0, 10\.0\)"),
    (lambda: WeatherSampler(swell_offset=1.0), r"WeatherSampler.swell_offset=1\.0 needs a swell"),
    (lambda: WeatherSampler(swell=Swell(1.0, 10.0), swell_offset=math.nan), r"swell_offset must be .*got nan"),
    (lambda: WeatherSampler(swell=Swell(1.0, 10.0), swell_offset=(2.0, 1.0)), r"swell_offset .*got \(2\.0, 1\.0\)"),
    (lambda: WeatherSampler(components=3), r"WeatherSampler components must be an integer in \[4, 1024\].*got 3"),
    (lambda: WeatherSampler(components=7, swell=Swell(1.0, 10.0)), r"in \[8, 1024\] \(4 per sea, 2 seas\), got 7"),
    (lambda: WeatherSampler(components=32.0), r"components must be an integer .*got 32\.0"),
    (lambda: WeatherSampler(deck="float"), r"WeatherSampler: .*deck must be 'rao' or 'wave_slope'.*got 'float'"),
    (lambda: WeatherSampler(vessel_speed=(2.0, 1.0)), r"WeatherSampler.vessel_speed must be .*got \(2\.0, 1\.0\)"),
    (lambda: WeatherSampler(vessel_speed=11.0), r"vessel_speed .*\[0, 10\] m/s.*got 11\.0"),
    (lambda: WeatherSampler(vessel_speed=-0.5), r"vessel_speed .*got -0\.5"),
    (lambda: WeatherSampler(vessel_speed="fast"), r"vessel_speed .*got 'fast'"),
    (lambda: WeatherWind(altitude=0.001), r"WeatherWind.altitude must be in \[0\.01, 300\] m, got 0\.001"),
    (lambda: WeatherWind(altitude=500.0), r"WeatherWind.altitude must be in \(0, 300\] m, got 500\.0"),
    (lambda: WeatherWind(turbulence=1), r"WeatherWind.turbulence must be True or False, got 1"),
    (lambda: WeatherWind(cda=(0.1, 0.1)), r"WeatherWind.cda must be 3 drag areas"),
    (lambda: Scenario(weather=(8.0, 0.0)), r"Scenario.weather must be a shiplanding_env.weather.Weather or None, "
                                           r"got tuple"),
    (lambda: Scenario.from_dict({**Scenario().to_dict(), "weather": {"u10": -1.0}}), r"Weather.u10 .*got -1\.0"),
    (lambda: Scenario.from_dict({**Scenario().to_dict(), "weather": {"wind": 5.0}}), r"not a Weather.to_dict"),
    (lambda: gym.make("ShipLanding-v0", scenario_sampler=WeatherSampler(forces=8)), r"forces .*got 8"),
])
def test_bad_arguments_raise_naming_the_value(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# --- the page's example -------------------------------------------------------------------------------


def test_weather_page_examples_run():
    blocks = re.findall(r"^```python\n(.*?)^```\s*$", DOC.read_text(), re.S | re.M)
    assert blocks, "docs/weather.md has a ```python block for the weather in the env"
    namespace: dict = {}
    for code in blocks:
        exec(compile(code, str(DOC), "exec"), namespace)


def test_a_vector_reset_gives_the_wind_its_weather_without_building_a_scenario_per_env():
    """The native vector env hands WeatherWind's reset the episode's weather from its draws (the sampler's own
    ``weather(u)``): equal to the whole Scenario's, no Scenario built at reset, and anything else a disturbance
    asks of it comes from the whole one."""
    from shiplanding_env.vector import _ScenarioForReset

    env = gym.make_vec("ShipLanding-Calm-Attitude-v1", num_envs=3, vectorization_mode="vector_entry_point")
    env.reset(seed=5)
    assert all(s is None for s in env._scenarios)
    for i in range(3):
        view = _ScenarioForReset(env, i)
        assert view.weather == env.scenario(i).weather and view.vessel == env.scenario(i).vessel
        single = gym.make("ShipLanding-Calm-Attitude-v1")
        single.reset(seed=5 + i)  # the vector env's row i: seed 5 + i
        assert single.unwrapped.scenario.weather == view.weather
        np.testing.assert_array_equal(env.disturbance.parts[0].mean_wind(i),
                                      single.unwrapped.disturbance.parts[0].mean_wind(0))
        single.close()
    env.close()
