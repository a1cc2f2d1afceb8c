"""Configure: a form generated from the config's field metadata (sections, help, ranges,
components from the registries, protocols as a checklist); presets with what each runs
and costs; the form's estimated wall time under the Run button; TOML in and out."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal
from textual.screen import Screen
from textual.widgets import Button, Footer, Header, Select, Static

from common.errors import UserError
from console.commands.plan import duration
from console.tui.widgets.config_form import ConfigForm
from console.tui.widgets.estimate_line import EstimateLine
from console.tui.widgets.path_prompt import PathPrompt
from scenarios import Scenario
from scenarios.config import to_toml

DEFAULTS = "(defaults)"


def initial_preset(scenario: Scenario) -> str:
    """`quick` when there is one: a newcomer's first run should take seconds, not hours."""
    return "quick" if "quick" in scenario.presets else DEFAULTS


def measured(scenario: Scenario, preset: str) -> float | None:
    """The preset's measured wall time (s); None when not measured (absent, or a 0 left
    as a placeholder: no run takes no time)."""
    seconds = scenario.preset_seconds.get(preset)
    return seconds if seconds and seconds > 0 else None


def preset_prompt(scenario: Scenario, preset: str) -> str:
    """`standard · 4 min 20 s`: the preset selector's option, with its measured time."""
    seconds = measured(scenario, preset)
    return preset if seconds is None else f"{preset} · {duration(seconds)}"


def preset_text(scenario: Scenario, preset: str) -> str:
    """`standard — 4 min 20 s on the reference machine: loco, strict, …` (what the
    preset runs and what it cost where it was measured; either part left out when the
    scenario does not say it)."""
    name = "defaults" if preset == DEFAULTS else preset
    try:
        protocols = ", ".join(scenario.preset_protocols(None if preset == DEFAULTS
                                                        else preset))
    except UserError:
        protocols = ""
    seconds = measured(scenario, preset)
    cost = "" if seconds is None else f" — {duration(seconds)} on the reference machine"
    if not cost and not protocols:
        return ""
    return f"{name}{cost}: {protocols}" if protocols else f"{name}{cost}"


class ConfigureScreen(Screen):
    """Edit one scenario's config, then Run (ctrl+r) it in the Run screen."""

    BINDINGS = [
        Binding("ctrl+r", "run", "Run"),
        Binding("ctrl+o", "load", "Load TOML"),
        Binding("ctrl+s", "save", "Save TOML"),
        Binding("escape", "app.back", "Back"),
    ]

    def __init__(self, scenario: Scenario, config: Any = None) -> None:
        """`config`: start from these values (a past run's) instead of a preset."""
        super().__init__()
        self.scenario = scenario
        self.preset = initial_preset(scenario) if config is None else DEFAULTS
        self.initial = config

    def compose(self) -> ComposeResult:
        s = self.scenario
        yield Header()
        yield Static(f"{s.name} — {s.title}", classes="heading")
        with Horizontal(classes="bar"):
            yield Select([(preset_prompt(s, p), p) for p in [*s.presets, DEFAULTS]],
                         value=self.preset, allow_blank=False, id="preset", compact=True)
            yield Button("Run ▶", id="run", variant="success", compact=True)
            yield Button("Load", id="load", compact=True)
            yield Button("Save", id="save", compact=True)
        yield Static(id="preset-info", classes="status")
        if s.read is not None:  # a scenario with protocols to plan (not the robot gallery)
            yield EstimateLine(self.app.registry.target(s.name),
                               lambda: self.form.config(reveal=False), id="estimate")
        initial = self.initial if self.initial is not None else self._preset_config(self.preset)
        yield ConfigForm(s.config_class, initial, id="form")
        yield Footer()

    def on_mount(self) -> None:
        self._show_preset()
        fields = self.form.query(".field-row > Input, .field-row > Select, .field-row > Switch")
        if fields:
            fields.first().focus()

    def _preset_config(self, preset: str):
        return self.scenario.make_config(preset=None if preset == DEFAULTS else preset)

    @property
    def form(self) -> ConfigForm:
        return self.query_one(ConfigForm)

    def _show_preset(self) -> None:
        info = self.query_one("#preset-info", Static)
        text = preset_text(self.scenario, self.preset)
        info.update(Text(text))
        info.display = bool(text)

    async def on_select_changed(self, event: Select.Changed) -> None:
        if event.select.id == "preset" and event.value != self.preset:
            self.preset = str(event.value)
            self._show_preset()
            await self.form.fill(self._preset_config(self.preset))
            self.notify(f"preset {self.preset}", timeout=2)

    # -- the estimate under the Run button: kept up to date while the screen is shown ----
    def _estimate(self) -> EstimateLine | None:
        found = self.query(EstimateLine)
        return found.first() if found else None

    def on_config_form_changed(self, _: ConfigForm.Changed) -> None:
        if (line := self._estimate()) is not None and self.is_current:
            line.schedule()

    def on_screen_resume(self) -> None:
        if (line := self._estimate()) is not None:
            line.schedule()

    def on_screen_suspend(self) -> None:
        """A run (or a prompt) is in front: no estimate competes with it for the cores."""
        if (line := self._estimate()) is not None:
            line.stop()

    def on_button_pressed(self, event: Button.Pressed) -> None:
        actions = {"run": self.action_run, "load": self.action_load, "save": self.action_save}
        actions[event.button.id]()

    def action_run(self) -> None:
        from console.tui.screens.run import RunScreen

        try:
            config = self.form.config()
        except UserError as exc:
            self.notify(str(exc), title="not started", severity="error", timeout=8)
            return
        self.app.push_screen(RunScreen(self.scenario, config))

    def _default_path(self) -> str:
        return str(Path("configs") / f"{self.scenario.name}.toml")

    def action_load(self) -> None:
        self.app.push_screen(PathPrompt("Load config from TOML file:", self._default_path()),
                             self._load)

    async def _load(self, path: str | None) -> None:
        if not path:
            return
        try:
            config = self.scenario.make_config(config_file=path)
        except (UserError, OSError) as exc:
            self.notify(str(exc), title="not loaded", severity="error", timeout=8)
            return
        await self.form.fill(config)
        self.notify(f"loaded {path}", timeout=3)

    def action_save(self) -> None:
        try:
            self.form.config()
        except UserError as exc:
            self.notify(str(exc), title="not saved", severity="error", timeout=8)
            return
        self.app.push_screen(PathPrompt("Save config as TOML file:", self._default_path()),
                             self._save)

    def _save(self, path: str | None) -> None:
        if not path:
            return
        try:
            target = Path(path).expanduser()
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(to_toml(self.form.config()))
        except (UserError, OSError) as exc:
            self.notify(str(exc), title="not saved", severity="error", timeout=8)
            return
        self.notify(f"saved {target}", timeout=3)
