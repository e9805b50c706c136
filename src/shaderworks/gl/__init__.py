"""The GL layer: the only package that talks to moderngl.

``gl_session()`` is the process's owner of GPU state (its ``stats()`` and ``clear()`` are
public); :class:`GLWorker` runs GL work on one thread for callers on any thread.
"""

from __future__ import annotations

from shaderworks.gl.session import BoundedCache, CacheStats, GLSession, session
from shaderworks.gl.worker import GLWorker

gl_session = session

__all__ = ["BoundedCache", "CacheStats", "GLSession", "GLWorker", "gl_session", "session"]
