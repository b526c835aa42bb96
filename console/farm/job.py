"""What a render farm job ships to its workers: the settings, the timeline and the job's identity.

The timeline is computed once, on the client (``console.timeline.show_frames``), and shipped as
it is: per frame the camera ``Pose`` (world ICRF, m), the scene time (J2000 TDB s) and the fade.
Workers never plan a flight, so every worker draws the camera poses the client computed, and a
frame is the same bits as the frame ``domepilot render`` draws in-process.

``renderer_version`` is the domepilot version and a digest of the render code and shaders: a
frame checksum is valid only for the renderer that drew it. ``job_key`` digests everything else
a frame depends on (settings, format, scene time, the timeline's numbers); two renders with the
same key give the same files, so a later run may take the earlier one's frames.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

import domepilot
import domepilot.engine.render as render_pkg

JOB_FORMAT = 1   # the manifest's layout; a change makes earlier manifests unreadable on purpose


@dataclass(frozen=True, eq=False)
class FrameSpec:
    """One frame of the timeline: ``pose`` (engine.camera.Pose), ``t_tdb_s``, ``fade`` 0..1."""

    pose: Any
    t_tdb_s: float
    fade: float


@dataclass(frozen=True)
class RenderJob:
    """Everything a worker needs besides the timeline (small: it travels with every task).

    ``settings``: engine.render.RenderSettings; ``scene_at``: the time the client built
    ``Scene.default`` for (ISO-8601 or J2000 s, as the show gives it); ``out_dir``: the output
    folder as the workers see it (shared storage); ``fmt``: png, jpg or tga.
    """

    settings: Any
    scene_at: Any
    out_dir: str
    fmt: str
    job_key: str
    renderer_version: str


def timeline_from_frames(frames: list) -> tuple[FrameSpec, ...]:
    """The shipped timeline from ``console.runner.Frame`` objects (the rest of a Frame stays here)."""
    return tuple(FrameSpec(f.pose, float(f.t_tdb_s), float(f.fade)) for f in frames)


def timeline_digest(timeline: tuple[FrameSpec, ...]) -> str:
    """SHA-256 of the timeline's numbers (positions, quaternions, times, fades, as float64)."""
    h = hashlib.sha256()
    if timeline:
        h.update(np.ascontiguousarray([f.pose.position for f in timeline], dtype=np.float64).tobytes())
        h.update(np.ascontiguousarray([f.pose.rotation.as_quat() for f in timeline], dtype=np.float64).tobytes())
        h.update(np.asarray([f.t_tdb_s for f in timeline], dtype=np.float64).tobytes())
        h.update(np.asarray([f.fade for f in timeline], dtype=np.float64).tobytes())
    return h.hexdigest()


def job_key(settings: Any, fmt: str, scene_at: Any, timeline: tuple[FrameSpec, ...]) -> str:
    """The identity of a render (without the frame range): 16 hex digits of a SHA-256."""
    doc = {"format": JOB_FORMAT, "settings": asdict(settings), "fmt": fmt, "scene_at": str(scene_at),
           "timeline": timeline_digest(timeline)}
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:16]


@lru_cache(maxsize=1)
def renderer_version() -> str:
    """``VERSION+DIGEST``: the installed domepilot version and 12 hex digits of a SHA-256 over
    the render package's Python sources and shaders (the code that decides a frame's pixels)."""
    root = Path(render_pkg.__file__).resolve().parent
    h = hashlib.sha256()
    for path in sorted(p for p in root.rglob("*") if p.is_file() and p.suffix in (".py", ".vert", ".frag", ".glsl")):
        h.update(path.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(path.read_bytes())
    return f"{domepilot.__version__}+{h.hexdigest()[:12]}"
