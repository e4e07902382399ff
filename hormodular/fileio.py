"""Atomic file output: a reader never sees a half-written file."""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file and an atomic rename."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        # mkstemp creates 0600; give the file the mode a plain open() would.
        os.chmod(tmp, 0o666 & ~_UMASK)
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return target


def _read_umask() -> int:
    current = os.umask(0)
    os.umask(current)
    return current


# Read once: os.umask can only be read by setting it, and setting it per write would
# briefly give every other thread of the process (the evolve service has several) a zero
# umask.
_UMASK = _read_umask()


def write_text_atomic(path: str | os.PathLike[str], text: str) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically."""
    return write_bytes_atomic(path, text.encode("utf-8"))


def write_json_atomic(path: str | os.PathLike[str], value: Any, *, indent: int | None = 2) -> Path:
    """Write ``value`` as JSON (sorted keys only where the caller sorts) atomically."""
    return write_text_atomic(path, json.dumps(value, indent=indent) + "\n")


def atomic_output_path(path: str | os.PathLike[str]) -> tuple[Path, Path]:
    """Return ``(temporary, final)`` paths for a tool that writes a file by itself.

    Write to ``temporary`` (same folder, same suffix), then call
    ``os.replace(temporary, final)``; delete ``temporary`` on failure.
    """
    final = Path(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{final.stem}.", suffix=final.suffix, dir=final.parent)
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_UMASK)
    return Path(tmp), final


def replace_folder(work: str | os.PathLike[str], target: str | os.PathLike[str]) -> Path:
    """Move the finished folder ``work`` to ``target``, replacing what is there as a whole.

    ``work`` must be on the same file system (beside ``target``); the old ``target``
    is moved aside first and removed after the new one is in place.
    """
    work, target = Path(work), Path(target)
    old = None
    if target.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old.", dir=target.parent))
        os.replace(target, old / "previous")
    os.replace(work, target)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    return target


@contextlib.contextmanager
def staged_folder(target: str | os.PathLike[str]) -> Iterator[Path]:
    """Build a folder in a hidden temporary folder beside ``target``; on success it
    replaces ``target`` (:func:`replace_folder`), on any error it is removed, so a failed
    run leaves neither a half-written folder nor a damaged old one."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    try:
        yield work
        work.chmod(0o777 & ~_UMASK)  # mkdtemp made it private; the result is an ordinary folder
        replace_folder(work, target)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
