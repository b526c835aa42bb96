"""Where the exhibit player's frames go: optional, so the exhibit also runs headless without GL.

A :class:`FrameOutput` takes one :class:`OutputFrame` per frame (scene, camera pose, simulation
time, fade) and may raise: the player treats that as a fault of its ``renderer`` part, closes the
output and builds a new one after a backoff (console.exhibit.backoff), while the show goes on.
:class:`RenderOutput` is the real one: the output layer of console.output (the live window on
the dome's screen, recordings, streams, numbered frames), built when the player needs it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from domepilot.console.errors import OutputError
from domepilot.console.exhibit.quiet import fit_still
from domepilot.console.output import OutputLayer, OutputSpec, parse_outputs
from domepilot.engine.camera import Pose
from domepilot.engine.profile import load_profile
from domepilot.engine.render import FrameView, output_settings


@dataclass(frozen=True, eq=False)
class OutputFrame:
    """One frame for the output: ``pose`` (world ICRF, m) in ``scene`` at ``t_tdb_s`` (J2000 TDB
    s), ``fade`` (0 picture, 1 black), ``index`` (frames since the exhibit started) and the
    supervisor clock ``t_mono_s``. A black frame (``fade`` 1) may come without a scene and pose
    (a dark dome before anything has played); ``still`` (quiet hours with an image: the
    schedule's decoded (H, W, 3) uint8 picture) is shown instead of black, fitted to the frame
    (console.exhibit.quiet.fit_still)."""

    index: int
    t_mono_s: float
    scene: Any
    pose: Pose | None
    t_tdb_s: float
    fade: float
    still: Any = None

    @property
    def black(self) -> bool:
        return self.fade >= 1.0 or self.pose is None


class FrameOutput(Protocol):
    """A frame sink; ``fps`` is the rate at which the player offers frames. One that reopens
    outputs of its own (:class:`RenderOutput`) may also have ``down``: the labels of those
    waiting for their reopen, which the player reports as down parts."""

    fps: float

    def write(self, frame: OutputFrame) -> None:
        """Draw (and store or show) ``frame``; raise on failure."""

    def close(self) -> None:
        """Release GL and files; safe to call twice."""


OutputFactory = Callable[[], FrameOutput]


class RenderOutput:
    """The exhibit's picture through the output layer (console.output): the profile's frames
    (size override ``size_px``) to ``outputs`` (``--output`` specs: a window on the dome's
    screen, files, streams) and, with ``out_dir``, numbered frames there. ``window_factory``:
    the layer's (a stand-in window for tests; None: the live window).

    Inside the layer a lost window or stream is logged (``log_event``) and reopened on its own
    while the others go on (``down`` names it meanwhile); a failure to open at all raises, and
    the player restarts the whole output after its backoff.
    """

    def __init__(self, profile: Any, *, fps: float, out_dir: str | Path | None = None,
                 size_px: int | None = None, fmt: str = "png", outputs: tuple[str, ...] = (),
                 log_event: Callable[[str, dict], None] | None = None,
                 window_factory: Callable[..., Any] | None = None) -> None:
        prof = load_profile(profile)
        specs = parse_outputs(list(outputs), "--output")
        if out_dir:
            specs.append(OutputSpec("folder", str(out_dir), path=Path(out_dir)))
        self.fps = float(fps)
        self.layer: OutputLayer | None = OutputLayer(specs, output_settings(prof, size_px=size_px), fps=self.fps,
                                 events=_EventsToLog(log_event) if log_event else None,
                                 folder_format=fmt, title="domepilot exhibit",
                                 window_factory=window_factory).open()
        #: A window is shown black, frame after frame, while the dome is dark (its events are
        #: handled, a closed window noticed); files and streams need only one black frame.
        self.every_frame = any(s.kind == "window" for s in specs)
        self.rendered = 0
        self._fitted: tuple[Any, Any] | None = None     # (still, fitted to this frame)

    @property
    def down(self) -> tuple[str, ...]:
        """The outputs inside the layer that are down, waiting for their reopen (``window:0``
        while its X server is gone): the exhibit's health names them."""
        return tuple(self.layer.down) if self.layer is not None else ()

    @property
    def renderer(self) -> Any:
        return self.layer._renderer_for_now() if self.layer is not None else None

    def write(self, frame: OutputFrame) -> None:
        if self.layer is None:
            raise OutputError("the exhibit output is closed")
        if frame.still is not None:
            self.layer.show(frame.index, self._fit(frame.still))
            self.rendered += 1
            return
        view = None if frame.black else FrameView.from_scene(frame.scene, frame.pose, frame.t_tdb_s,
                                                             fade=frame.fade)
        self.layer.show(frame.index, view)
        self.rendered += 1

    def _fit(self, still: Any) -> Any:
        """``still`` fitted to the layer's frame, computed once per image."""
        if self._fitted is None or self._fitted[0] is not still:
            assert self.layer is not None
            self._fitted = (still, fit_still(still, self.layer.settings))
        return self._fitted[1]

    def close(self) -> None:
        layer, self.layer = self.layer, None
        if layer is not None:
            layer.close()


class _EventsToLog:
    """The layer's ``output`` events as exhibit log lines (``log_event(name, fields)``)."""

    def __init__(self, log_event: Callable[[str, dict], None]) -> None:
        self.log_event = log_event

    def write(self, event: str, t_mono_s: float, **fields: Any) -> None:
        self.log_event(event, fields)
