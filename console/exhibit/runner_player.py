"""The exhibit's show player: the show runner, the idle behaviour, dark, and an optional output.

:class:`RunnerPlayer` implements :class:`console.exhibit.player.ShowPlayer` for the supervisor:

- ``start_show``: the show file is loaded and preflighted once (:class:`ShowCache`, shared by the
  players of one supervisor), a :class:`console.runner.ShowRunner` is built and the show's first
  GO is given: the scheduled start *is* that GO. Later GO-stops wait for the supervisor's
  auto-GO (or an operator). ``from_cue`` resumes after a fault: the runner gets the show from
  that cue on, starting where the cue before it ends (as the preflight plans it), and the cue
  index it reports is counted in the original show's numbering.
- ``start_idle``: ``[idle] behavior`` runs that stop behaviour of engine.behaviors around its
  target (:mod:`console.exhibit.idle`) in the sky of the present moment; ``[idle] show`` plays
  a show in a loop, giving its GO-stops a GO after ``idle_go_s``.
- ``go_dark`` (and a STOP): the picture fades to black over ``fade_s``, the camera still
  moving, then everything is released; with the schedule's quiet-hours ``still`` the output
  then shows that image (fitted to the frame by the output) instead of black. Starting a show or the idle fades in from black.
- ``tick``: advances whatever plays to the supervisor's clock and, with an output, offers a
  frame when one is due at the output's frame rate. Its status tells the controllers' state as
  ``domepilot play`` does (a stop that waits for GO is ``standby``), and ``passed`` lists every
  state the show went through since the last tick, from the runner's state events: a flight
  shorter than a tick leaves standby and is back in it by the next tick, and a box that presses
  GO on entering standby must see it leave.

Each runner gets the cached preflight's flights (flown where a cue starts as planned) and plans
the next flight ahead in a worker thread while the camera rests; a runner the player lets go is
closed, which ends that thread.

The output (a renderer) is a part of its own: it is built on the first frame, and when it
raises, the player closes it, reports the fault in :attr:`PlayerStatus.parts`, and builds a new
one after a backoff (1, 2, 4 ... 60 s, the supervisor's :class:`Backoff`), while the show goes
on without pictures. A renderer's first good frame is reported as ``recovered`` (it clears the
faults before it, like a good player restart). A window or stream that the output layer lost
and reopens on its own (the X server gone) raises nothing here: it is reported in
:attr:`PlayerStatus.down` under its label (``window:0``) until it is back, and restarts
nothing. Without an output the player runs headless (no GL at all).

Errors that are the show file's (it does not load, a flight cannot be planned) raise
:class:`ShowUnavailable` before anything changes; any other exception is a player fault for the
supervisor, which rebuilds the player and resumes the show at the cue it had reached.
"""

from __future__ import annotations

import itertools
import logging
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from domepilot.console.errors import ConsoleError, RunnerError
from domepilot.console.exhibit.backoff import Backoff
from domepilot.console.exhibit.idle import IdleMotion, scene_now
from domepilot.console.exhibit.output import FrameOutput, OutputFactory, OutputFrame
from domepilot.console.exhibit.player import PartReport, PlayerStatus, ShowUnavailable
from domepilot.console.exhibit.schedule import IdleBehaviour
from domepilot.console.exhibit.showcache import LoadedShow, ShowCache
from domepilot.console.runner import EventLog, ShowRunner, State
from domepilot.devices.commands import CommandKind
from domepilot.engine.easing import smootherstep
from domepilot.engine.errors import EngineError
from domepilot.engine.profile import load_profile

log = logging.getLogger("exhibit")

DEFAULT_IDLE_PROFILE = "dome-unidirectional"  # the idle's comfort limits when none is given


