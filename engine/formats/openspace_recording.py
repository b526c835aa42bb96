"""OpenSpace session recordings: write ASCII 03.00; read 00.85, 01.00, 02.00, 03.00, ASCII and binary.

The layout is OpenSpace's ``src/interaction/sessionrecording.cpp`` (``readHeader``,
``readTimestamps``, ``readCamera``, ``readScript`` and their ``write`` twins). A header line
``OpenSpace_record/playback`` + a 5-character version + ``A`` (ASCII) or ``B`` (binary), then
entries. An ASCII camera entry in version **03.00**::
    camera <t_rec> <t_sim> <px> <py> <pz> <qw> <qx> <qy> <qz> <scale> <F|-> <anchor>

Versions before 02.00 have a third, leading timestamp (``t_os``, read and dropped); versions
before 03.00 store the quaternion ``qx qy qz qw`` (``readCamera``: "The order of quaternions was
changed from (x,y,z,w) -> (w,x,y,z)").

- ``t_rec``: seconds since the recording started; ``t_sim``: simulation time, J2000 TDB s;
- ``p``: the camera's offset from the anchor's centre, m; ``q``: camera -> frame rotation
  (OpenGL camera, looks along -Z, +Y up). With ``-`` both are in OpenSpace's **world axes, which
  are Galactic** (:mod:`engine.galactic`); with ``F`` (follow the anchor's rotation) both are in
  the anchor's body-fixed frame, as ``generateCameraKeyframe``
  (``src/network/messagestructureshelper.cpp``) builds them;
- ``scale``: the camera's scaling; OpenSpace's ``OrbitalNavigator::updateCameraScalingFromAnchor``
  sets it to ``StereoscopicDepthOfFocusSurface / distance to the anchor's surface`` (default
  40 m), a 32-bit float. domepilot writes that and ignores it on reading;
- ``anchor``: the node identifier (:mod:`engine.formats.openspace_nodes` maps domepilot's).

``script <t_rec> <t_sim> <n> <text>`` entries carry Lua; ``n`` is the number of lines of the
script, the first on this line. OpenSpace takes the simulation time from the first camera entry
and changes it only through scripts, so domepilot writes ``openspace.time.setDeltaTime``,
``setPause`` and ``setTime`` scripts wherever the track's simulation-time rate or time changes.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation

from domepilot.engine.camera import quat_wxyz, rotation_from_wxyz
from domepilot.engine.formats.atomic import write_text_atomic
from domepilot.engine.formats.errors import FormatError
from domepilot.engine.formats.openspace_nodes import domepilot_node, openspace_anchor
from domepilot.engine.formats.text import finite_float, read_bytes
from domepilot.engine.formats.track import CameraTrack, anchor_positions
from domepilot.engine.frozen import freeze_arrays
from domepilot.engine.galactic import ICRF_TO_GALACTIC_ROTATION, from_galactic, to_galactic

if TYPE_CHECKING:
    from domepilot.engine.scene import Scene

HEADER_TITLE = "OpenSpace_record/playback"
WRITE_VERSION = "03.00"
READ_VERSIONS = ("00.85", "01.00", "02.00", "03.00")
HEADER = f"{HEADER_TITLE}{WRITE_VERSION}A"
#: OrbitalNavigator's StereoscopicDepthOfFocusSurface default (m): scale = this / surface distance.
DEPTH_OF_FOCUS_M = 40.0
#: A change of simulation time faster than this (s per s of playback) is a jump (setTime), not a
#: rate: no time-lapse runs at 30 years a second.
JUMP_RATE = 1.0e9
#: Relative change of the time rate that gets a new setDeltaTime (rates from sampled times carry
#: ~1e-6 of round-off at 30 fps).
RATE_RTOL = 1.0e-3


@dataclass(frozen=True, eq=False)
class CameraKeyframe:
    """One ``camera`` entry as stored in the file (anchor-relative; see the module docstring)."""

    t_rec_s: float
    t_sim_s: float
    position_m: np.ndarray
    rotation_wxyz: np.ndarray
    scale: float
    follow_rotation: bool
    anchor: str
    line: int = 0

    def __post_init__(self) -> None:
        freeze_arrays(self)


@dataclass(frozen=True)
class ScriptEntry:
    """One ``script`` entry: Lua text (never run by domepilot) and its timestamps."""

    t_rec_s: float
    t_sim_s: float
    script: str
    line: int = 0


@dataclass
class Recording:
    """A parsed recording: its version, data mode and entries in file order."""

    version: str
    binary: bool
    keyframes: list[CameraKeyframe] = field(default_factory=list)
    scripts: list[ScriptEntry] = field(default_factory=list)


# -- frames ---------------------------------------------------------------------------------------


def _anchor_frames(scene: Scene, anchors: Sequence[str], t_tdb_s: npt.ArrayLike) -> Rotation:
    """Each sample's anchor frame -> ICRF world. A node without a rotation model has OpenSpace's
    world axes (Galactic): in OpenSpace a node without a Rotation takes its parent's, and the
    root's is the identity in Galactic axes."""
    galactic = ICRF_TO_GALACTIC_ROTATION.inv().as_quat()
    quats = np.tile(galactic, (len(anchors), 1))
    names = np.array(anchors, dtype=object)
    t = np.asarray(t_tdb_s, float)
    for name in dict.fromkeys(anchors):
        sel = np.flatnonzero(names == name)
        uniq, inv = np.unique(t[sel], return_inverse=True)
        rot = scene.body_rotation(name, uniq)
        if rot is None:
            continue
        q = np.atleast_2d(rot.as_quat())
        quats[sel] = q[inv] if len(q) == len(uniq) else q[0]
    return Rotation.from_quat(quats)


