"""Fixtures for the console's tests: an app on the demo scenario, writing to tmp_path."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # the registry imports "demo_scenario:..."

import demo_scenario

from console.tui.app import HriApp


@pytest.fixture
def runs_dir(tmp_path: Path) -> Path:
    return tmp_path / "runs"


@pytest.fixture
def app(runs_dir: Path) -> HriApp:
    return HriApp(registry=demo_scenario.registry(), runs_dir=runs_dir)


async def wait_until(pilot, condition, timeout: float = 20.0) -> None:
    """Pause the pilot until `condition()` holds (the worker thread runs meanwhile)."""
    import time

    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError("condition not met in time")
        await pilot.pause(0.05)


async def open_demo(app, pilot):
    """The demo's Configure screen, opened as Enter on Home opens it."""
    from console.tui.screens.configure import ConfigureScreen

    app.open_configure("demo")
    await pilot.pause()
    assert isinstance(app.screen, ConfigureScreen)
    return app.screen
