"""MkDocs hook: one page per registered ShipLanding id, written at ``mkdocs build`` time.

As Gymnasium's ``docs/_scripts/gen_mds.py`` does for its environments, every page is generated from
``gymnasium.registry`` / ``gymnasium.spec(id)`` and docstrings with numpy-style sections headed
``## Description``, ``## Action Space``, ... The pages exist only in the build (mkdocs
``File.generated``): nothing is written into ``docs/`` and nothing generated is committed.

``ShipLandingEnv``'s docstring documents ShipLanding-v0. An id whose registration changes only the
action space (``ACTION_KEYS``) gets its sections, with the paragraph of its action mode. An id that
changes the world is described by the *parts* of its world, read off the env that ``gymnasium.make(id)``
builds (:func:`world_parts`), each by its own class docstring: the scenario sampler
(``env.scenario_sampler``: sea, vessel, deck, start; with the weather presets and the shipped hull it draws on,
from their data), the observation spec (its attribute docstring in ``shiplanding_env.observation``) and the
sensor model (``env.sensors``), the contact judge (``env.contact_judge``, where ``touchdown="contact"``), the
disturbance's parts (``env.disturbance``). A part's docstring may hold the page sections of :data:`WORLD_SECTIONS`
(``## Description``, ``## Starting State``, ``## Rewards``, ``## Episode End``), each about what that part
does to the world:

* Description: a heading per topic (sea, vessel and deck; what the agent observes; success; disturbance),
  each with the parts' ``## Description`` (or, without one, the docstring's first paragraph); success is
  the contact judge's Description where there is one, then generated from the thresholds' fields and their
  attribute docstrings (which then give only ``threshold_success``), and a named constant's docstring
  (``ROLLING_DECK_THRESHOLDS``, ``SENSOR_WORLD_DISTURBANCE``), or that of a registration
  (``register_disturbance("weather-sensor-world", ...)``), is quoted where the registered value is one.
  ShipLanding-v0's Description follows, folded: the quadrotor, equations and integrator every id shares.
* Starting State: the registered sampler's ``## Starting State`` (ShipLanding-v0's section where the
  sampler is its default), then the other parts'.
* Rewards and Episode End: ShipLanding-v0's section, which every world shares (the same weights, the same
  ways to end), then the parts' sections on what differs, and this id's success thresholds (and its own time
  limit where it is not ShipLanding-v0's).

So a new id made of documented parts needs no change here, and a new part documents itself in its
docstring. The observation spec (``shiplanding_env.observation.OBSERVATIONS[name].markdown_table()``), the
thresholds' fields and the disturbances' parameters are also shown in full.

``mkdocs.yml`` lists this file under ``hooks:`` and puts ``envs/index.md`` in the nav; the hook adds
the id pages after it. ``tests/test_docs.py`` imports :func:`pages`, :func:`page_sections` and
:func:`world_parts`.
"""

from __future__ import annotations

import ast
import dataclasses
import inspect
import math
import re
import textwrap
from functools import cache

import gymnasium as gym
import numpy as np

from shiplanding_env.hulls import Hull
from shiplanding_env.tiers import TIER_LIST

ENV_DIR = "envs"
"""Folder of the generated pages inside the site (``envs/<id>.md``)."""
PREFIX = "ShipLanding"
ACTION_KEYS = ("normalize_actions", "action_mode")
"""Registered arguments that pick the action space; every other one changes the world."""
TIER_SAMPLERS = tuple(tier.sampler_name for tier in TIER_LIST)
"""The registered samplers of the benchmark tiers (``"tier-calm"``, ...): their ids' guide is the Benchmark page."""
GUIDES = (  # (argument, its values or None for any, guide page, title): the first match is the id's guide
    ("scenario_sampler", TIER_SAMPLERS, "benchmark.md", "ShipLanding Benchmark v1"),
    ("observation", ("sensors",), "guides/sensors-wind-mismatch.md", "Sensors, wind and mismatch"),
    ("scenario_sampler", ("sea-states",), "guides/real-seas.md", "Real seas"),
    (None, None, "guides/paper-world.md", "The paper's world"),
)
GENERATED_NOTE = (
    '!!! note "Generated page"\n'
    "    Written at `mkdocs build` time by `docs/hooks/env_pages.py` from `gymnasium.spec(\"{id}\")` and the\n"
    "    docstring of `{entry}`; it is not kept in the repository."
)


# --- reading the registry and the docstrings ------------------------------------------------------