def camera_scale(scene: Scene, anchors: Sequence[str], offsets_m: npt.ArrayLike) -> npt.NDArray[np.float32]:
    """OpenSpace's camera scaling for each sample: 40 m / distance to the anchor's surface (m),
    rounded to a 32-bit float as OpenSpace keeps it (``Camera::scaling`` is a float)."""
    radius = np.array([float(scene.node(a).radius_m) for a in anchors])
    surface_m = np.linalg.norm(np.asarray(offsets_m, float), axis=1) - radius
    # Inside the bounding sphere (a landed camera): the surface is at most a metre away.
    surface_m = np.maximum(surface_m, 1.0)
    scale: npt.NDArray[np.float32] = (DEPTH_OF_FOCUS_M / surface_m).astype(np.float32)
    return scale


# -- writing -----------------------------------------------------------------------------------


def keyframes_from_track(track: CameraTrack, scene: Scene, follow_rotation: bool = False) -> list[CameraKeyframe]:
    """The recording's camera entries for ``track``: anchors OpenSpace has, Galactic world axes
    (``-``) or the anchor's body frame (``F``)."""
    anchors = [openspace_anchor(scene.node(a).id) for a in track.anchor]
    offsets = track.anchor_offsets(scene).copy()
    moved = np.array([a != b for a, b in zip(anchors, track.anchor)])
    if moved.any():
        sel = np.flatnonzero(moved)
        offsets[sel] = track.position_m[sel] - anchor_positions(scene, [anchors[i] for i in sel],
                                                                track.t_tdb_s[sel])
    rot = track.rotations
    scale = camera_scale(scene, anchors, offsets)
    stored = to_galactic(offsets)
    q_file = (ICRF_TO_GALACTIC_ROTATION * rot).as_quat()
    # `F` only relative to a node whose body frame domepilot has (the IAU models OpenSpace's
    # SpiceRotation also uses): a spacecraft's attitude (the ISS's SPICE frame, Voyager's
    # VG1_SC_BUS) is not known here, and a `-` line is exact for any node.
    follow = np.array([follow_rotation and scene.has_rotation(a) for a in anchors], dtype=bool)
    if follow.any():
        frame = _anchor_frames(scene, anchors, track.t_tdb_s)
        stored = np.where(follow[:, None], frame.inv().apply(offsets), stored)
        q_file = np.where(follow[:, None], (frame.inv() * rot).as_quat(), q_file)
    q = np.atleast_2d(quat_wxyz(Rotation.from_quat(q_file)))
    return [CameraKeyframe(float(track.t_s[i]), float(track.t_tdb_s[i]), stored[i], q[i], float(scale[i]),
                           bool(follow[i]), anchors[i]) for i in range(len(track))]


def _rate_text(rate: float) -> str:
    return repr(float(rate))


