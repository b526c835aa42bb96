"""Bad specifications: clear SpecErrors naming the instruction index and the key."""

import json
import math

import pytest

from domepilot.engine.errors import SpecError
from domepilot.engine.path import create_path, load_spec


@pytest.mark.parametrize("instruction, needle", [
    ({"Target": "Moon", "Duration": -3}, "Instructions[0].Duration: must be 0 (an instant jump) or a positive number of seconds, got -3"),
    ({"Target": "Moon", "Duration": math.nan}, "Instructions[0].Duration: must be 0 (an instant jump) or a positive number"),
    ({"Target": "Moon", "Duration": True}, "Instructions[0].Duration"),
    ({"Duration": 4}, "Instructions[0].Target: missing"),
    ({"Target": "Moon", "Height": 10, "Position": [1, 2, 3]}, "Instructions[0].Position: contradicts Height"),
    ({"TargetType": "Node", "Target": "Moon", "NavigationState": {"Anchor": "Moon", "Position": [1, 0, 0]}},
     "Instructions[0].NavigationState: not allowed with TargetType 'Node'"),
    ({"TargetType": "NavigationState", "Target": "Moon"}, "Instructions[0].Target: not allowed"),
    ({"TargetType": "NavigationState"}, "Instructions[0].NavigationState: missing"),
    ({"TargetType": "Planet", "Target": "Moon"}, "Instructions[0].TargetType: must be 'Node' or 'NavigationState'"),
    ({"Target": "Moon", "Durration": 3}, "Instructions[0]: unknown key 'Durration'; did you mean 'Duration'?"),
    ({"Target": "Moon", "PathType": "ZoomOut"}, "Instructions[0].PathType: unknown path type 'ZoomOut'"),
    ({"Target": "Moon", "Height": -1}, "Instructions[0].Height"),
    ({"Target": "Moon", "Position": [0, 0, 0]}, "Instructions[0].Position: must not be [0, 0, 0]"),
    ({"Target": "Moon", "Stop": {"Duration": -1}}, "Instructions[0].Stop.Duration"),
    ({"Target": "Moon", "UseTargetUpDirection": "yes"}, "Instructions[0].UseTargetUpDirection"),
])
def test_parse_errors_name_index_and_key(instruction, needle):
    with pytest.raises(SpecError) as err:
        load_spec({"Instructions": [{"Target": "Earth"}, instruction][1:]})
    assert needle in str(err.value)


def test_second_instruction_is_named(tmp_path):
    f = tmp_path / "spec.json"
    f.write_text(json.dumps({"Instructions": [{"Target": "Moon"}, {"Target": "Mars", "Duration": -3}]}))
    with pytest.raises(SpecError, match=r"spec.json: Instructions\[1\].Duration: must be 0 \(an instant jump\) or a positive number of seconds, got -3"):
        load_spec(str(f))


def test_unknown_target_and_anchor_are_named(scene):
    with pytest.raises(SpecError, match=r"Instructions\[1\].Target: unknown node 'Mras'; did you mean 'Mars'"):
        create_path({"Instructions": [{"Target": "Moon"}, {"Target": "Mras"}]}, scene)
    with pytest.raises(SpecError, match=r"Instructions\[0\].NavigationState.Anchor: unknown node 'Nowhere'"):
        create_path({"Instructions": [{"TargetType": "NavigationState",
                                       "NavigationState": {"Anchor": "Nowhere", "Position": [1e7, 0, 0]}}]}, scene)
    with pytest.raises(SpecError, match=r"StartState.Anchor: unknown node"):
        create_path({"StartState": {"Anchor": "Erth", "Position": [1e7, 0, 0]},
                     "Instructions": [{"Target": "Moon"}]}, scene)


def test_file_errors(tmp_path):
    bad = tmp_path / "broken.json"
    bad.write_text('{"Instructions": [')
    with pytest.raises(SpecError, match="broken.json:1: not valid JSON"):
        load_spec(str(bad))
    with pytest.raises(SpecError, match="no such file"):
        load_spec(str(tmp_path / "missing.json"))
    with pytest.raises(SpecError, match="Instructions: must be a non-empty list"):
        load_spec({"Instructions": []})
    with pytest.raises(SpecError, match="unknown key 'StopAtTarget'"):
        load_spec({"Instructions": [{"Target": "Moon"}], "StopAtTarget": True})


def test_toml_and_stops(tmp_path):
    f = tmp_path / "spec.toml"
    f.write_text('StopAtTargets = true\n[[Instructions]]\nTarget = "Moon"\nDuration = 10\n'
                 '[[Instructions]]\nTarget = "Jupiter"\nStop = { Duration = 5, Behavior = "hold" }\n'
                 '[[Instructions]]\nTarget = "Mars"\n')
    spec = load_spec(str(f))
    kinds = [(i.stop.kind.value, i.stop.duration_s, i.stop.behavior) for i in spec.instructions]
    assert kinds == [("wait", 0.0, None), ("duration", 5.0, "hold"), ("wait", 0.0, None)]
    single = load_spec({"Target": "Moon", "Duration": 3})
    assert len(single.instructions) == 1 and single.instructions[0].duration_s == 3.0


@pytest.mark.parametrize("name, needle", [
    ("orbit", "Instructions[0].Stop.Behavior: 'orbit' runs only in a show's stop"),
    ("Orbit", "Instructions[0].Stop.Behavior: unknown behaviour 'Orbit'; did you mean 'orbit'?"),
    ("spin", "show behaviours: hold, omni-orbit, orbit, time-lapse"),
])
def test_stop_behavior_is_checked_against_the_show_behaviours(name, needle):
    with pytest.raises(SpecError) as err:
        load_spec({"Instructions": [{"Target": "Moon", "Stop": {"Duration": 5, "Behavior": name}}]})
    assert needle in str(err.value)


def test_duration_zero_with_waypoints_is_refused():
    with pytest.raises(SpecError, match=r"Instructions\[0\]\.Waypoints: an instruction with Duration 0 is an instant jump"):
        load_spec({"Instructions": [{"Target": "Saturn", "Duration": 0, "Waypoints": [{"Target": "Mars"}]}]})