def registered_ids() -> list[str]:
    """Every registered ShipLanding id, in registration order."""
    import shiplanding_env  # noqa: F401  (registers the ids)

    return [i for i in gym.registry if PREFIX in i]


def page_path(env_id: str) -> str:
    """Where the page of ``env_id`` lies in the site, relative to ``docs/``."""
    return f"{ENV_DIR}/{env_id}.md"


def _load(entry_point: str):
    module, _, name = entry_point.partition(":")
    return getattr(__import__(module, fromlist=[name]), name)


def docstring_sections(doc: str) -> tuple[str, dict[str, str]]:
    """(summary, {title: body}) of a docstring whose sections are headed ``## Title``."""
    parts = re.split(r"^## (.+)$", inspect.cleandoc(doc or ""), flags=re.M)
    return parts[0].strip(), {t.strip(): b.strip() for t, b in zip(parts[1::2], parts[2::2])}


def attribute_docs(obj) -> dict[str, str]:
    """The attribute docstrings of a module or class (a string right after an assignment), by name."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(obj)))
    body = tree.body[0].body if inspect.isclass(obj) else tree.body
    docs = {}
    for node, after in zip(body, body[1:]):
        target = (node.targets[0] if isinstance(node, ast.Assign) and len(node.targets) == 1
                  else node.target if isinstance(node, ast.AnnAssign) else None)
        if (isinstance(target, ast.Name) and isinstance(after, ast.Expr)
                and isinstance(after.value, ast.Constant) and isinstance(after.value.value, str)):
            docs[target.id] = inspect.cleandoc(after.value.value)
    return docs


def markdown(text: str) -> str:
    """A reST/numpy docstring fragment as Markdown: roles and literals as code, simple tables and
    ``Parameters`` sections as Markdown tables."""
    text = re.sub(r":(?:class|func|meth|data|mod|attr):`~?([\w.]+)`",
                  lambda m: f"`{m.group(1).rsplit('.', 1)[-1] if m.group(0).count('~') else m.group(1)}`", text)
    text = re.sub(r"(?<!`)``([^`]+?)``(?!`)", r"`\1`", text)
    text = _simple_tables(text)
    return _parameters(text)


def _simple_tables(text: str) -> str:
    """reST simple tables (``====  ====`` rules around rows) as Markdown tables with empty headers."""
    lines, out, i = text.splitlines(), [], 0
    rule = re.compile(r"^=+( +=+)+$")
    while i < len(lines):
        if not rule.match(lines[i]):
            out.append(lines[i])
            i += 1
            continue
        starts = [m.start() for m in re.finditer(r"=+", lines[i])]
        end = next(j for j in range(i + 1, len(lines)) if rule.match(lines[j]))
        rows = [[line[a:b].strip() for a, b in zip(starts, [*starts[1:], None])] for line in lines[i + 1:end]]
        out += ["| " + " | ".join([""] * len(starts)) + " |", "|" + "---|" * len(starts)]
        out += ["| " + " | ".join(row) + " |" for row in rows]
        i = end + 1
    return "\n".join(out)


def _parameters(text: str) -> str:
    """A numpy ``Parameters`` section as a Markdown table."""
    match = re.search(r"^Parameters\n-+\n((?:.+\n?)+)", text, flags=re.M)
    if not match:
        return text
    rows = []
    for line in match.group(1).splitlines():
        name, sep, meaning = line.partition(" : ")
        if sep:
            rows.append([name.strip(), meaning.strip()])
        elif rows:
            rows[-1][1] += " " + line.strip()
    table = "| parameter | meaning |\n|---|---|\n" + "\n".join(f"| `{n}` | {m} |" for n, m in rows)
    return text[:match.start()] + table + "\n" + text[match.end():]


# --- formatting values ------------------------------------------------------------------------------


def _number(x: float) -> str:
    return f"{x:.4g}"


def box(space: gym.spaces.Box) -> str:
    """A Box as the docs write it: ``Box(low, high, shape, dtype)``, bounds to 4 digits."""
    def bound(values: np.ndarray) -> str:
        flat = values.ravel()
        if np.all(flat == flat[0]):
            return _number(float(flat[0]))
        return "[" + ", ".join(_number(float(v)) for v in flat) + "]"

    return f"Box({bound(space.low)}, {bound(space.high)}, {space.shape}, {space.dtype})"


def value(v) -> str:
    """A registered argument's value as Python would write it (a disturbance with its parts)."""
    parts = getattr(v, "parts", None)
    if isinstance(parts, tuple):
        return f"{type(v).__name__}(" + ", ".join(value(p) for p in parts) + ")"
    return repr(v)


