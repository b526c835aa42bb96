"""Show files for the exhibit player: loaded and preflighted once per file, kept while unchanged.

A show is parsed (:func:`console.show.load_show`) and every flight preflighted
(:func:`console.show.preflight`) the first time it is played; later plays of the same file reuse
the result as long as the file's modification time and size are unchanged (an edited show is
loaded again at its next start). A file that fails raises :class:`ShowUnavailable` with the
loader's message (file, cue, key). The cache is shared by the players a supervisor builds, so
a player restart after a fault costs no reload. The preflight's flights are kept with it: the
runner flies them where a cue starts as planned (:meth:`LoadedShow.plans_from`), and a resume
finds where a cue ends from them.
"""

from __future__ import annotations

import dataclasses
import logging
import os
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from domepilot.console.errors import ConsoleError
from domepilot.console.exhibit.player import ShowUnavailable
from domepilot.console.runner.handover import EXACT, fits
from domepilot.console.show import load_show, preflight
from domepilot.console.show.model import Until
from domepilot.console.show.planning import plan_cue, start_pose
from domepilot.engine.camera import Pose
from domepilot.engine.errors import EngineError
from domepilot.engine.navstate import NavigationState
from domepilot.engine.profile import load_profile
from domepilot.engine.scene import Scene

log = logging.getLogger("exhibit")

_KEEP = 16  # distinct show files kept (a schedule names a handful)


@dataclass
class LoadedShow:
    """A parsed, preflighted show with its scene and profile; ``plans`` from the preflight."""

    path: Path
    show: Any                  # console.show.Show
    scene: Any                 # engine.scene.Scene at the show's time
    profile: Any               # engine.profile.Profile
    plans: list[Any]           # console.show.CuePlan per cue
    _ends: list[tuple[Pose, float]] = field(default_factory=list)

    def end_state(self, cue: int) -> tuple[Pose, float]:
        """Camera pose (world, m) and simulation time (TDB s) where cue ``cue`` ends when the
        show is flown from its start without navigation (as the preflight plans it).

        Simulation time moves at the show's ``time_rate`` through flights and timed stops; GO
        stops count as zero length (how long they waited is not known). A flight the preflight
        planned from the same pose at the same time is taken from it, not planned again.
        """
        show = self.show
        if not self._ends:
            pose, t = start_pose(show, self.scene), self.scene.t_tdb_s
        else:
            pose, t = self._ends[-1]
        while len(self._ends) <= cue:
            c = show.cues[len(self._ends)]
            scene = self.scene if t == self.scene.t_tdb_s else self.scene.at(t)
            k = len(self._ends)
            flight = self.plans[k].flight if k < len(self.plans) else None
            if flight is not None and fits(flight, c, show.curve, self.profile, pose, scene, EXACT):
                path = flight.path
            else:
                path = plan_cue(c, scene, pose, self.profile, show.curve)
            stop_s = c.stop.duration_s if c.stop.until is Until.DURATION else 0.0
            pose, t = path.end_pose, t + show.time_rate * (float(path.duration) + stop_s)
            self._ends.append((pose, t))
        return self._ends[cue]

    def plans_from(self, cue: int) -> list[Any]:
        """The preflight's plans of the show :meth:`from_cue` gives (cue ``cue`` on)."""
        return list(self.plans[max(int(cue), 0):])

    def from_cue(self, cue: int):
        """The show from cue ``cue`` on, starting where cue ``cue - 1`` ends (a resume).

        Cues are renumbered from 0; the caller adds ``cue`` back to the runner's cue index.
        """
        show = self.show
        if cue <= 0:
            return show
        pose, t = self.end_state(cue - 1)
        anchor = show.cues[cue - 1].target
        scene = self.scene if t == self.scene.t_tdb_s else self.scene.at(t)
        start = NavigationState.from_pose(pose, scene, anchor, "Root", t)
        cues = tuple(dataclasses.replace(c, index=i) for i, c in enumerate(show.cues[cue:]))
        return dataclasses.replace(show, cues=cues, start=start,
                                   time=t if t != self.scene.t_tdb_s else show.time)


class ShowCache:
    """Loaded shows by file; ``profile`` (name, path or Profile) overrides the shows' own."""

    def __init__(self, profile: Any = None) -> None:
        self.profile = profile
        self._items: OrderedDict[str, tuple[tuple[int, int], LoadedShow]] = OrderedDict()
        self.loads = 0  # files loaded and preflighted (for tests and the soak)

    def get(self, path: str | Path) -> LoadedShow:
        """The loaded show ``path``; ShowUnavailable (with the loader's message) if it fails."""
        p = Path(path)
        key = str(p.resolve())
        try:
            st = os.stat(p)
        except OSError as exc:
            raise ShowUnavailable(f"{p}: show file cannot be read ({exc.strerror or exc})") \
                from None
        stamp = (st.st_mtime_ns, st.st_size)
        hit = self._items.get(key)
        if hit is not None and hit[0] == stamp:
            self._items.move_to_end(key)
            return hit[1]
        loaded = self._load(p)
        self._items[key] = (stamp, loaded)
        self._items.move_to_end(key)
        while len(self._items) > _KEEP:
            self._items.popitem(last=False)
        return loaded

    def _load(self, p: Path) -> LoadedShow:
        try:
            show = load_show(p)
            profile = load_profile(self.profile if self.profile is not None else show.profile)
            scene = Scene.default(at=show.time)
            plans = preflight(show, scene, profile)
        except (ConsoleError, EngineError) as exc:
            # The message is the cause's own (it names the file, cue and key); the cause stays
            # attached for a caller that wants its parts.
            raise ShowUnavailable(str(exc)) from exc
        self.loads += 1
        log.info("loaded %s: %d cues, planned flights %.1f s", p, len(show.cues),
                 sum(pl.duration_s for pl in plans))
        return LoadedShow(p, show, scene, profile, plans)
