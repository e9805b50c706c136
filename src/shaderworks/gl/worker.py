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

import math
import queue
import threading
import weakref
from collections.abc import Callable
from concurrent.futures import Future
from typing import Any, TypeVar

from shaderworks.errors import GLWorkerError, InputError
from shaderworks.gl.session import session

T = TypeVar("T")

_STOP = object()


class GLWorker:
    """Runs callables on one thread that owns the GL context (see the module docstring)."""

    def __init__(self, *, name: str = "shaderworks-gl") -> None:
        owner = session()
        if owner.started and owner.owner is not None:
            owner.release_thread()  # GLThreadError unless this thread holds the context
        self._queue: queue.SimpleQueue[Any] = queue.SimpleQueue()
        self._closed = False
        self._lock = threading.Lock()
        # The thread holds the queue, not the worker: a worker dropped without close() is
        # collected, and its finaliser stops the thread, which lets go of the context.
        self._thread = threading.Thread(target=_serve, args=(self._queue,), name=name, daemon=True)
        self._thread.start()
        self._finalizer = weakref.finalize(self, self._queue.put, _STOP)
        try:  # take the context now, so two workers cannot both believe they will hold it
            self.submit(lambda: session().context).result()
        except BaseException:
            self.close()
            raise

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
        self._finalizer()  # queues the stop, once
        if threading.current_thread() is not self._thread:
            self._thread.join()

    def __enter__(self) -> GLWorker:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _serve(work: queue.SimpleQueue[Any]) -> None:
    """The GL thread: run queued calls in order until the stop marker comes."""
    try:
        while True:
            item = work.get()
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


class ProcessGLWorker:
    """Runs GL work in a child process with its own context: a crash or hang costs a restart.

    A shader can kill the driver (Mesa's compiler overflows its stack on huge expressions)
    or compile for minutes, and nothing inside a process stops either. A server sends such
    work here instead: ``call`` returns the result, raises what the work raised, or raises
    :class:`~shaderworks.errors.GLWorkerError` when the child crashed or ran past
    ``timeout`` -- and the next call starts a fresh child. Functions, arguments and results
    travel by pickle (``sw.render``, ``sw.check``... and NumPy arrays do); one call runs at a
    time, in the order they come.
    """

    def __init__(self, *, name: str = "shaderworks-gl-process") -> None:
        import multiprocessing

        self.name = name
        self._mp = multiprocessing.get_context("spawn")  # a fresh interpreter: no GL inherited
        self._lock = threading.Lock()
        self._process: Any = None
        self._connection: Any = None
        self._closed = False
        self._started = False
        self.restarts = 0
        """How many times a crashed or hung child was replaced."""

    @property
    def pid(self) -> int | None:
        """The child's process id (None before the first call and after a crash)."""
        return self._process.pid if self._process is not None else None

    def call(
        self, function: Callable[..., T], /, *args: Any, timeout: float | None = None, **kwargs: Any
    ) -> T:
        """Run ``function(*args, **kwargs)`` in the child and return its result.

        ``timeout``: seconds (a finite number > 0) before the child is stopped; None waits.
        """
        from multiprocessing.reduction import ForkingPickler

        timeout = _check_timeout(timeout)
        with self._lock:
            if self._closed:
                raise GLWorkerError(
                    "this ProcessGLWorker is closed", hint="make a new ProcessGLWorker()"
                )
            if self._process is None or not self._process.is_alive():
                self._start()
            # Pickled here, sent below: a payload that cannot travel and a child that is gone
            # are different faults with different fixes.
            try:
                message = ForkingPickler.dumps((function, args, kwargs))
            except Exception as exc:  # pickling: a lambda, an open file, a GL object...
                raise GLWorkerError(
                    f"cannot send {getattr(function, '__name__', function)!r} to the GL worker "
                    f"process: {exc}",
                    hint="send module-level functions and plain data (arrays, paths, text)",
                ) from None
            try:
                self._connection.send_bytes(message)
            except OSError as exc:  # a broken pipe: the child died (or never started)
                self._process.join(5)
                code = self._process.exitcode
                self._stop(kill=True)
                raise GLWorkerError(
                    f"the GL worker process {_exit_reason(code)} before it got "
                    f"{_describe(function)} ({exc.strerror or exc}); the next call starts a new "
                    "one",
                    hint="the worker could not start or crashed at once: see its stderr (a "
                    "missing OpenGL driver, an import error)",
                ) from None
            if not self._connection.poll(timeout):
                self._stop(kill=True)
                raise GLWorkerError(
                    f"{_describe(function)} ran past {timeout} s in the GL worker process, "
                    "which was stopped (the next call starts a new one)",
                    hint="a compile or draw that long is likely a runaway loop or a huge "
                    "shader; give the call a larger timeout if the work is really that big",
                )
            try:
                succeeded, payload = self._connection.recv()
            except (EOFError, OSError):
                self._process.join(5)
                code = self._process.exitcode
                self._stop(kill=True)
                raise GLWorkerError(
                    f"the GL worker process {_exit_reason(code)} while running "
                    f"{_describe(function)} (the next call starts a new one)",
                    hint="a crash in the OpenGL driver: see the worker's stderr for the shader "
                    "it was compiling; split huge expressions or shaders",
                ) from None
        if succeeded:
            return payload
        raise payload

    def close(self) -> None:
        """Stop the child (after the call in progress) and refuse later calls."""
        with self._lock:
            self._closed = True
            self._stop(kill=False)

    def __enter__(self) -> ProcessGLWorker:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _start(self) -> None:
        parent, child = self._mp.Pipe()
        process = self._mp.Process(target=_serve_process, args=(child,), name=self.name)
        process.daemon = True
        process.start()
        child.close()
        if self._started:
            self.restarts += 1  # the one before crashed or hung
        self._started = True
        self._process, self._connection = process, parent

    def _stop(self, *, kill: bool) -> None:
        process, connection = self._process, self._connection
        self._process = self._connection = None
        if process is None:
            return
        if not kill and process.is_alive():
            try:
                connection.send(None)
                process.join(10)
            except (OSError, EOFError):
                pass
        if process.is_alive():
            process.kill()
            process.join(5)
        connection.close()


