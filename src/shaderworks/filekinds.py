"""What a path on disk is, in words for messages (standard library only: every layer uses it).

Loaders check a file's kind with ``os.stat`` before opening it: reading a named pipe blocks
until someone writes, and ``/dev/zero`` never ends.
"""

from __future__ import annotations

import stat


def file_kind(mode: int) -> str:
    """``"a regular file"``, ``"a folder"``, ``"a named pipe (FIFO)"``, ``"a device"``..."""
    if stat.S_ISREG(mode):
        return "a regular file"
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a named pipe (FIFO)"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "a special file"


def not_regular(mode: int) -> str | None:
    """What a file that is not a regular one is (None for a regular file)."""
    return None if stat.S_ISREG(mode) else file_kind(mode)
