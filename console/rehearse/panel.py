"""The status panel's lines, from a :class:`console.rehearse.status.RehearsalStatus` snapshot.

Pure (no pygame): the window draws each line with the font and colour of its ``role``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from domepilot.console.rehearse.keys import key_help


@dataclass(frozen=True)
class PanelLine:
    """One line of the panel; ``role``: title, text, label, state, ok, over, warn, dim, gap."""

    text: str
    role: str = "text"
    value: str = ""      # drawn in a second column, after ``text``


def _distance(m: float) -> str:
    """A distance in the unit a reader takes in at a glance (m, km, million km, AU, ly)."""
    au, ly = 1.495978707e11, 9.4607304725808e15
    if m < 1e4:
        return f"{m:,.0f} m"
    if m < 1e9:
        return f"{m / 1e3:,.0f} km"
    if m < 1e12:
        return f"{m / 1e9:,.2f} million km"
    if m < 0.1 * ly:
        return f"{m / au:,.1f} AU"
    return f"{m / ly:,.2f} ly"


def _figure(x: float) -> str:
    """A comfort figure to three significant digits (rounding noise below 1e-6 shows as 0)."""
    return "0" if abs(x) < 1e-6 else f"{x:.3g}"


def panel_lines(snap: dict[str, Any], *, speed: float, view: str, view_px: tuple[int, int],
                prompt: str | None = None) -> list[PanelLine]:
    """The panel for one frame: show and profile, state, cues, time left, target, comfort.
    ``prompt``: a warning under the state (the armed Esc: "press Esc again within 2 s to stop")."""
    out = [PanelLine("domepilot rehearse", "title"), PanelLine(snap["show"], "text"),
           PanelLine(f"profile {snap['profile']}   {view} {view_px[0]}x{view_px[1]}   "
                     f"time {speed:g}x", "dim"), PanelLine("", "gap")]
    state = snap["state"].upper()
    if snap["state"] == "blackout":
        state += f" (over {snap['state_beneath']})"
    out.append(PanelLine(state, "state"))
    if prompt:
        out.append(PanelLine(prompt, "warn"))
    cur, stb = snap["current_cue"], snap["standby_cue"]
    out.append(PanelLine("current", "label", f"{cur['number']} {cur['name']}" if cur else "-"))
    out.append(PanelLine("standby", "label", f"{stb['number']} {stb['name']}" if stb else "- (end of show)"))
    out.append(PanelLine("target", "label", snap["next_target"] or "-"))
    kind, left = snap["time_left"]["kind"], snap["time_left"]["s"]
    if kind == "flight":
        what = f"flight {left:.1f} s left" + ("  (back)" if snap["flight_kind"] in ("back", "start") else "")
    elif kind == "stop":
        what = f"stop {left:.1f} s left"
    elif kind == "go":
        what = "waiting for GO"
    else:
        what = "-"
    out.append(PanelLine("time", "label", what))
    out.append(PanelLine("", "gap"))
    comfort = snap["comfort"]
    if comfort is None:
        out.append(PanelLine("path", "label", "no flight under way"))
    else:
        out.append(PanelLine("path", "label",
                             f"{_distance(comfort['length_m'])} in {comfort['duration_s']:.1f} s"))
        out.append(PanelLine("comfort", "dim", "path's worst / profile's limit"))
        for f in comfort["figures"]:
            limit = "no limit" if f["limit"] is None else f"{_figure(f['limit'])} {f['unit']}"
            out.append(PanelLine(f["label"], "over" if f["over"] else "ok",
                                 f"{_figure(f['value'])} / {limit}"))
        hit = "over" if comfort["collisions"] else "ok"
        out.append(PanelLine("clearance", hit, f"{_distance(comfort['min_clearance_m'])} "
                                                f"({comfort['min_clearance_body']})"))
        out.append(PanelLine("collisions", hit, str(comfort["collisions"])))
    out.append(PanelLine("", "gap"))
    out.extend(PanelLine(line, "dim") for line in key_help())
    if snap["last"]:
        out.append(PanelLine("", "gap"))
        out.append(PanelLine(f"last: {snap['last']}", "dim"))
    return out
