"""Shared fixtures: the real-recordings folder, the real device artefacts and headless
rendering."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")


def _shared_folder(variable: str, parts: tuple[str, ...], what: str) -> Path:
    """`variable`, or `../shared/<parts>` beside the repository, read where it is (never
    copied). Missing: the test is skipped locally and failed in CI (`.ci/run` sets
    HRI_REQUIRE_DATA=1), so no data test is ever skipped silently there."""
    value = os.environ.get(variable)
    path = Path(value) if value else Path(__file__).resolve().parents[2].joinpath(
        "shared", *parts)
    if not path.is_dir():
        if os.environ.get("HRI_REQUIRE_DATA") == "1":
            pytest.fail(f"HRI_REQUIRE_DATA=1 but the {what} folder {path} is missing")
        pytest.skip(f"{what} not found at {path} (set {variable})")
    return path


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """The real recordings: `HRI_DATA_DIR` or `../shared/data`."""
    return _shared_folder("HRI_DATA_DIR", ("data",), "real recordings")


@pytest.fixture(scope="session")
def fixtures_dir() -> Path:
    """The real device artefacts: `HRI_FIXTURES_DIR` or `../shared/fixtures/real-formats`."""
    return _shared_folder("HRI_FIXTURES_DIR", ("fixtures", "real-formats"),
                          "real-format fixtures")