def _first_paragraph(doc: str | None) -> str:
    return inspect.cleandoc(doc or "").split("\n\n", 1)[0].replace("\n", " ")


def cell(text: str) -> str:
    """Text for a Markdown table cell: one line, its pipes escaped."""
    return text.replace("\n", " ").replace("|", "\\|")


def _spec_name(name: str) -> tuple[str, str]:
    """(module attribute name, attribute docstring) of the observation spec called ``name``."""
    from shiplanding_env import observation

    spec, docs = observation.OBSERVATIONS[name], attribute_docs(observation)
    attr = next(n for n, v in vars(observation).items() if v is spec and n != "OBSERVATIONS" and n in docs)
    return attr, docs[attr]


def _argument_summary(key: str, v) -> str:
    """One line on what a registered world argument is, from the docstring of what it names."""
    if key == "observation":
        return _first_paragraph(_spec_name(v)[1])
    if key == "scenario_sampler" and isinstance(v, str):
        from shiplanding_env.samplers import make_sampler

        return f"`{type(make_sampler(v)).__name__}`: " + _first_paragraph(type(make_sampler(v)).__doc__)
    if isinstance(v, (str, bool, int, float)):
        return ""
    return _first_paragraph(type(v).__doc__)


# --- the parts of a world ---------------------------------------------------------------------------


WORLD_SECTIONS = ("Description", "Starting State", "Rewards", "Episode End")
"""The page sections a world part's class docstring may hold, headed ``## Title`` as in the env's docstring."""
SEA, OBSERVES, SUCCESS, DISTURBANCE = "Sea, vessel and deck", "What the agent observes", "Success", "Disturbance"
"""The Description's headings of a world page, in order."""
WORLD_ARGUMENTS = ("scenario_sampler", "observation", "sensors", "thresholds", "touchdown", "disturbance")
"""The arguments whose parts the Description's headings show; any other registered world argument gets a line
under "Other registered arguments"."""


class Part:
    """One part of an id's world: the Description's heading it goes under (``topic``), what it is (``label``,
    Markdown), its class's name and the docstring that documents it."""

    def __init__(self, topic: str, label: str, name: str, doc: str) -> None:
        self.topic, self.label, self.name, self.doc = topic, label, name, doc

    def section(self, title: str) -> str | None:
        """The docstring's ``## title`` section (one of :data:`WORLD_SECTIONS`), if it has one."""
        assert title in WORLD_SECTIONS, title
        return docstring_sections(self.doc)[1].get(title)

    def description(self) -> str:
        """Its ``## Description`` section, or the docstring's first paragraph."""
        return self.section("Description") or _first_paragraph(self.doc)


def _shown(obj) -> str:
    """``repr(obj)`` where its class writes one, else its class name (the default repr holds an address)."""
    return value(obj) if type(obj).__repr__ is not object.__repr__ else type(obj).__name__


def _weather_part(sampler) -> Part | None:
    """The weather a sampler draws from, where it has presets (``WeatherSampler.presets``): each preset's winds,
    fetch and the wind seas they raise (``WeatherPreset.wind_sea_ranges``), and its swell."""
    from shiplanding_env.weather import WeatherPreset

    presets = getattr(sampler, "presets", None)
    if not (isinstance(presets, tuple) and presets and all(isinstance(p, WeatherPreset) for p in presets)):
        return None
    lines = []
    for preset in presets:
        (hs_lo, hs_hi), (tp_lo, tp_hi) = preset.wind_sea_ranges()
        limit = ("over the open ocean (fully developed)" if preset.fetch is None and preset.duration is None
                 else " and ".join(([f"over a {preset.fetch / 1000:g} km fetch"] if preset.fetch is not None else [])
                                   + ([f"after {preset.duration:g} s"] if preset.duration is not None else [])))
        lo, hi = preset.u10_range
        lines.append(f"{preset.name}: U10 {lo:.1f}-{hi:.1f} m/s {limit}, its wind sea Hs {hs_lo:.2f}-{hs_hi:.2f} m, "
                     f"Tp {tp_lo:.1f}-{tp_hi:.1f} s")
    text = "; ".join(lines) + "."
    swell = getattr(sampler, "swell", None)
    if swell is not None:
        offset = getattr(sampler, "swell_offset", None)
        heading = (f"at {math.degrees(offset[0]):g}-{math.degrees(offset[1]):g} deg to the wind" if offset
                   else f"towards {math.degrees(swell.direction):g} deg from +x")
        text += f" With a swell of Hs {swell.hs:g} m, Tp {swell.tp:g} s in every episode, travelling {heading}."
    forces = getattr(sampler, "forces", None)
    label = f"`forces={forces}`" if forces is not None else "the weather"
    return Part(SEA, f"{label} (`shiplanding_env.weather.BEAUFORT`)", "WeatherPreset", text)


