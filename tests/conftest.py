"""Shared fixtures: the real-recordings folder, the real device artefacts and headless
rendering."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """`HRI_DATA_DIR`, or `../shared/data` beside the repo; required when HRI_REQUIRE_DATA=1.

    Locally a missing folder skips the data tests; in CI (`.ci/run` sets HRI_REQUIRE_DATA)
    it fails them, so they are never skipped silently there.
    """
    value = os.environ.get("HRI_DATA_DIR")
    path = Path(value) if value else Path(__file__).resolve().parents[2] / "shared" / "data"
    if not path.is_dir():
        if os.environ.get("HRI_REQUIRE_DATA") == "1":
            pytest.fail(f"HRI_REQUIRE_DATA=1 but the data folder {path} is missing")
        pytest.skip(f"real recordings not found at {path} (set HRI_DATA_DIR)")
    return path


@pytest.fixture(scope="session")
def fixtures_dir() -> Path:
    """The real device artefacts, read where they are, never copied: `HRI_FIXTURES_DIR`,
    or `../shared/fixtures/real-formats` beside the repository; skipped when missing
    locally, failed in CI (`HRI_REQUIRE_DATA=1`)."""
    value = os.environ.get("HRI_FIXTURES_DIR")
    path = Path(value) if value else \
        Path(__file__).resolve().parents[2] / "shared" / "fixtures" / "real-formats"
    if not path.is_dir():
        if os.environ.get("HRI_REQUIRE_DATA") == "1":
            pytest.fail(f"HRI_REQUIRE_DATA=1 but the fixtures folder {path} is missing")
        pytest.skip(f"real-format fixtures not found at {path} (set HRI_FIXTURES_DIR)")
    return path