def time_scripts(t_rec_s: npt.ArrayLike, t_sim_s: npt.ArrayLike) -> list[tuple[int, str]]:
    """``(sample index, Lua)`` for the time changes of a track: the rate and pause state at the
    first sample, then ``setDeltaTime`` / ``setPause`` where the rate changes and ``setTime``
    where the time jumps. The script at index i takes effect at sample i."""
    t_rec = np.asarray(t_rec_s, float)
    t_sim = np.asarray(t_sim_s, float)
    n = len(t_rec)
    if n == 0:
        return []
    out: list[tuple[int, str]] = []
    current: float | None = None
    for i in range(max(n - 1, 1)):
        if n == 1:
            rate = 1.0 if current is None else current
        else:
            dt = t_rec[i + 1] - t_rec[i]
            ds = t_sim[i + 1] - t_sim[i]
            if dt <= 0 or abs(ds) > JUMP_RATE * dt:
                out.append((i + 1, f"openspace.time.setTime({float(t_sim[i + 1])!r})"))
                continue
            rate = ds / dt
            if abs(rate) < 1e-9:
                rate = 0.0
        if current is None:
            if rate == 0.0:
                out.append((i, "openspace.time.setDeltaTime(1.0);openspace.time.setPause(true);"))
            else:
                out.append((i, f"openspace.time.setPause(false);openspace.time.setDeltaTime({_rate_text(rate)});"))
        elif rate == 0.0 and current != 0.0:
            out.append((i, "openspace.time.setPause(true);"))
        elif rate != 0.0 and current == 0.0:
            out.append((i, f"openspace.time.setDeltaTime({_rate_text(rate)});openspace.time.setPause(false);"))
        elif rate != 0.0 and abs(rate - current) > RATE_RTOL * abs(current):
            out.append((i, f"openspace.time.setDeltaTime({_rate_text(rate)});"))
        else:
            continue
        current = rate
    return out


def format_keyframe(kf: CameraKeyframe) -> str:
    """One 03.00 ``camera`` line (no newline), numbers as OpenSpace's ``std::format("{}")``
    writes them: shortest round trip (the scale as the float it is)."""
    if not kf.anchor or any(c.isspace() for c in kf.anchor):
        raise FormatError(f"OpenSpace recording: anchor {kf.anchor!r} must be one word (a node identifier)")
    nums = [kf.t_rec_s, kf.t_sim_s, *kf.position_m, *kf.rotation_wxyz]
    return " ".join(["camera", *(repr(float(x)) for x in nums), str(np.float32(kf.scale)),
                     "F" if kf.follow_rotation else "-", kf.anchor])


def format_script(t_rec_s: float, t_sim_s: float, script: str) -> str:
    """One ``script`` line (``writeScript``: line breaks become ``;``, so the count is 1)."""
    text = script.replace("\r", "").replace("\n", ";")
    return f"script {float(t_rec_s)!r} {float(t_sim_s)!r} 1 {text}"


def format_recording(track: CameraTrack, scene: Scene, follow_rotation: bool = False) -> str:
    """The whole ``.osrectxt`` text: header, then time scripts and camera lines in time order."""
    scripts: dict[int, list[str]] = {}
    for i, s in time_scripts(track.t_s, track.t_tdb_s):
        scripts.setdefault(i, []).append(s)
    lines = [HEADER]
    for i, kf in enumerate(keyframes_from_track(track, scene, follow_rotation)):
        for s in scripts.get(i, ()):
            lines.append(format_script(kf.t_rec_s, kf.t_sim_s, s))
        lines.append(format_keyframe(kf))
    return "\n".join(lines) + "\n"


def write_recording(track: CameraTrack, path: str | Path, scene: Scene, follow_rotation: bool = False) -> Path:
    """Write ``track`` as an OpenSpace ASCII session recording (03.00), atomically."""
    return write_text_atomic(path, format_recording(track, scene, follow_rotation))


# -- reading ------------------------------------------------------------------------------------


def _header(head: str, source: str) -> tuple[str, str]:
    if not head.startswith(HEADER_TITLE) or len(head) != len(HEADER_TITLE) + 6:
        raise FormatError(f"{source}:1: not an OpenSpace session recording: expected a header like "
                          f"'{HEADER}', got {head[:60]!r}")
    version, mode = head[len(HEADER_TITLE):-1], head[-1]
    if mode not in ("A", "B"):
        raise FormatError(f"{source}:1: unknown data mode {mode!r} in the header (expected A for ASCII "
                          f"or B for binary)")
    if version not in READ_VERSIONS:
        raise FormatError(f"{source}:1: recording format version {version} is not supported "
                          f"(supported: {', '.join(READ_VERSIONS)})")
    return version, mode


def _ascii_fields(version: str) -> list[str]:
    old = version in ("00.85", "01.00")
    quat = ["qw", "qx", "qy", "qz"] if version == "03.00" else ["qx", "qy", "qz", "qw"]
    return ["camera"] + (["t_os"] if old else []) + ["t_rec", "t_sim", "px", "py", "pz"] + quat + [
        "scale", "F|-", "anchor"]


