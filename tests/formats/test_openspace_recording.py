"""OpenSpace session recordings: OpenSpace's own test files (every version, ASCII and binary), the
Galactic world axes of `-` lines, round trips, time scripts, anchors, bad input.

tests/formats/data/openspace/*.osrec* are OpenSpace's test recordings, copied unchanged from
github.com/OpenSpace/OpenSpace, folder tests/sessionrecording (commit 37e7e4f9458f), MIT licence.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from domepilot.engine.formats import CameraTrack, FormatError, read_recording, write_recording
from domepilot.engine.formats.openspace_recording import (
    format_recording,
    parse_recording,
    parse_recording_bytes,
    read_recording_file,
    time_scripts,
    track_from_keyframes,
)

from .test_galactic import spice_matrix

DATA = Path(__file__).parent / "data" / "openspace"


def _one_sample(scene, offset, q_wxyz, anchor="Earth", t_s=0.0):
    pos = scene.position(anchor) + np.asarray(offset, float)
    return CameraTrack([t_s], scene.t_tdb_s, [pos], [q_wxyz], (anchor,), [offset])


def _q_wxyz(rot: Rotation) -> np.ndarray:
    x, y, z, w = rot.as_quat()
    return np.array([w, x, y, z])


# -- writing --------------------------------------------------------------------------------------


def test_dash_lines_hold_galactic_components(scene):
    """The `-` line's offset and rotation are in OpenSpace's world axes: SPICE's GALACTIC."""
    offset = np.array([1.0e7, -2.5e6, 3.0])
    rot = Rotation.from_euler("z", 90, degrees=True)
    lines = format_recording(_one_sample(scene, offset, _q_wxyz(rot)), scene).splitlines()
    assert lines[0] == "OpenSpace_record/playback03.00A"
    assert lines[1].startswith(f"script 0.0 {scene.t_tdb_s!r} 1 openspace.time.")
    tok = lines[2].split()
    assert tok[0] == "camera" and len(tok) == 13 and tok[11:] == ["-", "Earth"]
    assert float(tok[1]) == 0.0 and float(tok[2]) == scene.t_tdb_s
    np.testing.assert_allclose([float(x) for x in tok[3:6]], spice_matrix() @ offset, rtol=0, atol=1e-8)
    w, x, y, z = (float(v) for v in tok[6:10])
    stored = Rotation.from_quat([x, y, z, w])
    expected = Rotation.from_matrix(spice_matrix()) * rot
    assert (stored.inv() * expected).magnitude() < 1e-12
    # scale: OrbitalNavigator's 40 m / distance to the surface, a float32.
    surface = np.linalg.norm(offset) - scene.node("Earth").radius_m
    assert float(tok[10]) == pytest.approx(40.0 / surface, rel=1e-7)
    assert str(np.float32(40.0 / surface)) == tok[10]


def test_every_line_has_the_published_fields(track, scene):
    lines = format_recording(track, scene).splitlines()
    cams = [ln for ln in lines if ln.startswith("camera")]
    assert len(cams) == len(track)
    for line in cams:
        tok = line.split()
        assert len(tok) == 13 and tok[11] == "-" and tok[12] in ("Earth", "Moon")
        assert abs(np.linalg.norm([float(x) for x in tok[6:10]]) - 1.0) < 1e-12
    assert cams[0].split()[1] == "0.0" and float(cams[-1].split()[1]) == pytest.approx(10.0)


@pytest.mark.parametrize("follow", [False, True])
def test_plan_export_read_back(track, scene, tmp_path, follow):
    """plan -> OpenSpace file -> read: the same world positions (1e-9 relative) and rotations (1e-9 rad)."""
    out = write_recording(track, tmp_path / "flight.osrectxt", scene, follow_rotation=follow)
    back = read_recording(out, scene)
    assert back.anchor == track.anchor
    np.testing.assert_array_equal(back.t_s, track.t_s)
    np.testing.assert_array_equal(back.t_tdb_s, track.t_tdb_s)
    ref = track.anchor_offsets(scene)
    err = np.linalg.norm(back.offset_m - ref, axis=1) / np.linalg.norm(ref, axis=1)
    assert err.max() < 1e-12
    world_err = np.linalg.norm(back.position_m - track.position_m, axis=1) / np.linalg.norm(track.position_m, axis=1)
    assert world_err.max() < 1e-9
    assert (back.rotations.inv() * track.rotations).magnitude().max() < 1e-9


