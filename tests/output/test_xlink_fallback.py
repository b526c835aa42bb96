"""Where the X server's death cannot be outlived (libX11 older than 1.7): the old behaviour, said
at start. The supported path runs under a real Xvfb in test_xserver_death_xvfb.py."""

from __future__ import annotations

import types

from domepilot.console.output import xlink
from domepilot.console.output.layer import OutputLayer
from domepilot.console.output.spec import parse_outputs
from domepilot.console.runner.events import EventLog
from domepilot.engine.render.settings import RenderSettings


def _old_libx11(monkeypatch) -> list[str]:
    """libX11 as before 1.7 (no XSetIOErrorExitHandler): the only stand-in is the library."""
    loaded: list[str] = []

    def cdll(name: str):
        loaded.append(name)
        return types.SimpleNamespace(XSetIOErrorHandler=lambda handler: None, XInitThreads=lambda: 1)

    monkeypatch.setattr(xlink.ctypes, "CDLL", cdll)
    monkeypatch.setattr(xlink, "_xlib", None)
    monkeypatch.setattr(xlink, "_why_not", None)
    return loaded


def test_without_the_exit_handler_nothing_is_hooked_and_the_reason_is_given(monkeypatch):
    loaded = _old_libx11(monkeypatch)
    why = xlink.unsupported()
    assert why is not None and "XSetIOErrorExitHandler" in why and "1.7" in why
    assert loaded == ["libX11.so.6"]          # nothing else loaded, no handler installed
    with xlink.opening() as opened:
        assert opened == []
    assert xlink.watch([]) is None
    assert xlink.unsupported() == why and loaded == ["libX11.so.6"]    # asked once


class _Window:
    """The output layer's window as the layer sees it, with LiveWindow's ``x_note``."""

    def __init__(self, spec, title: str = "", vsync: bool = True, note: str | None = None) -> None:
        self.spec, self.x_note = spec, note
        self.size_px, self.screen_px, self.gl_renderer, self.vsync = (64, 64), None, "stand-in", False
        self.ctx = object()

    def open(self):
        return self.ctx

    def close(self) -> None:
        self.ctx = None


def _layer(note: str | None) -> tuple[OutputLayer, EventLog]:
    events = EventLog()
    layer = OutputLayer(parse_outputs(["window"]), RenderSettings(size_px=64), fps=30.0,
                        events=events, clock=lambda: 1.0,
                        window_factory=lambda spec, **kw: _Window(spec, note=note, **kw))
    return layer, events


def test_the_layer_warns_at_the_first_open_where_the_window_says_why():
    layer, events = _layer("libX11 has no XSetIOErrorExitHandler (libX11 1.7 or later needed)")
    layer.open()
    out = [(r["status"], r.get("reason", "")) for r in events.records if r["event"] == "output"]
    assert [s for s, _ in out] == ["opened", "warning"]
    assert out[1][1] == ("the X server going away would end this process: libX11 has no "
                         "XSetIOErrorExitHandler (libX11 1.7 or later needed)")
    layer.close()
    quiet, events = _layer(None)
    quiet.open()
    assert [r["status"] for r in events.records if r["event"] == "output"] == ["opened"]
    quiet.close()