def _keyframe(nums: dict[str, float], flag: str, anchor: str, where: str, line: int) -> CameraKeyframe:
    if flag not in ("F", "-"):
        raise FormatError(f"{where}: follow-rotation flag must be 'F' or '-', got {flag!r}")
    q = np.array([nums["qw"], nums["qx"], nums["qy"], nums["qz"]])
    if np.linalg.norm(q) < 1e-12:
        raise FormatError(f"{where}: the rotation quaternion is zero")
    return CameraKeyframe(nums["t_rec"], nums["t_sim"], np.array([nums["px"], nums["py"], nums["pz"]]),
                          q / np.linalg.norm(q), nums["scale"], flag == "F", anchor, line)


def _parse_ascii(lines: list[str], version: str, source: str) -> Recording:
    rec = Recording(version, False)
    n_times = 3 if version in ("00.85", "01.00") else 2
    fields = _ascii_fields(version)
    number = 1
    while number < len(lines):
        raw = lines[number]
        number += 1
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        tokens = line.split()
        kind = tokens[0]
        where = f"{source}:{number}"
        if kind == "script":
            if len(tokens) < n_times + 2:
                raise FormatError(f"{where}: script entry needs {n_times} times and a line count")
            times = [finite_float(tok, where, "script time") for tok in tokens[1:1 + n_times]]
            try:
                count = int(tokens[1 + n_times])
            except ValueError:
                raise FormatError(f"{where}: script entry: line count must be an integer, "
                                  f"got {tokens[1 + n_times]!r}") from None
            if count < 1:
                raise FormatError(f"{where}: script entry: line count must be at least 1, got {count}")
            first = line.split(None, 2 + n_times)[2 + n_times] if len(tokens) > 2 + n_times else ""
            body = [first] + [s.strip() for s in lines[number:number + count - 1]]
            if number + count - 1 > len(lines):
                raise FormatError(f"{where}: script entry announces {count} lines but the file ends first")
            number += count - 1
            rec.scripts.append(ScriptEntry(times[-2], times[-1], "\n".join(body), number - count + 1))
            continue
        if kind != "camera":
            raise FormatError(f"{where}: unknown entry type {kind!r} (expected camera or script)")
        if len(tokens) != len(fields):
            raise FormatError(f"{where}: camera entry has {len(tokens)} fields, expected {len(fields)}: "
                              f"{' '.join(fields)}")
        values = dict(zip(fields, tokens))
        nums = {k: finite_float(values[k], where, k) for k in fields[1:-2]}
        rec.keyframes.append(_keyframe(nums, values["F|-"], values["anchor"], where, number))
    return rec


class _Bytes:
    """A little-endian reader over a binary recording that names the entry on a short file."""

    def __init__(self, data: bytes, offset: int, source: str) -> None:
        self.data, self.pos, self.source, self.entry = data, offset, source, 0

    def take(self, fmt: str) -> tuple[Any, ...]:
        size = struct.calcsize(fmt)
        if self.pos + size > len(self.data):
            raise FormatError(f"{self.source}: binary entry {self.entry} is cut short at byte {self.pos} "
                              f"(the file ends inside it)")
        values = struct.unpack_from(fmt, self.data, self.pos)
        self.pos += size
        return values

    def text(self, length: int, what: str) -> str:
        if length < 0 or self.pos + length > len(self.data):
            raise FormatError(f"{self.source}: binary entry {self.entry}: {what} of {length} bytes runs past "
                              f"the end of the file")
        raw = self.data[self.pos:self.pos + length]
        self.pos += length
        try:
            return raw.decode("utf-8")
        except UnicodeDecodeError:
            raise FormatError(f"{self.source}: binary entry {self.entry}: {what} is not UTF-8 text") from None


