"""Which frames of a render are done: per-frame records from the workers, a manifest from the client.

In the output folder (shared storage, seen by the client and every worker):

- ``frame_000123.png``: the frame, written to a unique temporary name and renamed (atomic);
- ``.farm/frame_000123.json``: the worker's record of it, written after the frame, the same way:
  ``{"frame", "file", "sha256", "bytes", "job", "renderer", "gl_renderer"}``; a retried range
  takes the frames an earlier, killed attempt finished from these;
- ``manifest.json``: the client's summary, rewritten as tasks come back and at the end:
  ``{"job", "renderer", "frames": {"123": {"file", "sha256", "bytes"}}, ...}``.

A frame counts as done only when its record or manifest entry is for the same job and renderer
version and the file on disk has that size and SHA-256, so a frame that was cut short, edited or
drawn by other code is rendered again.
"""

from __future__ import annotations

import hashlib
import json
import os
import uuid
from pathlib import Path
from typing import Any

from domepilot.engine.render.output import frame_name

RECORD_DIR = ".farm"
MANIFEST_NAME = "manifest.json"
PART_SUFFIX = ".farm-part"     # temporary files; a killed writer may leave one, the client removes them


def frame_file(index: int, fmt: str) -> str:
    """The frame's file name (the same as ``domepilot render`` in-process writes)."""
    return frame_name(index, fmt)


def atomic_write(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder, then rename.

    The temporary name is unique (process id and a random token), so two attempts at the same
    frame never write into one file; the rename makes the frame appear complete or not at all.
    """
    tmp = path.with_name(f"{path.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}{PART_SUFFIX}")
    try:
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def sha256_file(path: Path) -> str | None:
    """SHA-256 of the file's bytes, or None when it cannot be read."""
    h = hashlib.sha256()
    try:
        with open(path, "rb") as f:
            for block in iter(lambda: f.read(1 << 22), b""):
                h.update(block)
    except OSError:
        return None
    return h.hexdigest()


def record_path(out_dir: Path, index: int) -> Path:
    return out_dir / RECORD_DIR / f"frame_{index:06d}.json"


def write_record(out_dir: Path, record: dict[str, Any]) -> None:
    """The worker's record of one finished frame (after the frame itself is in place)."""
    atomic_write(record_path(out_dir, int(record["frame"])), json.dumps(record, sort_keys=True).encode())


def _valid(out_dir: Path, entry: dict[str, Any], job: str, renderer: str) -> bool:
    if entry.get("job") != job or entry.get("renderer") != renderer:
        return False
    path = out_dir / str(entry.get("file", ""))
    try:
        if path.stat().st_size != int(entry.get("bytes", -1)):
            return False
    except (OSError, ValueError):
        return False
    return sha256_file(path) == entry.get("sha256")


def load_record(out_dir: Path, index: int, job: str, renderer: str) -> dict[str, Any] | None:
    """The record of frame ``index`` if it is for this job and renderer and the file matches it."""
    try:
        entry = json.loads(record_path(out_dir, index).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(entry, dict) or entry.get("frame") != index:
        return None
    return entry if _valid(out_dir, entry, job, renderer) else None


def load_manifest(out_dir: Path) -> dict[str, Any] | None:
    """The manifest as written, or None (missing, unreadable or from another manifest layout)."""
    try:
        doc = json.loads((out_dir / MANIFEST_NAME).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return doc if isinstance(doc, dict) and isinstance(doc.get("frames"), dict) else None


def done_frames(out_dir: Path, wanted: list[int], job: str, renderer: str) -> dict[int, dict[str, Any]]:
    """The frames of ``wanted`` that are done and valid: from the manifest, else from the records."""
    doc = load_manifest(out_dir)
    listed: dict[str, Any] = {}
    if doc is not None and doc.get("job") == job and doc.get("renderer") == renderer:
        listed = doc["frames"]
    done: dict[int, dict[str, Any]] = {}
    for i in wanted:
        entry = listed.get(str(i))
        if isinstance(entry, dict):
            entry = {**entry, "frame": i, "job": job, "renderer": renderer}
            if _valid(out_dir, entry, job, renderer):
                done[i] = entry
                continue
        rec = load_record(out_dir, i, job, renderer)
        if rec is not None:
            done[i] = rec
    return done


def write_manifest(out_dir: Path, job: str, renderer: str, frames: dict[int, dict[str, Any]],
                   extra: dict[str, Any] | None = None) -> None:
    """Rewrite ``manifest.json`` (atomically) with every frame known to be done."""
    doc = load_manifest(out_dir)
    kept: dict[str, Any] = {}
    if doc is not None and doc.get("job") == job and doc.get("renderer") == renderer:
        kept = dict(doc["frames"])      # a range rendered earlier stays listed
    for i, entry in frames.items():
        kept[str(i)] = {k: entry[k] for k in ("file", "sha256", "bytes", "gl_renderer") if k in entry}
    out = {"job": job, "renderer": renderer, **(extra or {}),
           "frames": dict(sorted(kept.items(), key=lambda kv: int(kv[0])))}
    atomic_write(out_dir / MANIFEST_NAME, json.dumps(out, indent=1).encode())


def remove_stale_parts(out_dir: Path) -> int:
    """Remove temporary files left by killed writers (call only when no task is running)."""
    n = 0
    for folder in (out_dir, out_dir / RECORD_DIR):
        for p in folder.glob(f"*{PART_SUFFIX}"):
            p.unlink(missing_ok=True)
            n += 1
    return n


def forget(out_dir: Path) -> None:
    """Remove the manifest and every record (``--overwrite``): no frame counts as done."""
    (out_dir / MANIFEST_NAME).unlink(missing_ok=True)
    if (out_dir / RECORD_DIR).is_dir():
        for p in (out_dir / RECORD_DIR).glob("frame_*.json"):
            p.unlink(missing_ok=True)
