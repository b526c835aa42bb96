"""Errors in parts: the engine's SpecError, BehaviorParamError, TimeFormatError and
NavigationStateError carry ``where``, ``key`` and ``detail``, and callers build their own errors
from those parts (never by reading the message back)."""

from __future__ import annotations

import pickle
import re
import tomllib
from pathlib import Path

import pytest

from domepilot.console.errors import ShowFileError
from domepilot.console.exhibit.schedule import load_schedule
from domepilot.console.show.parse import parse_show
from domepilot.engine.behaviors import check_behavior
from domepilot.engine.errors import (
    BehaviorParamError,
    NavigationStateError,
    NodeNotFoundError,
    SpecError,
    TimeFormatError,
)
from domepilot.engine.formats.errors import ExtentError, LuaTableError
from domepilot.engine.navstate import NavigationState
from domepilot.engine.path.spec import load_spec, parse_spec
from domepilot.engine.timeutil import parse_time
from domepilot.userfile import load_toml, toml_error_line

ROOT = Path(__file__).resolve().parents[2]


def test_a_spec_error_names_source_key_and_detail():
    with pytest.raises(SpecError) as info:
        parse_spec({"Instructions": [{"Target": "Mars"}, {"Target": "Moon", "Duration": -3}]}, "spec.json")
    e = info.value
    assert (e.where, e.key) == ("spec.json", "Instructions[1].Duration")
    assert e.detail.startswith("must be ") and e.detail.endswith("got -3")
    assert str(e) == f"spec.json: Instructions[1].Duration: {e.detail}"


def test_a_navigation_state_error_inside_a_spec_keeps_its_key():
    bad = {"TargetType": "NavigationState",
           "NavigationState": {"Anchor": "Earth", "Position": [1, 2, 3], "Timestamp": "yesterday"}}
    with pytest.raises(SpecError) as info:
        parse_spec({"Instructions": [bad]}, "s.json")
    assert info.value.key == "Instructions[0].NavigationState.Timestamp"
    assert info.value.detail.startswith("cannot read 'yesterday' as a time")
    # A slipped exponent (ExtentError inside) comes out under the same kind of key.
    far = {"TargetType": "NavigationState", "NavigationState": {"Anchor": "Earth", "Position": [1e30, 0, 0]}}
    with pytest.raises(SpecError) as info:
        parse_spec(far, "s.json")
    assert info.value.key == "Instructions[0].NavigationState.Position"
    assert "farther than 1e+27 m" in info.value.detail


def test_a_waypoint_error_names_the_waypoint():
    spec = {"Target": "Mars", "Duration": 10, "Waypoints": [{"Target": "Moon"}, {"Target": "Moon", "Height": -1}]}
    with pytest.raises(SpecError) as info:
        parse_spec(spec, "w.json")
    assert (info.value.where, info.value.key) == ("w.json", "Instructions[0].Waypoints[1].Height")


def test_a_lua_spec_error_keeps_line_and_column(tmp_path):
    p = tmp_path / "bad.lua"
    p.write_text("return {\n  Target = \"Mars\",\n  Duration = os.time(),\n}\n", encoding="utf-8")
    with pytest.raises(SpecError) as info:
        load_spec(p)
    assert info.value.where == f"{p}:3:14"
    assert str(info.value) == f"{p}:3:14: {info.value.detail}"


def test_behaviour_errors_name_the_parameter():
    with pytest.raises(BehaviorParamError) as info:
        check_behavior("orbit", {"period_s": -1}, "stop")
    e = info.value
    assert (e.where, e.key, e.detail) == ("stop", "period_s", "must be positive, got -1")
    assert str(e) == "stop: key 'period_s': must be positive, got -1"
    with pytest.raises(BehaviorParamError) as info:
        check_behavior("orbt", {}, "idle.behavior")
    assert info.value.key == "" and info.value.suggestion == "orbit"
    assert str(info.value).startswith("idle.behavior: unknown behavior 'orbt'; did you mean 'orbit'?")


def test_a_time_error_names_what_the_caller_called_it():
    with pytest.raises(TimeFormatError) as info:
        parse_time(float("nan"), "--at")
    assert (info.value.where, info.value.detail) == ("--at", "time must be finite, got nan")
    assert str(info.value) == "--at: time must be finite, got nan"


def test_a_navigation_state_error_joins_where_and_key_with_a_dot():
    with pytest.raises(NavigationStateError) as info:
        NavigationState.from_dict({"Anchor": "Earth", "Position": [0, 0, 1], "Yaw": "left"}, "start.navstate")
    assert (info.value.where, info.value.key) == ("start.navstate", "Yaw")
    assert info.value.location == "start.navstate.Yaw"
    assert str(info.value) == "start.navstate.Yaw: expected a finite number of radians, got 'left'"


