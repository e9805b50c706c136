"""What a path on disk is, in words for messages, and when its time stamp can be trusted
(standard library only: every layer uses it).

Loaders check a file's kind with ``os.stat`` before opening it: reading a named pipe blocks
until someone writes, and ``/dev/zero`` never ends.
"""

from __future__ import annotations

import stat
import time

RACY_NS = 3_000_000_000
"""A file modified less than this long ago may change again within one time-stamp tick
(file systems stamp coarsely; git calls such entries "racy"): compare its content too."""


def recently_modified(mtime_ns: int) -> bool:
    """Whether a file with this ``st_mtime_ns`` may still change without its stamp showing."""
    return time.time_ns() - mtime_ns < RACY_NS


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
