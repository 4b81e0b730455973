"""The hulls the sea-state and weather worlds can put the landing pad on: their RAO tables and deck geometry.

Each hull's table is computed offline with Capytaine by ``tools/compute_raos.py --hull NAME`` and shipped in
``shiplanding_env/data``; ``docs/hull.md`` gives the hulls' hydrostatics, natural periods, the mesh checks and
the sea states in which each is a credible platform. This module only names them (no numba, no Capytaine).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

DATA = Path(__file__).resolve().parent / "data"


@dataclass(frozen=True)
class Hull:
    """A shipped hull: ``hull_id`` (its RAO table's), the table's file in ``shiplanding_env/data``, and where the
    pad is: ``deck_height`` m above the hull's centre of rotation (the CoG, on the waterline) along the deck
    normal, on a deck disc of ``deck_radius`` with the pad of ``pad_radius`` at its centre. ``sea_states``: the
    WMO codes in which the hull is a credible landing platform (``docs/hull.md``)."""

    name: str
    hull_id: str
    table_file: str
    deck_height: float
    deck_radius: float
    pad_radius: float
    sea_states: tuple[int, ...]
    description: str

    @property
    def table(self) -> Path:
        return DATA / self.table_file


HULLS = {
    "usv4": Hull("usv4", "usv_box_L4.0_B3.0_T0.40", "usv_box_rao.npz", deck_height=0.40, deck_radius=1.5,
                 pad_radius=0.5, sea_states=(2, 3, 4),
                 description="4 m x 3 m box-barge USV, 0.40 m draft; the pad on its deck, 0.40 m above the waterline"),
    "workboat12": Hull("workboat12", "workboat_box_L12.0_B4.0_T0.60", "workboat_box_rao.npz", deck_height=1.2,
                       deck_radius=2.0, pad_radius=0.5, sea_states=(2, 3, 4, 5),
                       description="12 m x 4 m box hull with a survey/patrol workboat's main dimensions, 0.60 m "
                                   "draft; the pad on its aft deck, 1.2 m above the waterline"),
}
"""The shipped hulls by name, smallest first (``SeaStateSampler(hull=...)``, ``WeatherSampler(hull=...)``)."""

DEFAULT_HULL = "usv4"


def hull(name) -> Hull:
    """The shipped hull called ``name`` (a key of :data:`HULLS`); ValueError naming it otherwise."""
    if not isinstance(name, str) or name not in HULLS:
        raise ValueError(f"hull must be one of {sorted(HULLS)} (the shipped hulls, docs/hull.md), got {name!r}")
    return HULLS[name]


def shipped_table(hull_id: str) -> Path | None:
    """The shipped table of the hull with this ``hull_id``, or None."""
    for entry in HULLS.values():
        if entry.hull_id == hull_id:
            return entry.table
    return None
