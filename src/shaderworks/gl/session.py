"""The one owner of GPU state: the process's GL context, its thread, and bounded caches.

Every GPU object shaderworks makes lives in one of the named caches of :func:`session`
(programs, mesh buffers, vertex arrays, textures, free render targets), each bounded in
items *and* bytes. Eviction only drops the cache's reference: an object is deleted when
nothing holds it any more, so a :class:`~shaderworks.api.Renderer` (or any caller) that
still uses a program, target or texture never sees it freed under its feet.

Deletion itself is deferred: the context runs in moderngl's ``context_gc`` mode, in which a
garbage-collected object is queued, and the queue is emptied (:meth:`GLSession.collect`) on
the thread that owns the context at the start of the next GL operation. So an object may
die on any thread (a finaliser, a worker's result) without a GL call on the wrong thread.

An EGL context is current in one thread at a time. The session records that thread; a call
from another one raises :class:`~shaderworks.errors.GLThreadError` naming both. To use
shaderworks from servers and thread pools, give the context to a
:class:`~shaderworks.gl.worker.GLWorker`, which runs GL calls on its own thread.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable, Iterator
from dataclasses import asdict, dataclass
from typing import Any, Generic, TypeVar

import moderngl

from shaderworks.errors import GLThreadError, GLUnavailableError

K = TypeVar("K", bound=Hashable)
V = TypeVar("V")

MiB = 1024 * 1024


@dataclass(frozen=True)
class CacheStats:
    """What one cache holds now and how it has been used since the last :meth:`clear`."""

    name: str
    items: int
    bytes: int
    max_items: int
    max_bytes: int
    hits: int
    misses: int
    evictions: int

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


class BoundedCache(Generic[K, V]):
    """A least-recently-used map bounded in items and in (estimated) bytes.

    Eviction forgets the entry and calls ``on_evict(key, value)``; it never releases the
    value, which lives on while someone else holds it. The newest entry is never evicted,
    so one value larger than ``max_bytes`` is still cached (alone). Thread-safe.
    """

    def __init__(
        self,
        name: str,
        *,
        max_items: int,
        max_bytes: int,
        on_evict: Callable[[K, V], None] | None = None,
    ) -> None:
        self.name = name
        self.max_items = max_items
        self.max_bytes = max_bytes
        self._on_evict = on_evict
        self._entries: OrderedDict[K, tuple[V, int]] = OrderedDict()
        self._bytes = 0
        self._lock = threading.RLock()
        self.hits = self.misses = self.evictions = 0

    def get(self, key: K) -> V | None:
        with self._lock:
            entry = self._entries.get(key)
            if entry is None:
                self.misses += 1
                return None
            self._entries.move_to_end(key)
            self.hits += 1
            return entry[0]

    def put(self, key: K, value: V, nbytes: int = 0) -> None:
        evicted: list[tuple[K, V]] = []
        with self._lock:
            old = self._entries.pop(key, None)
            if old is not None:
                self._bytes -= old[1]
            self._entries[key] = (value, int(nbytes))
            self._bytes += int(nbytes)
            while len(self._entries) > 1 and (
                len(self._entries) > self.max_items or self._bytes > self.max_bytes
            ):
                old_key, (old_value, old_bytes) = self._entries.popitem(last=False)
                self._bytes -= old_bytes
                self.evictions += 1
                evicted.append((old_key, old_value))
        if self._on_evict is not None:  # outside the lock: a callback may use other caches
            for old_key, old_value in evicted:
                self._on_evict(old_key, old_value)

    def pop(self, key: K) -> V | None:
        """Forget ``key`` (no eviction callback); its value, or None."""
        with self._lock:
            entry = self._entries.pop(key, None)
            if entry is None:
                return None
            self._bytes -= entry[1]
            return entry[0]

    def take(self, predicate: Callable[[K], bool]) -> V | None:
        """Remove and return the most recently used value whose key matches, or None."""
        with self._lock:
            for key in reversed(self._entries):
                if predicate(key):
                    value, nbytes = self._entries.pop(key)
                    self._bytes -= nbytes
                    self.hits += 1
                    return value
            self.misses += 1
            return None

    def discard_where(self, predicate: Callable[[K], bool]) -> int:
        """Forget every entry whose key matches; how many were dropped."""
        with self._lock:
            doomed = [key for key in self._entries if predicate(key)]
            for key in doomed:
                self._bytes -= self._entries.pop(key)[1]
            return len(doomed)

    def values(self) -> Iterator[V]:
        with self._lock:
            snapshot = [value for value, _ in self._entries.values()]
        return iter(snapshot)

    def clear(self) -> None:
        with self._lock:
            self._entries.clear()
            self._bytes = 0
            self.hits = self.misses = self.evictions = 0

    def __len__(self) -> int:
        return len(self._entries)

    def __contains__(self, key: object) -> bool:
        return key in self._entries

    @property
    def nbytes(self) -> int:
        return self._bytes

    def stats(self) -> CacheStats:
        with self._lock:
            return CacheStats(
                self.name,
                len(self._entries),
                self._bytes,
                self.max_items,
                self.max_bytes,
                self.hits,
                self.misses,
                self.evictions,
            )


def _int_env(name: str, default: int) -> int:
    try:
        return max(1, int(os.environ.get(name, default)))
    except ValueError:
        return default


class _EGL:
    """The two EGL calls that move a context between threads (moderngl has neither)."""

    def __init__(self) -> None:
        library = ctypes.util.find_library("EGL") or "libEGL.so.1"
        egl = ctypes.CDLL(library)
        self.get_display = egl.eglGetCurrentDisplay
        self.get_display.restype = ctypes.c_void_p
        self.get_context = egl.eglGetCurrentContext
        self.get_context.restype = ctypes.c_void_p
        self.make_current = egl.eglMakeCurrent
        self.make_current.argtypes = [ctypes.c_void_p] * 4
        self.make_current.restype = ctypes.c_uint


class GLSession:
    """The process's GL context and every cache of GPU objects (see the module docstring).

    Created lazily by :func:`session`; the context itself is made on first use.
    """

    def __init__(self) -> None:
        self._context: moderngl.Context | None = None
        self._owner: int | None = None  # thread ident; None while nobody holds the context
        self._owner_name = ""
        self._egl_handles: tuple[int, int] | None = None  # (display, context) for hand-over
        self._lock = threading.RLock()
        self._deferred: list[Callable[[], None]] = []  # raw-GL deletions to run on the owner
        self.programs: BoundedCache[Hashable, Any] = BoundedCache(
            "programs",
            max_items=_int_env("SHADERWORKS_MAX_PROGRAMS", 64),
            max_bytes=256 * MiB,
            on_evict=self._program_evicted,
        )
        self.program_requests: BoundedCache[Hashable, Any] = BoundedCache(
            "program-requests", max_items=256, max_bytes=64 * MiB
        )
        self.meshes: BoundedCache[int, Any] = BoundedCache(
            "mesh-buffers", max_items=64, max_bytes=512 * MiB, on_evict=self._mesh_evicted
        )
        # (id of the program, id of the mesh, primitive) -> (VAO, vertex count, weak mesh)
        self.vertex_arrays: BoundedCache[tuple[int, int, str], Any] = BoundedCache(
            "vertex-arrays", max_items=256, max_bytes=1 << 62
        )
        self.textures: BoundedCache[Hashable, Any] = BoundedCache(
            "textures", max_items=64, max_bytes=512 * MiB
        )
        # (target shape, id of the target) -> a free RenderTarget
        self.targets: BoundedCache[tuple[Any, int], Any] = BoundedCache(
            "free-targets", max_items=16, max_bytes=512 * MiB
        )
        # id of a program -> its uniform blocks' feeding plan and buffers (gl/blocks.py)
        self.uniform_blocks: BoundedCache[int, Any] = BoundedCache(
            "uniform-blocks", max_items=256, max_bytes=64 * MiB
        )

    # -- the context and its thread -------------------------------------------------------

    @property
    def context(self) -> moderngl.Context:
        """The context, made on first use; only from the thread that owns it."""
        ident = threading.get_ident()
        if self._context is not None and self._owner == ident:
            return self._context
        with self._lock:
            if self._context is None:
                self._context = self._create()
                self._owner, self._owner_name = ident, threading.current_thread().name
                self._egl_handles = _current_egl_handles()
                _guard_thread(self, ident)
            elif self._owner is None:
                self._adopt(ident)
            elif self._owner != ident:
                raise GLThreadError(
                    f"the OpenGL context belongs to thread {self._owner_name!r} "
                    f"(id {self._owner}), but thread {threading.current_thread().name!r} "
                    f"(id {ident}) used it",
                    hint="an OpenGL context is current in one thread at a time: call "
                    "shaderworks from the thread that first used it, or run the GL work on "
                    "a shaderworks.gl.GLWorker (worker.call(sw.render, ...)) from any thread",
                )
            return self._context

    @property
    def started(self) -> bool:
        """True once the context exists (asking does not create it)."""
        return self._context is not None

    @property
    def owner(self) -> tuple[int, str] | None:
        """(thread ident, thread name) of the thread holding the context, if any."""
        return None if self._owner is None else (self._owner, self._owner_name)

    def _create(self) -> moderngl.Context:
        backend = os.environ.get("SHADERWORKS_GL_BACKEND", "egl")
        try:
            kwargs: dict[str, Any] = {"standalone": True, "require": 330}
            if backend:
                kwargs["backend"] = backend
            ctx = moderngl.create_context(**kwargs)
        except Exception as exc:  # the driver raises plain Exceptions with varied text
            raise GLUnavailableError(
                f"cannot create a headless OpenGL context ({backend}): {exc}",
                hint="install Mesa's EGL: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri "
                "(make demo / make test do this), or run `shaderworks doctor`",
            ) from exc
        # Garbage-collected objects are queued and deleted by collect() on the owning thread.
        ctx.gc_mode = "context_gc"
        return ctx

    def release_thread(self) -> None:
        """Make the context current in no thread, so another thread can take it.

        Called by the owning thread (a :class:`GLWorker` does this on start and stop); the
        next thread that uses shaderworks adopts the context.
        """
        with self._lock:
            if self._context is None or self._owner is None:
                return
            if self._owner != threading.get_ident():
                raise GLThreadError(
                    f"only the thread holding the OpenGL context ({self._owner_name!r}) can "
                    "hand it over",
                    hint="create the GLWorker on the thread that has used shaderworks so far",
                )
            self.collect()
            self._context.finish()
            handles = _current_egl_handles()
            if handles is None or not _EGL().make_current(handles[0], None, None, None):
                raise GLThreadError(
                    "the OpenGL context cannot be handed to another thread (EGL refused)",
                    hint="use shaderworks from a single thread with this driver",
                )
            self._egl_handles = handles
            self._owner, self._owner_name = None, ""

    def _adopt(self, ident: int) -> None:
        if self._egl_handles is None:
            raise GLThreadError(
                "the OpenGL context cannot be moved to this thread (no EGL handles known)",
                hint="use shaderworks from the thread that first used it",
            )
        display, context = self._egl_handles
        if not _EGL().make_current(display, None, None, context):
            raise GLThreadError(
                "this thread cannot take the OpenGL context (EGL refused eglMakeCurrent)",
                hint="use shaderworks from a single thread with this driver",
            )
        self._owner, self._owner_name = ident, threading.current_thread().name
        _guard_thread(self, ident)

    def _let_go_at_exit(self, ident: int) -> None:
        """Run by a thread that ends while holding the context: make it free for others
        (EGL keeps a context current to a finished thread, and nobody could take it)."""
        with self._lock:
            if self._owner != ident or self._egl_handles is None:
                return
            egl = _EGL()
            if egl.make_current(self._egl_handles[0], None, None, None):
                self._owner, self._owner_name = None, ""

    # -- deferred deletion -----------------------------------------------------------------

    def defer(self, delete: Callable[[], None]) -> None:
        """Queue a raw-GL deletion to run on the owning thread at the next :meth:`collect`."""
        with self._lock:
            self._deferred.append(delete)

    def collect(self) -> int:
        """Delete the GL objects nothing holds any more; how many were deleted.

        Runs on the owning thread; another thread (or no context yet) deletes nothing.
        """
        ctx = self._context
        if ctx is None or self._owner != threading.get_ident():
            return 0
        with self._lock:
            deferred, self._deferred = self._deferred, []
        pending = len(ctx.objects) + len(deferred)
        if not pending:
            return 0
        # moderngl re-binds "its" framebuffer after making others: never leave a deleted one
        # bound, so park on a framebuffer that lives as long as the session.
        from shaderworks.gl.targets import parking_framebuffer

        parking_framebuffer().use()
        count = 0
        queue = ctx.objects
        while queue:  # moderngl's ctx.gc(), minus its crash on objects released by hand
            native = queue.popleft()
            release = getattr(native, "release", None)  # an InvalidObject: released already
            if release is not None:
                release()
                count += 1
        for delete in deferred:
            delete()
        return count + len(deferred)

    # -- caches ----------------------------------------------------------------------------

    def caches(self) -> tuple[BoundedCache[Any, Any], ...]:
        return (
            self.programs,
            self.program_requests,
            self.meshes,
            self.vertex_arrays,
            self.textures,
            self.targets,
            self.uniform_blocks,
        )

    def stats(self) -> dict[str, CacheStats]:
        """Every cache's statistics by name (``sw.gl.session().stats()["programs"].items``)."""
        return {cache.name: cache.stats() for cache in self.caches()}

    def clear(self) -> None:
        """Forget every cached object (what callers still hold stays valid) and collect."""
        for cache in self.caches():
            cache.clear()
        self.collect()

    def _program_evicted(self, key: Hashable, compiled: Any) -> None:
        # vertex arrays hold their program: let them go with it
        program_id = id(compiled.program)
        self.vertex_arrays.discard_where(lambda k: k[0] == program_id)
        self.uniform_blocks.pop(program_id)

    def forget_mesh(self, key: int) -> None:
        """Drop the GPU copies of the mesh ``id`` ``key`` and its vertex arrays (it died)."""
        self.meshes.pop(key)
        self._mesh_evicted(key, None)

    def _mesh_evicted(self, key: int, buffers: Any) -> None:
        self.vertex_arrays.discard_where(lambda k: k[1] == key)


