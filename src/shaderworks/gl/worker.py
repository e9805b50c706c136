"""A thread that owns the GL context and runs GL work sent from any other thread.

An OpenGL context is current in one thread at a time, so a server, a thread pool or a
notebook with background jobs sends its renders to one :class:`GLWorker`::

    with GLWorker() as worker:
        image = worker.call(sw.render, fragment="clouds.frag", size=(256, 256))
        future = worker.submit(sw.render_project, "examples/outline")

Calls run one after another, in the order they were sent. On start the worker takes the
context over from the thread that held it (which must be the thread creating the worker);
on :meth:`GLWorker.close` it lets go, and the next thread to use shaderworks takes it.
"""

from __future__ import annotations

import queue
import threading
from collections.abc import Callable
from concurrent.futures import Future
from typing import Any, TypeVar

from shaderworks.errors import GLWorkerError
from shaderworks.gl.session import session

T = TypeVar("T")

_STOP = object()


class GLWorker:
    """Runs callables on one thread that owns the GL context (see the module docstring)."""

    def __init__(self, *, name: str = "shaderworks-gl") -> None:
        owner = session()
        if owner.started:
            owner.release_thread()  # GLThreadError unless this thread holds the context
        self._queue: queue.SimpleQueue[Any] = queue.SimpleQueue()
        self._closed = False
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._serve, name=name, daemon=True)
        self._thread.start()

    @property
    def thread(self) -> threading.Thread:
        return self._thread

    def submit(self, function: Callable[..., T], /, *args: Any, **kwargs: Any) -> Future[T]:
        """Queue ``function(*args, **kwargs)`` for the GL thread; a future of its result."""
        future: Future[T] = Future()
        with self._lock:
            if self._closed:
                raise GLWorkerError(
                    "this GLWorker is closed", hint="make a new GLWorker() for more GL work"
                )
            self._queue.put((future, function, args, kwargs))
        return future

    def call(
        self, function: Callable[..., T], /, *args: Any, timeout: float | None = None, **kwargs: Any
    ) -> T:
        """Run ``function(*args, **kwargs)`` on the GL thread and return what it returns.

        Exceptions (a :class:`~shaderworks.errors.ShaderworksError` from a bad shader, say)
        are raised here, in the calling thread.
        """
        if threading.current_thread() is self._thread:
            return function(*args, **kwargs)  # already on the GL thread: no queue round trip
        return self.submit(function, *args, **kwargs).result(timeout)

    def close(self) -> None:
        """Finish the queued work, stop the thread and let go of the context."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
            self._queue.put(_STOP)
        if threading.current_thread() is not self._thread:
            self._thread.join()

    def __enter__(self) -> GLWorker:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _serve(self) -> None:
        try:
            while True:
                item = self._queue.get()
                if item is _STOP:
                    break
                future, function, args, kwargs = item
                if not future.set_running_or_notify_cancel():
                    continue
                try:
                    result = function(*args, **kwargs)
                except BaseException as exc:  # handed to the caller, who decides
                    future.set_exception(exc)
                else:
                    future.set_result(result)
                del future, function, args, kwargs, item  # let results die on their holders
        finally:
            owner = session()
            current = owner.owner
            if current is not None and current[0] == threading.get_ident():
                owner.release_thread()
