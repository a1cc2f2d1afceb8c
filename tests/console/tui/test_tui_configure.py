"""Configure: a form generated from the config dataclass, validated inline, TOML in and out."""

from __future__ import annotations

from pathlib import Path

from textual.widgets import Input, Select, Switch

from console.tui.screens.configure import ConfigureScreen
from console.tui.screens.run import RunScreen
from console.tui.widgets.config_form import ConfigForm


async def open_demo(app, pilot) -> ConfigureScreen:
    app.open_configure("demo")
    await pilot.pause()
    assert isinstance(app.screen, ConfigureScreen)
    return app.screen


async def test_widgets_follow_field_types_and_quick_preset_is_filled(app):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        assert isinstance(screen.query_one("#field-render"), Switch)
        assert isinstance(screen.query_one("#field-engine"), Select)
        assert isinstance(screen.query_one("#field-gamma"), Input)
        assert screen.query_one("#field-episodes", Input).value == "4"  # the quick preset
        assert screen.query_one("#field-note", Input).value == ""  # None shows blank


async def test_bad_value_shows_inline_message_and_does_not_start(app, runs_dir):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        field = screen.query_one("#field-gamma", Input)
        field.focus()
        field.value = ""
        await pilot.press(*"fast")
        await pilot.pause()
        error = screen.query_one("#error-gamma")
        assert "expected a number" in str(error.render())
        assert error.has_class("shown")
        await pilot.press("ctrl+r")
        await pilot.pause()
        assert isinstance(app.screen, ConfigureScreen)
        assert not runs_dir.exists()
        assert any(n.title == "not started" for n in app._notifications)


async def test_check_in_post_init_is_shown_at_its_field(app):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        screen.query_one("#field-episodes", Input).value = "0"
        await pilot.pause()
        await pilot.press("ctrl+r")
        await pilot.pause()
        assert isinstance(app.screen, ConfigureScreen)
        assert "at least 1" in str(screen.query_one("#error-episodes").render())


async def test_preset_select_refills_the_form(app):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        screen.query_one("#preset", Select).value = "paper"
        await pilot.pause()
        assert screen.query_one("#field-episodes", Input).value == "50"


async def test_save_then_load_toml_round_trips(app, tmp_path: Path):
    target = tmp_path / "cfg" / "demo.toml"
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        screen.query_one("#field-label", Input).value = "saved"
        screen.query_one("#field-engine", Select).value = "pybullet"
        await pilot.pause()
        screen._save(str(target))
        assert 'label = "saved"' in target.read_text()
        screen.query_one(ConfigForm).fill(screen.scenario.make_config())
        screen._load(str(target))
        await pilot.pause()
        assert screen.query_one("#field-label", Input).value == "saved"
        assert screen.query_one("#field-engine", Select).value == "pybullet"


async def test_loading_a_bad_toml_file_notifies_and_keeps_the_form(app, tmp_path: Path):
    bad = tmp_path / "bad.toml"
    bad.write_text("episodes = [1, 2\n")
    wrong = tmp_path / "wrong.toml"
    wrong.write_text('engine = "unity"\n')
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        for path in (bad, wrong, tmp_path / "missing.toml"):
            screen._load(str(path))
        await pilot.pause()
        messages = [n.message for n in app._notifications]
        assert any("not valid TOML" in m for m in messages)
        assert any("'unity' is not one of" in m for m in messages)
        assert any("does not exist" in m for m in messages)
        assert screen.query_one("#field-episodes", Input).value == "4"


async def test_ctrl_r_with_valid_values_opens_the_run_screen(app):
    async with app.run_test(size=(80, 24)) as pilot:
        await open_demo(app, pilot)
        await pilot.press("ctrl+r")
        await pilot.pause()
        assert isinstance(app.screen, RunScreen)
        await app.workers.wait_for_complete()
