"""The loopback helpers of the sensor tests (the real device artefacts' `fixtures_dir`
is in `tests/conftest.py`, shared with the rps-match tests)."""

from __future__ import annotations

import sys
from pathlib import Path

# the bounded-wait and free-port helpers of the live stream tests, shared, not copied
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "live"))
