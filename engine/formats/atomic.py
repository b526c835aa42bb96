"""Write a file so that readers see either the old file or the whole new one, never half."""

from __future__ import annotations

import os
import stat
import tempfile
import threading
from pathlib import Path

from domepilot.engine.formats.errors import FormatError


def write_text_atomic(path: str | os.PathLike[str], text: str, *, make_folder: bool = False) -> Path:
    """Write ``text`` (UTF-8, ``\\n`` line ends) to ``path`` through a temp file and a rename.

    The data and then the folder are synced, so after a crash or power cut the file holds either
    the old or the whole new text. ``make_folder`` creates missing parent folders.
    """
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if make_folder:
        folder.mkdir(parents=True, exist_ok=True)
    if not folder.is_dir():
        raise FormatError(f"{target}: the folder {folder} does not exist")
    if target.is_dir():
        raise FormatError(f"{target}: is a folder; give a file name")
    if target.exists() and not target.is_file():
        # A device node, a FIFO or a socket: the rename would replace it (data loss, or a
        # device file gone); only a regular file is ever replaced.
        raise FormatError(f"{target}: is not a regular file (a device, FIFO or socket); give a file name")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise FormatError(f"{target}: cannot write in {folder} ({exc.strerror or exc})") from None
    try:
        # mkstemp makes the file 0600; the result gets the mode any new file would (0666 less
        # the umask), or the mode of the file it replaces.
        os.fchmod(fd, stat.S_IMODE(target.stat().st_mode) if target.is_file() else 0o666 & ~_umask())
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(exc, OSError):   # disk full, a read-only file system: the old file stays
            raise FormatError(f"{target}: cannot be written ({exc.strerror or exc})") from None
        raise
    _sync_folder(folder)
    return target


_UMASK_LOCK = threading.Lock()


def _umask() -> int:
    """The process's umask (read by setting and restoring it, under a lock)."""
    with _UMASK_LOCK:
        mask = os.umask(0o022)
        os.umask(mask)
    return mask


def _sync_folder(folder: Path) -> None:
    """fsync a folder so a rename in it survives a power cut (where the file system allows)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return  # some file systems do not open folders; the rename is still atomic
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
