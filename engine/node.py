"""Scene nodes: identity, tags, bounding sphere and the position model relative to the parent."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from domepilot.engine.motion import PositionModel

KINDS = ("barycenter", "star", "planet", "dwarf_planet", "moon", "asteroid", "spacecraft",
         "surface_site", "galaxy", "region", "point")


@dataclass(frozen=True)
class Node:
    """One node of the scene graph.

    ``id`` is case-sensitive without spaces (OpenSpace's identifier where OpenSpace has the
    object); ``name`` is the display name; ``radius_m`` the bounding-sphere radius in metres;
    ``model`` gives the position relative to ``parent`` (ICRF axes, m). ``valid_from_tdb_s``
    (J2000 TDB seconds) is the first instant the node exists or its model holds.
    """

    id: str
    name: str
    parent: str | None
    kind: str
    tags: tuple[str, ...]
    radius_m: float
    model: PositionModel = field(repr=False, compare=False)
    color_rgb: tuple[float, float, float] = (0.7, 0.7, 0.7)
    valid_from_tdb_s: float | None = None

    def to_json(self) -> dict[str, Any]:
        """The node's static description (no position)."""
        return {"id": self.id, "name": self.name, "parent": self.parent, "kind": self.kind,
                "tags": list(self.tags), "radius": self.radius_m}
