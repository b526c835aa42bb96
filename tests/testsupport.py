"""Helpers shared by the tests: missing system parts and waiting for a condition.

``missing(reason)`` skips a test on a developer machine without the part (OpenGL, Xvfb, OSMesa)
but FAILS it under CI (``CI=true``), where ``./dev`` installs every system package the suite
needs: a renderer that silently stopped being tested is a defect, not a skip.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from typing import NoReturn, TypeVar

import pytest

T = TypeVar("T")


def in_ci() -> bool:
    """True when the suite runs in CI (``CI=true``, as CI services set it)."""
    return os.environ.get("CI", "").lower() == "true"


def missing(reason: str) -> NoReturn:
    """Skip (developer machine) or fail (CI) because a system part the test needs is missing."""
    if in_ci():
        pytest.fail(f"{reason} (CI=true: the set-up must install it; a skip would hide the test)")
    pytest.skip(reason)


def wait_until(condition: Callable[[], T | None], timeout_s: float = 30.0, interval_s: float = 0.02,
               alive: Callable[[], bool] | None = None) -> T | None:
    """Poll ``condition()`` until it returns a truthy value (returned) or ``timeout_s`` passes (None).

    ``alive`` (optional) is checked between polls; when it says False, the wait ends early
    (returning None) so a crashed process fails the test at once instead of after the timeout.
    """
    deadline = time.monotonic() + timeout_s
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() >= deadline or (alive is not None and not alive()):
            return None
        time.sleep(interval_s)


class FakeClock:
    """A monotonic clock (s) that moves only when told: ``clock()`` reads it, ``advance(dt_s)`` moves it.

    Hand it to a CommandStream and its controllers (``clock=``) so lockout and debounce windows
    are crossed by ``advance`` instead of real sleeps that a loaded machine can overrun.
    """

    def __init__(self, start_s: float = 1000.0) -> None:
        self.now_s = start_s

    def __call__(self) -> float:
        return self.now_s

    def advance(self, dt_s: float) -> None:
        self.now_s += dt_s

    def sleep(self, dt_s: float) -> None:
        """What a pacer that sleeps on the clock it reads does: the time passes at once."""
        self.now_s += dt_s
