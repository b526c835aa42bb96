"""Errors for reading and writing other programs' camera files."""

from __future__ import annotations

from typing import Any

from domepilot.engine.errors import EngineError


class FormatError(EngineError):
    """A camera file (recording, camera path, track, profile, Lua table) is malformed.

    The message names the file and the line (and the column for Lua text) and what is wrong.
    """


class ExtentError(FormatError):
    """A navigation state's value is out of all proportion (a slipped exponent): ``key`` names
    it (``Position``, ``Yaw``, ``Pitch``) and ``detail`` says what is wrong, for callers that
    report it under their own file and key."""

    def __init__(self, where: str, key: str, detail: str) -> None:
        self.where, self.key, self.detail = where, key, detail
        super().__init__(f"{where}: key {key!r}: {detail}")

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (self.where, self.key, self.detail))


class LuaTableError(FormatError):
    """Lua-table text could not be read: a syntax error, or something that is not plain data."""

    def __init__(self, source: str, line: int, column: int, message: str) -> None:
        self.source, self.line, self.column, self.detail = source, line, column, message
        super().__init__(f"{self.location}: {message}")

    @property
    def location(self) -> str:
        """``"source:line:column"``, the message without the detail."""
        return f"{self.source}:{self.line}:{self.column}"

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (self.source, self.line, self.column, self.detail))
