"""One rule for every file a user hands domepilot: read it, parse it, bound it.

``read_text`` opens regular files only (a FIFO, ``/dev/zero`` or a terminal would block or never
end), at most :data:`~domepilot.limits.MAX_TEXT_FILE_BYTES`, UTF-8 with or without a byte-order
mark. ``load_toml`` / ``load_json`` parse that text and ``check_tree`` bounds what came out:
nesting depth, integers and floats (finite, within :data:`~domepilot.limits.MAX_ABS_NUMBER`), so
no reader meets a RecursionError, an OverflowError or a NaN further on. Every error comes from the
caller's ``error(path_or_source, message)`` factory, so each package raises its own exception type
with the same words. Imports nothing of the project but :mod:`domepilot.limits`.
"""

from __future__ import annotations

import json
import math
import os
import re
import stat
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

from domepilot.limits import (
    MAX_ABS_NUMBER,
    MAX_INT_DIGITS,
    MAX_NESTING_DEPTH,
    MAX_TEXT_FILE_BYTES,
)

ErrorFactory = Callable[[Any, str], Exception]
LineErrorFactory = Callable[[Any, str, "int | None"], Exception]
"""``error(source, message, line)``: for text that does not parse, with the line (from 1) or None."""
BOM = "\ufeff"


class UserFileError(ValueError):
    """The default error: ``"path: message"``."""


def _default_error(where: Any, message: str) -> Exception:
    return UserFileError(f"{where}: {message}")


def not_utf8_problem(raw: bytes) -> str | None:
    """None when ``raw`` is UTF-8 text; else what the file seems to be, for an error message."""
    try:
        raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
            return "is UTF-16 text; save it as UTF-8"
        if b"\x00" in raw[:4096]:
            return "is not a text file (it holds binary data)"
        return f"is not UTF-8 text (byte {exc.start} is not UTF-8); save it as UTF-8"
    return None


def _file_type(mode: int) -> str:
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def _size(n: int) -> str:
    return f"{n / (1024 * 1024):.0f} MiB" if n >= 1024 * 1024 else f"{n} bytes"


def read_bytes(path: str | Path, kind: str = "a file", missing: str = "no such file",
               error: ErrorFactory = _default_error, max_bytes: int = MAX_TEXT_FILE_BYTES) -> bytes:
    """The bytes of the regular file ``path`` (for formats that may be binary).

    Raises ``error(path, message)`` where it is a folder (``not {kind}``), missing (``missing``),
    not a regular file (a FIFO or device: opened without blocking and refused), larger than
    ``max_bytes`` or unreadable (the OS's reason)."""
    p = Path(path)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(p, flags)
    except FileNotFoundError:
        raise error(p, missing) from None
    except IsADirectoryError:
        raise error(p, f"is a folder, not {kind}") from None
    except OSError as exc:
        raise error(p, f"cannot be read: {exc.strerror or exc}") from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise error(p, f"is a folder, not {kind}")
        if not stat.S_ISREG(st.st_mode):
            raise error(p, f"is {_file_type(st.st_mode)}, not {kind} (only regular files are read)")
        if st.st_size > max_bytes:
            raise error(p, f"is {st.st_size:,} bytes; a file may be at most {_size(max_bytes)}")
        chunks: list[bytes] = []
        total = 0
        while True:
            try:
                chunk = os.read(fd, 1 << 20)
            except OSError as exc:
                raise error(p, f"cannot be read: {exc.strerror or exc}") from None
            if not chunk:
                break
            total += len(chunk)
            if total > max_bytes:   # grew while being read
                raise error(p, f"is over {max_bytes:,} bytes; a file may be at most {_size(max_bytes)}")
            chunks.append(chunk)
    finally:
        os.close(fd)
    return b"".join(chunks)


def read_text(path: str | Path, kind: str = "a file", missing: str = "no such file", not_text_hint: str = "",
              error: ErrorFactory = _default_error, max_bytes: int = MAX_TEXT_FILE_BYTES) -> str:
    """The UTF-8 text of the regular file ``path`` (a leading byte-order mark dropped): the
    :func:`read_bytes` rule, then ``error(path, ...)`` naming what the bytes seem to be (and
    ``not_text_hint``) when they are not UTF-8."""
    raw = read_bytes(path, kind, missing, error, max_bytes)
    problem = not_utf8_problem(raw)
    if problem:
        raise error(Path(path), problem + (f" ({not_text_hint})" if not_text_hint else ""))
    text = raw.decode("utf-8")
    return text[1:] if text.startswith(BOM) else text


# -- parsing and bounding ---------------------------------------------------------------------------

class _BigInt(int):
    """A JSON/Lua integer literal with more than MAX_INT_DIGITS digits, kept for check_tree to name."""

    digits: int


