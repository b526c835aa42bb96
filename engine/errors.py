"""The engine's exception tree: every error a user can cause derives from :class:`EngineError`.

Messages say what is wrong, where (file, instruction, key), and what to do next. The CLI turns an
error with ``exit_status == 2`` (bad input) into exit status 2 with the message and no traceback.
"""

from __future__ import annotations

from typing import Any


class EngineError(Exception):
    """Base of every engine error. ``exit_status`` is 2 for bad input, 1 for other failures."""

    exit_status: int = 2


class LocatedError(EngineError):
    """An error in one value of a user's input, in parts: ``where`` names the file, source or
    value the caller gave (may be empty), ``key`` the key within it (may be empty) and ``detail``
    what is wrong (``"must be a positive number of seconds, got -3"``).

    A caller that reports the error under its own file and key builds its error from ``key`` and
    ``detail`` (``ShowFileError(file, exc.detail, key=...) from exc``), never from the message.
    Each subclass joins the parts as its messages have always read (:meth:`join`).
    """

    def __init__(self, where: str, detail: str, *, key: str = "") -> None:
        self.where, self.key, self.detail = where, key, detail
        super().__init__(self.join(where, key, detail))

    @property
    def location(self) -> str:
        """The message without the detail: ``where`` and ``key`` joined (may be empty)."""
        return self.join(self.where, self.key, "")

    @classmethod
    def join(cls, where: str, key: str, detail: str) -> str:
        """The message: ``"where: key: detail"``, empty parts left out."""
        return ": ".join(part for part in (where, key, detail) if part)

    def __reduce__(self) -> tuple[Any, ...]:
        # The default pickles ``args`` (the message) and calls cls(message); a Dask worker's error
        # must arrive with its parts.
        return (_rebuild, (type(self), self.where, self.detail, self.key))


def _rebuild(cls: type[LocatedError], where: str, detail: str, key: str) -> LocatedError:
    return cls(where, detail, key=key)


class TimeFormatError(LocatedError):
    """A simulation time could not be read (expects ISO-8601 UTC or J2000 TDB seconds). ``where``
    is what the caller called the value (``"time"``, ``"--at"``)."""


class EphemerisRangeError(EngineError):
    """A time lies outside the range an ephemeris or model covers."""


class SceneError(EngineError):
    """A scene (or scene file) is inconsistent: duplicate ids, unknown parents, bad values."""


class NodeNotFoundError(SceneError):
    """A node identifier or display name is not in the scene; the message names close matches."""

    def __init__(self, name: str, suggestions: list[str], where: str = "") -> None:
        self.name, self.suggestions, self.where = name, suggestions, where
        hint = f"; did you mean {', '.join(repr(s) for s in suggestions)}?" if suggestions else ""
        self.detail = f"unknown node {name!r}{hint}"
        """The message without ``where``, for callers that report it under their own key."""
        super().__init__(f"{where}: {self.detail}" if where else self.detail)

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (self.name, self.suggestions, self.where))


class NavigationStateError(LocatedError):
    """A navigation state is malformed (missing anchor, bad vector, unknown reference frame).
    ``where`` names the state (``"navigation state"``, ``"spec.json: StartState"``), ``key`` its
    key (``"Position"``); the message is ``"where.key: detail"``."""

    @classmethod
    def join(cls, where: str, key: str, detail: str) -> str:
        head = f"{where}.{key}" if where and key else where or key
        return f"{head}: {detail}" if head and detail else head or detail


class SpecError(LocatedError):
    """A path specification is invalid. ``where`` is the source (the file name or ``"spec"``),
    ``key`` the key path in it (``"Instructions[1].Duration"``): ``"spec.json:
    Instructions[1].Duration: must be a positive number of seconds, got -3"``."""


class BehaviorParamError(SpecError):
    """A stop behaviour is unknown or one of its parameters is invalid. ``where`` is what the
    caller called the stop (``"stop"``), ``key`` the parameter (``"period_s"``, empty for the
    behaviour's name): ``"stop: key 'period_s': must be positive, got -1"``.
    ``suggestion`` is the closest known behaviour name for an unknown one (or None)."""

    def __init__(self, where: str, detail: str, *, key: str = "", suggestion: str | None = None) -> None:
        self.suggestion = suggestion
        super().__init__(where, detail, key=key)

    @classmethod
    def join(cls, where: str, key: str, detail: str) -> str:
        return super().join(where, f"key {key!r}" if key else "", detail)

    def __reduce__(self) -> tuple[Any, ...]:
        return (_rebuild_behavior, (self.where, self.detail, self.key, self.suggestion))


def _rebuild_behavior(where: str, detail: str, key: str, suggestion: str | None) -> BehaviorParamError:
    return BehaviorParamError(where, detail, key=key, suggestion=suggestion)


class ProfileError(EngineError):
    """A display profile file is missing or invalid (names the file and the key)."""


class PathError(EngineError):
    """A path could not be built (e.g. start and end coincide with no orientation change)."""

    exit_status = 1


class CollisionError(PathError):
    """No construction keeps a flight clear of a body (names the segment, the body and the
    shortfall). ``path`` is the best flight found, for study (``plan --allow-collision``)."""

    def __init__(self, message: str, path: Any = None) -> None:   # an engine.path.Path
        super().__init__(message)
        self.path = path


class RenderError(EngineError):
    """Rendering failed: no OpenGL backend, or an output that cannot be written."""

    exit_status = 1


class RenderSettingsError(RenderError):
    """A render setting is out of range or of the wrong kind (bad input: exit status 2)."""

    exit_status = 2


class MissingExtraError(EngineError):
    """An optional feature's package is not installed; the message names the extra to install."""

    exit_status = 1