def world_parts(env, kwargs: dict | None = None) -> list[Part]:
    """The documented parts of an unwrapped :class:`ShipLandingEnv`'s world, in the Description's order: the
    scenario sampler, its weather (where it draws one) and its hull (where it has one of
    ``shiplanding_env.hulls.HULLS``), the observation spec and
    the sensor model (where there is one), the contact judge (where the touchdown is judged by its contact phase),
    the disturbance's parts.
    ``kwargs``: the registered arguments, to name the sampler as registered."""
    sampler = env.scenario_sampler
    spec_attr, spec_doc = _spec_name(env.observation)
    kwargs = kwargs or {}
    registered = kwargs.get("scenario_sampler", inspect.signature(type(env)).parameters["scenario_sampler"].default)
    sampler_label = (f"`scenario_sampler=\"{registered}\"`" if isinstance(registered, str) else "`scenario_sampler`")
    sampler_label += ": " if "scenario_sampler" in kwargs else " (the default): "
    parts = [Part(SEA, f"{sampler_label}`{_shown(sampler)}`", type(sampler).__name__,
                  inspect.getdoc(type(sampler)) or "")]
    weather = _weather_part(sampler)
    if weather is not None:
        parts.append(weather)
    hull = getattr(sampler, "hull", None)
    if isinstance(hull, Hull):  # the shipped hull the sampler puts the pad on: its entry of HULLS
        parts.append(Part(SEA, f"`hull=\"{hull.name}\"` (`shiplanding_env.hulls.HULLS`): `{hull.hull_id}`", "Hull",
                          f"{hull.description[0].upper()}{hull.description[1:]}; a deck disc of {hull.deck_radius:g} "
                          f"m radius, the pad, {hull.pad_radius:g} m in radius, at its centre."))
    parts.append(Part(OBSERVES, f"`observation=\"{env.observation}\"`: `shiplanding_env.observation.{spec_attr}`",
                      spec_attr, spec_doc))
    if env.sensors is not None:
        parts.append(Part(OBSERVES, f"`sensors`: `{type(env.sensors).__name__}` (its levels under "
                                    "[Observation Space](#observation-space))", type(env.sensors).__name__,
                          inspect.getdoc(type(env.sensors)) or ""))
    judge = getattr(env, "contact_judge", None)
    if judge is not None:  # touchdown="contact" (or a ContactJudge): the contact phase decides success
        registered = kwargs.get("touchdown")
        label = f"`touchdown=\"{registered}\"`" if isinstance(registered, str) else "`touchdown`"
        parts.append(Part(SUCCESS, f"{label}: `{value(judge)}`", type(judge).__name__,
                          inspect.getdoc(type(judge)) or ""))
    if env.disturbance is not None:
        parts += [Part(DISTURBANCE, f"`{value(p)}`", type(p).__name__, inspect.getdoc(type(p)) or "")
                  for p in getattr(env.disturbance, "parts", (env.disturbance,))]
    return parts


def _constant_doc(v) -> tuple[str, str] | None:
    """(name, docstring) of a documented constant of ``shiplanding_env`` or of the module of ``v``'s class whose
    value is ``v`` (``SENSOR_WORLD_DISTURBANCE = "sensor-world"``, ``ROLLING_DECK_THRESHOLDS``), if there is one."""
    import sys

    import shiplanding_env

    for module in (shiplanding_env, sys.modules.get(type(v).__module__)):
        if module is None or not module.__name__.startswith("shiplanding_env"):
            continue
        for name, doc in attribute_docs(module).items():
            candidate = getattr(module, name, None)
            if type(candidate) is type(v) and not isinstance(v, (bool, int, float)) and candidate == v:
                return name, doc
    return None


def _registration_doc(function: str, name: str) -> str | None:
    """The docstring of ``function("name", ...)`` in ``shiplanding_env`` (the string right after the call, as
    ``register_disturbance("weather-sensor-world", ...)`` has), if there is one."""
    import shiplanding_env

    body = ast.parse(inspect.getsource(shiplanding_env)).body
    for node, after in zip(body, body[1:]):
        call = node.value if isinstance(node, ast.Expr) else None
        if (isinstance(call, ast.Call) and isinstance(call.func, ast.Name) and call.func.id == function
                and call.args and isinstance(call.args[0], ast.Constant) and call.args[0].value == name
                and isinstance(after, ast.Expr) and isinstance(after.value, ast.Constant)
                and isinstance(after.value.value, str)):
            return inspect.cleandoc(after.value.value)
    return None