def test_follow_rotation_stores_body_fixed_offsets(track, scene):
    a = parse_recording(format_recording(track, scene, follow_rotation=False))
    b = parse_recording(format_recording(track, scene, follow_rotation=True))
    assert all(k.follow_rotation for k in b) and not any(k.follow_rotation for k in a)
    earth = scene.body_rotation("Earth", scene.t_tdb_s)
    icrf = earth.apply(np.array(b[0].position_m))   # Rotation.apply refuses read-only arrays
    np.testing.assert_allclose(spice_matrix() @ icrf, a[0].position_m, rtol=1e-12, atol=1e-6)


def test_a_switch_between_dash_and_f_lines_is_continuous(scene):
    """A recording made the way OpenSpace makes one (generateCameraKeyframe in
    src/network/messagestructureshelper.cpp): `-` lines hold anchorNodeToCameraVector() and the
    camera's rotation in world (GALACTIC) axes, `F` lines both times the inverse of the anchor's
    worldRotationMatrix(). Two frames 16 ms apart switch from one to the other."""
    g = spice_matrix()
    t0 = scene.t_tdb_s
    earth_pos = scene.positions("Earth", np.array([t0, t0 + 0.016]))
    lines = ["OpenSpace_record/playback03.00A"]
    for i, (t_rec, flag) in enumerate([(0.0, "-"), (0.016, "F")]):
        offset_icrf = np.array([1.2e7, -3.0e6, 4.0e6]) + np.array([40.0, 10.0, 0.0]) * i
        cam_icrf = Rotation.from_euler("zyx", [20, 10, 5], degrees=True)
        body = scene.body_rotation("Earth", t0 + t_rec)     # body -> ICRF
        world_rot = Rotation.from_matrix(g) * body           # body -> GALACTIC (worldRotationMatrix)
        cam_world = Rotation.from_matrix(g) * cam_icrf
        if flag == "-":
            p, q = g @ offset_icrf, cam_world
        else:
            p, q = world_rot.inv().apply(g @ offset_icrf), world_rot.inv() * cam_world
        x, y, z, w = (float(c) for c in q.as_quat())
        px, py, pz = (float(c) for c in p)
        lines.append(f"camera {t_rec!r} {t0 + t_rec!r} {px!r} {py!r} {pz!r} {w!r} {x!r} {y!r} {z!r} "
                     f"2e-06 {flag} Earth")
    tr = track_from_keyframes(parse_recording("\n".join(lines) + "\n"), scene)
    moved = np.array([40.0, 10.0, 0.0])
    jump = np.linalg.norm((tr.position_m[1] - earth_pos[1]) - (tr.position_m[0] - earth_pos[0]) - moved)
    assert jump < 1e-6 * np.linalg.norm(tr.offset_m[0])
    assert (tr.rotations[0].inv() * tr.rotations[1]).magnitude() < 1e-9
    # Read as ICRF instead, the `-` line would be 121 degrees off:
    wrong = np.linalg.norm(g @ tr.offset_m[0] - tr.offset_m[0]) / np.linalg.norm(tr.offset_m[0])
    assert wrong > 1.5


def test_anchors_openspace_lacks_are_reanchored(scene):
    """Alpha Centauri has no node in OpenSpace: the line anchors to SolarSystemBarycenter, and the
    world position survives the trip."""
    pos = scene.position("AlphaCentauri") + np.array([1e12, 0.0, 0.0])
    tr = CameraTrack([0.0], scene.t_tdb_s, [pos], [[1.0, 0.0, 0.0, 0.0]], ("AlphaCentauri",))
    text = format_recording(tr, scene)
    cam = [ln for ln in text.splitlines() if ln.startswith("camera")][0].split()
    assert cam[12] == "SolarSystemBarycenter"
    back = track_from_keyframes(parse_recording(text), scene)
    assert back.anchor == ("SolarSystemBarycenter",)
    assert np.linalg.norm(back.position_m[0] - pos) < 1e-12 * np.linalg.norm(pos)


def test_root_anchor_is_the_barycentre(scene):
    text = f"OpenSpace_record/playback03.00A\ncamera 0.0 {scene.t_tdb_s!r} 1e12 0 0 1 0 0 0 1.0 - Root\n"
    tr = track_from_keyframes(parse_recording(text), scene)
    assert tr.anchor == ("SolarSystemBarycenter",)
    np.testing.assert_allclose(tr.position_m[0] - scene.position("SolarSystemBarycenter"),
                               spice_matrix().T @ [1e12, 0.0, 0.0], rtol=1e-14)


