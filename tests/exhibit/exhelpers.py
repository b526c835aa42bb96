"""Fake-clock driver and supervisor builder for the exhibit tests (and nothing else)."""

from __future__ import annotations

import datetime as dt
from pathlib import Path

from domepilot.console.exhibit.clock import FakeClock
from domepilot.console.exhibit.schedule import load_schedule
from domepilot.console.exhibit.simulate import SimShow, SimulatedPlayer
from domepilot.console.exhibit.supervisor import Supervisor

UTC = dt.UTC

#: The part of a schedule most tests share: the idle orbit of the Earth and quiet hours from
#: 18:00 to 09:00 (``quiet`` adds keys to that quiet entry).
_IDLE_AND_QUIET = """
[idle]
behavior = "orbit"
options = { target = "Earth", period_s = 600 }
[[quiet]]
from = "18:00"
until = "09:00"
"""


def schedule_text(timezone: str, shows: str, quiet: str = "") -> str:
    """A schedule's TOML: ``timezone``, the shared idle and quiet hours, then ``shows``."""
    return f'\ntimezone = "{timezone}"' + _IDLE_AND_QUIET + (quiet + "\n" if quiet else "") + shows.lstrip("\n")


def drive(sup: Supervisor, clock: FakeClock, seconds: float, step_s: float = 1.0) -> None:
    """Step the supervisor for ``seconds`` of fake time."""
    end = clock.t_s + seconds
    while clock.t_s < end:
        sup.step()
        clock.advance(step_s)


def make(path: Path, start: dt.datetime, state_dir: Path, *, show=SimShow(3, 60.0),
         health_every_s: float = 3600.0, **kw):
    """A supervisor on a fake clock with simulated players (kept in ``players``)."""
    schedule = load_schedule(path)
    clock = FakeClock(start)
    players: list[SimulatedPlayer] = []

    def factory() -> SimulatedPlayer:
        p = SimulatedPlayer(default=show)
        players.append(p)
        return p

    sup = Supervisor(schedule, factory, clock, state_dir, health_every_s=health_every_s, **kw)
    return sup, clock, players