def _success(thresholds, registered: bool, judges: list[Part] = ()) -> list[str]:
    """The Description's success paragraphs: the contact judge's Description where the touchdown is judged by its
    contact phase (``judges``), then the thresholds' fields with their values and meanings."""
    from shiplanding_env.landing import SuccessThresholds

    named = _constant_doc(thresholds)
    head = ("`thresholds` = " + (f"`{named[0]}`" if named else f"`{value(thresholds)}`") if registered
            else "`thresholds`: the default `SuccessThresholds()`")
    out = []
    for judge in judges:
        out += [f"{judge.label}. {markdown(judge.description())}", ""]
    if judges:  # the thresholds' verdict is kept, as threshold_success, and decides nothing
        out += [f"{head}: with the contact phase judging the touchdown, these limits on the state at first contact "
                "give only `threshold_success` in `info[\"landing\"]`, not `success`.", ""]
    else:
        out += [f"{head}. {_first_paragraph(SuccessThresholds.__doc__)}" + (f" {markdown(named[1])}" if named else ""),
                ""]
    docs = attribute_docs(SuccessThresholds)
    for f in dataclasses.fields(thresholds):
        out.append(f"* `{f.name}`: {_threshold_value(f.name, getattr(thresholds, f.name))}. "
                   + markdown(docs.get(f.name, "")).replace("\n", " "))
    return out


def _threshold_value(name: str, v) -> str:
    return "not checked" if v is None else f"{math.degrees(v):.4g} deg" if "tilt" in name else f"{v:.4g} m/s"


def _description(env, kwargs: dict, world: dict, guide: tuple[str, str], v0_description: str) -> list[str]:
    """A world page's Description: a heading per topic, from the docstrings of the world's parts."""
    from shiplanding_env.briefing import Briefing
    from shiplanding_env.disturbances import Disturbance

    parts = world_parts(env, kwargs)
    out = ["ShipLanding-v0's task, touching down on the vessel's landing pad, gently, at a peak of the deck's "
           f"heave, in another world ([{guide[1]}](../{guide[0]})). Each heading below is what the registered "
           "arguments make of it, from the docstrings of what they name; the quadrotor, its equations and the "
           "integrator are ShipLanding-v0's (the note at the end).", ""]
    for topic in (SEA, OBSERVES):
        out += [f"### {topic}", ""]
        for part in (p for p in parts if p.topic == topic):
            out += [f"{part.label}. {markdown(part.description())}", ""]
        if topic == OBSERVES and env.sensors is None:
            # ShipLandingEnv.briefing is the public one exactly when the env has a sensor model.
            exact = env.disturbance is None or all(
                type(p).observation is Disturbance.observation
                for p in getattr(env.disturbance, "parts", (env.disturbance,)))
            briefing = _first_paragraph(Briefing.privileged.__doc__)
            out += [("The readings are the true values, without noise or latency. " if exact else "")
                    + f"Controllers are briefed with `Briefing.privileged`: {briefing}", ""]
    out += [f"### {SUCCESS}", "", *_success(env.thresholds, "thresholds" in kwargs,
                                            [p for p in parts if p.topic == SUCCESS]),
            "", "The table is under [Episode End](#episode-end).", ""]
    out += [f"### {DISTURBANCE}", ""]
    if env.disturbance is None:
        out += ["None (`disturbance=None`): still air, and the quadrotor that flies is the nominal one that "
                "controllers are told.", ""]
    else:
        name = kwargs.get("disturbance")
        named = _constant_doc(name) if isinstance(name, str) else None
        registration = _registration_doc("register_disturbance", name) if isinstance(name, str) else None
        head = f"`disturbance=\"{name}\"`" if isinstance(name, str) else "`disturbance`"
        out += [f"{head}" + (f" (`{named[0]}`): {markdown(named[1])}" if named
                             else f": {markdown(registration)}" if registration
                             else f": {markdown(_first_paragraph(type(env.disturbance).__doc__))}"), ""]
        out += [f"* {part.label}: {markdown(part.description())}".replace("\n", "\n  ")
                for part in parts if part.topic == DISTURBANCE]
        out += ["", "Their parameters are under [Disturbances](#disturbances).", ""]
    others = {k: v for k, v in world.items() if k not in WORLD_ARGUMENTS}
    if others:
        out += ["### Other registered arguments", ""]
        for k, v in others.items():
            doc = _argument_summary(k, v)
            out.append(f"* `{k}` = `{value(v)}`" + (f": {markdown(doc)}" if doc else ""))
        out.append("")
    out += ['??? note "ShipLanding-v0\'s description (the quadrotor, equations and integrator this id shares)"',
            textwrap.indent(markdown(v0_description), "    "), ""]
    return out


