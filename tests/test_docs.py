"""The README is a front door and the documentation site builds.

* README.md has at most 250 lines, the install and test lines CI runs, and a table of every id of ``ENV_IDS``
  (the benchmark tiers' are on docs/benchmark.md).
* Every relative link in README.md and docs/ points to a file that exists (a page of ``docs/envs/`` to one
  that ``docs/hooks/env_pages.py`` generates).
* Every registered id's generated page has the sections of a Gymnasium env page, and describes its own world:
  the facts each check expects are read off the env that ``gymnasium.make(id)`` builds (its sampler, sensor
  model, thresholds, disturbance), so a page that describes another world fails (checked on every pair of
  worlds); the numbers the world docstrings state are checked against the code's.
* ``mkdocs build --strict`` passes (into a temporary folder) with one generated page per registered id, and
  the built pages load nothing from another host. Skipped, saying so, where mkdocs-material is not installed.
"""

from __future__ import annotations

import functools
import importlib.util
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import shiplanding_env
from shiplanding_env.observation import OBSERVATIONS

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
DOCS = ROOT / "docs"
HOOK = DOCS / "hooks" / "env_pages.py"
MAX_README_LINES = 250
CI_LINES = ('pip install -e ".[dev]"', "python -m pytest")
"""What .ci/run greps the README for, then runs."""


@functools.cache
def _hook():
    spec = importlib.util.spec_from_file_location("env_pages", HOOK)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _registered() -> list[str]:
    """The ids that ``import shiplanding_env`` registers (a fresh interpreter's, as the mkdocs build sees them)."""
    ids = [i for i in gym.registry if "ShipLanding" in i]
    assert set(shiplanding_env.ENV_IDS) <= set(ids)
    return list(shiplanding_env.ENV_IDS)


# --- the README -------------------------------------------------------------------------------------


def test_readme_is_at_most_250_lines():
    lines = README.read_text().count("\n")
    assert lines <= MAX_README_LINES, f"README.md has {lines} lines; the front door keeps to {MAX_README_LINES}"


@pytest.mark.parametrize("line", CI_LINES)
def test_readme_shows_the_commands_ci_runs(line):
    assert line in README.read_text()


def test_readme_id_table_lists_every_registered_id():
    ids = re.findall(r"^\| `(ShipLanding[\w-]*)` \|", README.read_text(), flags=re.M)
    assert sorted(ids) == sorted(_registered())


# --- links ------------------------------------------------------------------------------------------


def _markdown_files() -> list[Path]:
    return [README, *sorted(p for p in DOCS.rglob("*.md") if "hooks" not in p.relative_to(DOCS).parts)]


def _links(path: Path) -> list[str]:
    """The link targets of a Markdown file, outside code blocks and inline code."""
    text = re.sub(r"^```.*?^```", "", path.read_text(), flags=re.S | re.M)
    text = re.sub(r"`[^`\n]*`", "", text)
    return re.findall(r"\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)", text)


