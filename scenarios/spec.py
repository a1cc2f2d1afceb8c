"""`Scenario`: what the console needs to know about one scenario module."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from common.errors import UserError, choices_message
from scenarios.config import build_config, load_toml
from scenarios.events import Events
from scenarios.result import Result


@dataclass(frozen=True)
class Scenario:
    """One scenario: its config class, its `run`, named presets and where it comes from.

    `key_metric` names the metric the Runs screen shows; `presets` map a name to field
    overrides (every field still has its default).
    """

    name: str
    title: str
    paper: str
    summary: str
    config_class: type
    run: Callable[[Any, Events], Result]
    presets: dict[str, dict[str, Any]] = field(default_factory=dict)
    key_metric: str = ""

    def make_config(
        self,
        preset: str | None = None,
        config_file: str | Path | None = None,
        overrides: dict[str, Any] | None = None,
    ) -> Any:
        """Defaults ← preset ← TOML file ← command-line overrides, validated at each step."""
        values: dict[str, Any] = {}
        if preset is not None:
            if preset not in self.presets:
                raise UserError(choices_message("preset", preset, list(self.presets)))
            values.update(self.presets[preset])
        build_config(self.config_class, values, where=f"preset {preset}" if preset else "")
        if config_file is not None:
            file_values = load_toml(config_file)
            build_config(self.config_class, file_values, where=str(config_file))
            values.update(file_values)
        if overrides:
            build_config(self.config_class, {**values, **overrides})
            values.update(overrides)
        return build_config(self.config_class, values)
