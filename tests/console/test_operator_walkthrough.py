"""An operator's and a show author's bad inputs, through the real CLI.

Each test runs ``domepilot`` (``console.cli.main`` in-process, or a subprocess where a signal
is needed) with one mistake and asserts the exit status (2: bad input) and the words of the
message: the file, the cue or key or option, and what is wrong. No traceback, nothing
half-written.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from domepilot.console.cli import main

ROOT = Path(__file__).resolve().parents[2]


def run(capsys, *argv: str) -> tuple[int, str, str]:
    """(exit status, stdout, stderr) of ``domepilot ARGV``."""
    status = main(list(argv))
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return status, out, err


def show_file(tmp_path: Path, flight: str, extra: str = "", stop: str = "") -> Path:
    """A one-cue show named 'Moon' with the given flight table (and show keys, stop table)."""
    f = tmp_path / "show.toml"
    f.write_text(f'title = "walkthrough"\n{extra}\n[[cue]]\nname = "Moon"\nflight = {flight}\n'
                 + (f"stop = {stop}\n" if stop else ""), encoding="utf-8")
    return f


@pytest.fixture
def spec(tmp_path: Path) -> Path:
    f = tmp_path / "moon.json"
    f.write_text(json.dumps({"Instructions": [{"TargetType": "Node", "Target": "Moon", "Duration": 10}]}))
    return f


# -- show files ---------------------------------------------------------------------------------

def test_a_folder_given_as_show_is_named_as_a_folder(capsys, tmp_path):
    status, _, err = run(capsys, "check", str(tmp_path))
    assert status == 2
    assert f"{tmp_path}: is a folder, not a show file" in err


def test_utf16_and_binary_show_files_say_what_they_are(capsys, tmp_path):
    u16 = tmp_path / "u16.toml"
    u16.write_text('title = "x"\n', encoding="utf-16")
    status, _, err = run(capsys, "check", str(u16))
    assert status == 2 and f"{u16}: is UTF-16 text; save it as UTF-8" in err
    binary = tmp_path / "bin.toml"
    binary.write_bytes(bytes(range(256)))
    status, _, err = run(capsys, "check", str(binary))
    assert status == 2 and f"{binary}: is not a text file" in err


@pytest.mark.parametrize("flight, key, words", [
    ('{ target = "Moon", duration_s = 1e300 }', "flight.duration_s", "at most 3600, got 1e+300"),
    ('{ target = "Moon", height_m = 1e300 }', "flight.height_m", "at most 1e+27, got 1e+300"),
    ('{ target = "Moon", position_m = [1e300, 0.0, 0.0] }', "flight.position_m", "each at most 1e+27"),
    ('{ waypoints = [{ target = "Mars", duration_s = 1e9 }, { target = "Moon" }] }',
     "flight.waypoints[0].duration_s", "at most 3600"),
])
def test_a_slipped_exponent_in_a_flight_names_cue_and_key(capsys, tmp_path, flight, key, words):
    f = show_file(tmp_path, flight)
    status, _, err = run(capsys, "check", str(f))
    assert status == 2
    assert f"{f}:5: cue 'Moon': key '{key}'" in err and words in err


def test_a_timed_stop_longer_than_a_show_is_refused(capsys, tmp_path):
    f = show_file(tmp_path, '{ target = "Moon" }', stop="{ duration_s = 1e300 }")
    status, _, err = run(capsys, "check", str(f))
    assert status == 2 and "key 'stop.duration_s'" in err and "at most 21600" in err


@pytest.mark.parametrize("time_value", ["1e300", '"3026-01-01T00:00:00Z"'])
def test_a_show_time_outside_the_ephemeris_names_the_key(capsys, tmp_path, time_value):
    f = show_file(tmp_path, '{ target = "Moon" }', extra=f"time = {time_value}")
    status, _, err = run(capsys, "check", str(f))
    assert status == 2
    assert f"{f}:2: key 'time': outside the DE421 ephemeris range" in err


def test_a_start_state_beyond_the_universe_names_the_key(capsys, tmp_path):
    f = show_file(tmp_path, '{ target = "Moon" }',
                  extra='[start_state]\nAnchor = "Earth"\nPosition = [1e30, 0.0, 0.0]')
    status, _, err = run(capsys, "check", str(f))
    assert status == 2 and "key 'start_state.Position': 1e+30 m from the anchor" in err


def test_check_numbers_cues_from_one_like_play(capsys):
    status, out, _ = run(capsys, "check", "thesis_example")
    assert status == 0
    lines = [ln.split() for ln in out.splitlines() if ln.strip().startswith("cue ")]
    assert [(ln[1], ln[2]) for ln in lines] == [("1", "Moon"), ("2", "Jupiter"), ("3", "Mars")]


def test_check_plots_into_a_file_is_refused(capsys, tmp_path):
    f = tmp_path / "plots"
    f.write_text("not a folder")
    status, _, err = run(capsys, "check", "thesis_example", "--plots", str(f))
    assert status == 2 and f"--plots {f}: is a file; give a folder" in err


# -- options --------------------------------------------------------------------------------------

def test_at_outside_the_ephemeris_names_the_option(capsys, spec):
    for argv in (("scene", "--at", "1e300"), ("plan", str(spec), "--at", "1e300")):
        status, _, err = run(capsys, *argv)
        assert status == 2 and "--at 1e300: outside the DE421 ephemeris range" in err


@pytest.mark.parametrize("argv", [
    ("plan", "{spec}", "--json", "--fps", "1e9"),
    ("export", "{spec}", "--format", "csv", "--out", "{tmp}/x.csv", "--fps", "inf"),
    ("render", "thesis_example", "--out", "{tmp}/frames", "--fps", "inf"),
    ("play", "thesis_example", "--headless", "--fps", "nan"),
    ("demo", "--out", "{tmp}/demo", "--fps", "1e6"),
])
def test_an_absurd_frame_rate_is_refused_before_any_work(capsys, tmp_path, spec, argv):
    argv = [a.format(spec=spec, tmp=tmp_path) for a in argv]
    status, _, err = run(capsys, *argv)
    assert status == 2 and "--fps: must be a positive number per second, at most 1000" in err
    assert not any(tmp_path.rglob("*.csv")) and not (tmp_path / "frames").exists()


def test_hold_s_nan_is_refused(capsys, tmp_path):
    status, _, err = run(capsys, "render", "thesis_example", "--out", str(tmp_path / "f"), "--hold-s", "nan")
    assert status == 2 and "--hold-s: must be a finite number of seconds >= 0, got nan" in err
    assert not (tmp_path / "f").exists()


@pytest.mark.parametrize("command", ["plan", "check", "render", "play"])
def test_an_unknown_profile_names_the_option(capsys, tmp_path, spec, command):
    source = str(spec) if command == "plan" else "thesis_example"
    extra = {"render": ["--out", str(tmp_path / "f")], "play": ["--headless", "--controller", "virtual://x"]}
    status, _, err = run(capsys, command, source, "--profile", "dome-unidirectionl", *extra.get(command, []))
    assert status == 2
    assert "--profile dome-unidirectionl: unknown display profile 'dome-unidirectionl'" in err


def test_plan_plot_into_a_folder_or_unknown_kind(capsys, tmp_path, spec):
    status, _, err = run(capsys, "plan", str(spec), "--plot", str(tmp_path))
    assert status == 2 and f"--plot {tmp_path}: is a folder" in err
    status, _, err = run(capsys, "plan", str(spec), "--plot", str(tmp_path / "p.txt"))
    assert status == 2 and "cannot write a .txt picture" in err


def test_plan_plot_without_suffix_says_where_the_png_went(capsys, tmp_path, spec):
    status, _, err = run(capsys, "plan", str(spec), "--plot", str(tmp_path / "picture"))
    assert status == 0 and f"wrote the picture to {tmp_path / 'picture.png'}" in err
    assert (tmp_path / "picture.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_play_without_a_display_or_output_says_what_to_give(capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    status, _, err = run(capsys, "play", "thesis_example", "--controller", "virtual://x")
    assert status == 2 and "no display to show the live picture on" in err
    assert "--output FILE.mp4" in err and "--headless" in err and "planned flights" not in err
    status, _, err = run(capsys, "play", "thesis_example", "--controller", "virtual://x", "--output", "window")
    assert status == 2 and "--output window: no display to open it on" in err
    with pytest.raises(SystemExit):
        main(["play", "--help"])
    assert "window:WxH (desktop window)" in " ".join(capsys.readouterr().out.split())


@pytest.mark.parametrize("option", ["--screenshot", "--status", "--events"])
def test_rehearse_output_that_is_a_folder_is_refused_before_the_window(capsys, tmp_path, option):
    status, _, err = run(capsys, "rehearse", "thesis_example", "--exit-after-s", "1", option, str(tmp_path))
    assert status == 2 and f"{option} {tmp_path}: is a folder; give a file name" in err
    assert "renderer" not in err      # no window was opened


def test_render_frames_help_explains_negative_ranges(capsys):
    with pytest.raises(SystemExit):
        main(["render", "--help"])
    assert "--frames=-30:" in capsys.readouterr().out


def test_devices_watch_seconds_must_be_positive(capsys):
    for value in ("nan", "-1", "0"):
        status, _, err = run(capsys, "devices", "--watch", "virtual://box", "--seconds", value)
        assert status == 2 and "--seconds: must be a finite number of seconds above 0" in err


def test_exhibit_speed_must_be_finite(capsys):
    status, _, err = run(capsys, "exhibit", str(ROOT / "shows/schedules/museum_day.toml"), "--dry-run",
                         "--clock", "virtual", "--speed", "inf")
    assert status == 2 and "--speed: must be a finite number above 0" in err


def test_exhibit_without_schedule_says_it_once(capsys):
    status, _, err = run(capsys, "exhibit")
    assert status == 2
    assert err.strip() == ("domepilot exhibit: error: a SCHEDULE file is required, e.g. domepilot "
                           "exhibit shows/schedules/museum_day.toml")


# -- controller URLs ------------------------------------------------------------------------------

@pytest.mark.parametrize("argv", [
    ("play", "thesis_example", "--headless", "--controller", "seral:///dev/ttyUSB0"),
    ("devices", "--watch", "seral:///dev/ttyUSB0"),
    ("exhibit", str(ROOT / "shows/schedules/museum_day.toml"), "--dry-run", "--clock", "virtual",
     "--controller", "seral:///dev/ttyUSB0"),
])
def test_a_misspelt_controller_scheme_is_named_with_a_suggestion(capsys, argv):
    status, _, err = run(capsys, *argv)
    assert status == 2
    assert "controller URL 'seral:///dev/ttyUSB0': unknown controller scheme 'seral'://" in err
    assert "did you mean serial://?" in err
    assert "planned flights" not in err      # play: refused before the preflight


def test_an_unknown_url_option_is_named(capsys):
    status, _, err = run(capsys, "devices", "--watch", "virtual://box?after=1", "--seconds", "0.1")
    assert status == 2 and "unknown option(s) after for virtual://" in err


# -- export ---------------------------------------------------------------------------------------

def test_export_source_or_out_that_is_a_folder(capsys, tmp_path, spec):
    status, _, err = run(capsys, "export", str(tmp_path), "--format", "csv", "--out", str(tmp_path / "x.csv"))
    assert status == 2 and f"{tmp_path}: is a folder, not a show or path specification file" in err
    target = tmp_path / "out"
    target.mkdir()
    status, _, err = run(capsys, "export", str(spec), "--format", "csv", "--out", str(target))
    assert status == 2 and f"{target}: is a folder; give a file name" in err
    assert list(target.iterdir()) == [] and not list(tmp_path.glob(".*.tmp"))


def test_export_utf16_source_says_so(capsys, tmp_path):
    f = tmp_path / "spec.json"
    f.write_text('{"Instructions": []}', encoding="utf-16")
    status, _, err = run(capsys, "export", str(f), "--format", "csv", "--out", str(tmp_path / "x.csv"))
    assert status == 2 and f"{f}: is UTF-16 text; save it as UTF-8" in err


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs a /proc file system")
def test_export_into_an_unwritable_folder(capsys, spec):
    status, _, err = run(capsys, "export", str(spec), "--format", "csv", "--out", "/proc/track.csv")
    assert status == 2 and "/proc/track.csv: cannot write in /proc" in err


def test_export_takes_a_shipped_show_by_name(capsys, tmp_path):
    out = tmp_path / "tour.csv"
    status, _, err = run(capsys, "export", "thesis_example", "--format", "csv", "--out", str(out),
                         "--fps", "2", "--hold-s", "0")
    assert status == 0 and f"to {out}" in err
    rows = out.read_text().splitlines()
    assert len(rows) > 100    # 2 samples/s over a show of more than a minute, plus the header lines


# -- navigation states (--start) ------------------------------------------------------------------

@pytest.mark.parametrize("name, text, words", [
    ("typo.lua", '{ Anchor = "Eath", Position = { 1.0E8, 2.0, 3.0 } }',
     "typo.lua: key 'Anchor': unknown node 'Eath'; did you mean 'Earth'"),
    ("frame.navstate", '{"anchor": "Earth", "position": {"x": 1e8, "y": 0, "z": 0}, "referenceFrame": "Mon"}',
     "frame.navstate: key 'ReferenceFrame': unknown node 'Mon'"),
    ("nan.navstate", '{"anchor": "Earth", "position": {"x": nan, "y": 0, "z": 0}}',
     "nan.navstate:1:39: not valid JSON"),
    ("yaw.navstate", '{"anchor": "Earth", "position": {"x": 1e8, "y": 0, "z": 0}, "yaw": 1e300}',
     "yaw.navstate: key 'Yaw': 1e+300 rad is more than"),
    ("far.navstate", '{"anchor": "Earth", "position": {"x": 1e300, "y": 0, "z": 0}}',
     "far.navstate: key 'Position': 1e+300 m from the anchor"),
    ("short.lua", '{ Anchor = "Earth", Position = { 1.0E7, 2.0 } }',
     "short.lua: navigation state.Position: expected three numbers"),
    ("code.lua", '{ Anchor = os.exit() }', "code.lua:1:12: expected a value"),
])
def test_a_malformed_start_names_the_file_and_key(capsys, tmp_path, spec, name, text, words):
    f = tmp_path / name
    f.write_text(text)
    status, _, err = run(capsys, "plan", str(spec), "--start", str(f))
    assert status == 2 and words in err and str(tmp_path) in err


def test_a_folder_or_binary_file_as_start(capsys, tmp_path, spec):
    status, _, err = run(capsys, "plan", str(spec), "--start", str(tmp_path))
    assert status == 2 and f"{tmp_path}: is a folder, not a .navstate" in err
    f = tmp_path / "state.navstate"
    f.write_bytes(b"\x00\x01\x02\xff" * 20)
    status, _, err = run(capsys, "plan", str(spec), "--start", str(f))
    assert status == 2 and f"{f}: is not a text file" in err


def test_a_good_lua_start_still_plans(capsys, tmp_path, spec):
    f = tmp_path / "state.lua"
    f.write_text('return { Anchor = "Earth", Position = { 1.0E8, 2.0, 3.0 }, Pitch = 0.1, }')
    status, out, _ = run(capsys, "plan", str(spec), "--start", str(f), "--json", "--fps", "1")
    doc = json.loads(out)
    assert status == 0 and doc["samples"][0]["anchor"] == "Earth"


# -- interrupts -----------------------------------------------------------------------------------

def _start(*argv: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "domepilot.console.cli", *argv], cwd=ROOT, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def test_ctrl_c_in_play_exits_130_with_a_whole_event_log(tmp_path):
    # Nobody presses GO, so the show waits in standby until the operator's Ctrl-C.
    events = tmp_path / "events.jsonl"
    proc = _start("play", "thesis_example", "--headless", "--fast", "--controller", "virtual://box",
                  "--events", str(events))
    try:
        deadline = time.monotonic() + 40
        while time.monotonic() < deadline and '"standby"' not in (events.read_text() if events.exists() else ""):
            time.sleep(0.1)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=20)
    finally:
        proc.kill()
    assert proc.returncode == 130
    assert "domepilot play: interrupted" in err and "Traceback" not in err
    records = [json.loads(line) for line in events.read_text().splitlines()]
    assert records and any(r.get("to") == "standby" for r in records)


def test_ctrl_c_during_a_class_definition_still_exits_130(tmp_path):
    """An interrupt that lands while a dataclass is being made (its methods come from exec() of
    a string, e.g. in a module imported lazily mid-show) is CPython's 'unhandled' kind: without
    care the process then dies by SIGINT (-2) although the CLI caught it and said so."""
    probe = tmp_path / "interrupt_probe.py"
    probe.write_text(
        "import sys\n"
        "from domepilot.console import cli\n"
        "import domepilot.console.commands.scene as scene\n"
        "def interrupted(args):\n"
        "    exec('import dataclasses\\n@dataclasses.dataclass\\nclass Late:\\n    x: int = 0\\n'\n"
        "         'raise KeyboardInterrupt')\n"
        "register = scene.register\n"
        "def patched(sub):\n"
        "    register(sub)\n"
        "    sub.choices['scene'].set_defaults(func=interrupted)\n"
        "scene.register = patched\n"
        "sys.exit(cli.main(['scene']))\n")
    # -m, as the installed `domepilot` script and `python -m domepilot` run it.
    done = subprocess.run([sys.executable, "-m", "interrupt_probe"], cwd=tmp_path, text=True,
                          capture_output=True, timeout=60)
    assert "domepilot scene: interrupted" in done.stderr and "Traceback" not in done.stderr
    assert done.returncode == 130


def test_an_interrupted_mp4_render_leaves_no_video(capsys, tmp_path, monkeypatch):
    """And an earlier complete video of the same name stays as it was."""
    pytest.importorskip("moderngl")
    pytest.importorskip("imageio_ffmpeg")
    from domepilot.console.output import OutputLayer

    real = OutputLayer.show_sequence

    def interrupted(self, view, frames, progress=True, label="rendering"):
        real(self, view, list(frames)[:3], progress=False)
        raise KeyboardInterrupt

    monkeypatch.setattr(OutputLayer, "show_sequence", interrupted)
    out = tmp_path / "video"
    out.mkdir()
    (out / "frames.mp4").write_bytes(b"an earlier, complete render")
    status = main(["render", "thesis_example", "--out", str(out), "--format", "mp4", "--size", "32",
                   "--fps", "2", "--frames", "0:6", "--no-progress", "--overwrite"])
    err = capsys.readouterr().err
    if status == 1 and "OpenGL" in err:
        from testsupport import missing

        missing(f"no OpenGL backend: {err}")
    assert status == 130 and "domepilot render: interrupted" in err
    assert f"removed the incomplete video {out / 'frames.partial.mp4'}" in err
    assert not (out / "frames.partial.mp4").exists()
    assert (out / "frames.mp4").read_bytes() == b"an earlier, complete render"


# -- more files an operator passes, and path-spec bounds ----------------------------------------

@pytest.mark.parametrize("kind", ["folder", "utf16"])
def test_a_bad_scene_file_names_itself(capsys, tmp_path, kind):
    if kind == "folder":
        bad = tmp_path / "scene_dir"
        bad.mkdir()
        words = "is a folder, not a scene file"
    else:
        bad = tmp_path / "scene.toml"
        bad.write_text("[[nodes]]\n", encoding="utf-16")
        words = "is UTF-16 text; save it as UTF-8"
    status, _, err = run(capsys, "scene", "--scene", str(bad))
    assert status == 2 and f"{bad}: {words}" in err


def test_a_binary_mapping_file_names_itself(capsys, tmp_path):
    bad = tmp_path / "map.toml"
    bad.write_bytes(b"\xff\xfe\x00\x01binary")
    status, _, err = run(capsys, "devices", "--watch", "virtual://", "--mapping", str(bad), "--seconds", "0.1")
    assert status == 2 and f"{bad}: is UTF-16 text; save it as UTF-8" in err


def test_a_binary_rehearsal_script_is_refused_before_the_window_opens(capsys, tmp_path):
    bad = tmp_path / "script.toml"
    bad.write_bytes(b"step = \x80\x81\n")   # not UTF-8 (and no UTF-16 mark)
    status, _, err = run(capsys, "rehearse", "thesis_example", "--script", str(bad))
    assert status == 2 and f"{bad}: is not UTF-8 text" in err


def test_exhibit_controls_refuse_an_unknown_scheme_before_anything_opens():
    from domepilot.console.exhibit.controls import check_urls
    from domepilot.devices.errors import ControllerURLError

    with pytest.raises(ControllerURLError, match="seral://x.*serial"):
        check_urls(["seral://x"])


@pytest.mark.parametrize("instruction, key", [
    ({"Target": "Mars", "Duration": 1e7}, "Instructions[0].Duration: must be at most 3600"),
    ({"Target": "Mars", "Height": 1e300}, "Instructions[0].Height: must be at most 1e+27"),
    ({"Target": "Mars", "Position": [1e300, 0, 0]}, "Instructions[0].Position: each number must be at most"),
])
def test_a_path_spec_with_a_slipped_exponent_names_the_key(capsys, tmp_path, instruction, key):
    f = tmp_path / "spec.json"
    f.write_text(json.dumps({"Instructions": [instruction]}))
    status, _, err = run(capsys, "plan", str(f))
    assert status == 2 and f"{f}: {key}" in err


def test_a_profile_file_that_is_not_utf8_names_itself(capsys, tmp_path, spec):
    bad = tmp_path / "dome.toml"
    bad.write_text('name = "dome"\n', encoding="utf-16")
    status, _, err = run(capsys, "plan", str(spec), "--profile", str(bad))
    assert status == 2 and f"{bad}: is UTF-16 text; save it as UTF-8" in err


def test_a_path_spec_stop_with_a_slipped_exponent_names_the_key(capsys, tmp_path):
    f = tmp_path / "stop.json"
    f.write_text(json.dumps({"Instructions": [{"Target": "Mars", "Stop": {"Duration": 1e300}}]}))
    status, _, err = run(capsys, "plan", str(f), "--json")
    assert status == 2 and f"{f}: Instructions[0].Stop.Duration: must be at most 21600" in err