def json_int(token: str) -> int:
    digits = len(token.lstrip("-"))
    if digits > MAX_INT_DIGITS:
        big = _BigInt(0)
        big.digits = digits
        return big
    return int(token)


def _json_constant(token: str) -> float:
    return float(token)   # NaN, Infinity, -Infinity: check_tree refuses them with the key


def _key_path(parts: tuple[Any, ...]) -> str:
    out = ""
    for part in parts:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out or "the top level"


def number_problem(value: Any) -> str | None:
    """What is wrong with a number from a user file (None when it is fine or not a number)."""
    if isinstance(value, bool):
        return None
    if isinstance(value, _BigInt):
        return f"is an integer of {value.digits} digits (at most {MAX_INT_DIGITS})"
    if isinstance(value, int):
        if abs(value) > MAX_ABS_NUMBER:
            return f"is an integer of {len(str(abs(value)))} digits (at most {MAX_ABS_NUMBER:g} in magnitude)"
        return None
    if isinstance(value, float):
        if not math.isfinite(value):
            return f"must be a finite number, got {value!r}"
        if abs(value) > MAX_ABS_NUMBER:
            return f"must be at most {MAX_ABS_NUMBER:g} in magnitude, got {value!r}"
    return None


def check_tree(data: Any, source: Any, error: ErrorFactory = _default_error,
               max_depth: int = MAX_NESTING_DEPTH) -> Any:
    """``data`` unchanged when it nests at most ``max_depth`` deep and every number in it is
    finite and within bounds; else ``error(source, "KEY: problem")``. Iterative: any depth is safe."""
    stack: list[tuple[Any, tuple[Any, ...]]] = [(data, ())]
    while stack:
        value, parts = stack.pop()
        if isinstance(value, (dict, list)):
            if len(parts) >= max_depth:
                raise error(source, f"{_key_path(parts)}: nested more than {max_depth} tables/arrays deep")
            items = value.items() if isinstance(value, dict) else enumerate(value)
            stack.extend((v, parts + (k,)) for k, v in items)
            continue
        problem = number_problem(value)
        if problem:
            raise error(source, f"{_key_path(parts)}: {problem}")
    return data


def _too_deep(source: Any, error: ErrorFactory) -> Exception:
    return error(source, f"nested more than {MAX_NESTING_DEPTH} tables/arrays deep")


_TOML_AT_LINE = re.compile(r"\(at line (\d+), column \d+\)$")


def toml_error_line(exc: tomllib.TOMLDecodeError, text: str) -> int | None:
    """The line (from 1) of ``text`` that tomllib's error names, or None.

    Python 3.14's tomllib keeps it in ``lineno``; before that it is only in the message, which
    ends ``(at line N, column M)`` or ``(at end of document)`` (the last line). This is the one
    place that reads it there."""
    lineno = getattr(exc, "lineno", None)
    if isinstance(lineno, int):
        return lineno
    message = str(exc)
    m = _TOML_AT_LINE.search(message)
    if m:
        return int(m.group(1))
    if message.endswith("(at end of document)"):
        return text.count("\n") + 1
    return None


def load_toml(text: str, source: Any, error: ErrorFactory = _default_error, *,
              syntax_error: LineErrorFactory | None = None) -> dict[str, Any]:
    """TOML ``text`` as a table, bounded by :func:`check_tree`; ``error(source, ...)`` when it is not
    valid TOML (tomllib's message, with its line) or out of bounds. ``syntax_error(source, message,
    line)``, where given, is used instead for text tomllib cannot parse, with the line it names
    (:func:`toml_error_line`), so a caller need not read the line out of the message."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        message = f"not valid TOML: {exc}"
        if syntax_error is not None:
            raise syntax_error(source, message, toml_error_line(exc, text)) from None
        raise error(source, message) from None
    except RecursionError:
        raise _too_deep(source, error) from None
    except ValueError as exc:   # an integer literal beyond Python's digit limit
        raise error(source, f"not valid TOML: {exc}") from None
    return check_tree(data, source, error)


def load_json(text: str, source: Any, error: ErrorFactory = _default_error, first_line: int = 1) -> Any:
    """JSON ``text`` as data, bounded by :func:`check_tree`; ``error(source, ...)`` when it is not
    valid JSON (``source:LINE``, counting from ``first_line``) or out of bounds."""
    try:
        data = json.loads(text, parse_int=json_int, parse_constant=_json_constant)
    except json.JSONDecodeError as exc:
        raise error(f"{source}:{first_line - 1 + exc.lineno}", f"not valid JSON ({exc.msg}, column {exc.colno})") from None
    except RecursionError:
        raise _too_deep(source, error) from None
    except ValueError as exc:
        raise error(source, f"not valid JSON: {exc}") from None
    return check_tree(data, source, error)
