"""The operator's panel: an :class:`~domepilot.console.operator.snapshot.OperatorSnapshot` as a rich
renderable (for ``rich.live.Live`` in the terminal) or as one plain log line (for a log file)."""

from __future__ import annotations

from typing import Any

from domepilot.console.operator.snapshot import OperatorSnapshot

STATE_STYLE = {"standby": "bold green", "flying": "bold cyan", "paused": "bold yellow",
               "holding": "bold blue", "blackout": "bold white on grey23", "finished": "bold magenta"}
STATUS_STYLE = {"connected": "green", "lost": "bold red", "reconnecting": "yellow", "closed": "dim"}
MAX_WARNINGS = 6
CUE_ROWS = 12          # the list scrolls to keep the current and standby cues in view


def seconds(value: float | None) -> str:
    """``12.3 s`` or ``4:05`` (m:ss from a minute on); ``-`` for None."""
    if value is None:
        return "-"
    if value < 60.0:
        return f"{value:.1f} s"
    m, s = divmod(int(round(value)), 60)
    return f"{m}:{s:02d}"


def timing_text(snap: OperatorSnapshot) -> str:
    """``in cue 12.3 s, 4.0 s left, then until GO`` and the like."""
    parts = []
    if snap.in_cue_s is not None:
        parts.append(f"in cue {seconds(snap.in_cue_s)}")
    if snap.left_s is not None:
        parts.append(f"{seconds(snap.left_s)} left" + (", then until GO" if snap.then_go else ""))
    elif snap.then_go:
        parts.append("until GO")
    return ", ".join(parts) or "-"


def output_text(snap: OperatorSnapshot) -> str:
    """``29.9 / 30 fps, 0 late, 0 dropped``."""
    o = snap.output
    fps = "-" if o.fps is None else f"{o.fps:.1f}"
    return f"{fps} / {o.target_fps:g} fps, {o.late} late, {o.dropped} dropped"


def plain_line(snap: OperatorSnapshot) -> str:
    """The snapshot as one log line (no colours, no layout)."""
    head = f"{snap.state} cue {snap.cue_number}/{snap.cue_count} {snap.cue_name!r} ({timing_text(snap)})"
    nxt = "" if snap.next_name is None else (
        f"; standby {snap.next_name!r}" + (f" {seconds(snap.next_flight_s)} flight"
                                           if snap.next_flight_s is not None else ""))
    ctl = "; ".join(f"{c.url} {c.status}" for c in snap.controllers)
    prompt = f"; {snap.prompt}" if snap.prompt else ""
    return f"{head}{prompt}{nxt}; {output_text(snap)}; controllers: {ctl or 'none'}"


def render_panel(snap: OperatorSnapshot) -> Any:
    """The snapshot as a rich renderable: the header, the cue list, controllers, output, warnings."""
    from rich.console import Group
    from rich.panel import Panel
    from rich.table import Table
    from rich.text import Text

    state = Text(f" {snap.state.upper()} ", style=STATE_STYLE.get(snap.state, "bold"))
    header = Text.assemble(state, "  ", (f"cue {snap.cue_number}/{snap.cue_count} ", "bold"),
                           (snap.cue_name, "bold"), f"   {timing_text(snap)}")
    if snap.next_name is not None:
        nxt = Text.assemble(("next: ", "dim"), (snap.next_name, "bold green"),
                            f"  ({seconds(snap.next_flight_s)} planned flight)"
                            if snap.next_flight_s is not None else "")
    else:
        nxt = Text("next: - (GO at the end finishes the show)" if snap.state != "finished"
                   else "next: - (the show is over)", style="dim")

    cues = Table(box=None, expand=True, padding=(0, 1), show_edge=False)
    cues.add_column("", width=9)
    cues.add_column("#", justify="right", width=3)
    cues.add_column("cue", ratio=3)
    cues.add_column("target", ratio=2)
    cues.add_column("flight", justify="right", width=8)
    cues.add_column("stop", ratio=2)
    for line in _visible(snap):
        mark, style = {"current": ("> RUNNING", "bold cyan"), "standby": ("> STANDBY", "bold green"),
                       "done": ("", "dim")}.get(line.mark, ("", ""))
        cues.add_row(mark, str(line.number), line.name, line.target, seconds(line.flight_s), line.stop,
                     style=style)

    ctl = Table(box=None, expand=True, padding=(0, 1), show_edge=False)
    ctl.add_column("controller", ratio=3)
    ctl.add_column("status", ratio=2)
    ctl.add_column("last input", ratio=3)
    for c in snap.controllers:
        status = c.status + ("" if c.since_s is None else f" ({seconds(c.since_s)})")
        last = "-" if not c.last_input else f"{c.last_input}, {seconds(c.last_input_ago_s)} ago"
        ctl.add_row(c.url, Text(status, style=STATUS_STYLE.get(c.status, "")), last)

    out = Text.assemble(("output: ", "dim"), output_text(snap),
                        ("  (virtual clock)" if snap.clock == "virtual" else ""),
                        style="red" if snap.output.late or snap.output.dropped else "")
    parts: list[Any] = [header]
    if snap.prompt:
        parts.append(Text(f"  {snap.prompt}", style="bold black on yellow"))
    parts.extend([nxt, Text(""), cues, Text(""), ctl, out])
    if snap.warnings:
        shown = snap.warnings[:MAX_WARNINGS]
        more = len(snap.warnings) - len(shown)
        parts.append(Text("comfort warnings:", style="bold yellow"))
        parts.extend(Text(f"  {w}", style="yellow") for w in shown)
        if more:
            parts.append(Text(f"  ... and {more} more (domepilot check lists them all)", style="yellow"))
    parts.extend(Text(n, style="dim") for n in snap.notes)
    if snap.keys:
        parts.append(Text(f"keys: {snap.keys}", style="dim"))
    return Panel(Group(*parts), title=f"domepilot play: {snap.title}", title_align="left")


def _visible(snap: OperatorSnapshot) -> tuple:
    """The cue rows that fit, scrolled so that the running and standby cues are in view."""
    lines = snap.cues
    if len(lines) <= CUE_ROWS:
        return lines
    focus = next((i for i, c in enumerate(lines) if c.mark in ("current", "standby")), 0)
    start = max(0, min(focus - 2, len(lines) - CUE_ROWS))
    return lines[start:start + CUE_ROWS]


def render_text(snap: OperatorSnapshot, width: int = 110) -> str:
    """The panel as plain text (no colours) ``width`` columns wide: for tests and logs."""
    import io

    from rich.console import Console

    console = Console(width=width, record=True, color_system=None, force_terminal=False,
                      file=io.StringIO())
    console.print(render_panel(snap))
    return console.export_text()
