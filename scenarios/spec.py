"""`Scenario`: what the console needs to know about one scenario package."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from common.errors import UserError, choices_message
from executors import Execution
from scenarios.config import build_config, component_defaults, flatten, load_toml, merge
from scenarios.events import Events
from scenarios.result import Result


@dataclass(frozen=True)
class Scenario:
    """One scenario: its config class, its `run`, named presets and where it comes from.

    `run(config, events, execution)` — `execution` says where independent jobs (folds)
    run and must not change the metrics. `read(config, executor, events)` reads the data
    a run's protocols work on (what `--plan` times before it times the protocols); a
    scenario without protocols (the robot gallery) has none. `key_metric` names the
    metric the Runs screen shows; `presets` map a name to field overrides (every field
    still has its default); `aliases` map the flat names of earlier versions
    (`learning_rate`) to where the value lives now (`embedder.learning_rate`), so old
    command lines and configs keep working.
    """

    name: str
    title: str
    paper: str
    summary: str
    config_class: type
    run: Callable[[Any, Events, Execution], Result]
    presets: dict[str, dict[str, Any]] = field(default_factory=dict)
    key_metric: str = ""
    aliases: dict[str, str] = field(default_factory=dict)
    preset_help: dict[str, str] = field(default_factory=dict)
    preset_seconds: dict[str, float] = field(default_factory=dict)
    """Each preset's measured `wall_time_s` on the reference machine (docs: where)."""
    read: Callable[[Any, Any, Events], Any] | None = None

    def protocols(self) -> list[tuple[str, str]]:
        """`(name, help)` of each registered protocol of this scenario: the default
        config's, in its order, then the others (a plugin's)."""
        from scenarios.protocols import describe

        order = {name: k for k, name in enumerate(self.preset_protocols(None))}
        return sorted(describe(self.name), key=lambda item: order.get(item[0], len(order)))

    def preset_protocols(self, preset: str | None) -> tuple[str, ...]:
        """The protocols a preset (None: the defaults) runs: its list less those its
        budget turns off."""
        config = self.make_config(preset)
        if not hasattr(config, "protocols"):
            return ()
        from scenarios.protocols import selected

        return tuple(p.name for p in selected(self.name, config))

    def make_config(
        self,
        preset: str | None = None,
        config_file: str | Path | None = None,
        overrides: dict[str, Any] | None = None,
    ) -> Any:
        """Defaults ← preset ← TOML file ← command-line overrides, validated at each step
        (so a message names the layer the bad value came from)."""
        layers: list[tuple[str, dict[str, Any]]] = []
        if preset is not None:
            if preset not in self.presets:
                raise UserError(choices_message("preset", preset, list(self.presets)))
            layers.append((f"preset {preset}", self.presets[preset]))
        if config_file is not None:
            layers.append((str(config_file), load_toml(config_file)))
        if overrides:
            layers.append(("", overrides))
        values: dict[str, Any] = {}
        defaults = component_defaults(self.config_class)
        for where, layer in layers:
            values = merge(values, flatten(layer, self.aliases), defaults)
            build_config(self.config_class, values, where=where)
        return self.build(values)

    def build(self, values: dict[str, Any], where: str = "") -> Any:
        """A config from one mapping (a recorded config, a sweep cell, a form)."""
        return build_config(self.config_class, values, where, self.aliases)

    def execute(self, config: Any, events: Events, execution: Execution | None = None
                ) -> Result:
        """Run with `execution` (default: serially in this process)."""
        return self.run(config, events, execution or Execution())