def _notes(env, title: str, skip: str | None = None) -> list[str]:
    """The ``## title`` sections of the world's parts (but the one named ``skip``), each under its name."""
    out = []
    for part in world_parts(env):
        text = part.section(title)
        if text and part.name != skip:
            out += [f"**`{part.name}`**: {markdown(text)}", ""]
    return out


# --- one page ---------------------------------------------------------------------------------------


def _action_section(body: str, kwargs: dict) -> str:
    """The docstring's Action Space paragraphs for the id's mode: for another mode than the paper's torques
    the paragraph starting ``With <its argument>``, then the torque table that every mode maps onto."""
    paragraphs = body.split("\n\n")
    common = "\n\n".join(p for p in paragraphs if not p.startswith("With "))
    if kwargs.get("action_mode", "torques") != "torques":
        mode = "With ``action_mode="
    elif kwargs.get("normalize_actions"):
        mode = "With ``normalize_actions=True"
    else:
        return common
    own = "\n\n".join(p for p in paragraphs if p.startswith(mode))
    return f"{own}\n\nThe paper's input, which every mode maps onto:\n\n{common}"


def _observation_section(name: str, space, sensors) -> str:
    from shiplanding_env import observation

    spec = observation.OBSERVATIONS[name]
    spec_name, doc = _spec_name(name)
    lines = [f"`Box({space.shape[0]},)`, float32: `observation=\"{name}\"`, "
             f"`shiplanding_env.observation.{spec_name}`. {markdown(doc)}", "",
             spec.markdown_table(), "", "Values are clipped to the table's bounds."]
    if sensors is not None:
        lines += ["", f"Noise, bias and latency: the env's `sensors` argument, here `{sensors!r}` "
                      f"(`{type(sensors).__name__}`: {_first_paragraph(type(sensors).__doc__)})"]
    return "\n".join(lines)


def _thresholds(thresholds) -> str:
    from shiplanding_env.landing import SuccessThresholds

    docs = attribute_docs(SuccessThresholds)
    rows = [f"| `{f.name}` | {_threshold_value(f.name, getattr(thresholds, f.name))} | "
            f"{cell(markdown(docs.get(f.name, '')))} |" for f in dataclasses.fields(thresholds)]
    return "| threshold | value | meaning |\n|---|---|---|\n" + "\n".join(rows)


def _world(world: dict) -> str | None:
    """The expression of ``shiplanding_env`` that gives the id's world arguments (``SEA_STATE_WORLD``,
    ``sensor_world()``, ``sensor_world(SEA_STATE_WORLD)``), if one does."""
    import shiplanding_env as se

    candidates = (("SEA_STATE_WORLD", se.SEA_STATE_WORLD), ("sensor_world()", se.sensor_world()),
                  ("sensor_world(SEA_STATE_WORLD)", se.sensor_world(se.SEA_STATE_WORLD)))
    for name, kwargs in candidates:
        if {k: value(v) for k, v in kwargs.items()} == {k: value(v) for k, v in world.items()}:
            return name
    return None


def _guide(kwargs: dict) -> tuple[str, str]:
    for key, wanted, page, title in GUIDES:
        if key is None or kwargs.get(key) in wanted:
            return page, title
    raise AssertionError("GUIDES ends with a catch-all")


def page_sections(page: str) -> dict[str, str]:
    """``{title: body}`` of a generated page's ``## Title`` sections, in order (for the tests)."""
    return docstring_sections(page)[1]


