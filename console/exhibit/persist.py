"""Atomic files: the supervisor's resume state and the health file.

Written as temp file + fsync + rename (+ fsync of the folder), so a crash or power cut leaves
either the old or the new document, never a torn one.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from domepilot.engine.formats.atomic import write_text_atomic
from domepilot.userfile import load_json, read_text


def atomic_write_json(path: str | Path, document: Any) -> None:
    """Replace ``path`` with ``document`` as JSON, atomically (parent folders created)."""
    write_text_atomic(path, json.dumps(document, indent=2, sort_keys=True) + "\n", make_folder=True)


class DamagedFile(Exception):
    """A state file that is not a readable, bounded JSON document; the message says why."""


def _damaged(where: Any, message: str) -> DamagedFile:
    return DamagedFile(f"{where}: {message}")


def read_json(path: str | Path) -> Any | None:
    """The JSON document at ``path``, or None when it is missing. DamagedFile (naming the file and
    the problem) when it is unreadable, not a regular file, too large, not JSON or nested too deep:
    the caller logs it, since a damaged state file must not stop an exhibit from starting."""
    p = Path(path)
    if not p.exists() and not p.is_symlink():
        return None
    return load_json(read_text(p, "a state file", error=_damaged), p, _damaged)