@pytest.mark.parametrize("error", [
    SpecError("spec.json", "must be true or false, got 1", key="StopAtTargets"),
    BehaviorParamError("stop", "unknown behavior 'orbt'", suggestion="orbit"),
    BehaviorParamError("stop", "must be positive, got -1", key="period_s"),
    TimeFormatError("time", "time must be finite, got nan"),
    NavigationStateError("navigation state", "expected three numbers, got 3", key="Position"),
    NodeNotFoundError("Marz", ["Mars"], "spec: Instructions[0].Target"),
    ExtentError("start.navstate", "Yaw", "2e+06 rad is more than 1e+06 rad"),
    LuaTableError("spec.lua", 3, 14, "a call (os.time) is not plain data"),
])
def test_errors_survive_pickling_with_their_parts(error):
    # A render farm's worker sends its errors back pickled; the default pickling would call the
    # class with the message alone.
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is type(error) and str(back) == str(error)
    assert vars(back) == vars(error)


# -- the console reports the engine's parts under its own keys ----------------------------------

SHOW = 'title = "t"\n'


@pytest.mark.parametrize(("body", "key", "detail"), [
    ('[[cue]]\nname = "a"\nflight = { target = "Mars" }\nstop = { behavior = "orbit", period_s = -1 }\n',
     "stop.period_s", "must be positive, got -1"),
    ('[start_state]\nAnchor = "Earth"\nPosition = [1, "x", 3]\n[[cue]]\nname = "a"\nflight = { target = "Mars" }\n',
     "start_state.Position", "expected three numbers, got [1, 'x', 3]"),
    ('[start_state]\nAnchor = "Earth"\nPosition = [1e30, 0, 3]\n[[cue]]\nname = "a"\nflight = { target = "Mars" }\n',
     "start_state.Position", "1e+30 m from the anchor is farther than 1e+27 m"),
    ('[[cue]]\nname = "a"\nflight = { navigation_state = { Anchor = "Earth", Position = [1, 2, 3], '
     'Timestamp = "bad" } }\n', "flight.navigation_state.Timestamp", "cannot read 'bad' as a time"),
    ('time = "yesterday"\n[[cue]]\nname = "a"\nflight = { target = "Mars" }\n',
     "time", "cannot read 'yesterday' as a time"),
    ('curve = "Linaer"\n[[cue]]\nname = "a"\nflight = { target = "Mars" }\n',
     "curve", "unknown path type 'Linaer'; did you mean 'Linear'?"),
])
def test_show_errors_carry_the_engine_key_under_the_show_key(body, key, detail):
    with pytest.raises(ShowFileError) as info:
        parse_show(SHOW + body, "s.toml")
    e = info.value
    assert e.key == key
    assert detail in str(e)
    # The engine's own prefixes ("stop:", "time:", "navigation state") are not repeated.
    assert not re.search(r"key '[^']+': (stop|time|curve|navigation state)\b", str(e)), str(e)


def test_a_schedule_names_the_idle_option():
    text = ('timezone = "UTC"\n[idle]\nbehavior = "orbit"\noptions = { period_s = -1 }\n'
            '[[show]]\nname = "a"\nshow = "a.toml"\nat = ["20:00"]\n')
    from domepilot.console.exhibit.schedule import parse_schedule

    with pytest.raises(ShowFileError) as info:
        parse_schedule(tomllib.loads(text), Path("s.toml"))
    assert info.value.key == "idle.options.period_s"
    assert str(info.value) == "s.toml: key 'idle.options.period_s': must be positive, got -1"


# -- TOML syntax errors: the line comes with the error, not out of its message ------------------

@pytest.mark.parametrize(("text", "line"), [
    ('a = 1\nb = 2\nc = = 3\n', 3),
    ('a = 1\nb = [1,\n', 3),     # "at end of document": the last line
    ('a = 1\n\n\nname = "x\n', 4),
])
def test_toml_errors_give_their_line(text, line):
    with pytest.raises(tomllib.TOMLDecodeError) as info:
        tomllib.loads(text)
    assert toml_error_line(info.value, text) == line
    seen: list[int | None] = []

    def syntax(source, message, at):
        seen.append(at)
        return ValueError(message)

    with pytest.raises(ValueError, match="^not valid TOML: "):
        load_toml(text, "x.toml", syntax_error=syntax)
    assert seen == [line]
    with pytest.raises(ShowFileError) as shown:
        parse_show(text, "x.toml")
    assert shown.value.line == line and str(shown.value).startswith(f"x.toml:{line}: not valid TOML")


def test_a_schedule_syntax_error_names_its_line(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text('timezone = "UTC"\n[idle\n', encoding="utf-8")
    with pytest.raises(ShowFileError) as info:
        load_schedule(p)
    assert info.value.line == 2


# -- nobody reads an error's message back -------------------------------------------------------

MESSAGE_READS = (
    re.compile(r"re\.\w+\([^\n]*str\((exc|e|err|error)\)"),
    re.compile(r"str\((exc|e|err|error)\)\.(removeprefix|split|partition|startswith|lstrip)\("),
    re.compile(r"(SpecError|BehaviorParamError|TimeFormatError|NavigationStateError)\(str\((exc|e|err)\)\)"),
)


def test_no_error_message_is_parsed_back():
    offenders = []
    for package in ("engine", "console", "devices", "domepilot"):
        for path in sorted((ROOT / package).rglob("*.py")):
            text = path.read_text(encoding="utf-8")
            offenders += [f"{path.relative_to(ROOT)}: {m.group(0)}" for p in MESSAGE_READS for m in p.finditer(text)]
    assert not offenders, "build the outer error from the inner one's key and detail:\n" + "\n".join(offenders)