def _parse_binary(data: bytes, offset: int, version: str, source: str) -> Recording:
    """``loadSessionRecording`` for data mode B: entries of a type byte (``c`` camera, ``s``
    script), the timestamps as doubles, then the camera or script fields (little-endian, as every
    machine OpenSpace runs on writes them)."""
    rec = Recording(version, True)
    old = version in ("00.85", "01.00")
    b = _Bytes(data, offset, source)
    while b.pos < len(data):
        b.entry += 1
        where = f"{source}: binary entry {b.entry}"
        (kind,) = b.take("c")
        times = b.take("<3d" if old else "<2d")
        t_rec, t_sim = times[-2], times[-1]
        if kind == b"s":
            (length,) = b.take("<I")
            if version == "00.85":
                b.take("<I")
            rec.scripts.append(ScriptEntry(t_rec, t_sim, b.text(length, "the script"), b.entry))
            continue
        if kind != b"c":
            raise FormatError(f"{where}: unknown entry type {kind!r} (expected b'c' or b's')")
        px, py, pz = b.take("<3d")
        if old:
            qx, qy, qz, qw = b.take("<4d")
        elif version == "02.00":
            qx, qy, qz, qw = b.take("<4f")
        else:
            qw, qx, qy, qz = b.take("<4f")
        (follow,) = b.take("<B")
        (name_length,) = b.take("<i")
        anchor = b.text(name_length, "the anchor name")
        (scale,) = b.take("<f")
        if old:
            b.take("<d")
        nums = {"t_rec": t_rec, "t_sim": t_sim, "px": px, "py": py, "pz": pz,
                "qw": qw, "qx": qx, "qy": qy, "qz": qz, "scale": scale}
        bad = [k for k, v in nums.items() if not math.isfinite(v)]
        if bad:
            raise FormatError(f"{where}: {bad[0]} must be finite, got {nums[bad[0]]!r}")
        rec.keyframes.append(_keyframe(nums, "F" if follow == 1 else "-", anchor, where, b.entry))
    return rec


def parse_recording_bytes(data: bytes, source: str = "recording") -> Recording:
    """A whole recording file, ASCII or binary; errors name ``source`` and the line or entry."""
    end = data.find(b"\n")
    head_raw = data if end < 0 else data[:end]
    head = head_raw.rstrip(b"\r").decode("latin-1").strip()
    if not data.strip():
        raise FormatError(f"{source}:1: empty file; expected the header '{HEADER}'")
    version, mode = _header(head, source)
    if mode == "B":
        return _parse_binary(data, len(data) if end < 0 else end + 1, version, source)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise FormatError(f"{source}: an ASCII recording holds bytes that are not UTF-8 text (byte "
                          f"{exc.start}); convert it in OpenSpace: openspace.sessionRecording"
                          f".convertFile or the ConvertRecFormat task") from None
    return _parse_ascii(text.splitlines(), version, source)


def parse_recording(text: str, source: str = "recording") -> list[CameraKeyframe]:
    """The camera entries of an ASCII recording's text; errors name ``source`` and the line."""
    return parse_recording_bytes(text.encode("utf-8"), source).keyframes


def track_from_keyframes(keyframes: list[CameraKeyframe], scene: Scene, source: str = "recording") -> CameraTrack:
    """World-frame (ICRF) track for anchor-relative keyframes (anchors looked up in ``scene``)."""
    if not keyframes:
        raise FormatError(f"{source}: the recording holds no camera entries")
    anchors = [scene.node(domepilot_node(k.anchor), f"{source}:{k.line}: anchor").id for k in keyframes]
    t_sim = np.array([k.t_sim_s for k in keyframes])
    stored = np.array([k.position_m for k in keyframes])
    rot = rotation_from_wxyz(np.array([k.rotation_wxyz for k in keyframes]))
    follow = np.array([k.follow_rotation for k in keyframes])
    offsets = from_galactic(stored)
    q = (ICRF_TO_GALACTIC_ROTATION.inv() * rot).as_quat()
    if follow.any():
        frame = _anchor_frames(scene, anchors, t_sim)
        offsets = np.where(follow[:, None], frame.apply(stored), offsets)
        q = np.where(follow[:, None], (frame * rot).as_quat(), q)
    rot = Rotation.from_quat(q)
    t_rec = np.array([k.t_rec_s for k in keyframes])
    bad = np.flatnonzero(np.diff(t_rec) < 0)
    if len(bad):
        k = keyframes[int(bad[0]) + 1]
        raise FormatError(f"{source}:{k.line}: camera entry goes back in time ({k.t_rec_s} s after "
                          f"{keyframes[int(bad[0])].t_rec_s} s)")
    world = anchor_positions(scene, anchors, t_sim) + offsets
    return CameraTrack(t_rec - t_rec[0], t_sim, world, np.atleast_2d(quat_wxyz(rot)), tuple(anchors), offsets)


def read_recording_file(path: str | Path) -> Recording:
    """Parse the session recording at ``path`` (ASCII or binary, any version OpenSpace reads)."""

    p = Path(path)
    return parse_recording_bytes(read_bytes(p, "an OpenSpace session recording"), str(p))


def read_recording(path: str | Path, scene: Scene) -> CameraTrack:
    """Read a session recording (ASCII or binary) into a world-frame (ICRF) :class:`CameraTrack`;
    ``t_s`` counts from its first camera entry."""
    p = Path(path)
    return track_from_keyframes(read_recording_file(p).keyframes, scene, str(p))
