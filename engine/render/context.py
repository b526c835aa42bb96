"""Headless OpenGL contexts: EGL (default), OSMesa (fallback), with a clear error when neither works.

``open_context()`` returns a :class:`moderngl.Context` (OpenGL >= 3.3 core). The same code path
serves Mesa's llvmpipe on a machine without a GPU and an NVIDIA driver's EGL on a GPU machine.

glcontext (moderngl's context library) has an EGL backend but no OSMesa backend, so OSMesa is
driven here through ctypes (``libOSMesa.so.8``) and handed to moderngl as a context loader
(any object with ``load_opengl_function(name) -> address``). Every context made here also keeps
that loader in ``ctx.extra`` so :func:`gl_function` can reach raw GL entry points moderngl does
not wrap (cube-map face attachments, see ``cubemap.py``).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
from collections.abc import Callable
from typing import Any

from domepilot.engine.errors import RenderError

BACKENDS = ("auto", "egl", "osmesa")
_REQUIRE_GL = 330

# Debian/Ubuntu packages that provide each backend (named in error messages).
_PACKAGES = {
    "egl": "libegl1 libegl-mesa0 libgl1-mesa-dri libgbm1",
    "osmesa": "libosmesa6",
}

# OSMesa constants (GL/osmesa.h).
_OSMESA_FORMAT = 0x22
_OSMESA_RGBA = 0x1908
_OSMESA_DEPTH_BITS = 0x30
_OSMESA_STENCIL_BITS = 0x31
_OSMESA_ACCUM_BITS = 0x32
_OSMESA_PROFILE = 0x33
_OSMESA_CORE_PROFILE = 0x34
_OSMESA_CONTEXT_MAJOR_VERSION = 0x36
_OSMESA_CONTEXT_MINOR_VERSION = 0x37
_GL_UNSIGNED_BYTE = 0x1401


class _LoaderContext:
    """Wraps a glcontext backend object so moderngl can use it and we can keep it (for raw GL)."""

    def __init__(self, raw: Any, name: str) -> None:
        self._raw = raw
        self.name = name

    def load_opengl_function(self, name: str) -> int:
        address: int = self._raw.load_opengl_function(name)
        return address

    def __enter__(self) -> Any:
        return self._raw.__enter__()

    def __exit__(self, *args: Any) -> Any:
        return self._raw.__exit__(*args)

    def release(self) -> None:
        self._raw.release()


class _OSMesaContext:
    """An OSMesa off-screen context made current on a 1x1 buffer (rendering goes to FBOs)."""

    name = "osmesa"

    def __init__(self) -> None:
        path = ctypes.util.find_library("OSMesa") or "libOSMesa.so.8"
        try:
            lib = ctypes.CDLL(path)
        except OSError as exc:
            raise OSError(f"cannot load {path}: {exc}") from exc
        lib.OSMesaCreateContextAttribs.restype = ctypes.c_void_p
        lib.OSMesaCreateContextAttribs.argtypes = [ctypes.POINTER(ctypes.c_int), ctypes.c_void_p]
        lib.OSMesaMakeCurrent.restype = ctypes.c_ubyte
        lib.OSMesaMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_uint,
                                          ctypes.c_int, ctypes.c_int]
        lib.OSMesaGetProcAddress.restype = ctypes.c_void_p
        lib.OSMesaGetProcAddress.argtypes = [ctypes.c_char_p]
        lib.OSMesaDestroyContext.argtypes = [ctypes.c_void_p]
        attribs = (ctypes.c_int * 17)(
            _OSMESA_FORMAT, _OSMESA_RGBA, _OSMESA_DEPTH_BITS, 24, _OSMESA_STENCIL_BITS, 8,
            _OSMESA_ACCUM_BITS, 0, _OSMESA_PROFILE, _OSMESA_CORE_PROFILE,
            _OSMESA_CONTEXT_MAJOR_VERSION, 3, _OSMESA_CONTEXT_MINOR_VERSION, 3, 0, 0, 0)
        handle = lib.OSMesaCreateContextAttribs(attribs, None)
        if not handle:
            raise OSError("OSMesaCreateContextAttribs failed (no OpenGL 3.3 core profile)")
        self._lib = lib
        self._handle = handle
        self._buffer = (ctypes.c_ubyte * 4)()
        self._make_current()

    def _make_current(self) -> None:
        if not self._lib.OSMesaMakeCurrent(self._handle, self._buffer, _GL_UNSIGNED_BYTE, 1, 1):
            raise OSError("OSMesaMakeCurrent failed")

    def load_opengl_function(self, name: str) -> int:
        address: int | None = self._lib.OSMesaGetProcAddress(name.encode())   # c_void_p: None for NULL
        return address or 0

    def __enter__(self) -> None:
        self._make_current()

    def __exit__(self, *args: Any) -> None:
        pass

    def release(self) -> None:
        if self._handle:
            self._lib.OSMesaDestroyContext(self._handle)
            self._handle = None


def _make_egl() -> _LoaderContext:
    import glcontext

    raw = glcontext.get_backend_by_name("egl")(mode="standalone", glversion=_REQUIRE_GL)
    return _LoaderContext(raw, "egl")


_FACTORIES: dict[str, Callable[[], Any]] = {"egl": _make_egl, "osmesa": _OSMesaContext}


def open_context(backend: str = "auto") -> Any:
    """A standalone moderngl context (GL 3.3 core): ``"egl"``, ``"osmesa"`` or ``"auto"`` (EGL first).

    The environment variable ``DOMEPILOT_GL_BACKEND`` overrides ``"auto"``. Raises
    :class:`RenderError` naming the system packages to install when no backend works.
    """
    if backend not in BACKENDS:
        raise RenderError(f"unknown OpenGL backend {backend!r}; expected one of {', '.join(BACKENDS)}")
    if backend == "auto":
        backend = os.environ.get("DOMEPILOT_GL_BACKEND", "auto")
        if backend not in BACKENDS:
            raise RenderError(f"DOMEPILOT_GL_BACKEND={backend!r} is not one of {', '.join(BACKENDS)}")
    order = ["egl", "osmesa"] if backend == "auto" else [backend]
    import moderngl

    failures = []
    for name in order:
        try:
            loader = _FACTORIES[name]()
            ctx = moderngl.create_context(standalone=True, require=_REQUIRE_GL, context=loader)
        except Exception as exc:  # noqa: BLE001 - any failure means "try the next backend"
            failures.append(f"{name}: {exc} (Debian/Ubuntu package: {_PACKAGES[name]})")
            continue
        ctx.extra = {"domepilot_loader": loader, "domepilot_backend": name}
        return ctx
    packages = " ".join(_PACKAGES[n] for n in order)
    raise RenderError(
        "no headless OpenGL 3.3 context could be created; "
        + "; ".join(failures)
        + f". Install the system packages (apt-get install {packages}) or run ./dev setup."
    )


# GL_RENDERER names of Mesa's software rasterisers (no GPU).
_SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast", "software rasterizer")


def is_software_renderer(gl_renderer: str) -> bool:
    """Whether ``gl_renderer`` (GL_RENDERER) is a software rasteriser rather than a GPU."""
    name = gl_renderer.lower()
    return any(s in name for s in _SOFTWARE_RENDERERS)


def backend_name(ctx: Any) -> str:
    """``"egl"``, ``"osmesa"`` or ``"external"`` for a context made elsewhere."""
    extra = getattr(ctx, "extra", None)
    return extra.get("domepilot_backend", "external") if isinstance(extra, dict) else "external"


def gl_function(ctx: Any, name: str, restype: Any, *argtypes: Any) -> Callable[..., Any]:
    """A raw GL entry point of the current context as a ctypes function."""
    address = 0
    extra = getattr(ctx, "extra", None)
    if isinstance(extra, dict) and "domepilot_loader" in extra:
        address = extra["domepilot_loader"].load_opengl_function(name)
    if not address:
        address = _foreign_proc_address(name)
    if not address:
        raise RenderError(f"OpenGL function {name} is not available in this context")
    return ctypes.CFUNCTYPE(restype, *argtypes)(address)


def _foreign_proc_address(name: str) -> int:
    """Look ``name`` up for a context made outside this module (EGL, then GLX)."""
    for lib_name, fn_name in (("libEGL.so.1", "eglGetProcAddress"),
                              ("libGL.so.1", "glXGetProcAddressARB")):
        try:
            fn = getattr(ctypes.CDLL(lib_name), fn_name)
        except (OSError, AttributeError):
            continue
        fn.restype = ctypes.c_void_p
        fn.argtypes = [ctypes.c_char_p]
        address: int | None = fn(name.encode())   # c_void_p: None for NULL
        if address:
            return address
    return 0