_THREAD_GUARD = threading.local()


def _guard_thread(owner: GLSession, ident: int) -> None:
    """Make sure this thread lets go of the context when it ends (one guard per thread:
    replacing it would run the old one's release now)."""
    if getattr(_THREAD_GUARD, "token", None) is None:
        _THREAD_GUARD.token = _LetGoOnThreadExit(owner, ident)


class _LetGoOnThreadExit:
    """Kept in the owning thread's locals: when that thread ends, its locals are cleared in
    the thread itself, and this lets go of the context there."""

    def __init__(self, owner: GLSession, ident: int) -> None:
        self.owner = owner
        self.ident = ident

    def __del__(self) -> None:
        try:
            if threading.get_ident() == self.ident:
                self.owner._let_go_at_exit(self.ident)
        except Exception:  # at interpreter shutdown anything may be gone
            pass


def _current_egl_handles() -> tuple[int, int] | None:
    """(display, context) current in this thread, for moving the context to another one."""
    try:
        egl = _EGL()
        display, context = egl.get_display(), egl.get_context()
    except (OSError, AttributeError):
        return None
    return (display, context) if display and context else None


_SESSION: GLSession | None = None
_SESSION_LOCK = threading.Lock()


def session() -> GLSession:
    """The process's :class:`GLSession` (made on first call; no GL work until needed)."""
    global _SESSION
    if _SESSION is None:
        with _SESSION_LOCK:
            if _SESSION is None:
                _SESSION = GLSession()
    return _SESSION
