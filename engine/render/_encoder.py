"""Encoder worker process: ``python engine/render/_encoder.py`` (stand-alone, stdlib + Pillow).

Reads frames from stdin, each a header line ``PATH\\tFMT\\tHEIGHT\\tWIDTH\\tNBYTES`` followed by
NBYTES of RGB pixels, writes the file, and answers ``ok`` or ``err MESSAGE`` on stdout. A reader
thread takes the next frame off the pipe while the current one is encoded, so the renderer's
write returns at once. Runs as a plain subprocess: nothing of the parent (GL state, ``__main__``)
is inherited or re-imported.
"""

from __future__ import annotations

import os
import queue
import struct
import sys
import threading
import zlib
from typing import BinaryIO

# One frame off the pipe: path, format, height and width (px), packed RGB bytes; None at the end.
_Frame = tuple[str, str, int, int, bytes] | None

# PNG written directly: filter type 0 on every row and zlib level 1. Domemasters are mostly black,
# so this is about as small as Pillow's adaptive filters at level 6 and twice as fast as Pillow
# at level 1 (its per-row filter search is most of its cost). zlib releases the GIL.
PNG_ZLIB_LEVEL = 1
JPEG_QUALITY = 92


def png_bytes(rgb: bytes, height: int, width: int) -> bytes:
    """A complete 8-bit RGB PNG (no interlace, filter 0) for ``height`` rows of packed RGB."""
    stride = 3 * width
    rows = bytearray((stride + 1) * height)
    view = memoryview(rows)
    src = memoryview(rgb)
    for y in range(height):      # each row: filter byte 0, then the pixels
        start = y * (stride + 1) + 1
        view[start:start + stride] = src[y * stride:(y + 1) * stride]
    data = zlib.compress(rows, PNG_ZLIB_LEVEL)   # no bytes() copy: 192 MiB less at 8192 px

    def chunk(tag: bytes, payload: bytes) -> bytes:
        crc = zlib.crc32(tag + payload) & 0xFFFFFFFF
        return struct.pack(">I", len(payload)) + tag + payload + struct.pack(">I", crc)

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", data) + chunk(b"IEND", b"")


def encoded_bytes(fmt: str, height: int, width: int, data: bytes) -> bytes:
    """The complete file for one RGB frame as png, jpg or tga (the same bytes wherever it runs)."""
    if fmt == "png":
        return png_bytes(data, height, width)
    import io

    from PIL import Image

    img = Image.frombuffer("RGB", (width, height), data, "raw", "RGB", 0, 1)
    buf = io.BytesIO()
    if fmt == "jpg":
        img.save(buf, format="JPEG", quality=JPEG_QUALITY)
    else:
        img.save(buf, format="TGA", compression=None)
    return buf.getvalue()


def encode(path: str, fmt: str, height: int, width: int, data: bytes) -> None:
    """Write one RGB frame to ``path`` as png, jpg or tga (via a ``.part`` file, then renamed)."""
    tmp = path + ".part"
    try:
        payload = encoded_bytes(fmt, height, width, data)
        with open(tmp, "wb") as f:
            f.write(payload)
        os.replace(tmp, path)
    except BaseException:
        # A full disk or an interrupt: no .part file is left beside the complete frames.
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def _reader(stream: BinaryIO, frames: queue.Queue[_Frame]) -> None:
    while True:
        header = stream.readline()
        if not header:
            frames.put(None)
            return
        path, fmt, h, w, n = header.decode("utf-8").rstrip("\n").split("\t")
        data = stream.read(int(n))
        frames.put((path, fmt, int(h), int(w), data))


def main() -> int:
    frames: queue.Queue[_Frame] = queue.Queue(maxsize=2)
    threading.Thread(target=_reader, args=(sys.stdin.buffer, frames), daemon=True).start()
    out = sys.stdout
    while True:
        item = frames.get()
        if item is None:
            return 0
        try:
            encode(*item)
            out.write("ok\n")
        except Exception as exc:  # noqa: BLE001 - reported to the parent, which raises
            out.write(f"err {item[0]}: {exc}".replace("\n", " ") + "\n")
        out.flush()


if __name__ == "__main__":
    sys.exit(main())
