"""A harness for table-driven tests of bad input: one row per case, every surface.

A :class:`Case` names its input, the surface it reaches (``cli``, ``api``, ``project``,
``glsl``, ``server``), the expected outcome and a fragment of the message. :func:`check_case`
runs it in a fresh folder and asserts what every bad input must give:

- CLI: exit status 2 (or the case's own), the fragment in the output, no ``Traceback``, and
  the folder exactly as it was before (no partial, changed or removed file);
- API: a :class:`~shaderworks.errors.ShaderworksError` subclass (or the case's own class)
  whose message holds the fragment, and the folder unchanged as well.

Files a case needs are written by ``files`` (name -> text or bytes) or a ``setup`` callable
that gets the folder. The folder is the working directory while the case runs.
"""

from __future__ import annotations

import hashlib
import os
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

from shaderworks.errors import ShaderworksError

Surface = str  # "cli" | "api" | "project" | "glsl" | "server"


@dataclass
class Case:
    """One bad input and what it must give."""

    id: str
    surface: Surface
    run: Sequence[str] | Callable[[Path], Any]  # CLI argv, or an API call given the folder
    message: str  # a regular expression the message must contain (case-insensitive)
    status: int = 2
    error: type[BaseException] = ShaderworksError  # for API cases
    files: Mapping[str, str | bytes] = field(default_factory=dict)
    setup: Callable[[Path], None] | None = None
    changes: Sequence[str] = ()  # names the case may legitimately create or change
    warn: bool = False  # API: the call succeeds and must warn (message matches the warning)

    def __str__(self) -> str:
        return self.id


def snapshot(folder: Path) -> dict[str, tuple[int, str]]:
    """Every file below ``folder`` (hidden ones too): relative path -> (size, content hash)."""
    state: dict[str, tuple[int, str]] = {}
    for root, _dirs, names in os.walk(folder):
        for name in names:
            path = Path(root) / name
            if path.is_symlink() or not path.is_file():
                state[str(path.relative_to(folder))] = (-1, "special")
                continue
            data = path.read_bytes()
            state[str(path.relative_to(folder))] = (len(data), hashlib.sha1(data).hexdigest())
    return state


def _prepare(case: Case, folder: Path) -> None:
    for name, content in case.files.items():
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content)
    if case.setup is not None:
        case.setup(folder)


def _unchanged(case: Case, before: dict[str, tuple[int, str]], after: dict) -> None:
    allowed = set(case.changes)
    changed = {
        name
        for name in set(before) | set(after)
        if before.get(name) != after.get(name) and name not in allowed
    }
    assert not changed, f"{case.id}: files changed or left behind: {sorted(changed)}"


def run_cli(argv: Sequence[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    """Run the CLI in this process; (exit status, stdout + stderr)."""
    from shaderworks.cli.main import main

    try:
        status = main(list(argv))
    except SystemExit as exc:  # argparse's own errors
        status = exc.code if isinstance(exc.code, int) else 2
    captured = capsys.readouterr()
    return status, captured.out + captured.err


def check_case(case: Case, folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Run one case in ``folder`` and assert the rules in the module docstring."""
    _prepare(case, folder)
    before = snapshot(folder)
    previous = Path.cwd()
    os.chdir(folder)
    try:
        if callable(case.run):
            _check_api(case, folder)
        else:
            status, output = run_cli(case.run, capsys)
            assert "Traceback" not in output, f"{case.id}: a traceback:\n{output}"
            assert status == case.status, f"{case.id}: exit {status}, not {case.status}:\n{output}"
            assert re.search(case.message, output, re.IGNORECASE | re.DOTALL), (
                f"{case.id}: {case.message!r} not in:\n{output}"
            )
    finally:
        os.chdir(previous)
    _unchanged(case, before, snapshot(folder))


def _check_api(case: Case, folder: Path) -> None:
    assert callable(case.run)
    if case.warn:
        with pytest.warns(UserWarning, match=re.compile(case.message, re.IGNORECASE)):
            case.run(folder)
        return
    with pytest.raises(case.error) as info:
        case.run(folder)
    assert isinstance(info.value, ShaderworksError) or case.error is not ShaderworksError
    assert re.search(case.message, str(info.value), re.IGNORECASE | re.DOTALL), (
        f"{case.id}: {case.message!r} not in: {info.value}"
    )


def parametrize(cases: Sequence[Case]) -> Any:
    """``@parametrize(CASES)`` on a test taking ``case``: one test per row, named by its id."""
    ids = [c.id for c in cases]
    duplicates = {i for i in ids if ids.count(i) > 1}
    assert not duplicates, f"duplicate case ids: {duplicates}"
    return pytest.mark.parametrize("case", cases, ids=ids)
