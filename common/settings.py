"""Settings read from the environment, in one place."""

from __future__ import annotations

import os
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
