"""The few OpenGL calls moderngl lacks, through ctypes (layered depth, cube copies,
texture parameters, uniform-block offsets).

Entry points are looked up in the libGL that glcontext loaded for the context (the same
library, so the same dispatch), then through ``eglGetProcAddress``; always called with the
context's own objects (``.glo``), on the context's thread.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from collections.abc import Callable
from functools import cache

from shaderworks.errors import InputError

# name -> (result type, argument types) of the calls :func:`gl_call` makes
GL_SIGNATURES: dict[str, tuple[object, tuple[object, ...]]] = {
    "glGetIntegerv": (None, (ctypes.c_uint, ctypes.POINTER(ctypes.c_int))),
    "glGenTextures": (None, (ctypes.c_int, ctypes.POINTER(ctypes.c_uint))),
    "glDeleteTextures": (None, (ctypes.c_int, ctypes.POINTER(ctypes.c_uint))),
    "glBindTexture": (None, (ctypes.c_uint, ctypes.c_uint)),
    "glTexParameteri": (None, (ctypes.c_uint, ctypes.c_uint, ctypes.c_int)),
    "glGetTexParameteriv": (None, (ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p)),
    "glTexImage3D": (
        None,
        (ctypes.c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int)
        + (ctypes.c_int, ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p),
    ),
    "glGetTexImage": (
        None,
        (ctypes.c_uint, ctypes.c_int, ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p),
    ),
    "glBindFramebuffer": (None, (ctypes.c_uint, ctypes.c_uint)),
    "glBindBuffer": (None, (ctypes.c_uint, ctypes.c_uint)),
    "glPixelStorei": (None, (ctypes.c_uint, ctypes.c_int)),
    "glFramebufferTexture": (None, (ctypes.c_uint, ctypes.c_uint, ctypes.c_uint, ctypes.c_int)),
    "glCheckFramebufferStatus": (ctypes.c_uint, (ctypes.c_uint,)),
    "glCopyImageSubData": (
        None,
        (ctypes.c_uint, ctypes.c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int)
        + (ctypes.c_uint, ctypes.c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int)
        + (ctypes.c_int, ctypes.c_int, ctypes.c_int),
    ),
}


@cache
def _address(name: str) -> int | None:
    address = None
    libgl = ctypes.util.find_library("GL")
    if libgl:
        try:
            address = ctypes.cast(getattr(ctypes.CDLL(libgl), name), ctypes.c_void_p).value
        except (OSError, AttributeError):
            address = None
    if not address:
        libegl = ctypes.util.find_library("EGL")
        if libegl:
            try:
                loader = ctypes.CDLL(libegl).eglGetProcAddress
            except (OSError, AttributeError):
                return None
            loader.restype = ctypes.c_void_p
            loader.argtypes = [ctypes.c_char_p]
            address = loader(name.encode())
    return int(address) if address else None


@cache
def gl_function(name: str, restype: object, *argtypes: object) -> Callable[..., object] | None:
    """GL entry point ``name`` typed for ctypes, or None when the driver has none."""
    address = _address(name)
    if address is None:
        return None
    return ctypes.CFUNCTYPE(restype, *argtypes)(address)  # type: ignore[arg-type]


def gl_call(name: str) -> Callable[..., object]:
    """GL entry point ``name`` of :data:`GL_SIGNATURES`; an error when the driver lacks it."""
    restype, argtypes = GL_SIGNATURES[name]
    function = gl_function(name, restype, *argtypes)
    if function is None:
        raise InputError(
            f"the OpenGL driver has no {name}, which shaderworks needs for this",
            hint="run `shaderworks doctor` to see the driver; layered targets and cube-map "
            "copies need OpenGL 4.3",
        )
    return function


__all__ = ["GL_SIGNATURES", "gl_call", "gl_function"]
