"""Read Lua table constructors as plain data, never running them.

OpenSpace prints navigation states as Lua tables (``openspace.navigation.getNavigationState()``)::

    { Anchor = "Earth", Position = { 1.0E7, 2.0, 3.0 }, Pitch = 0.1, }  -- a comment

This reader accepts the data subset of Lua 5.4's grammar (reference manual sec. 3.1, 3.4.9):
table constructors (``Name = v``, ``["key"] = v`` and positional fields, separated by ``,`` or
``;``, trailing separator allowed), strings ('', "" with every escape of sec. 3.1, and long
brackets ``[[...]]``, ``[==[...]==]``), numbers (decimal and hexadecimal, with exponents, unary
minus), ``true``, ``false``, ``nil``, comments (``--`` and ``--[[ ]]``), and an optional leading
``return``. Anything else — a name, a call such as ``os.execute("...")``, an operator — is a
syntax error that names the line and column; nothing is ever evaluated.

Tables come back as ``dict`` (named keys) or ``list`` (only positional fields, 1..n); a mixed
table is a ``dict`` whose positional entries have integer keys 1, 2, ...
"""

from __future__ import annotations

import re
from typing import Any

from domepilot.engine.formats.errors import LuaTableError
from domepilot.limits import MAX_INT_DIGITS, MAX_NESTING_DEPTH

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_DEC = re.compile(r"(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_HEX = re.compile(r"0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)(?:[pP][+-]?\d+)?")
_KEYWORDS = {"true": True, "false": False, "nil": None}
_ESCAPES = {"a": "\a", "b": "\b", "f": "\f", "n": "\n", "r": "\r", "t": "\t", "v": "\v",
            "\\": "\\", '"': '"', "'": "'", "\n": "\n"}