def _check_timeout(timeout: object) -> float | None:
    """``timeout`` as seconds: None, or a finite number above 0."""
    if timeout is None:
        return None
    if isinstance(timeout, bool) or not isinstance(timeout, int | float):
        raise InputError(
            f"timeout: expected seconds (a number) or None, got {timeout!r}",
            hint="timeout=30",
        )
    if not math.isfinite(timeout) or timeout <= 0:
        raise InputError(
            f"timeout: {timeout!r} is not a finite number of seconds above 0",
            hint="timeout=30, or timeout=None to wait as long as the work takes",
        )
    return float(timeout)


def _describe(function: Callable[..., Any]) -> str:
    return f"{getattr(function, '__module__', '?')}.{getattr(function, '__qualname__', function)}"


def _exit_reason(code: int | None) -> str:
    import signal

    if code is None:
        return "stopped answering"
    if code < 0:
        try:
            return f"was killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"was killed by signal {-code}"
    return f"exited with status {code}"


def _serve_process(connection: Any) -> None:
    """The child's loop: run what arrives, send back (True, result) or (False, exception)."""
    import faulthandler
    import pickle

    faulthandler.enable()  # a driver crash still prints the shader files being compiled
    while True:
        try:
            item = connection.recv()
        except (EOFError, OSError):
            return
        if item is None:
            return
        function, args, kwargs = item
        try:
            reply: tuple[bool, Any] = (True, function(*args, **kwargs))
        except BaseException as exc:
            reply = (False, exc)
        try:
            connection.send(reply)
        except (pickle.PicklingError, TypeError, AttributeError) as exc:
            connection.send(
                (
                    False,
                    GLWorkerError(
                        f"the result of {_describe(function)} cannot be sent back: {exc}"
                    ),
                )
            )