def env_page(env_id: str) -> str:
    """The Markdown page of one registered id."""
    from shiplanding_env.samplers import make_sampler

    spec = gym.spec(env_id)
    cls = _load(spec.entry_point)
    summary, sections = docstring_sections(cls.__doc__)
    kwargs = dict(spec.kwargs)
    world = {k: v for k, v in kwargs.items() if k not in ACTION_KEYS}
    env = gym.make(env_id)
    action_space, observation_space, unwrapped = env.action_space, env.observation_space, env.unwrapped
    env.close()
    guide, guide_title = _guide(kwargs)
    observation_name = kwargs.get("observation", "paper")

    out = [f"# {env_id}", "", GENERATED_NOTE.format(id=env_id, entry=spec.entry_point), ""]
    if world:
        out += [f"The landing task of `{cls.__name__}` in another world than ShipLanding-v0's: "
                f"[{guide_title}](../{guide}); what its registration changes is under "
                "[Registered arguments](#registered-arguments) and [Description](#description).", ""]
    else:
        out += [markdown(summary), ""]
    rows = [("Action Space", f"`{box(action_space)}`"),
            ("Observation Space", f"`Box({observation_space.shape[0]},)`, {observation_space.dtype} "
                                  f"(`observation=\"{observation_name}\"`)"),
            ("import", f"`gymnasium.make(\"{env_id}\")`"),
            ("vector env", f"`gymnasium.make_vec(\"{env_id}\", num_envs=N, "
                           "vectorization_mode=\"vector_entry_point\")`"),
            ("max_episode_steps", f"{spec.max_episode_steps}"),
            ("entry point", f"`{spec.entry_point}`"),
            ("vector entry point", f"`{spec.vector_entry_point}`")]
    if spec.reward_threshold is not None:
        rows.append(("reward_threshold", f"{spec.reward_threshold}"))
    rows.append(("guide", f"[{guide_title}](../{guide})"))
    out += ["| | |", "|---|---|", *(f"| {k} | {v} |" for k, v in rows), ""]

    out += ["## Registered arguments", ""]
    if kwargs:
        out += [f"`gymnasium.spec(\"{env_id}\").kwargs`, passed to `{cls.__name__}` (any of them can be "
                f"overridden in `gymnasium.make`):", "", "| argument | value |", "|---|---|"]
        out += [f"| `{k}` | `{cell(value(v))}` |" for k, v in kwargs.items()]
        named = _world(world) if world else None
        if named:
            out += ["", f"The world's arguments are `shiplanding_env.{named}`."]
    else:
        out += [f"None: `{cls.__name__}`'s defaults (the [Arguments](#arguments) below)."]
    out.append("")

    out += ["## Description", ""]
    if not world:
        out += [markdown(sections["Description"]), ""]
    else:
        out += _description(unwrapped, kwargs, world, (guide, guide_title), sections["Description"])

    out += ["## Action Space", "", f"This id: `{box(action_space)}`.", "",
            markdown(_action_section(sections["Action Space"], kwargs)), ""]

    out += ["## Observation Space", ""]
    if observation_name == "paper":
        out += [markdown(sections["Observation Space"]), ""]
    else:
        out += [_observation_section(observation_name, observation_space, unwrapped.sensors), ""]

    shared = "ShipLanding-v0's, which this id shares"
    out += ["## Rewards", ""]
    if "reward_weights" in kwargs:
        out += [f"Registered weights: `{value(kwargs['reward_weights'])}`; the terms, at ShipLanding-v0's "
                "weights:", ""]
    elif world:
        out += [f"{shared} (the weights of `RewardWeights()`):", ""]
    out += [markdown(sections["Rewards"]), ""]
    notes = _notes(unwrapped, "Rewards") if world else []
    if notes:
        out += ["In this world, from the docstrings of its parts:", "", *notes]

    sampler = unwrapped.scenario_sampler
    own = docstring_sections(inspect.getdoc(type(sampler)) or "")[1].get("Starting State")
    sampler_doc = markdown(own or inspect.cleandoc(type(sampler).__doc__ or ""))
    out += ["## Starting State", ""]
    if "scenario_sampler" not in kwargs:
        default = inspect.signature(cls).parameters["scenario_sampler"].default
        out += [markdown(sections["Starting State"]), "",
                f"`\"{default}\"` (`{type(make_sampler(default)).__name__}`): "
                f"{markdown(_first_paragraph(type(sampler).__doc__))}", "", sampler_doc, ""]
    else:
        registered = kwargs["scenario_sampler"]
        shown = f"\"{registered}\"" if isinstance(registered, str) else value(registered)
        out += [f"`reset()` draws from `scenario_sampler={shown}` (`{_shown(sampler)}`); "
                "`reset(options={\"scenario\": s})` uses `s` exactly.", "", sampler_doc, ""]
    if world:
        out += _notes(unwrapped, "Starting State", skip=type(sampler).__name__)
    if unwrapped.disturbance is not None:
        out += ["The disturbance starts its episode at each `reset()` (`Disturbance.reset`, parameters under "
                "[Disturbances](#disturbances)), drawing from a generator of its own spawned from the env's seed: "
                "the scenario drawn for a seed is the one drawn without it.", ""]

    thresholds = unwrapped.thresholds
    out += ["## Episode End", ""]
    if world:
        out += [f"{shared}:", ""]
    out += [markdown(sections["Episode End"]), ""]
    v0_steps = gym.spec(f"{PREFIX}-v0").max_episode_steps
    if spec.max_episode_steps != v0_steps:
        steps = spec.max_episode_steps
        out += [f"This id is truncated after its own `max_episode_steps`: {steps} steps = "
                f"{steps * unwrapped.control_period:g} s, not ShipLanding-v0's {v0_steps}.", ""]
    notes = _notes(unwrapped, "Episode End") if world else []
    if notes:
        out += ["In this world, from the docstrings of its parts:", "", *notes]
    registered_note = " (registered; the list above states ShipLanding-v0's)" if "thresholds" in kwargs else ""
    if getattr(unwrapped, "contact_judge", None) is not None:
        out += [f"Thresholds of this id{registered_note}; they give only `threshold_success`, as `success` is the "
                "contact phase's (`held` on the pad):", "", _thresholds(thresholds), ""]
    else:
        out += [f"Success thresholds of this id{registered_note}:", "", _thresholds(thresholds), ""]

    disturbance = unwrapped.disturbance
    if disturbance is not None:
        name = kwargs.get("disturbance")
        summary_line = markdown(_first_paragraph(type(disturbance).__doc__))
        registered = f"`disturbance=\"{name}\"`, " if isinstance(name, str) else ""
        out += ["## Disturbances", "", f"{registered}`{value(disturbance)}`: {summary_line}", ""]
        for part in getattr(disturbance, "parts", (disturbance,)):
            body = docstring_sections(inspect.getdoc(type(part)) or "")[0]
            out += [f"### {type(part).__name__}", "", f"`{value(part)}`", "", markdown(body), ""]

    out += ["## Arguments", "", f"`{cls.__name__}`'s arguments (this id's registered ones are "
            "[above](#registered-arguments)):", "", markdown(sections["Arguments"]), ""]
    if "Version History" in sections and not world:  # the docstring's history is ShipLanding-v0's world's
        out += ["## Version History", "", markdown(sections["Version History"]), ""]
    return "\n".join(out)