class _Parser:
    def __init__(self, text: str, source: str) -> None:
        self.text = text
        self.source = source
        self.pos = 0
        self.depth = 0   # tables open around the current position

    # -- positions and errors ---------------------------------------------------------------

    def where(self, pos: int | None = None) -> tuple[int, int]:
        pos = self.pos if pos is None else pos
        line = self.text.count("\n", 0, pos) + 1
        col = pos - (self.text.rfind("\n", 0, pos) + 1) + 1
        return line, col

    def error(self, message: str, pos: int | None = None) -> LuaTableError:
        line, col = self.where(pos)
        return LuaTableError(self.source, line, col, message)

    def describe(self) -> str:
        if self.pos >= len(self.text):
            return "the end of the text"
        m = _NAME.match(self.text, self.pos)
        if m:
            return f"the name {m.group()!r}"
        return f"{self.text[self.pos]!r}"

    # -- lexical ----------------------------------------------------------------------------

    def long_bracket_level(self, pos: int) -> int | None:
        """Level of a long bracket ``[==[`` opening at ``pos``, or None."""
        m = re.compile(r"\[(=*)\[").match(self.text, pos)
        return len(m.group(1)) if m else None

    def read_long_bracket(self, what: str) -> str:
        start = self.pos
        level = self.long_bracket_level(self.pos)
        assert level is not None
        self.pos += level + 2
        close = "]" + "=" * level + "]"
        end = self.text.find(close, self.pos)
        if end < 0:
            raise self.error(f"unfinished long {what} (no closing {close!r})", start)
        body = self.text[self.pos:end]
        self.pos = end + len(close)
        # A newline right after the opening bracket is not part of the string (sec. 3.1).
        if body.startswith("\r\n"):
            body = body[2:]
        elif body.startswith("\n"):
            body = body[1:]
        return body

    def skip(self) -> None:
        """Skip white space and comments."""
        text = self.text
        while self.pos < len(text):
            c = text[self.pos]
            if c in " \t\r\n\f\v":
                self.pos += 1
            elif text.startswith("--", self.pos):
                self.pos += 2
                if self.long_bracket_level(self.pos) is not None:
                    self.read_long_bracket("comment")
                else:
                    nl = text.find("\n", self.pos)
                    self.pos = len(text) if nl < 0 else nl + 1
            else:
                break

    def peek(self) -> str:
        self.skip()
        return self.text[self.pos] if self.pos < len(self.text) else ""

    def expect(self, char: str, context: str) -> None:
        if self.peek() != char:
            raise self.error(f"expected {char!r} {context}, found {self.describe()}")
        self.pos += 1

    # -- values -----------------------------------------------------------------------------

    def value(self) -> Any:
        c = self.peek()
        start = self.pos
        if c == "{":
            return self.table()
        if c in "\"'":
            return self.string()
        if c == "[" and self.long_bracket_level(self.pos) is not None:
            return self.read_long_bracket("string")
        if c == "-" or c == "." or c.isdigit():
            return self.number()
        m = _NAME.match(self.text, self.pos)
        if m and m.group() in _KEYWORDS:
            self.pos = m.end()
            return _KEYWORDS[m.group()]
        if m:
            raise self.error(f"expected a value (string, number, true, false, nil or a table), found the "
                             f"name {m.group()!r}; only plain data is read, nothing is run", start)
        raise self.error(f"expected a value (string, number, true, false, nil or a table), found {self.describe()}")

    def number(self) -> float | int:
        start = self.pos
        sign = 1
        while self.peek() == "-":
            # ``--`` would have been a comment; a lone ``-`` is unary minus on a number.
            self.pos += 1
            sign = -sign
            self.skip()
            if self.peek() != "." and not self.peek().isdigit():
                raise self.error(f"expected a number after '-', found {self.describe()}")
        m = _HEX.match(self.text, self.pos) or _DEC.match(self.text, self.pos)
        if not m:
            raise self.error(f"malformed number near {self.text[start:self.pos + 8]!r}", start)
        token = m.group()
        end = m.end()
        if end < len(self.text) and (self.text[end].isalnum() or self.text[end] in "._"):
            raise self.error(f"malformed number near {self.text[self.pos:end + 1]!r}", self.pos)
        if len(token.lstrip("0xX")) > MAX_INT_DIGITS and not any(ch in token for ch in ".eEpP"):
            raise self.error(f"integer of {len(token)} digits (at most {MAX_INT_DIGITS})", start)
        self.pos = end
        if token[:2].lower() == "0x":
            if any(ch in token for ch in ".pP"):
                value: float | int = float.fromhex(token)
            else:
                value = int(token, 16)
        elif any(ch in token for ch in ".eE"):
            value = float(token)
        else:
            value = int(token)
        return sign * value

    def string(self) -> str:
        quote = self.text[self.pos]
        start = self.pos
        self.pos += 1
        out: list[str] = []
        text = self.text
        while True:
            if self.pos >= len(text):
                raise self.error("unfinished string (no closing quote)", start)
            c = text[self.pos]
            if c == quote:
                self.pos += 1
                return "".join(out)
            if c == "\n":
                raise self.error("unfinished string (a line break inside quotes needs '\\n')", start)
            if c != "\\":
                out.append(c)
                self.pos += 1
                continue
            esc_at = self.pos
            self.pos += 1
            if self.pos >= len(text):
                raise self.error("unfinished string (no closing quote)", start)
            e = text[self.pos]
            if e in _ESCAPES:
                out.append(_ESCAPES[e])
                self.pos += 1
            elif e == "\r":
                out.append("\n")
                self.pos += 2 if text.startswith("\r\n", self.pos) else 1
            elif e == "x":
                m = re.compile(r"[0-9a-fA-F]{2}").match(text, self.pos + 1)
                if not m:
                    raise self.error("'\\x' needs two hexadecimal digits", esc_at)
                out.append(chr(int(m.group(), 16)))
                self.pos = m.end()
            elif e == "z":
                self.pos += 1
                while self.pos < len(text) and text[self.pos] in " \t\r\n\f\v":
                    self.pos += 1
            elif e.isdigit():
                m = re.compile(r"\d{1,3}").match(text, self.pos)
                if m is None:      # cannot happen: text[self.pos] is a digit
                    raise self.error("expected a decimal escape", esc_at)
                code = int(m.group())
                if code > 255:
                    raise self.error(f"decimal escape '\\{m.group()}' is too large (0..255)", esc_at)
                out.append(chr(code))
                self.pos = m.end()
            elif e == "u":
                m = re.compile(r"\{([0-9a-fA-F]+)\}").match(text, self.pos + 1)
                if not m or int(m.group(1), 16) > 0x10FFFF:
                    raise self.error("'\\u' needs a code point like \\u{48}", esc_at)
                out.append(chr(int(m.group(1), 16)))
                self.pos = m.end()
            else:
                raise self.error(f"invalid escape sequence '\\{e}'", esc_at)

    def table(self) -> dict[Any, Any] | list[Any]:
        open_at = self.pos
        self.depth += 1
        if self.depth > MAX_NESTING_DEPTH:
            raise self.error(f"tables nested more than {MAX_NESTING_DEPTH} deep")
        try:
            return self._table(open_at)
        finally:
            self.depth -= 1

    def _table(self, open_at: int) -> dict[Any, Any] | list[Any]:
        self.expect("{", "to open a table")
        named: dict[Any, Any] = {}
        positional: list[Any] = []
        has_named = False
        while True:
            c = self.peek()
            if c == "":
                raise self.error("unfinished table (no closing '}')", open_at)
            if c == "}":
                self.pos += 1
                break
            key_at = self.pos
            if c == "[" and self.long_bracket_level(self.pos) is None:
                self.pos += 1
                key = self.value()
                self.expect("]", "after a table key")
                self.expect("=", "after a table key")
                if key is None:
                    raise self.error("a table key must not be nil", key_at)
                self._store(named, key, self.value(), key_at)
                has_named = True
            else:
                m = _NAME.match(self.text, self.pos)
                after = m.end() if m else -1
                if m and m.group() not in _KEYWORDS and self._next_is_equals(after):
                    self.pos = after
                    self.expect("=", "after a field name")
                    self._store(named, m.group(), self.value(), key_at)
                    has_named = True
                else:
                    positional.append(self.value())
            sep = self.peek()
            if sep in ",;":
                self.pos += 1
            elif sep != "}":
                raise self.error(f"expected ',' or '}}' after a table field, found {self.describe()}")
        if not has_named:
            return positional
        for i, v in enumerate(positional, start=1):
            self._store(named, i, v, open_at)
        return named

    def _next_is_equals(self, pos: int) -> bool:
        saved = self.pos
        self.pos = pos
        try:
            return self.peek() == "=" and not self.text.startswith("==", self.pos)
        finally:
            self.pos = saved

    def _store(self, table: dict[Any, Any], key: Any, value: Any, at: int) -> None:
        if key in table:
            raise self.error(f"duplicate table key {key!r}", at)
        table[key] = value


def parse_lua_table(text: str, source: str = "<text>") -> Any:
    """The value of one Lua table constructor (optionally ``return``-ed) in ``text``.

    Raises :class:`~engine.formats.errors.LuaTableError` naming ``source``, the line and the
    column for anything that is not plain data.
    """
    p = _Parser(text, source)
    p.skip()
    m = _NAME.match(text, p.pos)
    if m and m.group() == "return":
        p.pos = m.end()
    if p.peek() != "{":
        raise p.error(f"expected a table '{{ ... }}', found {p.describe()}")
    value = p.table()
    if p.peek() == ";":
        p.pos += 1
    if p.peek() != "":
        raise p.error(f"unexpected text after the table: {p.describe()}")
    return value