def test_every_relative_link_points_to_a_file_that_exists():
    generated = {DOCS / p for p in _hook().pages()}
    broken = []
    for path in _markdown_files():
        for target in _links(path):
            if re.match(r"[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
                continue  # another site, or an anchor on the same page
            file = (path.parent / target.split("#", 1)[0]).resolve()
            if not (file.exists() or file in generated):
                broken.append(f"{path.relative_to(ROOT)}: {target}")
    assert not broken, "links to files that do not exist:\n" + "\n".join(broken)


def test_the_link_check_sees_links():
    assert "docs/results.md" in _links(README) and "figures/eval_distributions.png" in _links(DOCS / "results.md")


# --- the generated id pages -------------------------------------------------------------------------


def test_one_generated_page_per_registered_id_from_its_registration():
    hook = _hook()
    pages = hook.pages()
    ids = _registered()
    assert set(pages) == {"envs/index.md", *(f"envs/{i}.md" for i in hook.registered_ids())}
    assert set(ids) <= set(hook.registered_ids())
    for env_id in ids:
        page, spec = pages[f"envs/{env_id}.md"], gym.spec(env_id)
        assert page.startswith(f"# {env_id}\n")
        for section in ("## Action Space", "## Observation Space", "## Rewards", "## Starting State",
                        "## Episode End", "## Arguments"):
            assert section in page, (env_id, section)
        assert OBSERVATIONS[spec.kwargs.get("observation", "paper")].markdown_table() in page
        assert f"| max_episode_steps | {spec.max_episode_steps} |" in page
        for name in spec.kwargs:
            assert f"| `{name}` |" in page, (env_id, name)
        assert f"[`{env_id}`]({env_id}.md)" in pages["envs/index.md"]
    assert not (DOCS / "envs").exists(), "the id pages are generated at build time, not kept in docs/"


REGISTERED = [i for i in gym.registry if "ShipLanding" in i]
"""Every registered ShipLanding id (``import shiplanding_env`` registers them)."""
PAGE_SECTIONS = ("Registered arguments", "Description", "Action Space", "Observation Space", "Rewards",
                 "Starting State", "Episode End", "Arguments")
"""The ``## `` sections every id page has, in this order (Gymnasium's env pages, plus the registration)."""


def _flat(text: str) -> str:
    return " ".join(text.split())


def _sections(page: str) -> dict[str, str]:
    """The page's sections with their whitespace collapsed; ``"Own description"``: a world page's Description
    without the folded note of ShipLanding-v0's."""
    sections = {title: _flat(body) for title, body in _hook().page_sections(page).items()}
    sections["Own description"] = sections.get("Description", "").split('??? note "ShipLanding-v0')[0]
    return sections


def _world_facts(env_id: str) -> list[tuple[str, str, bool]]:
    """``(section, text, expected)``: what the page of ``env_id`` must (``True``) and must not (``False``) say,
    from the parts of the env ``gymnasium.make(env_id)`` builds."""
    from shiplanding_env.disturbances import AirframeMismatch
    from shiplanding_env.hulls import HULLS
    from shiplanding_env.samplers import PaperSampler, SeaStateSampler, WeatherSampler
    from shiplanding_env.weather import BEAUFORT
    from shiplanding_env.wind import DrydenWind

    spec = gym.spec(env_id)
    env = gym.make(env_id)
    unwrapped = env.unwrapped
    env.close()
    world = {k: v for k, v in spec.kwargs.items() if k not in _hook().ACTION_KEYS}
    own = "Own description"
    facts = []
    sampler = unwrapped.scenario_sampler
    if isinstance(sampler, SeaStateSampler):  # a WeatherSampler is one too: the deck, the start, the rewards
        facts += [(own, repr(sampler), True), (own, "JONSWAP", True), (own, "RAO", True),
                  (own, "point float", False), (own, "monochromatic", False),
                  (own, f"`{sampler.hull.hull_id}`", True),
                  *((own, other.hull_id, False) for other in HULLS.values() if other.name != sampler.hull.name),
                  ("Starting State", "1 m above the episode's crest", True),
                  ("Rewards", "Scenario.crest", True), ("Rewards", "relative to the moving pad centre", True),
                  ("Episode End", "tilted deck plane", True), ("Episode End", "along the deck normal", True)]
        if sampler.deck == "rao6":
            facts.append((own, "six degrees of freedom", True))
    if isinstance(sampler, WeatherSampler):
        lo, hi = sampler.start_distance
        facts += [(own, "Beaufort", True), (own, "U10", True), (own, "CEM wind-wave relation", True),
                  (own, "DNV", True), (own, "travelling along the wind", True), (own, "WMO sea-state code", False),
                  ("Starting State", "U(`start_distance`) m from the vessel", True),
                  ("Starting State", f"start_distance=({lo!r}, {hi!r})", True)]
        facts += [(own, f"{BEAUFORT[force].name}: U10", force in sampler.forces) for force in BEAUFORT]
    elif isinstance(sampler, SeaStateSampler):
        facts += [(own, "WMO sea-state code", True), (own, "heaves, rolls and pitches", True),
                  (own, "Beaufort", False), ("Starting State", "2-4 m from the vessel", True)]
    if isinstance(sampler, PaperSampler):
        facts += [("Starting State", "U(0.4, 0.6) m", True), ("Starting State", "Scenario.crest", False),
                  ("Rewards", "Scenario.crest", False), ("Episode End", "tilted deck plane", False)]
        if world:
            facts += [(own, "monochromatic deep-water wave", True), (own, "point float", True),
                      (own, "never rolls or pitches", True), (own, "JONSWAP", False), (own, "RAO", False)]
        else:
            facts += [("Description", "monochromatic deep-water wave", True), ("Description", "JONSWAP", False)]
    if unwrapped.contact_judge is not None:  # touchdown="contact": the contact phase decides success
        facts += [(own, "`held`", True), (own, "on the pad and its outcome is `held`", True),
                  (own, "only `threshold_success`", True), (own, "on the pad and within these limits", False),
                  ("Rewards", "follows the contact phase's", True),
                  ("Episode End", "does not advance the episode's time", True),
                  ("Episode End", "they give only `threshold_success`", True)]
    else:
        facts += [("Rewards", "follows the contact phase's", False),
                  ("Episode End", "they give only `threshold_success`", False)]
        if world:
            facts += [(own, "on the pad and within these limits", True), (own, "threshold_success", False)]
    tilt = unwrapped.thresholds.max_relative_tilt
    if tilt is not None:
        facts += [(own, f"`max_relative_tilt`: {math.degrees(tilt):.4g} deg", True), (own, "deck normal", True)]
    elif world:
        facts.append((own, "`max_relative_tilt`: not checked", True))
    else:
        facts.append(("Description", "relative_tilt", False))
    sensors = unwrapped.sensors
    if sensors is not None:
        facts += [(own, "white Gaussian noise", True), (own, "constant bias", True),
                  (own, f"`deck_latency` = {sensors.deck_latency:g} s late", True), (own, "does not observe", True),
                  (own, "the time to the next deck peak", True), (own, "Briefing.public", True),
                  (own, f"`deck_history` = {sensors.deck_history:g} s", True),
                  ("Observation Space", repr(sensors), True), ("Rewards", "true state", True),
                  ("Episode End", "true state", True), ("Starting State", "noise key", True)]
    else:
        facts += [(own if world else "Description", text, False) for text in ("Briefing.public", "bias", "latency =")]
        facts.append(("Observation Space", "SensorModel(", False))
        if world:
            facts += [(own, "The readings are the true values", True), (own, "Briefing.privileged", True)]
    disturbance = unwrapped.disturbance
    parts = getattr(disturbance, "parts", (disturbance,)) if disturbance is not None else ()
    if disturbance is not None:
        facts += [("Disturbances", f"### {type(p).__name__}", True) for p in parts]
        facts += [(own, f"`{_hook().value(p)}`", True) for p in parts]
    else:
        facts += [("Disturbances", "", False),  # no such section: "" is in every section
                  (own if world else "Description", "Dryden", False),
                  (own if world else "Description", "airframe", False)]
        if world:
            facts.append((own, "still air", True))
    for p in parts:
        if isinstance(p, DrydenWind):
            lo, hi = p.mean_speed
            facts += [(own, f"mean wind of {lo:g}-{hi:g} m/s", True), (own, "Dryden", True)]
        if isinstance(p, AirframeMismatch):
            facts += [(own, f"mass and inertia +-{100 * p.ranges['mass']:g} %", True),
                      ("Starting State", "draws the episode's airframe", True)]
    if not world:
        facts += [("Description", text, False) for text in ("sensor", "noise", "wind", "latency", "Dryden")]
    return facts


def _fact_failures(env_id: str, page: str) -> list[str]:
    """What ``page`` gets wrong about ``env_id``'s world (nothing: the page describes it)."""
    sections = _sections(page)
    failures = []
    for section, text, expected in _world_facts(env_id):
        if section not in sections:
            if expected:
                failures.append(f"no section {section!r} (for {text!r})")
            continue
        if (text in sections[section]) != expected:
            failures.append(f"{section}: {'missing' if expected else 'should not say'} {text!r}")
    return failures


@pytest.mark.parametrize("env_id", REGISTERED)
def test_every_id_page_has_the_sections_of_an_env_page(env_id):
    page = _hook().pages()[f"envs/{env_id}.md"]
    sections = _hook().page_sections(page)
    present = [title for title in sections if title in PAGE_SECTIONS]
    assert present == list(PAGE_SECTIONS), (env_id, list(sections))
    empty = [title for title in PAGE_SECTIONS if not sections[title].strip()]
    assert not empty, (env_id, empty)
    if spec_world := {k for k in gym.spec(env_id).kwargs if k not in _hook().ACTION_KEYS}:
        for topic in ("Sea, vessel and deck", "What the agent observes", "Success", "Disturbance"):
            assert f"### {topic}\n" in sections["Description"], (env_id, topic, spec_world)


@pytest.mark.parametrize("env_id", REGISTERED)
def test_every_id_page_describes_its_own_world(env_id):
    failures = _fact_failures(env_id, _hook().pages()[f"envs/{env_id}.md"])
    assert not failures, f"{env_id}:\n" + "\n".join(failures)


def test_the_world_checks_tell_every_pair_of_worlds_apart():
    """The checks above can fail: each id's checks, run on the page of an id of another world, fail."""
    hook = _hook()
    world = {i: {k: hook.value(v) for k, v in gym.spec(i).kwargs.items() if k not in hook.ACTION_KEYS}
             for i in REGISTERED}
    passed = [(a, b) for a in REGISTERED for b in REGISTERED
              if world[a] != world[b] and not _fact_failures(a, hook.pages()[f"envs/{b}.md"])]
    assert not passed, "checks of one world that pass on the page of another: " + repr(passed)


def test_a_new_id_of_documented_parts_is_described_without_editing_the_hook():
    from shiplanding_env.landing import ROLLING_DECK_THRESHOLDS

    env_id = "ShipLanding-DocsTestSeaState5Sensors-v0"
    gym.register(env_id, entry_point="shiplanding_env.env:ShipLandingEnv",
                 vector_entry_point="shiplanding_env.vector:ShipLandingVectorEnv", max_episode_steps=300,
                 kwargs={"scenario_sampler": "sea-state-5", "observation": "sensors",
                         "thresholds": ROLLING_DECK_THRESHOLDS, "disturbance": "sensor-world"})
    try:
        page = _hook().env_page(env_id)
        assert "SeaStateSampler(codes=(5,)" in page
        failures = _fact_failures(env_id, page)
        assert not failures, "\n".join(failures)
    finally:
        del gym.registry[env_id]


def test_the_world_docstrings_state_the_code_s_numbers():
    """Each number the world parts' docstrings state is the code's (the docstrings cannot compute them)."""
    from shiplanding_env.observation import SENSORS
    from shiplanding_env.reward import RewardWeights
    from shiplanding_env.samplers import DECK_HEIGHT, SEA_STATE_COMPONENTS, PaperSampler, SeaStateSampler
    from shiplanding_env.scenario import CREST_HORIZON
    from shiplanding_env.sea import RaoDeck, Vessel
    from shiplanding_env.sensors import SensorModel
    from shiplanding_env.spectra import DEFAULT_BAND, DEFAULT_GAMMA, DEFAULT_SPREADING, SEA_STATES

    hook = _hook()
    sea = {k: _flat(hook.markdown(v)) for k, v in hook.docstring_sections(SeaStateSampler.__doc__)[1].items()}
    sampler, vessel = SeaStateSampler(), Vessel()
    expected = [f"for codes {', '.join(map(str, sampler.codes[:-1]))} and {sampler.codes[-1]}",
                f"gamma {DEFAULT_GAMMA:g}", f"s = {DEFAULT_SPREADING:g}", f"({SEA_STATE_COMPONENTS} by default)",
                f"over [{DEFAULT_BAND[0]:g}, {DEFAULT_BAND[1]:g}] omega_p", f"{DECK_HEIGHT:.2f} m (`DECK_HEIGHT`)",
                f"disc of {vessel.deck_radius:g} m radius", f"pad, {vessel.pad_radius:g} m in radius"]
    expected += [f"{SEA_STATES[c].hs_range[0]:g}-{SEA_STATES[c].hs_range[1]:g} m" for c in sampler.codes]
    expected += [f"{SEA_STATES[c].tp_range[0]:.1f}-{SEA_STATES[c].tp_range[1]:.1f} s" for c in sampler.codes]
    table = RaoDeck().rao_table()
    meta = table.metadata
    expected += [table.hull_id, f"{meta['length_m']:.1f} m x {meta['beam_m']:.1f} m, {meta['draft_m']:.2f} m draft"]
    missing = [text for text in expected if text not in sea["Description"]]
    assert f"first {CREST_HORIZON:g} s" in sea["Starting State"] and f"first {CREST_HORIZON:g} s" in sea["Rewards"]
    weights = RewardWeights()
    assert f"{weights.safe_margin:g} m (`safe_margin`)" in sea["Rewards"]
    assert weights.tilt_penalty == 0 and "`RewardWeights().tilt_penalty` is 0" in sea["Rewards"]
    assert f"within {vessel.deck_radius:g} m" in sea["Episode End"]

    paper = _flat(hook.markdown(hook.docstring_sections(PaperSampler.__doc__)[1]["Description"]))
    drawn = PaperSampler().sample(np.random.default_rng(0)).vessel
    missing += [t for t in (f"disc of {drawn.deck_radius:g} m radius", f"pad, {drawn.pad_radius:g} m in radius")
                if t not in paper]

    m = SensorModel()
    sensors = _flat(hook.markdown(hook.docstring_sections(SensorModel.__doc__)[1]["Description"]))
    expected = [f"{SENSORS.size} floats", f"{100 * m.relative_position:g} cm and {100 * m.relative_velocity:g} cm/s",
                f"attitude ({math.degrees(m.attitude):.1f} deg", f"bias of {math.degrees(m.attitude_bias):.1f} deg",
                f"body rates ({m.body_rate:g} rad/s, bias {m.body_rate_bias:g} rad/s)",
                f"over ground ({100 * m.velocity:g} cm/s)", f"sea level ({100 * m.altitude:g} cm)",
                f"rangefinder ({100 * m.gear_clearance:g} cm)",
                f"({100 * m.deck_heave:g} cm, {100 * m.deck_heave_rate:g} cm/s, "
                f"{math.degrees(m.deck_attitude):.1f} deg)",
                f"`deck_latency` = {m.deck_latency:g} s", f"`deck_history` = {m.deck_history:g} s"]
    missing += [text for text in expected if text not in sensors]
    missing += _weather_and_contact_numbers_missing()
    assert not missing, "world docstrings that do not state the code's numbers: " + repr(missing)


def _weather_and_contact_numbers_missing() -> list[str]:
    """The numbers of ``WeatherSampler``'s and ``ContactJudge``'s page sections that are not the code's."""
    from shiplanding_env.contact import ContactJudge
    from shiplanding_env.hulls import HULLS
    from shiplanding_env.reward import RewardWeights
    from shiplanding_env.samplers import SEA_STATE_COMPONENTS, WEATHER_MAX_WAVENUMBER, WeatherSampler
    from shiplanding_env.scenario import CREST_HORIZON
    from shiplanding_env.spectra import DEFAULT_BAND, DEFAULT_GAMMA
    from shiplanding_env.weather import BEAUFORT, MIN_COMPONENTS_PER_SEA, SWELL_SPREADING, WIND_SEA_SPREADING

    hook = _hook()
    weather = {k: _flat(hook.markdown(v)) for k, v in hook.docstring_sections(WeatherSampler.__doc__)[1].items()}
    sampler = WeatherSampler()
    usv, workboat = HULLS["usv4"], HULLS["workboat12"]
    expected = {"Description": [
        *(f"{force} {p.u10_range[0]:.1f}-{p.u10_range[1]:.1f} m/s" for force, p in BEAUFORT.items()),
        f"cos-2s spreading (s = {WIND_SEA_SPREADING:g})",
        f"gamma {DEFAULT_GAMMA:g} and spreading s = {SWELL_SPREADING:g}",
        f"({SEA_STATE_COMPONENTS} by default)", f"at least {MIN_COMPONENTS_PER_SEA} each",
        f"over [{DEFAULT_BAND[0]:g}, {DEFAULT_BAND[1]:g}] omega_p", f"{WEATHER_MAX_WAVENUMBER:g} rad/m",
        f"U(0, {sampler.vessel_speed[1]:g}) by default",
        f"pad {usv.deck_height:.2f} m above the waterline on a deck disc of {usv.deck_radius:g} m radius",
        f"pad {workboat.deck_height:g} m above the waterline on a deck disc of {workboat.deck_radius:g} m radius",
        f"the pad, {usv.pad_radius:g} m in radius", f"pad, {workboat.pad_radius:g} m in radius"],
        "Starting State": [f"{sampler.start_distance[0]:g}-{sampler.start_distance[1]:g} m by default",
                           f"first {CREST_HORIZON:g} s", f"`{sampler.draws - 3 * sampler.components} + 3 components`"],
        "Rewards": [f"first {CREST_HORIZON:g} s", f"{RewardWeights().safe_margin:g} m (`safe_margin`)"],
        "Episode End": [f"{usv.deck_radius:g} m on `\"usv4\"`, {workboat.deck_radius:g} m on `\"workboat12\"`"]}
    missing = [text for title, texts in expected.items() for text in texts if text not in weather[title]]
    assert RewardWeights().tilt_penalty == 0 and "`RewardWeights().tilt_penalty` is 0" in weather["Rewards"]

    judge = ContactJudge()
    gear, policy, criteria = judge.gear, judge.policy, judge.criteria
    contact = _flat(hook.markdown(hook.docstring_sections(ContactJudge.__doc__)[1]["Description"]))
    expected = [f"next {criteria.duration:g} s", f"friction {gear.friction:g}", f"restitution {gear.restitution:g}",
                f"{100 * policy.idle_fraction:g} % of the hover thrust over {policy.ramp_time:g} s",
                f"more than {criteria.slide_limit:g} m", f"for {criteria.bounce_time:g} s",
                f"the lowest {100 * criteria.bounce_height:g} cm above it", f"faster than {gear.hard_speed:g} m/s",
                f"within {100 * criteria.settle_speed:g} cm/s and {criteria.settle_rate:g} rad/s",
                f"for {1000 * criteria.settle_time:g} ms"]
    assert policy.hold_down == 0 and gear.max_force == math.inf  # the docstring names no lock and no force limit
    return missing + [text for text in expected if text not in contact]


# --- the site ---------------------------------------------------------------------------------------


def test_mkdocs_build_strict_passes_with_a_page_per_id(tmp_path):
    pytest.importorskip("mkdocs", reason="mkdocs is not installed (pip install mkdocs-material)")
    pytest.importorskip("material", reason="the Material theme is not installed (pip install mkdocs-material)")
    site = tmp_path / "site"
    result = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--config-file", str(ROOT / "mkdocs.yml"),
         "--site-dir", str(site)],
        cwd=ROOT, capture_output=True, text=True, timeout=300,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1", "OMP_NUM_THREADS": "1"},
    )
    assert result.returncode == 0, result.stdout[-4000:] + result.stderr[-4000:]
    ids = [*_registered(), *shiplanding_env.TIER_IDS]  # what a fresh interpreter registers: the mkdocs build's ids
    assert {p.name for p in (site / "envs").iterdir() if p.is_dir()} == set(ids)
    for env_id in ids:
        assert env_id in (site / "envs" / env_id / "index.html").read_text()
    assert (site / "guides" / "rl-libraries" / "index.html").is_file()
    assert not (DOCS / "envs").exists(), "the build must not write the generated pages into docs/"
    external = []
    for html in site.rglob("*.html"):
        external += [f"{html.relative_to(site)}: {m}" for m in re.findall(
            r"<(?:link|script|img|iframe|source)\b[^>]*?(?:href|src)=\"((?:https?:)?//[^\"]+)\"", html.read_text())]
    assert not external, "pages that load from another host:\n" + "\n".join(external[:20])