class RunnerPlayer:
    """The show runner behind the supervisor's player interface (see the module docstring).

    ``profile`` overrides the shows' display profiles (and sets the idle's); ``cache`` is shared
    between the players of one supervisor; ``output_factory`` builds the frame output (None:
    headless); ``frames`` numbers output frames across player restarts; ``wall_clock`` gives
    the wall time (aware datetime) for the idle sky.
    """

    def __init__(self, profile: Any = None, *, cache: ShowCache | None = None,
                 output_factory: OutputFactory | None = None,
                 output_backoff: Backoff | None = None, idle_go_s: float = 8.0,
                 fade_s: float = 2.0, frames: Iterator[int] | None = None,
                 wall_clock: Callable[[], Any] | None = None) -> None:
        self.cache = cache if cache is not None else ShowCache(profile)
        self.profile = profile
        self.output_factory = output_factory
        self.output_backoff = output_backoff or Backoff()
        self.idle_go_s = float(idle_go_s)
        self.fade_s = max(float(fade_s), 0.0)
        self.frames = frames if frames is not None else itertools.count()
        self.wall_clock = wall_clock
        self.closed = False

        self.mode = "dark"         # show | idle | idle-show | dark | ended
        self.runner: Any = None    # console.runner.ShowRunner
        self.offset = 0            # cue of the original show the runner's cue 0 is
        self.show_path: Path | None = None
        self.idle_motion: IdleMotion | None = None
        self._idle: IdleBehaviour | None = None
        self._idle_wait_s: float | None = None
        self._view: tuple[Any, Any, float] | None = None   # scene, pose, t_tdb_s
        self._now_s = 0.0
        self._last_s: float | None = None
        self._fade = (1.0, 1.0, 0.0, 0.0)   # from, to, t0_s, length_s
        self._released = True               # sources dropped once dark
        self._runner_fade = 0.0             # the runner's own BLACKOUT fade
        self._still: Any = None             # the quiet-hours image while dark, None = black

        self.output: FrameOutput | None = None
        self._output_restart_s: float | None = 0.0 if output_factory is not None else None
        self._output_recovering = False
        self._output_fresh = False
        self._next_frame_s: float | None = None
        self._dark_frame_written = False
        self._reports: list[PartReport] = []
        self._lamp_runner: Any = None       # the runner whose states go to the controllers
        self._passed: list[tuple[str, int | None]] = []

    # -- the ShowPlayer interface ---------------------------------------------------------------

    def start_show(self, show: Path, now_s: float, *, from_cue: int = 0) -> None:
        self._check_open()
        self._now_s = now_s
        loaded = self.cache.get(show)          # ShowUnavailable: nothing has changed yet
        cue = min(max(int(from_cue), 0), len(loaded.show.cues) - 1)
        before = self._lamp_runner, self._passed
        try:
            runner = self._start_runner(loaded, cue, now_s, lamps=True)
        except (ConsoleError, EngineError) as exc:
            # the show's own data (a flight that cannot be planned from this cue): a restart
            # would fail the same way
            self._lamp_runner, self._passed = before
            raise ShowUnavailable(f"{show}: cannot start at cue {cue}: {exc}") from None
        except BaseException:
            self._lamp_runner, self._passed = before
            raise
        self._drop_sources()      # the runner before, if any (not the new one's states)
        self.runner, self.offset, self.show_path = runner, cue, Path(show)
        self.mode = "show"
        self._fade_in(now_s)
        log.info("player: %s from cue %d (%s)", Path(show).name, cue, loaded.show.cues[cue].name)

    def start_idle(self, idle: IdleBehaviour, now_s: float) -> None:
        self._check_open()
        self._now_s = now_s
        self._drop_sources()
        self._idle = idle
        try:
            if idle.show is not None:
                self.runner = self._start_runner(self.cache.get(idle.show), 0, now_s)
                self.mode = "idle-show"
            elif idle.behavior is not None:
                scene = scene_now(self.wall_clock() if self.wall_clock else None)
                self.idle_motion = IdleMotion(idle, scene, self._idle_profile())
                self._view = (scene, self.idle_motion.pose, self.idle_motion.t_tdb_s)
                self.mode = "idle"
            else:
                self._go_black(now_s)
                return
        except (ShowUnavailable, ConsoleError, EngineError) as exc:
            # A configuration problem, not a fault a restart would cure: the dome stays dark.
            log.error("idle %s cannot run, the dome stays dark between shows: %s", idle.label, exc)
            self._drop_sources()
            self._go_black(now_s)
            return
        self._fade_in(now_s)

    def go_dark(self, now_s: float, *, still: Any = None) -> None:
        self._check_open()
        self._now_s = now_s
        self._go_black(now_s)
        self._still = still

    def command(self, kind: CommandKind, now_s: float) -> None:
        self._check_open()
        self._now_s = now_s
        if self.mode != "show" or self.runner is None:
            log.debug("player: %s with no show playing: ignored", kind.value)
            return
        if kind is CommandKind.STOP:
            # The runner's STOP would cut back to the show's start; the exhibit ends the show:
            # the view freezes where it is and fades to black.
            self._close_runner()
            self.mode = "ended"
            self._fade_to(1.0, now_s)
            return
        self.runner.command(kind, source="exhibit", t_mono_s=now_s)

    def tick(self, now_s: float) -> PlayerStatus:
        self._check_open()
        dt_s = 0.0 if self._last_s is None else max(now_s - self._last_s, 0.0)
        self._last_s = self._now_s = now_s
        status = self._advance(now_s, dt_s)
        if self.output_factory is not None:
            self._output_frame(now_s)
        reports, self._reports = tuple(self._reports), []
        passed, self._passed = tuple(self._passed), []
        down = ("renderer",) if self.output_factory is not None and self.output is None \
            and self._output_restart_s is not None and self._output_recovering else ()
        # Outputs the output layer reopens itself (a window whose X server went away): not a
        # fault of the player or its renderer, nothing restarts for them, but the health says
        # the dome has no picture.
        down += tuple(getattr(self.output, "down", ()))
        if reports or down or passed:
            status = PlayerStatus(status.activity, status.state, status.cue_index,
                                  status.waiting_for_go, status.finished, reports, down,
                                  passed if status.activity == "show" else ())
        return status

    def close(self) -> None:
        self.closed = True
        self._drop_sources()
        self._close_output()

    # -- motion ---------------------------------------------------------------------------------

    def _advance(self, now_s: float, dt_s: float) -> PlayerStatus:
        if self.mode == "show":
            frame = self.runner.tick(now_s)
            self._view = (self.runner.scene, frame.pose, frame.t_tdb_s)
            self._runner_fade = frame.fade
            behavior = self.runner.behavior
            finished = frame.state is State.FINISHED and (behavior is None or behavior.at_rest)
            status = PlayerStatus(
                "show", _lamp_state(self.runner), self.offset + frame.cue_index,
                waiting_for_go=self.runner.awaiting_go and frame.state is not State.FINISHED,
                finished=finished)
            if finished:
                self.mode = "ended"   # hold the last view until the supervisor says what next
            return status
        if self.mode == "idle-show":
            self._tick_idle_show(now_s)
            return PlayerStatus("idle", "idle")
        if self.mode == "idle":
            assert self.idle_motion is not None and self._view is not None   # set with the mode
            pose, t = self.idle_motion.step(dt_s)
            self._view = (self._view[0], pose, t)
            return PlayerStatus("idle", "idle")
        # dark or ended: whatever moved keeps moving while the picture fades, then it is dropped
        if not self._released:
            if self.runner is not None:
                frame = self.runner.tick(now_s)
                self._view = (self.runner.scene, frame.pose, frame.t_tdb_s)
            elif self.idle_motion is not None and self._view is not None:
                pose, t = self.idle_motion.step(dt_s)
                self._view = (self._view[0], pose, t)
            if self.mode == "dark" and self._fade_level(now_s) >= 1.0:
                self._drop_sources()
        if self.mode == "ended":
            return PlayerStatus("show", "finished", finished=True)
        return PlayerStatus("dark", "dark")

    def _tick_idle_show(self, now_s: float) -> None:
        frame = self.runner.tick(now_s)
        self._view = (self.runner.scene, frame.pose, frame.t_tdb_s)
        self._runner_fade = frame.fade
        behavior = self.runner.behavior
        if frame.state is State.FINISHED and (behavior is None or behavior.at_rest):
            # the loop: from the top, from where the show started
            assert self._idle is not None and self._idle.show is not None
            self._close_runner()
            self.runner = self._start_runner(self.cache.get(self._idle.show), 0, now_s)
            self._idle_wait_s = None
        elif self.runner.awaiting_go:
            if self._idle_wait_s is None:
                self._idle_wait_s = now_s
            elif now_s - self._idle_wait_s >= self.idle_go_s:
                self._idle_wait_s = None
                self.runner.command(CommandKind.GO, source="exhibit-idle", t_mono_s=now_s)
        else:
            self._idle_wait_s = None

    def _start_runner(self, loaded: LoadedShow, cue: int, now_s: float, *, lamps: bool = False):
        """A runner for ``loaded`` from cue ``cue``, its first GO given. With ``lamps`` its
        state changes from that GO on are kept for the controllers (:attr:`PlayerStatus.passed`)."""
        show = loaded.from_cue(cue)
        events = EventLog(keep=False)   # weeks of shows: nothing kept in memory
        events.subscribe(self._on_event)
        runner = ShowRunner(show, loaded.scene, loaded.profile, clock=lambda: self._now_s,
                            events=events, plans=loaded.plans_from(cue), plan_ahead=True)
        if lamps:
            # subscribed after the runner is built: its first standby, before the exhibit's own
            # GO, is not a state the boxes should act on
            self._lamp_runner, self._passed = runner, []
            events.subscribe(lambda record: self._on_state(runner, cue, record))
        try:
            outcome = runner.command(CommandKind.GO, source="exhibit", t_mono_s=now_s)
            if not outcome.accepted:
                raise RunnerError(f"{loaded.path}: the show did not start ({outcome.reason})")
        except BaseException:
            runner.close()
            raise
        self._runner_fade = 0.0
        return runner

    def _on_event(self, record: dict) -> None:
        event = record["event"]
        if event in ("ignored", "rejected", "note"):
            log.info("runner %s: %s (cue %s, %s)", event, record.get("reason", ""),
                     record.get("cue"), record.get("state"))
        elif event == "state":
            log.debug("runner state %s -> %s (%s)", record.get("from"), record.get("to"),
                      record.get("reason", ""))

    def _on_state(self, runner: Any, offset: int, record: dict) -> None:
        """Keep a state change of the show's runner for the controllers."""
        if record["event"] != "state" or runner is not self._lamp_runner:
            return
        self._passed.append((_lamp_state(runner), offset + runner.cue_index))

    def _close_runner(self) -> None:
        if self.runner is self._lamp_runner:
            self._lamp_runner = None
            self._passed = []
        runner, self.runner = self.runner, None
        if runner is not None:
            runner.close()

    def _drop_sources(self) -> None:
        self._close_runner()
        self.idle_motion = None
        self._idle_wait_s = None
        self._released = True
        self._runner_fade = 0.0

    def _idle_profile(self) -> Any:
        return load_profile(self.profile if self.profile is not None else DEFAULT_IDLE_PROFILE)

    def _check_open(self) -> None:
        if self.closed:
            raise RunnerError("the exhibit player is closed")

    # -- fades ----------------------------------------------------------------------------------

    def _fade_level(self, now_s: float) -> float:
        a, b, t0, length = self._fade
        if length <= 0.0 or now_s >= t0 + length:
            return b
        return a + (b - a) * smootherstep((now_s - t0) / length)

    def _fade_to(self, target: float, now_s: float) -> None:
        self._fade = (self._fade_level(now_s), target, now_s, self.fade_s)
        self._dark_frame_written = False

    def _fade_in(self, now_s: float) -> None:
        self._released = False
        self._still = None
        self._fade = (1.0, 0.0, now_s, self.fade_s)   # a cut to black, then the new picture
        self._dark_frame_written = False

    def _go_black(self, now_s: float) -> None:
        self.mode = "dark"
        self._still = None
        self._released = self.runner is None and self.idle_motion is None
        self._fade_to(1.0, now_s)

    # -- output ---------------------------------------------------------------------------------

    def _output_frame(self, now_s: float) -> None:
        if self.output is None:
            if self.output_factory is None or self._output_restart_s is None or now_s < self._output_restart_s:
                return
            try:
                self.output = self.output_factory()
            except Exception as exc:  # noqa: BLE001 - building the renderer can fail; retry
                self._output_failed(exc, now_s)
                return
            self._output_restart_s = None
            self._output_fresh = True
            self._dark_frame_written = False   # a new renderer gets its black frame too
            self._next_frame_s = now_s
        if now_s < (self._next_frame_s or 0.0):
            return
        fade = 1.0 if self._view is None else max(self._fade_level(now_s), self._runner_fade)
        if fade >= 1.0:
            if self._dark_frame_written and not getattr(self.output, "every_frame", False):
                return   # one black frame is enough; nothing to draw until the next picture
            self._dark_frame_written = True
        scene, pose, t = self._view if self._view is not None else (None, None, 0.0)
        # Quiet hours with an image: once the picture has faded out, the still instead of black.
        still = self._still if fade >= 1.0 and self.mode == "dark" else None
        try:
            self.output.write(OutputFrame(next(self.frames), now_s, scene, pose, t, fade, still))
        except Exception as exc:  # noqa: BLE001 - any renderer failure: restart that part
            self._output_failed(exc, now_s)
            return
        if self._output_fresh:
            # the first frame of this renderer: whatever failed before (here, or in a player or
            # process before this one) is recovered
            self._output_fresh = self._output_recovering = False
            self._reports.append(PartReport("renderer", "recovered"))
        period = 1.0 / self.output.fps
        self._next_frame_s = (self._next_frame_s or now_s) + period
        if self._next_frame_s <= now_s:   # late: drop frames rather than catch up in a burst
            self._next_frame_s = now_s + period

    def _output_failed(self, exc: BaseException, now_s: float) -> None:
        self._close_output()
        self._output_restart_s = self.output_backoff.on_fault(now_s)
        self._output_recovering = True
        self._dark_frame_written = False
        self._reports.append(PartReport("renderer", "fault", f"{exc!r}; restarting in "
                                        f"{self._output_restart_s - now_s:.0f} s"))

    def _close_output(self) -> None:
        output, self.output = self.output, None
        if output is not None:
            try:
                output.close()
            except Exception as exc:  # noqa: BLE001 - it is being replaced anyway
                log.warning("renderer close failed: %r", exc)


def _lamp_state(runner: Any) -> str:
    """The state the controllers are told: ``standby`` wherever only a GO moves the show on (as
    ``domepilot play`` tells them), else the runner's state."""
    if runner.awaiting_go and runner.state is not State.FINISHED:
        return "standby"
    return str(runner.state.value)
