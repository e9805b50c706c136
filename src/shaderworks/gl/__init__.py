"""The GL layer: the only package that talks to moderngl.

``gl_session()`` is the process's owner of GPU state (its ``stats()`` and ``clear()`` are
public); :class:`GLWorker` runs GL work on one thread for callers on any thread, and
:class:`ProcessGLWorker` in a child process that a driver crash or a hang cannot take down.
"""

from __future__ import annotations

from shaderworks.gl.session import BoundedCache, CacheStats, GLSession, session
from shaderworks.gl.worker import GLWorker, ProcessGLWorker

gl_session = session

__all__ = [
    "BoundedCache",
    "CacheStats",
    "GLSession",
    "GLWorker",
    "ProcessGLWorker",
    "gl_session",
    "session",
]