def _openspace_clock(scripts, t_rec, t_sim0):
    """Simulation time at each t_rec as OpenSpace's TimeManager would run it from the scripts
    (setDeltaTime, setPause, setTime in src/util/time_lua.inl), starting at the first camera's time."""
    import re

    events = dict(scripts)
    t, rate, paused, out = t_sim0, 1.0, False, []
    for i, now in enumerate(t_rec):
        if i:
            t += 0.0 if paused else rate * (now - t_rec[i - 1])
        for call, arg in re.findall(r"openspace\.time\.(\w+)\(([^)]*)\)", events.get(i, "")):
            if call == "setDeltaTime":
                rate = float(arg)
            elif call == "setPause":
                paused = arg == "true"
            elif call == "setTime":
                t = float(arg)
        out.append(t)
    return np.array(out)


def test_time_scripts_follow_the_rate():
    t_rec = np.arange(0.0, 10.0, 0.5)
    rate = np.where(t_rec < 3.0, 1.0, np.where(t_rec < 6.0, 3600.0, 0.0))
    t_sim = 8.5e8 + np.concatenate([[0.0], np.cumsum(rate[:-1] * 0.5)])
    t_sim[17:] += 1.0e10           # a jump of 300 years between two frames: setTime
    scripts = dict(time_scripts(t_rec, t_sim))
    assert scripts[0] == "openspace.time.setPause(false);openspace.time.setDeltaTime(1.0);"
    assert scripts[6] == "openspace.time.setDeltaTime(3600.0);"
    assert scripts[12] == "openspace.time.setPause(true);"
    assert scripts[17] == f"openspace.time.setTime({float(t_sim[17])!r})"
    assert set(scripts) == {0, 6, 12, 17}
    np.testing.assert_allclose(_openspace_clock(scripts.items(), t_rec, t_sim[0]), t_sim, rtol=0, atol=1e-6)


def test_time_scripts_reproduce_an_eased_time_lapse():
    """OpenSpace takes the time from the first camera line only; the scripts must carry the rest."""
    t_rec = np.arange(0.0, 8.0, 1.0 / 30.0)
    ease = np.clip((t_rec - 2.0) / 3.0, 0.0, 1.0)
    rate = 1.0 + 86399.0 * (3 * ease**2 - 2 * ease**3)        # 1 s/s easing to a day per second
    t_sim = 8.5e8 + np.concatenate([[0.0], np.cumsum(rate[:-1] / 30.0)])
    scripts = time_scripts(t_rec, t_sim)
    clock = _openspace_clock(scripts, t_rec, t_sim[0])
    assert np.max(np.abs(clock - t_sim)) < 1e-3 * (t_sim[-1] - t_sim[0])
    assert 5 < len(scripts) < len(t_rec)


def test_a_show_time_lapse_writes_scripts(scene):
    t_s = np.arange(5) * 1.0
    t_sim = scene.t_tdb_s + np.array([0.0, 1.0, 2.0, 62.0, 122.0])
    pos = np.tile(scene.position("Earth") + [2e7, 0, 0], (5, 1))
    tr = CameraTrack(t_s, t_sim, pos, np.tile([1.0, 0, 0, 0], (5, 1)), ("Earth",) * 5)
    lines = format_recording(tr, scene).splitlines()
    assert lines[1] == f"script 0.0 {float(t_sim[0])!r} 1 openspace.time.setPause(false);openspace.time.setDeltaTime(1.0);"
    assert lines[4] == f"script 2.0 {float(t_sim[2])!r} 1 openspace.time.setDeltaTime(60.0);"
    assert sum(ln.startswith("script") for ln in lines) == 2


# -- OpenSpace's own test recordings -------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(p.name for p in DATA.iterdir()))
def test_reads_every_openspace_test_file(name):
    rec = read_recording_file(DATA / name)
    assert rec.version == {"01": "01.00", "02": "02.00", "03": "03.00"}[name[:2]]
    assert rec.binary == name.endswith(".osrec")
    assert len(rec.keyframes) in (3, 4) and len(rec.scripts) in (2, 3)
    for k in rec.keyframes:
        assert abs(np.linalg.norm(k.rotation_wxyz) - 1.0) < 1e-12 and k.scale > 0
    assert "openspace." in rec.scripts[0].script


