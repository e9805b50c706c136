"""Errors a user can cause and fix.

Every error a user can trigger (bad file, bad value, shader that does not compile)
is a :class:`ShaderworksError`. The CLI prints its message and exits with status 2
without a traceback; Python callers can catch it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence


class ShaderworksError(Exception):
    """An error caused by user input: it says where, what went wrong, and what to do."""

    def __init__(self, message: str, *, hint: str | None = None, place: str | None = None) -> None:
        self.message = message
        self.hint = hint
        self.place = place
        super().__init__(self.__str__())

    def __str__(self) -> str:
        text = f"{self.place}: {self.message}" if self.place else self.message
        if self.hint:
            text += f"\n  hint: {self.hint}"
        return text

    def __reduce__(self) -> tuple[object, ...]:
        # Subclasses take other constructor arguments: rebuild from the state instead, so an
        # error crosses a process boundary (a ProcessGLWorker) whole.
        return (_rebuild_error, (type(self), self.args, self.__dict__.copy()))


def _rebuild_error(
    cls: type[ShaderworksError], args: tuple[object, ...], state: dict[str, object]
) -> ShaderworksError:
    error = cls.__new__(cls)
    Exception.__init__(error, *args)
    error.__dict__.update(state)
    return error


class InputError(ShaderworksError):
    """A missing or unreadable file, a malformed value, an impossible size."""


class OptionError(InputError, TypeError):
    """An unknown keyword option (a TypeError too, as Python raises for unknown keywords)."""


class ProjectError(ShaderworksError):
    """A project file (shaderworks.toml) that does not match the schema."""


class GLSLError(ShaderworksError):
    """A shader source that cannot be preprocessed, compiled or linked."""


class UniformError(ShaderworksError):
    """A uniform value of the wrong type or size, or for a uniform nobody declared."""


class MeshError(ShaderworksError):
    """A mesh file that cannot be read, or an unknown built-in mesh."""


class GLUnavailableError(ShaderworksError):
    """No OpenGL context could be created (Mesa EGL missing)."""


class GLThreadError(ShaderworksError):
    """The GL context was used from a thread other than the one it is current in."""


class GLWorkerError(ShaderworksError):
    """A GL worker was closed, or the work sent to it could not be run there."""


def did_you_mean(word: str, choices: list[str] | tuple[str, ...] | set[str]) -> str | None:
    """Return a 'did you mean ...?' hint for a misspelt name, or None."""
    import difflib

    close = difflib.get_close_matches(word, sorted(choices), n=3, cutoff=0.6)
    if not close:
        return None
    return "did you mean " + " or ".join(repr(c) for c in close) + "?"


def check_options(options: Mapping[str, object], allowed: Sequence[str]) -> None:
    """Unknown keywords as an :class:`OptionError` (also a TypeError, as Python would raise)."""
    for name in options:
        if name not in allowed:
            hint = did_you_mean(name, list(allowed)) or "options: " + ", ".join(sorted(allowed))
            raise OptionError(f"unknown option {name!r}", hint=hint)


def check_whole(value: object, name: str, *, minimum: int) -> int:
    """``value`` as an int of at least ``minimum``, or an :class:`InputError` naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, int) and not _is_numpy_integer(value):
        raise InputError(f"{name}: expected a whole number, got {value!r}")
    if int(value) < minimum:  # type: ignore[call-overload]  # an integer, checked above
        raise InputError(f"{name}: {value} is below {minimum}")
    return int(value)  # type: ignore[call-overload]


def _is_numpy_integer(value: object) -> bool:
    # NumPy is not imported here (errors are the lowest layer): ask only if it is loaded
    import sys

    numpy = sys.modules.get("numpy")
    return numpy is not None and isinstance(value, numpy.integer)
