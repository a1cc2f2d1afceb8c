"""What a scenario run returns: plain tables, metrics, figures, frames and models."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from scenarios.events import Figure

STATUSES = ("ok", "failed", "cancelled")


@dataclass
class Result:
    """The outcome of `run(config, events)`; the console writes it to a run directory.

    `tables` hold rows of flat plain values (str, int, float, bool, None); `metrics` are
    numbers (accuracies as fractions 0–1); `models` are torch `state_dict`s saved as
    safetensors, or a model's own safetensors file as bytes when its hyper-parameters must
    travel with the weights (in the file's metadata) for it to load back; `files` are
    extra text or bytes the scenario wants kept (e.g. a motion CSV), keyed by relative
    path.
    """

    scenario: str
    config: Any
    status: str = "ok"
    metrics: dict[str, float] = field(default_factory=dict)
    tables: dict[str, list[dict]] = field(default_factory=dict)
    figures: dict[str, Figure] = field(default_factory=dict)
    frames: dict[str, np.ndarray] = field(default_factory=dict)
    models: dict[str, dict | bytes] = field(default_factory=dict)
    files: dict[str, str | bytes] = field(default_factory=dict)
    message: str = ""

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}, got {self.status!r}")
