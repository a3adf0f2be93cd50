"""Atomic file writes (a failed or interrupted run never leaves a half-written output) and file patterns."""

from __future__ import annotations

import contextlib
import glob
import json
import os
import tempfile
from pathlib import Path


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; outputs get ordinary permissions
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write_text(path: str | Path, text: str) -> None:
    atomic_write_bytes(path, text.encode())


def atomic_write_json(path: str | Path, obj) -> None:
    atomic_write_text(path, json.dumps(obj, indent=2, sort_keys=False) + "\n")


@contextlib.contextmanager
def atomic_path(path: str | Path):
    """A temporary path beside `path` for writers that open files themselves (savefig, to_csv,
    SB3 `save`); it replaces `path` only when the block ends without an exception.

    The temporary name keeps `path`'s suffix, since such writers pick the format from it.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=f".tmp{path.suffix}", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


GLOB_CHARS = "*?["


def expand(patterns) -> list[Path]:
    """Files named by paths and glob patterns, in order, each once; a pattern matching nothing is an error."""
    out: list[Path] = []
    for pat in [patterns] if isinstance(patterns, (str, Path)) else patterns:
        pat = str(pat)
        hits = sorted(glob.glob(pat)) if any(c in pat for c in GLOB_CHARS) else [pat]
        if not hits:
            raise FileNotFoundError(f"{pat}: no file matches")
        out += [Path(h) for h in hits if Path(h) not in out]
    return out


def folder(root: str | Path, *parts: str) -> Path:
    """`root`/`parts`, created if missing: an output folder."""
    p = Path(root).joinpath(*parts)
    p.mkdir(parents=True, exist_ok=True)
    return p
