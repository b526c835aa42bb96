"""A picture of a path: top and side views with the bodies near it, and speed, angular speed and
clearance against time with the profile's limits drawn (matplotlib, Agg backend, imported lazily).

Distances in the views are log-scaled radially about the path's first anchor where the path spans
more than three decades (``r -> log10(1 + r / r0)``), so a flight from the ISS to Andromeda shows
both ends; the axes say which scaling is used.
"""

from __future__ import annotations

from pathlib import Path as FilePath
from typing import TYPE_CHECKING, Any

import numpy as np

from domepilot.engine.optional import import_optional
from domepilot.engine.path.jump import JumpSegment
from domepilot.engine.path.quality import motion_series
from domepilot.engine.path.segment import Segment
from domepilot.engine.profile import Profile, load_profile

if TYPE_CHECKING:
    from domepilot.engine.formats.recorded_flight import RecordedSegment
    from domepilot.engine.path.path import Path


def _scaled(points: np.ndarray, origin: np.ndarray, r0: float, log: bool) -> np.ndarray:
    d: np.ndarray = points - origin
    if not log:
        return d
    r = np.linalg.norm(d, axis=1, keepdims=True)
    result: np.ndarray = np.divide(d, r, out=np.zeros_like(d), where=r > 0) * np.log10(1.0 + r / r0)
    return result


def plot_path_report(path: Path, profile: str | Profile, out_png: str | FilePath, fps: float = 60.0) -> FilePath:
    """Write the PNG for ``path`` against ``profile`` (a Profile or name) to ``out_png``; returns it."""
    matplotlib = import_optional("matplotlib", "plots", "the path report plot (--plot)")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # here: matplotlib only when plotting
    from matplotlib.patches import Circle  # here: matplotlib only when plotting

    prof = load_profile(profile)
    series: list[tuple[Segment | JumpSegment | RecordedSegment, dict[str, Any]]] = []
    for seg in path.segments:
        n = max(int(np.ceil(seg.duration_s * fps)) + 1, 241)
        m = motion_series(seg, n, prof.size_change_min_diameter_deg)
        series.append((seg, m))
    pos = np.vstack([m["position"] for _, m in series])
    origin = path.segments[0].start.node_position_m
    r0 = max(path.segments[0].start.node_radius_m, 1.0)
    span = np.linalg.norm(pos - origin, axis=1).max()
    log = span > 1e3 * r0
    idx = path.scene.relevant
    near: set[int] = set()
    for _, m in series:
        for a, b in zip(m["position"][::50], m["position"][50::50]):
            near.update(int(i) for i in idx.near_segment(a, b, 0.0, radius_factor=20.0))
    fig = plt.figure(figsize=(12, 9))
    views = [(fig.add_subplot(2, 2, 1), (0, 1), "top view (x, y)"), (fig.add_subplot(2, 2, 2), (0, 2), "side view (x, z)")]
    p = _scaled(pos, origin, r0, log)
    for ax, (i, j), title in views:
        ax.plot(p[:, i], p[:, j], "-", color="tab:blue", lw=1.5, label="path")
        ax.plot(p[0, i], p[0, j], "o", color="tab:green", label="start")
        ax.plot(p[-1, i], p[-1, j], "s", color="tab:red", label="end")
        for k in sorted(near)[:40]:
            c = _scaled(idx.positions_m[k][None], origin, r0, log)[0]
            ax.plot(c[i], c[j], "o", color="0.4", ms=4)
            ax.annotate(idx.nodes[k].id, (c[i], c[j]), fontsize=7, color="0.3")
            if not log:
                ax.add_patch(Circle((c[i], c[j]), idx.radii_m[k], color="0.7", alpha=0.5))
        unit = f"log10(1 + r / {r0:.3g} m) about {path.segments[0].start.node_id}" if log else "m"
        ax.set_title(f"{title}, {unit}", fontsize=9)
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend(fontsize=7)
    t = np.concatenate([m["t"] + seg.start_time_s for seg, m in series])
    ti = np.concatenate([m["t"][1:] + seg.start_time_s for seg, m in series])
    ax = fig.add_subplot(2, 3, 4)
    ax.semilogy(t, np.maximum(np.concatenate([m["speed_m_s"] for _, m in series]), 1e-3))
    ax.set_title("speed (m/s)", fontsize=9)
    ax.set_xlabel("t (s)")
    ax = fig.add_subplot(2, 3, 5)
    ax.plot(ti, np.concatenate([m["angular_speed_deg_s"] for _, m in series]), label="angular speed deg/s")
    ax.axhline(prof.max_angular_speed_deg_s, color="tab:red", ls="--", label=f"limit {prof.max_angular_speed_deg_s:g}")
    tm = np.concatenate([m["t"][1:-1] + seg.start_time_s for seg, m in series])
    ax.plot(tm, np.concatenate([m["angular_accel_deg_s2"] for _, m in series]), alpha=0.6, label="accel deg/s^2")
    ax.axhline(prof.max_angular_accel_deg_s2, color="tab:orange", ls=":", label=f"limit {prof.max_angular_accel_deg_s2:g}")
    ax.plot(ti, np.concatenate([m["spin_deg_s"] for _, m in series]), color="tab:purple",
            label="image spin deg/s")
    ax.axhline(prof.max_spin_deg_s, color="tab:purple", ls="-.", label=f"spin limit {prof.max_spin_deg_s:g}")
    ax.set_title(f"view rotation ({prof.name})", fontsize=9)
    ax.set_xlabel("t (s)")
    ax.legend(fontsize=7)
    ax = fig.add_subplot(2, 3, 6)
    ax.semilogy(t, np.maximum(np.concatenate([m["nearest_surface_m"] for _, m in series]), 1e-3), label="nearest surface")
    ax2 = ax.twinx()
    ax2.plot(ti, np.concatenate([m["size_change_per_s"] for _, m in series]), color="tab:purple", alpha=0.6)
    ax2.axhline(prof.max_size_change_per_s, color="tab:purple", ls="--")
    ax2.set_ylabel("size change /s (limit dashed)", fontsize=8)
    ax.set_title("clearance (m, log) and size change", fontsize=9)
    ax.set_xlabel("t (s)")
    fig.suptitle(f"{len(path.segments)} segment(s), {path.duration:.1f} s, profile {prof.name}", fontsize=10)
    fig.subplots_adjust(hspace=0.3, wspace=0.3)
    out = FilePath(out_png)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out
