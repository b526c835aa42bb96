"""The narrow interface the supervisor drives: something that plays one show at a time.

The show runner (with its renderer) is adapted to this protocol; tests and the soak use the
timeline-only :class:`console.exhibit.simulate.SimulatedPlayer`. Every method may raise: the
supervisor treats any exception as a fault of the player part, closes it and builds a new one
with backoff. Times are the supervisor clock's monotonic seconds.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from domepilot.console.errors import ShowUnavailable  # noqa: F401  (the exhibit modules import it from here)
from domepilot.console.exhibit.schedule import IdleBehaviour
from domepilot.devices.commands import CommandKind


@dataclass(frozen=True)
class PartReport:
    """A part inside the player (``renderer``) failed (``event="fault"``, with the message) or
    came back (``"recovered"``); the supervisor counts these under the part's name."""

    part: str
    event: str
    message: str = ""


@dataclass(frozen=True)
class PlayerStatus:
    """The player after a tick.

    ``activity``: ``show`` (a show is loaded and not finished), ``idle`` (the idle behaviour),
    ``dark``. ``state`` is the runner state name (``playing``, ``standby`` ...), ``cue_index``
    the cue reached (0-based) and ``waiting_for_go`` True at a stop that waits for GO.
    ``parts``: faults and recoveries of the player's own parts since the last tick; ``down``:
    the parts that are down now, waiting for their restart (the show goes on without them), and
    the outputs the output layer is reopening, by their labels (``window:0``).
    ``passed``: the controller states (``devices.commands.STATE_NAMES``, with the cue index)
    the show went through since the last tick, in order, the last one the state now; a flight
    shorter than a tick goes standby -> flying -> standby between two ticks, and a box that
    presses GO on entering standby must see it leave. Empty: ``state`` is all there is to tell.
    """

    activity: str
    state: str = ""
    cue_index: int | None = None
    waiting_for_go: bool = False
    finished: bool = False
    parts: tuple[PartReport, ...] = ()
    down: tuple[str, ...] = ()
    passed: tuple[tuple[str, int | None], ...] = ()


class ShowPlayer(Protocol):
    """A show player (runner + renderer) driven by the supervisor's clock."""

    def start_show(self, show: Path, now_s: float, *, from_cue: int = 0) -> None:
        """Load ``show`` and start it at cue ``from_cue`` (resume after a fault): the start
        is the GO of its first cue. ShowUnavailable when the file cannot be played."""

    def start_idle(self, idle: IdleBehaviour, now_s: float) -> None:
        """Run the between-shows behaviour (a looping show or a named behaviour)."""

    def go_dark(self, now_s: float, *, still: Any = None) -> None:
        """Black dome: quiet hours. ``still``: the schedule's quiet-hours image ((H, W, 3)
        uint8, console.exhibit.quiet) shown instead of black once the picture has faded out."""

    def command(self, kind: CommandKind, now_s: float) -> None:
        """An operator (or auto-GO) command for the show in progress."""

    def tick(self, now_s: float) -> PlayerStatus:
        """Advance to ``now_s`` (render a frame when due) and report."""

    def close(self) -> None:
        """Release the renderer and files; safe to call twice."""
