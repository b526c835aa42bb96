"""The rehearsal loop: window inputs and controllers -> runner -> output layer (its window).

The structure is ``domepilot play``'s real-time loop, with a window for output and input: one
frame per ``1/fps`` s of real time (or of a virtual clock, ``fast``); the runner runs on a
:class:`ShowClock` (1x, 2x, 4x). The picture goes through console.output's OutputLayer into a
:class:`RehearsalWindow`, the live window with the status panel beside the picture. Esc (STOP)
passes a :class:`console.operator.escape.EscapeGuard`: it stops on the second press within 2 s.
Every key that means a show command is pressed on the ``virtual://rehearse`` box, which sits in
the same :class:`devices.CommandStream` as the ``--controller`` boxes: debounce and GO lockout
apply once, to every source. Commands reach the runner stamped with the show clock.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from domepilot.console.commands._common import _clean
from domepilot.console.errors import ConsoleError
from domepilot.console.operator.escape import EscapeGuard
from domepilot.console.output import OutputLayer
from domepilot.console.output.layer import frame_view
from domepilot.console.playback import FramePacer, LampState
from domepilot.console.rehearse.clock import ShowClock
from domepilot.console.rehearse.jump import jump_to_cue
from domepilot.console.rehearse.keys import (
    RehearsalAction,
    RehearsalKey,
    devices_key_name,
    interpret_key,
    rehearsal_mapping,
)
from domepilot.console.rehearse.navigate import dolly_pose, orbit_pose
from domepilot.console.rehearse.panel import PanelLine, panel_lines
from domepilot.console.rehearse.script import ScriptStep
from domepilot.console.rehearse.status import RehearsalStatus
from domepilot.console.rehearse.window import RehearsalWindow, rehearsal_layout, rehearsal_spec
from domepilot.console.runner import EventLog, ShowRunner
from domepilot.console.runner.clock import VirtualClock
from domepilot.console.runner.events import write_notice
from domepilot.devices import CommandStream, open_controller
from domepilot.devices.backends.virtual import VirtualController
from domepilot.devices.commands import CommandKind
from domepilot.engine.formats.atomic import write_text_atomic
from domepilot.engine.render import output_settings

BOX_URL = "virtual://rehearse"
#: Field of view of the monitor view when the profile is a dome profile (horizontal, deg).
MONITOR_FOV_DEG = 80.0
STATUS_EVERY_S = 0.2


@dataclass
class RehearsalOptions:
    """How to rehearse. Sizes in px, times in real seconds, ``cue`` 1-based.

    ``fast``: a virtual clock that moves ``1/fps`` s (times ``speed``) per frame, as fast as the
    machine draws (``play --fast``); script times and ``exit_after_s`` are on that clock too, so a
    scripted run is the same frames on any machine. ``captures``: frame index -> PNG of the
    window after that frame; ``screenshot``: PNG of the window at the end.
    """

    view: str = "dome"                        # "dome" (fisheye) or "monitor" (perspective)
    size_px: int = 512                        # dome diameter, or the monitor view's width
    speed: float = 1.0
    cue: int | None = None
    fps: float = 30.0
    controllers: list[str] = field(default_factory=list)
    script: list[ScriptStep] = field(default_factory=list)
    screenshot: Path | None = None
    captures: dict[int, Path] = field(default_factory=dict)
    exit_after_s: float | None = None
    status_path: Path | None = None
    events_path: Path | None = None
    fast: bool = False
    vsync: bool = True


def render_settings(profile, view: str, size_px: int):
    """The renderer's settings for the window's view (engine.render.RenderSettings): the
    profile's own output (``output_settings``, as ``play`` and ``render`` draw it) in the view's
    projection, ``size_px`` the dome's diameter or the monitor view's width."""
    if view == "dome":
        return output_settings(profile, size_px=size_px, projection="fisheye")
    extra = {} if profile.projection == "perspective" else {"fov_deg": MONITOR_FOV_DEG}
    return output_settings(profile, size_px=size_px, projection="perspective", **extra)


def _say(text: str) -> None:
    print(f"domepilot rehearse: {text}", file=sys.stderr, flush=True)


def _write_json_atomic(path: Path, document: dict[str, Any]) -> None:
    write_text_atomic(path, json.dumps(_clean(document), indent=2) + "\n")


class Rehearsal:
    """One rehearsal session: owns the stream, the runner and the output layer (its window)."""

    # Set by run() for the session under way.
    runner: ShowRunner
    box: VirtualController
    _lamps: LampState

    def __init__(self, show, scene, profile, options: RehearsalOptions, plans=None) -> None:
        self.show, self.scene, self.profile, self.options = show, scene, profile, options
        self.plans = plans   # the preflight's (console.show.preflight), flown where they fit
        if options.cue is not None and not 1 <= options.cue <= len(show.cues):
            raise ConsoleError(f"--cue {options.cue}: the show has cues 1 to {len(show.cues)}")
        self.settings = render_settings(profile, options.view, options.size_px)
        self.view_px = tuple(self.settings.output_size)
        self.window_px, self.view_rect, self.panel_rect = rehearsal_layout(self.view_px)
        # The real clock of the session: the monotonic clock, or a virtual one (--fast).
        self.real = VirtualClock(time.monotonic()) if options.fast else time.monotonic
        self.clock = ShowClock(options.speed, source=self.real)
        self.frames = 0
        self.render_s = 0.0
        self.real_s = 0.0
        self.quit = False
        self._nav_refused = False

    def run(self) -> int:
        opts = self.options
        events = EventLog(opts.events_path)
        stream = layer = None
        runner: ShowRunner | None = None
        try:
            box = open_controller(BOX_URL, rehearsal_mapping())
            assert isinstance(box, VirtualController)   # what virtual:// opens
            stream = CommandStream([box], go_lockout_s=self.show.go_lockout_s)
            for url in opts.controllers:
                stream.add(url)
            stream.set_cue_names([cue.name for cue in self.show.cues])  # key screens show them
            self.box, self.stream, self.events = box, stream, events
            # Esc stops only when pressed twice within 2 s of the session's real clock (virtual
            # with --fast, so a scripted double Esc means the same on any machine).
            self.guard = EscapeGuard(self.real, events, stamp=self.clock)
            self._lamps = LampState(stream)
            # The stream applies the GO lockout to every press; the runner's own would also
            # refuse the GO/SKIP replay of a cue jump.
            self.runner = runner = ShowRunner(self.show, self.scene, self.profile, clock=self.clock,
                                              events=events, go_lockout_s=0.0, plans=self.plans,
                                              plan_ahead=True)
            self.status = RehearsalStatus(runner)
            view_px = self.view_px

            def window_factory(spec, *, title: str, vsync: bool) -> RehearsalWindow:
                return RehearsalWindow(spec, view_px, title=title, vsync=vsync)

            # The output layer's window, the same GL path as play --output window:WxH; a lost
            # window is reopened with backoff while the runner goes on.
            layer = OutputLayer([rehearsal_spec(view_px)], self.settings, fps=opts.fps, events=events,
                                clock=self.clock, title=f"domepilot rehearse: {self.show.title}",
                                vsync=opts.vsync and not opts.fast, window_factory=window_factory)
            self.layer = layer.open()
            w, h = view_px
            _say(f"{self.show.title!r}: {len(self.show.cues)} cues, profile {self.profile.name}, "
                 f"{opts.view} view {w}x{h}, time {self.clock.speed:g}x"
                 f"{' (virtual clock)' if opts.fast else ''}, renderer {layer.gl_renderer}")
            if opts.cue is not None:
                jump_to_cue(runner, opts.cue - 1)
                self.status.last_message = f"jump: cue {opts.cue} {self.show.cues[opts.cue - 1].name}"
            frame = self._loop()
            if opts.screenshot is not None:
                self._show(frame, opts.screenshot)     # the last frame once more, saved
                _say(f"screenshot {opts.screenshot}")
            self._write_status(final=True)
            return 0
        finally:
            if runner is not None:
                runner.close()
            if stream is not None:
                stream.close()
            if layer is not None:
                layer.close()
            events.close()

    # -- the loop -------------------------------------------------------------------------------

    @property
    def window(self) -> RehearsalWindow | None:
        """The rehearsal window while it is up (None while the output layer reopens it)."""
        return self.layer.window

    def _loop(self):
        opts = self.options
        dt_s = 1.0 / opts.fps
        script = list(opts.script)
        t0 = self.real()
        pacer = None if opts.fast else FramePacer(dt_s, t0)
        next_status = t0
        self._push_lamps()
        frame = None
        while not self.quit:
            now = self.real()
            while script and script[0].at_s <= now - t0:
                self._play_step(script.pop(0))
            drag = [0.0, 0.0]
            wheel = 0
            window = self.window
            for ev in window.take_inputs() if window is not None else ():
                if ev.kind == "quit":
                    self.quit = True
                elif ev.kind == "key":
                    self._key(ev.name, ev.shift)
                elif ev.kind == "drag":
                    drag[0] += ev.dx_px
                    drag[1] += ev.dy_px
                elif ev.kind == "wheel":
                    wheel += ev.clicks
                elif ev.kind == "release":
                    self._nav_refused = False
            for command in self.guard.filter(self.stream.poll()):
                # Re-stamped on the show clock: at 2x or 4x the runner lives in show time.
                self.runner.command(command.kind, source=command.source, input_name=command.input)
            for notice in self.stream.notices():
                write_notice(self.events, self.clock(), notice)
            if drag != [0.0, 0.0] or wheel:
                self._navigate(drag, wheel)
            frame = self.runner.tick()
            self.status.update(frame)
            self._push_lamps()
            self._show(frame, opts.captures.pop(self.frames, None))
            self.frames += 1
            self.real_s = self.real() - t0
            if self.real() >= next_status:
                self._write_status()
                next_status = self.real() + STATUS_EVERY_S
            if opts.exit_after_s is not None and self.real_s >= opts.exit_after_s - 1e-9:
                return frame
            if pacer is not None:
                pacer.wait()
            else:
                self.real.advance(dt_s)
        return frame

    def _show(self, frame, capture: Path | None = None) -> None:
        """Draw ``frame`` with the panel and swap; ``capture``: save the window's frame (PNG)."""
        layer = self.layer
        window = self.window
        if window is not None:
            window.set_panel(self.panel())
            if capture is not None:
                window.capture_next(capture)
        t_render = time.monotonic()
        layer.draw(self.frames, frame_view(self.scene, frame))
        layer.present()
        self.render_s += time.monotonic() - t_render
        if capture is not None:
            self.events.write("output", self.clock(), output="screenshot",
                              status="saved" if window is not None and window is self.window else "skipped",
                              frame=self.frames, t_frame_s=None if frame is None else frame.t_mono_s,
                              path=str(capture))

    def panel(self) -> list[PanelLine]:
        """The status panel's lines now (with the Esc prompt while a first Esc waits)."""
        return panel_lines(self.status.snapshot(), speed=self.clock.speed, view=self.options.view,
                           view_px=self.view_px, prompt=self.guard.prompt)

    def _play_step(self, step: ScriptStep) -> None:
        window = self.window
        if step.command is not None:
            self.box.press(step.command)
        elif window is None:
            # The window is being reopened: the step is applied as the window would have.
            if step.key is not None:
                self._key(step.key, step.shift)
            elif step.drag_px is not None:
                self._navigate(list(step.drag_px), 0)
            elif step.wheel is not None:
                self._navigate([0.0, 0.0], step.wheel)
        elif step.key is not None:
            window.post_key(step.key, step.shift)
        elif step.drag_px is not None:
            window.post_drag(*step.drag_px)
        elif step.wheel is not None:
            window.post_wheel(step.wheel)

    def _key(self, name: str, shift: bool) -> None:
        meaning = interpret_key(name, shift=shift)
        if isinstance(meaning, CommandKind):
            # Through the box and its mapping, like any controller: same filters, same log.
            self.box.press(f"key:{devices_key_name(name)}")
        elif isinstance(meaning, RehearsalKey):
            self._action(meaning)

    def _action(self, key: RehearsalKey) -> None:
        runner = self.runner
        if key.action is RehearsalAction.QUIT:
            self.quit = True
        elif key.action is RehearsalAction.SPEED:
            self.clock.set_speed(key.value)
            self.events.write("note", self.clock(), reason=f"rehearsal time {key.value}x",
                              state=runner.state.value, cue=runner.cue_index)
        elif key.action in (RehearsalAction.JUMP, RehearsalAction.AGAIN):
            if key.action is RehearsalAction.JUMP:
                index = key.value - 1
            else:
                last = self.status.last_cue_flown
                index = runner.cue_index if last is None else last
            if index >= len(self.show.cues):
                self.status.last_message = f"no cue {index + 1} (the show has {len(self.show.cues)})"
                return
            jump_to_cue(runner, index)
            self.status.last_message = (f"{'again' if key.action is RehearsalAction.AGAIN else 'jump'}:"
                                        f" cue {index + 1} {self.show.cues[index].name}")

    def _navigate(self, drag: list[float], wheel: int) -> None:
        """Orbit (drag) or dolly (wheel) around the target of the behaviour at rest."""
        runner = self.runner
        behavior = runner.behavior
        if runner.flight is not None or behavior is None:
            if not self._nav_refused:
                self.status.last_message = "free navigation: only while the camera holds at a target"
                self._nav_refused = True
            return
        target = behavior.ctx.target
        centre = self.scene.position(target, runner.t_tdb_s)
        pose = runner.pose
        if drag != [0.0, 0.0]:
            pose = orbit_pose(pose, centre, drag[0], drag[1])
        if wheel:
            radius_m = float(self.scene.node(target).radius_m)
            pose = dolly_pose(pose, centre, wheel, min_distance_m=1.05 * radius_m)
        if not runner.navigate(pose, source="mouse"):
            if not self._nav_refused:
                self.status.last_message = (f"free navigation is off in this stop "
                                            f"(behavior {behavior.name!r})")
            self._nav_refused = True

    def _push_lamps(self) -> None:
        self._lamps.update(self.runner)

    def _write_status(self, final: bool = False) -> None:
        path = self.options.status_path
        if path is None:
            return
        real_s = self.real_s
        window = self.window
        doc = {**self.status.snapshot(), "speed": self.clock.speed, "view": self.options.view,
               "window_size_px": list(window.size_px if window is not None else self.window_px),
               "view_rect_px": list(self.view_rect), "panel_rect_px": list(self.panel_rect),
               "window_up": window is not None, "esc_armed": self.guard.armed,
               "gl_renderer": self.layer.gl_renderer, "frames": self.frames,
               "t_real_s": real_s, "fps": self.frames / real_s if real_s > 0 else None,
               "render_ms": 1e3 * self.render_s / self.frames if self.frames else None,
               "final": final}
        try:
            _write_json_atomic(path, doc)
        except OSError as exc:
            raise ConsoleError(f"--status {path}: cannot write the status file ({exc})") from None


def rehearse(show, scene, profile, options: RehearsalOptions, plans=None) -> int:
    """Open the rehearsal window on ``show`` and run until Q, the window closes, or
    ``options.exit_after_s``. ``plans``: the preflight's (``preflight(show, scene, profile)``),
    flown where a cue starts as planned. Returns the exit status."""
    return Rehearsal(show, scene, profile, options, plans).run()
