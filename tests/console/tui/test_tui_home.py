"""Home lists every registered scenario (and why one cannot load); the palette opens them."""

from __future__ import annotations

import io

from conftest import wait_until
from rich.console import Console
from textual.widgets import OptionList

from console.tui.screens.configure import ConfigureScreen
from console.tui.screens.home import HomeScreen


def as_text(renderable) -> str:
    console = Console(width=100, record=True, file=io.StringIO())
    console.print(renderable)
    return console.export_text()


async def test_home_lists_scenarios_with_paper_and_load_errors(app):
    async with app.run_test(size=(80, 24)) as pilot:
        await wait_until(pilot, lambda: len(app.entries) == 2)
        assert isinstance(app.screen, HomeScreen)
        options = app.screen.query_one("#scenarios", OptionList)
        prompts = [as_text(options.get_option_at_index(i).prompt) for i in
                   range(options.option_count)]
        demo = next(p for p in prompts if p.startswith("demo"))
        assert "Demo scenario" in demo and "paper: none (test fixture)" in demo
        broken = next(p for p in prompts if p.startswith("broken"))
        assert "ModuleNotFoundError" in broken


async def test_selecting_a_broken_scenario_notifies_and_stays_home(app):
    async with app.run_test(size=(80, 24)) as pilot:
        await wait_until(pilot, lambda: len(app.entries) == 2)
        await pilot.press("home", "enter")  # "broken" sorts first
        await pilot.pause()
        assert isinstance(app.screen, HomeScreen)
        assert any("cannot be loaded" in n.message for n in app._notifications)


async def test_enter_opens_configure_and_escape_comes_back(app):
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("down", "enter")
        await pilot.pause()
        assert isinstance(app.screen, ConfigureScreen)
        assert app.screen.scenario.name == "demo"
        await pilot.press("escape")
        assert isinstance(app.screen, HomeScreen)


async def test_command_palette_lists_scenarios_and_screens(app):
    async with app.run_test(size=(80, 24)):
        titles = [c.title for c in app.get_system_commands(app.screen)]
        for title in ("Home", "Runs", "Play rock-paper-scissors", "Teach a sign",
                      "Scenario: demo", "Scenario: broken"):
            assert title in titles


async def test_palette_command_opens_the_scenario(app):
    async with app.run_test(size=(80, 24)) as pilot:
        command = next(c for c in app.get_system_commands(app.screen)
                       if c.title == "Scenario: demo")
        command.callback()
        await pilot.pause()
        assert isinstance(app.screen, ConfigureScreen)


def test_hri_tui_is_registered_and_rejects_unknown_scenarios():
    import argparse

    import pytest

    from common.errors import UserError
    from console.commands import tui
    from console.tui.app import HriApp

    parser = argparse.ArgumentParser()
    tui.register(parser.add_subparsers())
    args = parser.parse_args(["tui", "rps-match", "--runs-dir", "x"])
    assert args.handler.__name__ == "_tui" and args.scenario == "rps-match"
    with pytest.raises(UserError, match="unknown scenario 'nope'"):
        HriApp(scenario="nope")