def test_quaternion_order_by_version():
    """02.00 stores x y z w and 03.00 w x y z (readCamera): the same recording reads the same."""
    a = read_recording_file(DATA / "0200_ascii_linux.osrectxt").keyframes
    b = read_recording_file(DATA / "0300_ascii_linux.osrectxt").keyframes
    for ka, kb in zip(a, b, strict=True):
        np.testing.assert_array_equal(ka.rotation_wxyz, kb.rotation_wxyz)
        np.testing.assert_array_equal(ka.position_m, kb.position_m)
    # First camera line of 03.00: "... -0.4365736 -0.36478543 0.4468942 -0.6903772 ..." (w first).
    q = np.array([-0.4365736, -0.36478543, 0.4468942, -0.6903772])
    np.testing.assert_allclose(b[0].rotation_wxyz, q / np.linalg.norm(q), rtol=1e-15)
    assert b[0].follow_rotation is False and b[0].anchor == "Venus"
    assert b[0].t_rec_s == 0.002065126085653901 and b[0].t_sim_s == 779267322.4886187
    assert b[-1].position_m[2] == 1117492338753629847552.0


@pytest.mark.parametrize("version", ["0100", "0200", "0300"])
def test_binary_and_ascii_windows_files_agree(version):
    """The windows pair holds the same entries in both data modes; binary keeps float32 rotations."""
    a = read_recording_file(DATA / f"{version}_ascii_windows.osrectxt")
    b = read_recording_file(DATA / f"{version}_binary_windows.osrec")
    assert [s.script for s in a.scripts] == [s.script for s in b.scripts]
    for ka, kb in zip(a.keyframes, b.keyframes, strict=True):
        assert (ka.t_rec_s, ka.t_sim_s, ka.anchor, ka.follow_rotation) == (kb.t_rec_s, kb.t_sim_s, kb.anchor,
                                                                            kb.follow_rotation)
        np.testing.assert_array_equal(ka.position_m, kb.position_m)
        np.testing.assert_allclose(ka.rotation_wxyz, kb.rotation_wxyz, atol=3e-8)
        assert ka.scale == pytest.approx(kb.scale, rel=1e-7)


def test_legacy_0100_times(scene):
    """01.00 has three times (t_os dropped) and x y z w quaternions."""
    rec = read_recording_file(DATA / "0100_ascii_linux.osrectxt")
    k = rec.keyframes[0]
    assert (k.t_rec_s, k.t_sim_s) == (0.0107105, 762933560.412) and k.line == 3
    q = np.array([0.6503710, 0.6953145, -0.2337213, -0.1973068])
    np.testing.assert_allclose(k.rotation_wxyz, q / np.linalg.norm(q), rtol=1e-15)
    assert rec.scripts[1].script == 'openspace.navigation.flyTo("Mars")' and rec.scripts[1].t_rec_s == 2.48093


def test_real_recording_as_a_track(scene):
    from domepilot.engine.scene import Scene

    rec = read_recording_file(DATA / "0300_binary_linux.osrec")
    s = Scene.default(at=rec.keyframes[0].t_sim_s)
    tr = read_recording(DATA / "0300_binary_linux.osrec", s)
    assert tr.t_s[0] == 0.0 and tr.anchor == ("Venus",) * 4
    # The first two entries (F, 3 ms apart) are the same place: 6378.5 km from Venus's centre.
    assert np.linalg.norm(tr.offset_m[0]) == pytest.approx(6378548.2, rel=1e-9)
    assert np.linalg.norm(tr.position_m[1] - tr.position_m[0]) < 1e-6 * np.linalg.norm(tr.offset_m[0]) + 100.0


# -- bad input -----------------------------------------------------------------------------------


@pytest.mark.parametrize("body, line, words", [
    ("camera 0.0 1.0 1 2 3 1 0 0 0 1.0 -\n", 2, "has 12 fields, expected 13"),
    ("camera 0.0 1.0 1 2 3 1 0 0 0 1.0 - Earth\ncamera 1.0 1.0 1 2 x 1 0 0 0 1.0 - Earth\n", 3, "pz must be a number"),
    ("camera 0.0 1.0 1 2 3 1 0 0 0 1.0 X Earth\n", 2, "'F' or '-'"),
    ("camera 0.0 1.0 1 2 3 0 0 0 0 1.0 - Earth\n", 2, "quaternion is zero"),
    ("keyframe 0.0 1.0\n", 2, "unknown entry type"),
    ("camera 0.0 1.0 1 2 3 nan 0 0 0 1.0 - Earth\n", 2, "finite"),
    ("script 0.0 1.0 3 openspace.time.setPause(true)\n", 2, "announces 3 lines"),
])
def test_malformed_lines_name_the_line(body, line, words):
    with pytest.raises(FormatError) as info:
        parse_recording("OpenSpace_record/playback03.00A\n" + body, "bad.osrectxt")
    assert str(info.value).startswith(f"bad.osrectxt:{line}: ")
    assert words in str(info.value)


