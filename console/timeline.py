"""A show as a deterministic sequence of frames, for offline rendering and export.

The runner is driven by a virtual clock at a fixed frame rate; wherever the show waits for the
operator (standby, a stop held until GO) a GO is given after ``hold_s`` seconds. No real time and
no device is involved, so frame ``i`` depends only on the show, the profile, the frame rate and
``i``: a long show can be rendered in ranges on several machines.

``plans`` (the preflight's, :func:`console.show.preflight`) are flown where a cue starts from the
identical pose and scene time they were planned from (:data:`console.runner.handover.EXACT`), so
the frames are the same bits as with every flight planned at GO; nothing is planned ahead.
"""

from __future__ import annotations

from domepilot.console.errors import RunnerError
from domepilot.console.runner import ShowRunner, State, VirtualClock
from domepilot.console.runner.handover import EXACT

# A show that runs longer than this is treated as stuck (a behaviour that never comes to rest).
MAX_SHOW_S = 6 * 3600.0


def show_frames(show, scene, profile, fps: float, hold_s: float = 3.0, *, events=None,
                max_show_s: float = MAX_SHOW_S, plans=None) -> list:
    """Every frame (``console.runner.Frame``) of ``show`` at ``fps``, GO given after ``hold_s``."""
    if not fps > 0:
        raise RunnerError(f"frame rate must be positive, got {fps}")
    dt_s = 1.0 / fps
    clock = VirtualClock(0.0)
    runner = ShowRunner(show, scene, profile, clock=clock, events=events, plans=plans, tolerance=EXACT)
    frames = []
    waiting_since: float | None = None
    runner.command("go", source="timeline", input_name="start")
    while True:
        frame = runner.tick()
        frames.append(frame)
        behavior = runner.behavior
        if frame.state is State.FINISHED and (behavior is None or behavior.at_rest):
            return frames
        if frame.t_mono_s > max_show_s:
            raise RunnerError(f"show {show.title!r} did not finish within {max_show_s:.0f} s of show time")
        if runner.awaiting_go:
            waiting_since = frame.t_mono_s if waiting_since is None else waiting_since
            if frame.t_mono_s - waiting_since >= hold_s - 1e-9:
                runner.command("go", source="timeline", input_name="hold elapsed")
                waiting_since = None
        else:
            waiting_since = None
        clock.advance(dt_s)
