"""The OpenGL context: one headless EGL context per process, and what it can do.

This package (``shaderworks.gl``) is the only one that imports moderngl.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import moderngl

from shaderworks.gl.session import session

# Limits worth knowing when writing geometry shaders and multi-target passes.
_LIMITS = {
    "GL_MAX_GEOMETRY_OUTPUT_VERTICES": 0x8DE0,
    "GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS": 0x8DE1,
    "GL_MAX_DRAW_BUFFERS": 0x8824,
    "GL_MAX_COLOR_ATTACHMENTS": 0x8CDF,
    "GL_MAX_TEXTURE_SIZE": 0x0D33,
    "GL_MAX_3D_TEXTURE_SIZE": 0x8073,
    "GL_MAX_ARRAY_TEXTURE_LAYERS": 0x88FF,
    "GL_MAX_TEXTURE_IMAGE_UNITS": 0x8872,
    "GL_MAX_VERTEX_ATTRIBS": 0x8869,
    "GL_MAX_TRANSFORM_FEEDBACK_SEPARATE_COMPONENTS": 0x8C80,
    "GL_MAX_TRANSFORM_FEEDBACK_INTERLEAVED_COMPONENTS": 0x8C8A,
    "GL_MAX_VIEWPORT_DIMS": 0x0D3A,
}


def get_context() -> moderngl.Context:
    """The process-wide headless context (EGL; ``SHADERWORKS_GL_BACKEND`` overrides).

    Owned by :func:`shaderworks.gl.session.session`; from a thread other than the one that
    holds it, this raises :class:`~shaderworks.errors.GLThreadError`.
    """
    return session().context


@dataclass
class Capabilities:
    renderer: str
    vendor: str
    version: str
    glsl_version: str
    version_code: int
    software: bool
    limits: dict[str, int | tuple[int, ...]]
    extensions: int

    def as_dict(self) -> dict[str, Any]:
        return {
            "renderer": self.renderer,
            "vendor": self.vendor,
            "version": self.version,
            "glsl_version": self.glsl_version,
            "software": self.software,
            "limits": self.limits,
            "extensions": self.extensions,
        }


def capabilities() -> Capabilities:
    """What the current driver is and its limits (``shaderworks doctor`` prints this)."""
    ctx = get_context()
    info = ctx.info
    limits: dict[str, int | tuple[int, ...]] = {}
    for name in _LIMITS:
        value = info.get(name)
        if value is not None:
            limits[name] = value
    renderer = str(info.get("GL_RENDERER", "?"))
    return Capabilities(
        renderer=renderer,
        vendor=str(info.get("GL_VENDOR", "?")),
        version=str(info.get("GL_VERSION", "?")),
        glsl_version=_glsl_version(ctx.version_code),
        version_code=ctx.version_code,
        software=any(s in renderer.lower() for s in ("llvmpipe", "softpipe", "swrast")),
        limits=limits,
        extensions=len(ctx.extensions),
    )


def _glsl_version(version_code: int) -> str:
    """GLSL version of a GL >= 3.3 context follows the GL version (4.5 -> 450)."""
    return f"{version_code // 100}.{version_code % 100:02d}"


_MAX_GS_COMPONENTS: int | None = None


def moderngl_version() -> str:
    return str(getattr(moderngl, "__version__", "?"))


def max_geometry_output_components() -> int:
    """GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS: ``max_vertices`` x components per vertex cap.

    moderngl's ``ctx.info`` does not list it, so it is asked with ``glGetIntegerv`` (through
    the libGL the context was made with) once per process; 1024, the GL minimum and
    llvmpipe's value, when that cannot be done.
    """
    global _MAX_GS_COMPONENTS
    if _MAX_GS_COMPONENTS is None:
        value = get_context().info.get("GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS")
        if not value:
            import ctypes
            import ctypes.util

            try:
                libgl = ctypes.CDLL(ctypes.util.find_library("GL") or "libGL.so.1")
                get_integer = libgl.glGetIntegerv
                get_integer.restype = None
                get_integer.argtypes = [ctypes.c_uint, ctypes.POINTER(ctypes.c_int)]
                result = ctypes.c_int(0)
                get_integer(
                    _LIMITS["GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS"], ctypes.byref(result)
                )
                value = result.value
            except (OSError, AttributeError):
                value = 0
            if get_context().error != "GL_NO_ERROR":  # an unknown enum: leave no error behind
                value = 0
        _MAX_GS_COMPONENTS = int(value) if value and int(value) > 0 else 1024
    return _MAX_GS_COMPONENTS


def point_size_range() -> tuple[float, float]:
    """The smallest and largest point size the driver draws (GL_POINT_SIZE_RANGE, or
    GL_ALIASED_POINT_SIZE_RANGE where ``ctx.info`` names only that); a larger size draws
    nothing at all on some drivers, so callers refuse it."""
    info = get_context().info
    for name in ("GL_POINT_SIZE_RANGE", "GL_ALIASED_POINT_SIZE_RANGE"):
        value = info.get(name)
        if isinstance(value, (tuple, list)) and len(value) == 2:
            return (float(value[0]), float(value[1]))
    return (1.0, 1.0)  # the GL minimum every driver supports
