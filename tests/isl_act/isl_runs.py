"""What the isl-act tests' runs share: the tiny config, and a run of it."""

from __future__ import annotations

from typing import Any

import scenarios
from executors import Execution
from scenarios.events import Recorder

TINY = {"gestures": ("go", "sweep", "shoot", "quiet_down"), "per_gesture": 2,
        "performers": 2, "fps": 6.0, "width": 240, "height": 180, "demo_videos": 1}
"""A config of a few seconds that goes through every protocol's code path."""
SCENARIO = scenarios.get("isl-act")


def tiny(overrides: dict[str, Any] | None = None, execution: Execution | None = None
         ) -> tuple[Any, Any, Recorder]:
    """The tiny config (with `overrides`) run: (config, result, events)."""
    config = SCENARIO.make_config(overrides={**TINY, **(overrides or {})})
    events = Recorder()
    return config, SCENARIO.run(config, events, execution), events