@pytest.mark.parametrize("header, words", [
    ("OpenSpace_record/playback03.00X", "unknown data mode"),
    ("OpenSpace_record/playback00.84A", "version 00.84 is not supported"),
    ("# not a recording", "not an OpenSpace session recording"),
])
def test_bad_headers(header, words):
    with pytest.raises(FormatError, match=words):
        parse_recording(header + "\n", "x.osrectxt")


def test_a_cut_binary_file_names_the_entry():
    data = (DATA / "0300_binary_linux.osrec").read_bytes()
    with pytest.raises(FormatError, match=r"x.osrec: binary entry \d+ .*(cut short|past the end)"):
        parse_recording_bytes(data[:200], "x.osrec")


def test_unknown_anchor_and_backwards_time(scene):
    text = f"OpenSpace_record/playback03.00A\ncamera 0.0 {scene.t_tdb_s} 1e7 0 0 1 0 0 0 1.0 - Eart\n"
    with pytest.raises(Exception, match=r"x:2: anchor: unknown node 'Eart'.*Earth"):
        track_from_keyframes(parse_recording(text, "x"), scene, "x")
    text = (f"OpenSpace_record/playback03.00A\ncamera 1.0 {scene.t_tdb_s} 1e7 0 0 1 0 0 0 1.0 - Earth\n"
            f"camera 0.5 {scene.t_tdb_s} 1e7 0 0 1 0 0 0 1.0 - Earth\n")
    with pytest.raises(FormatError, match="x:3: camera entry goes back in time"):
        track_from_keyframes(parse_recording(text, "x"), scene, "x")


def _hover(scene, anchor: str, offset_m) -> CameraTrack:
    """Two samples 1 s apart, the camera at ``offset_m`` (ICRF axes) from ``anchor``, looking at it."""
    from domepilot.engine.camera import look_at_rotation, quat_wxyz

    t = np.array([0.0, 1.0])
    tdb = scene.t_tdb_s + t
    centre = scene.positions(anchor, tdb)
    off = np.tile(np.asarray(offset_m, float), (2, 1))
    rot = look_at_rotation(-off, np.tile([0.0, 0.0, 1.0], (2, 1)))
    return CameraTrack(t, tdb, centre + off, np.atleast_2d(quat_wxyz(rot)), (anchor, anchor))


def test_follow_rotation_is_written_only_where_the_body_frame_is_known(scene):
    """`F` relative to Io (IAU_IO, as OpenSpace's SpiceRotation), `-` relative to the ISS, whose
    SPICE attitude frame domepilot does not have; both read back to the same world positions."""
    io = _hover(scene, "Io", [4e6, 1e6, 0.0])
    iss = _hover(scene, "ISS", [30.0, 0.0, 10.0])
    for track, flag in ((io, True), (iss, False)):
        frames = parse_recording(format_recording(track, scene, follow_rotation=True))
        assert [k.follow_rotation for k in frames] == [flag, flag]
        back = track_from_keyframes(frames, scene)
        err = np.linalg.norm(back.position_m - track.position_m, axis=1)
        assert err.max() < 1e-9 * np.linalg.norm(track.anchor_offsets(scene), axis=1).max() + 1e-6
        assert (back.rotations.inv() * track.rotations).magnitude().max() < 1e-9


def test_an_f_line_relative_to_io_is_in_io_s_body_frame(scene):
    """An `F` offset (r, 0, 0) is over 0 N 0 E of Io's IAU frame, the frame's x axis in ICRF."""
    line = f"camera 0.0 {scene.t_tdb_s!r} 4000000.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0 F Io"
    back = track_from_keyframes(parse_recording("OpenSpace_record/playback03.00A\n" + line + "\n"), scene)
    x_icrf = scene.body_rotation("Io", scene.t_tdb_s).apply([1.0, 0.0, 0.0])
    np.testing.assert_allclose(back.offset_m[0] / 4e6, x_icrf, atol=1e-12)


@pytest.mark.parametrize("moon, sidereal_period_d", [
    # Sidereal orbital periods from NASA's planetary fact sheets (nssdc.gsfc.nasa.gov): each of
    # these moons turns once per orbit, so its IAU prime meridian rate must match.
    ("Io", 1.769138), ("Europa", 3.551181), ("Ganymede", 7.154553), ("Callisto", 16.689018),
    ("Titan", 15.945421),
])
def test_moon_frames_turn_once_per_orbit(moon, sidereal_period_d):
    from domepilot.engine.rotation_models import ROTATION_MODELS

    model = ROTATION_MODELS[moon]
    assert 360.0 / model.w1 == pytest.approx(sidereal_period_d, rel=2e-5)
