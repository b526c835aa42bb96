"""Esc as a guarded STOP: the first Esc arms, a second within 2 s stops.

Esc is STOP in the terminal where ``play`` runs and in the rehearsal window (Space GO, P pause,
Esc stop), but it is also the key a hand lands on by reflex, and presentation clickers send it on
their start/stop button. A STOP from Esc therefore needs a second Esc within
:data:`CONFIRM_S`: the first one is held back, logged as a ``confirm`` event and shown to the
operator ("press Esc again within 2 s to stop"); the second stops. Other STOP inputs (X on the
keyboard, a box's stop button) stop at once.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

from domepilot.devices.commands import CommandKind

CONFIRM_S = 2.0
#: The inputs whose STOP needs the second press (devices key names, as in the mappings).
GUARDED_INPUTS = frozenset({"key:escape"})
PROMPT = "press Esc again within {s:g} s to stop"


class EscapeGuard:
    """Holds back the first STOP from Esc; ``clock`` (s) is the command stream's clock.

    :meth:`admit` says whether a command goes to the runner; :attr:`prompt` is the text to show
    while a first Esc waits for its second (None otherwise). ``events`` (an EventLog) gets one
    ``confirm`` event per first Esc, with the source, the input and ``within_s``; ``stamp``
    is the log's clock where it is not ``clock``.
    """

    def __init__(self, clock: Callable[[], float], events: Any = None, *,
                 confirm_s: float = CONFIRM_S, inputs: Iterable[str] = GUARDED_INPUTS,
                 stamp: Callable[[], float] | None = None) -> None:
        self.clock = clock
        self.events = events
        self.stamp = stamp or clock         # the event log's clock (rehearse: the show clock)
        self.confirm_s = float(confirm_s)
        self.inputs = frozenset(inputs)
        self._armed_s: float | None = None

    def admit(self, command: Any) -> bool:
        """True when ``command`` (kind, source, input) goes on to the runner."""
        if command.kind is not CommandKind.STOP or command.input not in self.inputs:
            return True
        now = self.clock()
        if self._armed_s is not None and now - self._armed_s <= self.confirm_s:
            self._armed_s = None
            return True
        self._armed_s = now
        if self.events is not None:
            self.events.write("confirm", self.stamp(), command="stop", source=command.source,
                              input=command.input, within_s=self.confirm_s, reason=self.text)
        return False

    def filter(self, commands: Iterable[Any]) -> list[Any]:
        """The commands that go on, in order."""
        return [c for c in commands if self.admit(c)]

    @property
    def armed(self) -> bool:
        """A first Esc is waiting for its second."""
        return self._armed_s is not None and self.clock() - self._armed_s <= self.confirm_s

    @property
    def text(self) -> str:
        """What the operator is told after a first Esc."""
        return PROMPT.format(s=self.confirm_s)

    @property
    def prompt(self) -> str | None:
        """:attr:`text` while armed, else None."""
        return self.text if self.armed else None
