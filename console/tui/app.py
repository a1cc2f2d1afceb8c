"""`HriApp`: the Textual console — Home, Configure, Run, Runs, Play and Teach screens.

Screens know scenarios only through the registry and the scenario contract
(`config_class`, `presets`, `run(config, events)`), so a scenario that lands later shows
up everywhere without UI code. Runs execute in worker threads; `q` cancels them and waits
for them to stop before the app exits, so no worker outlives the UI.
"""

from __future__ import annotations

import contextlib
import importlib
import os
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import Protocol

from textual.app import App, SystemCommand
from textual.binding import Binding
from textual.screen import Screen
from textual.worker import WorkerCancelled, WorkerError, WorkerFailed

import scenarios
from common.errors import UserError
from common.registry import Registry
from common.settings import runs_dir as default_runs_dir
from console.tui.catalog import Entry, describe
from console.tui.heap import freeze_heap
from console.tui.screens.home import HomeScreen
from scenarios import Scenario


class Cancellable(Protocol):
    """Work a worker thread serves (a run's events, the robot hand): quitting cancels it."""

    def cancel(self) -> None: ...


class HriApp(App):
    """The console. `registry` and `runs_dir` are parameters so tests can swap them."""

    CSS_PATH = "app.tcss"
    TITLE = "hri-console"
    SUB_TITLE = "sign-language & gesture HRI experiments"
    BINDINGS = [
        Binding("q", "quit", "Quit"),
        Binding("escape", "back", "Back", show=False),
    ]

    def __init__(self, registry: Registry[Scenario] | None = None,
                 runs_dir: Path | None = None, scenario: str | None = None) -> None:
        super().__init__()
        self.registry = registry if registry is not None else scenarios.REGISTRY
        if scenario is not None:
            self.registry.target(scenario)  # an unknown name is a UserError before start
        self.start_scenario = scenario
        self.runs_dir = Path(runs_dir) if runs_dir is not None else default_runs_dir()
        self.entries: dict[str, Entry] = {}
        # what a worker thread is serving (a run's events, the robot hand): `cancel()` each
        self.running: set[Cancellable] = set()

    def on_mount(self) -> None:
        self.push_screen(HomeScreen())
        freeze_heap()
        if self.start_scenario is not None:
            self.call_after_refresh(self.open_configure, self.start_scenario)
        if not self.is_headless and _terminal_attached():
            self.set_interval(1.0, self._quit_if_terminal_gone)

    async def _quit_if_terminal_gone(self) -> None:
        """Quit (cancelling runs, as `q` does) once the terminal has hung up: a closed
        window or a dropped ssh session whose hang-up signal did not reach this process
        (`make tui` runs it under make, which takes that signal itself). Textual's input
        thread reads end-of-file from a hung-up terminal over and over, so the app would
        otherwise keep one core busy until killed."""
        if not _terminal_attached():
            await self.action_quit()

    # -- navigation ----------------------------------------------------------------------
    def scenario(self, name: str) -> Scenario:
        """The scenario, or `UserError` with the reason it does not load."""
        entry = self.entries.get(name)
        if entry is None or entry.scenario is None:
            entry = describe(self.registry, name)
            self.entries[name] = entry
        if entry.scenario is None:
            raise UserError(f"scenario {name!r} cannot be loaded: {entry.error}")
        return entry.scenario

    def open_configure(self, name: str | None) -> None:
        from console.tui.screens.configure import ConfigureScreen

        if name is None:
            return
        try:
            scenario = self.scenario(name)
        except UserError as exc:
            self.notify(str(exc), severity="error", timeout=8)
            return
        self.push_screen(ConfigureScreen(scenario))

    def action_open_runs(self) -> None:
        from console.tui.screens.runs import RunsScreen

        self.push_screen(RunsScreen())

    def action_open_play(self) -> None:
        self._push_guarded("console.tui.screens.play:PlayScreen")

    def action_open_teach(self) -> None:
        self._push_guarded("console.tui.screens.teach:TeachScreen")

    def _push_guarded(self, target: str) -> None:
        """Play and Teach import their scenario's modules: a missing one is a notice."""
        module, name = target.split(":")
        try:
            self.push_screen(getattr(importlib.import_module(module), name)())
        except (UserError, ImportError) as exc:
            self.notify(f"cannot open: {exc}", severity="error", timeout=8)

    def action_home(self) -> None:
        while len(self.screen_stack) > 2 and getattr(self.screen, "can_leave", lambda: True)():
            self.pop_screen()

    def action_back(self) -> None:
        if len(self.screen_stack) > 2 and getattr(self.screen, "can_leave", lambda: True)():
            self.pop_screen()

    def get_system_commands(self, screen: Screen) -> Iterable[SystemCommand]:
        yield from super().get_system_commands(screen)
        yield SystemCommand("Home", "The list of scenarios", self.action_home)
        yield SystemCommand("Runs", "Past run directories: open, compare", self.action_open_runs)
        yield SystemCommand("Play rock-paper-scissors", "rps-match against the robot hand",
                            self.action_open_play)
        yield SystemCommand("Teach a sign", "teach-a-sign: teach, recognise, imitate",
                            self.action_open_teach)
        for name in self.registry.names():
            yield SystemCommand(f"Scenario: {name}", f"Configure and run {name}",
                                lambda name=name: self.open_configure(name))

    # -- quitting ------------------------------------------------------------------------
    async def action_quit(self) -> None:
        """Cancel every run, wait for its worker to stop, then exit."""
        for screen in self.screen_stack:
            getattr(screen, "before_quit", lambda: None)()
        for work in list(self.running):
            work.cancel()
        if any(worker.is_running for worker in self.workers):
            self.notify("waiting for background work to stop…", timeout=30)
        for worker in list(self.workers):
            # a failed run was already reported; all that matters here is that it stopped
            with contextlib.suppress(WorkerFailed, WorkerCancelled, WorkerError):
                await worker.wait()
        self.exit()


def _terminal_attached() -> bool:
    """Whether standard input is still a terminal (a hung-up one no longer is)."""
    stdin = sys.__stdin__
    return stdin is not None and os.isatty(stdin.fileno())
