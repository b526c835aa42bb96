"""GLSL sources (``shaders/*.glsl``, ``.vert``, ``.frag``) and program creation."""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any

from domepilot.engine.errors import RenderError

SHADER_DIR = Path(__file__).resolve().parent / "shaders"
_VERSION = "#version 330 core\n"


@cache
def source(name: str) -> str:
    """The text of ``shaders/NAME``."""
    return (SHADER_DIR / name).read_text(encoding="utf-8")


def program(ctx: Any, vert: str, frag: str, vert_includes: tuple[str, ...] = ("common.glsl",),
            frag_includes: tuple[str, ...] = ("common.glsl",), defines: tuple[str, ...] = ()) -> Any:
    """A linked program from shader files, each prefixed with the version line, ``#define`` lines
    for ``defines`` (compile-time switches: a software rasteriser runs both sides of a branch on
    a uniform) and the includes."""
    head = _VERSION + "".join(f"#define {name}\n" for name in defines)
    vs = head + "".join(source(i) for i in vert_includes) + source(vert)
    fs = head + "".join(source(i) for i in frag_includes) + source(frag)
    try:
        return ctx.program(vertex_shader=vs, fragment_shader=fs)
    except Exception as exc:  # noqa: BLE001 - moderngl raises plain Exception on compile errors
        raise RenderError(f"shader {vert} + {frag} failed to build: {exc}") from exc


def set_uniform(prog: Any, name: str, value: Any) -> None:
    """Set a uniform if the program uses it (the GLSL compiler drops unused ones)."""
    member = prog.get(name, None)
    if member is not None:
        member.value = value
