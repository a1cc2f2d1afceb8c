"""Settings read from the environment, in one place."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from common.errors import UserError


def data_dir(explicit: str | Path | None = None) -> Path:
    """Folder of real recordings (`auslan/`, `roshambo/`, `bvh/`).

    Taken from the argument, else from `HRI_DATA_DIR`; never a hard-coded path, because
    the recordings are not ours to ship and live outside the repository.
    """
    value = explicit if explicit not in (None, "") else os.environ.get("HRI_DATA_DIR")
    if not value:
        raise UserError("no data folder given: pass --data-dir DIR or set HRI_DATA_DIR")
    path = Path(value).expanduser()
    if not path.is_dir():
        raise UserError(f"data folder {str(path)!r} does not exist")
    return path


def runs_dir() -> Path:
    """Where run directories go: `HRI_RUNS_DIR`, else `./runs`."""
    return Path(os.environ.get("HRI_RUNS_DIR", "runs"))


def cache_dir() -> Path:
    """Where reusable generated artefacts go (synthetic video sets, default models):
    `HRI_CACHE_DIR`, else `$XDG_CACHE_HOME/hri-console`, else `~/.cache/hri-console`."""
    explicit = os.environ.get("HRI_CACHE_DIR")
    if explicit:
        return Path(explicit).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base).expanduser() / "hri-console"


def write_cache_file(path: Path, data: bytes) -> None:
    """Write `data` to `path` through a private temporary file renamed into place, so a
    reader (another process filling the same cache entry, a test worker beside `make
    run`) sees the old file or the whole new one, never half of it, and two writers never
    write into each other's temporary file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, partial = tempfile.mkstemp(prefix=f".{path.name}-", suffix=".partial", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(partial, path)
    except BaseException:
        Path(partial).unlink(missing_ok=True)
        raise
