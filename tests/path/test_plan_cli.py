"""`domepilot plan`: JSON document, readable summary, exit status 2 on bad input."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
THESIS = {"Instructions": [{"Target": "Moon", "Duration": 10},
                           {"Target": "Jupiter", "Stop": {"Duration": 5}},
                           {"Target": "Mars"}]}


def _plan(*args):
    return subprocess.run([sys.executable, "-m", "console", "plan", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def thesis_json(tmp_path_factory):
    f = tmp_path_factory.mktemp("plan") / "thesis.json"
    f.write_text(json.dumps(THESIS))
    out = _plan(str(f), "--json", "--fps", "10", "--at", "2026-12-14T20:00:00Z")
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def test_plan_json_document(thesis_json):
    doc = thesis_json
    assert (doc["frame"], doc["units"], doc["time"], doc["profile"]) == ("ICRF", "m", "2026-12-14T20:00:00Z", "monitor")
    segs = doc["segments"]
    assert [s["target"] for s in segs] == ["Moon", "Jupiter", "Mars"]
    assert segs[0]["duration"] == 10.0
    assert segs[1]["stop"] == {"kind": "duration", "duration_s": 5.0}
    assert segs[2]["start_time"] == pytest.approx(segs[1]["start_time"] + segs[1]["duration"] + 5.0)
    assert doc["duration"] == pytest.approx(segs[2]["start_time"] + segs[2]["duration"])
    times = {s["segment"]: [] for s in doc["samples"]}
    for s in doc["samples"]:
        times[s["segment"]].append(s["t"])
        assert np.linalg.norm(s["forward"]) == pytest.approx(1.0)
        assert s["rotation"][0] >= 0.0
    for seg in segs:
        ts = times[seg["index"]]
        assert ts[0] == pytest.approx(seg["start_time"], abs=1e-12)
        assert ts[-1] == pytest.approx(seg["start_time"] + seg["duration"] + seg["stop"].get("duration_s", 0.0))
    assert {b["id"] for b in doc["bodies"]} >= {"Sun", "Earth", "Moon", "Mars", "Jupiter"}
    q = doc["quality"]
    assert q["collisions"] == 0 and q["min_clearance_m"] > 0 and q["length_m"] > 1e12


def test_plan_summary_and_navstate_start(tmp_path, thesis_json):
    spec = tmp_path / "ns.json"
    spec.write_text(json.dumps({"Instructions": [{"TargetType": "NavigationState", "NavigationState": {
        "Anchor": "Mars", "ReferenceFrame": "Root", "Position": [1e7, 0, 0]}}]}))
    start = tmp_path / "start.navstate"
    start.write_text(json.dumps({"anchor": "Moon", "referenceFrame": "Root",
                                 "position": {"x": 0, "y": 8e6, "z": 0}}))
    out = _plan(str(spec), "--start", str(start), "--curve", "ZoomOutOverview")
    assert out.returncode == 0, out.stderr
    assert "ZoomOutOverview" in out.stdout and "Mars" in out.stdout and "collisions 0" in out.stdout


@pytest.mark.parametrize("content, needle", [
    ({"Instructions": [{"Target": "Moon"}, {"Target": "Mars", "Duration": -3}]},
     "Instructions[1].Duration: must be 0 (an instant jump) or a positive number of seconds, got -3"),
    ({"Instructions": [{"Target": "Mon"}]}, "Instructions[0].Target: unknown node 'Mon'; did you mean 'Moon'?"),
    ({"Instructions": [{"TargetType": "NavigationState", "NavigationState": {"Anchor": "Atlantis", "Position": [1, 2, 3]}}]},
     "Instructions[0].NavigationState.Anchor: unknown node 'Atlantis'"),
])
def test_plan_bad_input_exits_2(tmp_path, content, needle):
    f = tmp_path / "spec.json"
    f.write_text(json.dumps(content))
    out = _plan(str(f))
    assert out.returncode == 2
    assert needle in out.stderr and "Traceback" not in out.stderr


def test_plan_bad_options_exit_2(tmp_path):
    f = tmp_path / "spec.json"
    f.write_text(json.dumps(THESIS))
    for args, needle in [(["--curve", "Spiral"], "--curve: unknown path type 'Spiral'"),
                         (["--start", "Plutoo"], "unknown node 'Plutoo'"),
                         (["--fps", "0"], "--fps: must be a positive number")]:
        out = _plan(str(f), *args)
        assert out.returncode == 2, args
        assert needle in out.stderr


def test_plan_start_from_a_lua_table_state(tmp_path, capsys):
    from domepilot.console.cli import main

    spec = tmp_path / "moon.json"
    spec.write_text('{"Instructions": [{"TargetType": "Node", "Target": "Moon"}]}')
    lua = tmp_path / "start.lua"
    lua.write_text('{ Anchor = "Mars", Position = { 1.2E7, 0.0, 3.0E6 }, ReferenceFrame = "Root" }')
    assert main(["plan", str(spec), "--start", str(lua), "--json", "--fps", "2"]) == 0
    import json

    doc = json.loads(capsys.readouterr().out)
    assert doc["samples"][0]["anchor"] == "Mars"