def index_page(ids: list[str]) -> str:
    """``envs/index.md``: the table of every id."""
    out = ["# Environments", "", '!!! note "Generated pages"',
           "    This page and the id pages are written at `mkdocs build` time by `docs/hooks/env_pages.py` from",
           "    `gymnasium.registry`, `gymnasium.spec(id)` and the env class docstrings; they are not kept in the",
           "    repository.", "",
           "Every registered id (`[i for i in gymnasium.registry if 'ShipLanding' in i]`), one page each:", "",
           "| id | action space | observation | registered arguments | max_episode_steps |", "|---|---|---|---|---|"]
    for env_id in ids:
        spec = gym.spec(env_id)
        env = gym.make(env_id)
        out.append(f"| [`{env_id}`]({env_id}.md) | `{box(env.action_space)}` | "
                   f"`Box({env.observation_space.shape[0]},)` (`{spec.kwargs.get('observation', 'paper')}`) | "
                   + (", ".join(f"`{k}`" for k in spec.kwargs) or "none") + f" | {spec.max_episode_steps} |")
        env.close()
    return "\n".join(out) + "\n"


@cache
def pages() -> dict[str, str]:
    """Every generated page, ``{path relative to docs/: Markdown}``: ``envs/index.md`` and one per id."""
    ids = registered_ids()
    return {f"{ENV_DIR}/index.md": index_page(ids), **{page_path(i): env_page(i) for i in ids}}


# --- the MkDocs events ------------------------------------------------------------------------------


def on_config(config):
    """Add the id pages to the nav, after ``envs/index.md``."""
    def visit(items) -> bool:
        for i, item in enumerate(items):
            if item == f"{ENV_DIR}/index.md":
                items[i + 1:i + 1] = [{env_id: page_path(env_id)} for env_id in registered_ids()]
                return True
            children = next(iter(item.values())) if isinstance(item, dict) else None
            if isinstance(children, list) and visit(children):
                return True
        return False

    if config["nav"] is not None and not visit(config["nav"]):
        raise ValueError(f"mkdocs.yml's nav must list {ENV_DIR}/index.md, after which the id pages go")
    return config


def on_files(files, config):
    from mkdocs.structure.files import File

    for path, content in pages().items():
        files.append(File.generated(config, path, content=content))
    return files
