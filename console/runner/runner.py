"""The show runner: cues played as slides, driven by commands and a frame tick.

The runner knows nothing of threads or devices: a supervisor (``domepilot play``, a test) feeds
it commands with :meth:`ShowRunner.command` and calls :meth:`ShowRunner.tick` once per frame; the
clock is injected, so tests drive it with a fake clock at jittering frame times. States and the
commands each accepts are declared in :mod:`console.runner.states`.

Motion rules:

- A flight starts from where the camera actually is (after free navigation, or wherever a
  behaviour left it) at the current simulation time. Its path comes from the first of: the
  preflight's plan for the cue (``plans``), when the cue starts from the pose and scene time the
  preflight planned it from (:mod:`console.runner.handover`); the plan made ahead in a worker
  thread while the camera rested, or while a behaviour eased out after GO from the pose it
  would rest in (``plan_ahead``), when it was made from exactly this pose
  (:mod:`console.runner.ahead`); else it is planned at GO. The ``cue`` event says which
  (``plan``: a :class:`~console.runner.motion.PlanSource`, ``preflight``, ``ahead`` or ``go``).
  :meth:`ShowRunner.close` ends the worker.
- What moves the camera is one value (:mod:`console.runner.motion`): resting under a behaviour
  (a timed stop counting in it), leaving for a requested flight (the behaviour easing out, or a
  flight braking), or flying.
- PAUSE eases the flight's speed factor to 0 over ``pause_ease_s`` (smootherstep: the
  deceleration peaks at 15/8 of the mean, no freeze, no jump); CONTINUE eases it back to 1 along
  the same path, which still ends exactly at its end state.
- Leaving a stop first eases the behaviour out (its rate goes to 0), then the next flight, whose
  speed profile starts at rest, begins from that pose: no jump in position or velocity.
- SKIP jumps to the end of the flight (a cut); STOP/RESET cuts back to the start, standby at the
  first cue; BLACKOUT fades to black over ``blackout_fade_s`` and freezes the show beneath
  (flights ease to rest, timed stops stop counting) until BLACKOUT again.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from domepilot.console.errors import RunnerError
from domepilot.console.runner.ahead import PlanAhead
from domepilot.console.runner.events import EventLog
from domepilot.console.runner.frame import Frame
from domepilot.console.runner.handover import PreflightPlans, StartTolerance
from domepilot.console.runner.motion import (
    Flight,
    FlightKind,
    FlightRequest,
    Flying,
    Leaving,
    Motion,
    PlanSource,
    Resting,
)
from domepilot.console.runner.states import CHANGES, COMMANDS, Action, State
from domepilot.console.show import planning
from domepilot.console.show.model import Cue, Show, StopSpec, Until, Waypoint
from domepilot.console.show.planning import start_pose
from domepilot.devices.commands import Command, CommandKind
from domepilot.devices.lockout import GoLockout
from domepilot.engine.behaviors import Behavior, BehaviorContext, start_behavior
from domepilot.engine.camera import Pose
from domepilot.engine.easing import smootherstep
from domepilot.engine.ephemeris import clamp_to_range, valid_range_tdb_s
from domepilot.engine.navstate import NavigationState
from domepilot.engine.path.spec import Instruction
from domepilot.engine.path.traversal import TIME_EPS_S
from domepilot.engine.profile import load_profile
from domepilot.engine.scene import Scene
from domepilot.engine.timeutil import parse_time


@dataclass(frozen=True)
class Outcome:
    """The result of a command: ``accepted``, or why not (``reason``), and the state after it."""

    accepted: bool
    state: State
    reason: str = ""
    action: Action | None = None


class ShowRunner:
    """Plays ``show`` in ``scene`` (default: the built-in scene at the show's time).

    ``plans``: the preflight's plans of this show (``preflight(show, scene, profile)``, one per
    cue, or a :class:`PreflightPlans`), flown when a cue starts where they were planned from;
    ``tolerance`` says how close that must be. ``plan_ahead``: plan the next flight in a worker
    thread while the camera rests (for real-time front ends; call :meth:`close` at the end).
    """

    # Set in _init_show_state (declared here so that the properties above it know their types).
    state: State
    cue_index: int
    pose: Pose
    t_tdb_s: float
    _motion: Motion

    def __init__(self, show: Show, scene=None, profile: Any = None, *,
                 clock: Callable[[], float] = time.monotonic, events: EventLog | None = None,
                 go_lockout_s: float | None = None, plans: Sequence[Any] | PreflightPlans | None = None,
                 tolerance: StartTolerance = StartTolerance(), plan_ahead: bool = False) -> None:
        self.show = show
        self.profile = load_profile(profile if profile is not None else show.profile)
        if scene is None:
            scene = Scene.default(at=show.time)
        elif show.time is not None:
            if parse_time(show.time) != scene.t_tdb_s:
                scene = scene.at(show.time)
        self.scene = scene
        self.clock = clock
        self.events = events if events is not None else EventLog()
        self.lockout = GoLockout(show.go_lockout_s if go_lockout_s is None else go_lockout_s)
        self._handlers: dict[Action, Callable[[], str | None]] = {
            Action.START_CUE: self._start_cue, Action.NEXT_CUE: self._next_cue,
            Action.PAUSE: self._pause, Action.RESUME: self._resume, Action.SKIP: self._skip,
            Action.BACK: self._back, Action.BLACKOUT_IN: self._blackout_in,
            Action.BLACKOUT_OUT: self._blackout_out, Action.RESET: self._reset,
        }
        missing = set(Action) - set(self._handlers)
        if missing:
            raise RunnerError(f"runner has no handler for {sorted(a.value for a in missing)}")
        self._cue_targets = [scene.node(c.target).id for c in show.cues]
        if plans is not None and not isinstance(plans, PreflightPlans):
            plans = PreflightPlans(plans, tolerance)
        if plans is not None and len(plans) != len(show.cues):
            raise RunnerError(f"{len(plans)} preflight plans for a show of {len(show.cues)} cues")
        self._plans: PreflightPlans | None = plans
        self._ahead: PlanAhead | None = PlanAhead() if plan_ahead else None
        self._still_view: tuple | None = None     # the camera at the previous tick (bytes, t)
        self._looked_ahead: tuple | None = None   # (cue, view) already provided for
        #: Flights begun by where their path came from: preflight, ahead, go.
        self.plan_counts = {source.value: 0 for source in PlanSource}
        self._arrivals: dict[int, tuple[Pose, float]] = {}   # cue -> (pose, t_tdb_s) where it ended
        self.start_pose = start_pose(show, scene)
        self.start_t_tdb_s = scene.t_tdb_s
        self._scene_cache = scene
        self._frame_index = 0
        self._last_tick_s: float | None = None
        self._time_limit_noted = False
        self._now_s = clock()
        self.fade = 0.0
        self._fade_ramp: tuple[float, float, float, float] | None = None   # from, to, elapsed, length
        self.state_changes = 0   # every change of state, so a watcher that samples once a frame sees them
        self._init_show_state()
        self.events.write("state", self._now_s, to=self.state.value, **self._where())

    # -- public API -----------------------------------------------------------------------------

    @property
    def cue_name(self) -> str:
        return self.show.cues[self.cue_index].name

    @property
    def awaiting_go(self) -> bool:
        """True when only an operator's command moves the show on (standby, a stop until GO,
        finished)."""
        return self.state in (State.STANDBY, State.FINISHED) or (
            self.state is State.HOLDING and not self._stop_timed)

    @property
    def flight(self):
        """The path (engine.path.Path) being flown, or None."""
        return None if self._flight is None else self._flight.path

    @property
    def motion(self) -> Motion:
        """What moves the camera now: :class:`Resting`, :class:`Leaving` or :class:`Flying`."""
        return self._motion

    @property
    def ahead(self) -> PlanAhead | None:
        """The plan-ahead worker (None without ``plan_ahead``, or once closed)."""
        return self._ahead

    @property
    def behavior(self) -> Behavior | None:
        """The running stop behaviour, or None."""
        return self._behavior

    @property
    def flight_left_s(self) -> float | None:
        """Planned time left in the flight under way (s, at the planned speed), or None."""
        flight = self._flight
        if flight is None:
            return None
        return max(0.0, float(flight.path.duration) - float(flight.traversal.t_s))

    @property
    def stop_left_s(self) -> float | None:
        """Time left in a timed stop that is counting (s), or None (no stop, or one until GO)."""
        motion = self._motion
        if self._logical_state is not State.HOLDING or not isinstance(motion, Resting) \
                or motion.stop_elapsed_s is None:
            return None
        return max(0.0, self.show.cues[self.cue_index].stop.duration_s - motion.stop_elapsed_s)

    def command(self, command: Command | CommandKind | str, *, source: str = "api",
                input_name: str | None = None, t_mono_s: float | None = None) -> Outcome:
        """Apply an operator command now. Never raises for a command that does not apply:
        the outcome says why and the event log has it."""
        t_cmd: float | None
        if isinstance(command, Command):
            kind, source, input_name, t_cmd = command.kind, command.source, command.input, command.t_mono_s
        else:
            kind = command if isinstance(command, CommandKind) else CommandKind.parse(str(command))
            t_cmd = t_mono_s
        now = self.clock() if t_cmd is None else float(t_cmd)
        self._now_s = now
        fields = {"command": kind.value, "source": source, "input": input_name, **self._where()}
        if kind is CommandKind.GO and not self.lockout.offer(now):
            gap = self.lockout.since_last_s(now)
            reason = f"GO lockout: {gap:.3f} s after the previous GO (minimum {self.lockout.min_interval_s:g} s)"
            self.events.write("rejected", now, reason=reason, **fields)
            return Outcome(False, self.state, reason)
        action = COMMANDS[self.state].get(kind)
        if action is None:
            reason = f"{kind.value} does not apply in state {self.state.value}"
            self.events.write("ignored", now, reason=reason, **fields)
            return Outcome(False, self.state, reason)
        self.events.write("command", now, action=action.value, **fields)
        refused = self._handlers[action]()
        if refused:
            self.events.write("ignored", now, reason=refused, **fields)
            return Outcome(False, self.state, refused, action)
        return Outcome(True, self.state, "", action)

    def navigate(self, pose: Pose, *, source: str = "api") -> bool:
        """The operator's free navigation: put the camera at ``pose`` (world, m). Accepted while
        the camera rests under a behaviour that allows it (``hold`` with ``free = true``); the
        next flight is then planned from there."""
        now = self.clock()
        ok = (self.state in (State.STANDBY, State.HOLDING, State.FINISHED) and self._flight is None
              and self._behavior is not None and self._behavior.navigate(pose))
        if ok:
            self.pose = pose
            if self._ahead is not None:
                self._ahead.discard()    # planned from where the camera was
            self._looked_ahead = None
        self.events.write("navigate" if ok else "ignored", now, source=source,
                          reason=None if ok else f"free navigation not allowed in state {self.state.value}"
                          + (f" with behavior {self._behavior.name!r}" if self._behavior else ""),
                          **self._where())
        return ok

    def close(self) -> None:
        """End the plan-ahead worker thread (the runner goes on planning at GO). Safe to call
        twice."""
        if self._ahead is not None:
            self._ahead.close()
            self._ahead = None

    def __enter__(self) -> ShowRunner:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _note_time_limit(self, now: float) -> None:
        """Log once that the scene time reached an edge of the ephemeris (the clamp holds it
        exactly there) and stands still."""
        if self._time_limit_noted:
            return
        lo, hi = valid_range_tdb_s()
        if self.t_tdb_s not in (lo, hi):
            return
        self._time_limit_noted = True
        edge, advice = ("end", "start earlier") if self.t_tdb_s == hi else ("start", "start later")
        self.events.write("time_limit", now, t_tdb_s=self.t_tdb_s,
                          message=f"the scene time reached the {edge} of the DE421 ephemeris and stands "
                                  f"still there; lower the show's time_rate or {advice}",
                          **self._where())

    def tick(self, now_s: float | None = None) -> Frame:
        """Advance to ``now_s`` (default: the clock) and return the frame."""
        now = self.clock() if now_s is None else float(now_s)
        dt = 0.0 if self._last_tick_s is None else max(now - self._last_tick_s, 0.0)
        self._last_tick_s = now
        self._now_s = now
        self._advance_fade(dt)
        if self._flight is not None:
            path_pose = self._flight.traversal.step(dt)
            if self.show.time_rate:
                self.t_tdb_s = clamp_to_range(self.t_tdb_s + self.show.time_rate * dt)
            self.pose = self._world_pose(path_pose)
        elif self._behavior is not None:
            frame = self._behavior.step(dt)
            self.pose, self.t_tdb_s = frame.pose, frame.t_tdb_s
        self._note_time_limit(now)
        self._try_begin_flight()
        counting = self._stop_timed
        if isinstance(self._motion, Flying) and self._motion.flight.traversal.done:
            self._arrive()
        # A stop counts from the frame of arrival on (not the flight's last frame time).
        motion = self._motion
        if counting and isinstance(motion, Resting) and motion.stop_elapsed_s is not None \
                and self.state is State.HOLDING:
            elapsed_s = motion.stop_elapsed_s + dt
            self._motion = Resting(motion.behavior, elapsed_s)
            if elapsed_s >= self.show.cues[self.cue_index].stop.duration_s - TIME_EPS_S:
                self._stop_ended()
        if self._ahead is not None:
            self._look_ahead()
        speed = 0.0 if self._flight is None else float(self._flight.traversal.speed_factor)
        out = Frame(self._frame_index, now, dt, self.pose, self.t_tdb_s, self.fade, self.state,
                    self.cue_index, self.cue_name, speed)
        self._frame_index += 1
        return out

    # -- state ----------------------------------------------------------------------------------

    def _init_show_state(self) -> None:
        self.state = State.STANDBY
        self.cue_index = 0
        self._before_blackout: State | None = None
        self.pose = self.start_pose
        self.t_tdb_s = self.start_t_tdb_s
        self._motion = Resting(self._make_behavior("hold", {}, self.start_pose.anchor or "Earth"))
        if self._ahead is not None:
            self._ahead.discard()
        self._still_view = self._looked_ahead = None

    def _where(self) -> dict[str, Any]:
        return {"state": self.state.value, "cue": self.cue_index, "cue_name": self.cue_name}

    def _goto(self, new: State, why: str) -> None:
        """Change state (under a blackout, the state beneath it)."""
        if self.state is State.BLACKOUT and new is not State.BLACKOUT and why != "reset" \
                and why != "blackout":
            if (self._before_blackout, new) not in CHANGES and self._before_blackout is not new:
                raise RunnerError(f"state change {self._before_blackout} -> {new} is not declared")
            self._before_blackout = new
            self.events.write("state", self._now_s, **{"from": State.BLACKOUT.value}, to=new.value,
                              beneath="blackout", reason=why, cue=self.cue_index, cue_name=self.cue_name)
            return
        if new is self.state:
            return
        if (self.state, new) not in CHANGES:
            raise RunnerError(f"state change {self.state.value} -> {new.value} is not declared")
        old, self.state = self.state, new
        self.state_changes += 1
        self.events.write("state", self._now_s, **{"from": old.value}, to=new.value, reason=why,
                          cue=self.cue_index, cue_name=self.cue_name)

    @property
    def _logical_state(self) -> State:
        return self._before_blackout if self.state is State.BLACKOUT and self._before_blackout else self.state

    @property
    def _paused(self) -> bool:
        """PAUSE holds the flight (or the one asked for) at rest, under a blackout too."""
        return self._logical_state is State.PAUSED

    @property
    def _flight(self) -> Flight | None:
        """The flight that moves the camera: under way, or braking for the one asked for."""
        motion = self._motion
        if isinstance(motion, Flying):
            return motion.flight
        if isinstance(motion, Leaving) and isinstance(motion.easing, Flight):
            return motion.easing
        return None

    @property
    def _behavior(self) -> Behavior | None:
        """The behaviour that moves the camera: resting, or easing out for the flight asked for."""
        motion = self._motion
        if isinstance(motion, Resting):
            return motion.behavior
        if isinstance(motion, Leaving) and not isinstance(motion.easing, Flight):
            return motion.easing
        return None

    @property
    def _stop_timed(self) -> bool:
        """A timed stop is counting."""
        return isinstance(self._motion, Resting) and self._motion.stop_elapsed_s is not None

    # -- actions --------------------------------------------------------------------------------

    def _start_cue(self) -> str | None:
        self._goto(State.FLYING, "go")
        self._request_flight(self.cue_index, FlightKind.CUE)
        return None

    def _next_cue(self) -> str | None:
        if self.cue_index >= len(self.show.cues) - 1:
            self._release_behavior()
            self._goto(State.FINISHED, "go at the last cue")
            return None
        self.cue_index += 1
        self._goto(State.FLYING, "go")
        self._request_flight(self.cue_index, FlightKind.CUE)
        return None

    def _pause(self) -> str | None:
        if isinstance(self._motion, Flying):
            self._motion.flight.traversal.pause(self.show.pause_ease_s)
        self._goto(State.PAUSED, "pause")
        return None

    def _resume(self) -> str | None:
        if isinstance(self._motion, Flying):
            self._motion.flight.traversal.resume(self.show.pause_ease_s)
        self._goto(State.FLYING, "continue")
        return None

    def _skip(self) -> str | None:
        if isinstance(self._motion, Leaving):
            self._begin_flight()
        if not isinstance(self._motion, Flying):
            return "no flight to skip"
        flight = self._motion.flight
        tr = flight.traversal
        tr.t_s = flight.path.duration
        self.pose = self._world_pose(tr.pose())
        self._arrive()
        return None

    def _back(self) -> str | None:
        state = self._logical_state
        if state in (State.FLYING, State.PAUSED):
            target = self.cue_index - 1
        elif state is State.STANDBY:
            if self.cue_index == 0:
                return "back: already at the start"
            target = self.cue_index - 2
        else:   # holding at a cue, or finished at the last one
            target = self.cue_index - 1
        if target < 0:
            self.cue_index = 0
            self._goto(State.FLYING, "back to the start")
            self._request_flight(0, FlightKind.START)
        else:
            self.cue_index = target
            self._goto(State.FLYING, f"back to cue {target}")
            self._request_flight(target, FlightKind.BACK)
        return None

    def _blackout_in(self) -> str | None:
        self._before_blackout = self.state
        self._goto(State.BLACKOUT, "blackout")
        self._ramp_fade(1.0)
        if isinstance(self._motion, Flying) and not self._paused:
            self._motion.flight.traversal.pause(self.show.pause_ease_s)
        return None

    def _blackout_out(self) -> str | None:
        beneath = self._before_blackout or State.STANDBY
        self._before_blackout = None
        self._goto(beneath, "blackout")
        self._ramp_fade(0.0)
        if isinstance(self._motion, Flying) and not self._paused:
            self._motion.flight.traversal.resume(self.show.pause_ease_s)
        return None

    def _reset(self) -> str | None:
        old = self.state
        self._init_show_state()
        self.state = old
        self._goto(State.STANDBY, "reset")
        self._ramp_fade(0.0)
        return None

    # -- flights --------------------------------------------------------------------------------

    def _request_flight(self, cue: int, kind: FlightKind) -> None:
        """Plan a flight once the camera is at rest: ease the behaviour out, or bring a flight
        under way to rest first (BACK mid-flight). A request while leaving replaces the one
        waiting (a timed stop no longer counts)."""
        motion = self._motion
        if isinstance(motion, Resting):
            easing: Behavior | Flight = motion.behavior
        elif isinstance(motion, Flying):
            easing = motion.flight
        else:
            easing = motion.easing
        self._motion = Leaving(FlightRequest(cue, kind), easing)
        self._release_behavior()
        if isinstance(easing, Flight) and not easing.traversal.done:
            easing.traversal.pause(self.show.pause_ease_s)
        self._plan_for_rest(cue, kind)
        self._try_begin_flight()

    def _plan_for_rest(self, index: int, kind: FlightKind) -> None:
        """While a released behaviour eases out (an orbit coming to rest), plan the flight from
        the pose it will rest in: the envelope's integral is fixed from the release on, so that
        pose is known now. The flight takes the plan only if the camera rests there exactly (a
        show whose time runs on moves the target meanwhile: then it is planned at GO)."""
        b = self._behavior
        if self._ahead is None or kind is not FlightKind.CUE or b is None or b.at_rest \
                or index >= len(self.show.cues):
            return
        env = b.envelope
        if env.release_tau is None:
            return
        rest = b.frame_at(env.release_tau + env.ease_out_s)
        self._plan_ahead_from(index, rest.pose, rest.t_tdb_s)

    def _plan_ahead_from(self, index: int, pose: Pose, t_tdb_s: float) -> None:
        """Have cue ``index``'s flight from ``pose`` at ``t_tdb_s`` planned in the worker, unless
        the preflight has it or the job on hand is that flight already."""
        cue = self.show.cues[index]
        scene = self._scene_at(t_tdb_s)
        if self._plans is not None and self._plans.find(index, cue, self.show.curve, self.profile,
                                                        pose, scene) is not None:
            return
        ahead = self._ahead
        if ahead is not None and not ahead.has(index, pose, scene.t_tdb_s):
            ahead.submit(index, cue, scene, pose, self.profile, self.show.curve)

    def _try_begin_flight(self) -> None:
        motion = self._motion
        if not isinstance(motion, Leaving):
            return
        easing = motion.easing
        if isinstance(easing, Flight):
            if not easing.traversal.done and easing.traversal.speed_factor > 0.0:
                return
        elif not easing.at_rest:
            return
        self._begin_flight()

    def _begin_flight(self) -> None:
        motion = self._motion
        assert isinstance(motion, Leaving)      # the callers checked
        cue_index, kind = motion.request.cue, motion.request.kind
        # The request is taken: should planning raise, the camera stays with what moved it.
        easing = motion.easing
        self._motion = Flying(easing) if isinstance(easing, Flight) else Resting(easing)
        scene = self._scene_at(self.t_tdb_s)
        cue = self.show.cues[cue_index]
        if kind is FlightKind.START:
            cue = self._cue_to_pose(self.start_pose, self.start_pose.anchor or "Earth", self.start_t_tdb_s)
        elif kind is FlightKind.BACK and cue_index in self._arrivals:
            # Back to the view the cue ended in (the default view would depend on the approach).
            pose, t_tdb_s = self._arrivals[cue_index]
            cue = self._cue_to_pose(pose, self._cue_targets[cue_index], t_tdb_s)
        path, source = self._plan(cue_index, kind, cue, scene)
        self.plan_counts[source.value] += 1
        flight = Flight(path, cue_index, kind, scene.t_tdb_s)
        self._motion = Flying(flight)
        if self._paused or self.state is State.BLACKOUT:
            flight.traversal.speed_factor = 0.0
        self.events.write("cue", self._now_s, kind=kind.value, duration_s=round(path.duration, 6),
                          length_m=path.length_m, plan=source.value, **self._where())

    def _plan(self, cue_index: int, kind: FlightKind, cue, scene) -> tuple[Any, PlanSource]:
        """The path of the flight beginning now from ``self.pose`` in ``scene``, and where it
        came from."""
        if kind is FlightKind.CUE and self._plans is not None:
            flight = self._plans.find(cue_index, cue, self.show.curve, self.profile, self.pose, scene)
            if flight is not None:
                if self._ahead is not None:
                    self._ahead.discard()
                return flight.path, PlanSource.PREFLIGHT
        if self._ahead is not None:
            # A BACK flight is never planned ahead: take() finds no job for it and drops any.
            flight = self._ahead.take(cue_index if kind is FlightKind.CUE else -1, self.pose, scene.t_tdb_s)
            if flight is not None:
                return flight.path, PlanSource.AHEAD
        path = planning.plan_flight(cue, scene, self.pose, self.profile, self.show.curve,
                                    last_only=kind is not FlightKind.CUE).path
        return path, PlanSource.GO

    def _look_ahead(self) -> None:
        """While the camera rests where it rested at the previous tick, in standby or a stop,
        plan the flight that GO would begin (unless the preflight has it)."""
        pose = self.pose
        view = (np.asarray(pose.position).tobytes(), pose.rotation.as_quat(canonical=False).tobytes(),
                pose.anchor, self.t_tdb_s)
        still, self._still_view = view == self._still_view, view
        if not still or not isinstance(self._motion, Resting):
            return
        state = self._logical_state
        if state is State.STANDBY:
            index = self.cue_index
        elif state is State.HOLDING:
            index = self.cue_index + 1
        else:
            return
        if index >= len(self.show.cues) or self._looked_ahead == (index, view):
            return
        self._looked_ahead = (index, view)
        self._plan_ahead_from(index, pose, self.t_tdb_s)

    def _cue_to_pose(self, pose: Pose, anchor: str, t_tdb_s: float):
        """A one-waypoint cue whose target is ``pose``, held relative to node ``anchor``."""
        state = NavigationState.from_pose(pose, self.scene, anchor, "Root", t_tdb_s)
        return Cue(0, "back", (Waypoint(Instruction(0, "back", "NavigationState", navigation_state=state)),),
                   StopSpec())

    def _arrive(self) -> None:
        motion = self._motion
        assert isinstance(motion, Flying)       # the callers checked
        flight = motion.flight
        cue = self.show.cues[flight.cue]
        self.events.write("arrived", self._now_s, kind=flight.kind.value, **self._where())
        if flight.kind is FlightKind.START:
            self._motion = Resting(self._make_behavior("hold", {}, self.start_pose.anchor or "Earth"))
            self.cue_index = 0
            self._goto(State.STANDBY, "back at the start")
            return
        target = self._cue_targets[flight.cue]
        if flight.kind is FlightKind.CUE:
            self._arrivals[flight.cue] = (self.pose, self.t_tdb_s)
        stop = cue.stop
        if flight.kind is FlightKind.CUE and stop.until is Until.DURATION and stop.duration_s == 0.0:
            self._motion = Resting(self._make_behavior("hold", {}, target))
            self._stop_ended()
            return
        timed = flight.kind is FlightKind.CUE and stop.until is Until.DURATION
        self._motion = Resting(self._make_behavior(stop.behavior, stop.params, target), 0.0 if timed else None)
        self._goto(State.HOLDING, "arrived")

    def _stop_ended(self) -> None:
        cue = self.show.cues[self.cue_index]
        motion = self._motion
        assert isinstance(motion, Resting)      # a stop ends at rest
        self._motion = Resting(motion.behavior)
        self.events.write("stop-ended", self._now_s, **self._where())
        last = self.cue_index >= len(self.show.cues) - 1
        if last:
            self._release_behavior()
            self._goto(State.FINISHED, "last cue ended")
        elif cue.auto_follow:
            self.cue_index += 1
            self._goto(State.FLYING, "auto-follow")
            self._request_flight(self.cue_index, FlightKind.CUE)
        else:
            self._release_behavior()
            self.cue_index += 1
            self._goto(State.STANDBY, "stop ended")

    def _make_behavior(self, name: str, params: dict, target: str) -> Behavior:
        ctx = BehaviorContext(self.scene, target, self.pose, self.t_tdb_s, self.profile, self.show.time_rate)
        behavior = start_behavior(name, ctx, params)
        for note in behavior.notes:
            self.events.write("note", self._now_s, reason=note, **self._where())
        return behavior

    def _release_behavior(self) -> None:
        if self._behavior is not None:
            self._behavior.release()

    # -- helpers --------------------------------------------------------------------------------

    def _scene_at(self, t_tdb_s: float):
        if self._scene_cache.t_tdb_s != t_tdb_s:
            self._scene_cache = self.scene.at(t_tdb_s)
        return self._scene_cache

    def _world_pose(self, path_pose) -> Pose:
        """The path pose at the current simulation time: where simulation time has moved on since
        the flight was planned, the camera keeps its offset from its anchor node."""
        if self._flight is None or self.t_tdb_s == self._flight.t_built_s or path_pose.anchor is None:
            return path_pose
        centre = self.scene.position(path_pose.anchor, self.t_tdb_s)
        return Pose(np.asarray(centre) + path_pose.offset_m, path_pose.rotation, path_pose.anchor)

    def _ramp_fade(self, target: float) -> None:
        length = self.show.blackout_fade_s
        if length <= 0:
            self.fade, self._fade_ramp = target, None
        else:
            self._fade_ramp = (self.fade, target, 0.0, length)

    def _advance_fade(self, dt_s: float) -> None:
        if self._fade_ramp is None:
            return
        a, b, elapsed, length = self._fade_ramp
        elapsed = min(elapsed + dt_s, length)
        self.fade = a + (b - a) * smootherstep(elapsed / length)
        self._fade_ramp = None if elapsed >= length else (a, b, elapsed, length)
