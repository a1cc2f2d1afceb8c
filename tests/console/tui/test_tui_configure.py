"""Configure: a form from the config's field metadata — sections, help, ranges, components
from the registries — validated inline with the CLI's check; TOML in and out."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import open_demo
from textual.widgets import Collapsible, Input, Select, Switch

from console.tui.screens.configure import ConfigureScreen
from console.tui.screens.run import RunScreen
from console.tui.widgets.config_form import ConfigForm, message_key
from console.tui.widgets.form_rows import component_choices
from scenarios.components import init_defaults, registry
from scenarios.fields import SECTIONS, describe


def text(widget) -> str:
    return str(widget.render())


async def choose(screen, pilot, select_id: str, value: str) -> None:
    screen.query_one(select_id, Select).value = value
    await pilot.pause()
    await pilot.pause()  # the component's parameter rows are rebuilt after the change


async def test_widgets_follow_field_types_and_quick_preset_is_filled(app):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        assert isinstance(screen.query_one("#field-render"), Switch)
        assert isinstance(screen.query_one("#field-engine"), Select)
        assert isinstance(screen.query_one("#field-gamma"), Input)
        assert screen.query_one("#field-recognizer", Select).value == "nearest-mean"
        assert screen.query_one("#field-episodes", Input).value == "4"  # the quick preset
        assert screen.query_one("#field-note", Input).value == ""  # None shows blank


async def test_fields_are_grouped_in_collapsible_sections_with_their_help(app):
    config_class = app.scenario("demo").config_class
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        sections = [c.id for c in screen.query(Collapsible)]
        assert sections == [f"section-{s}" for s in SECTIONS]
        for doc in describe(config_class):  # every field sits in its section, with its help
            section = screen.query_one(f"#section-{doc.section}", Collapsible)
            assert section.query_one(f"#field-{doc.name}")
            helps = [text(s) for s in section.query(".field-help")]
            assert any(h.startswith(doc.help) for h in helps), doc.name
        protocol = screen.query_one("#section-protocol", Collapsible)
        assert any(text(s) == "discount of the toy Q update · [0, 1]"
                   for s in protocol.query(".field-help"))  # the range, after the help
        await pilot.click("#section-protocol CollapsibleTitle")
        await pilot.pause()
        assert protocol.collapsed
        assert not protocol.query_one(Collapsible.Contents).display
        assert screen.query_one("#field-gamma").region.area == 0  # not drawn


async def test_component_select_lists_the_registered_recognizers_that_fit(app):
    recognizers = registry("recognizer")
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        select = screen.query_one("#field-recognizer", Select)
        offered = [value for _, value in select._options if value is not Select.NULL]
        fitting = [n for n in recognizers.names()
                   if all(hasattr(recognizers.load(n), m) for m in ("fit", "predict"))]
        assert offered == fitting
        assert {"nearest-mean", "triplet-cnn", "emg-cnn"} <= set(offered)


def test_component_choices_keep_only_classes_with_the_needed_methods():
    embedders = component_choices("recognizer", ("transform", "pairwise"), "triplet-cnn")
    assert "raw-1nn" in embedders and "triplet-cnn" in embedders
    assert "dtw-1nn" not in embedders and "nearest-mean" not in embedders  # no transform
    assert "nearest-mean" in component_choices("recognizer", ("transform",), "nearest-mean")


async def test_switching_the_component_rebuilds_its_parameter_rows(app):
    triplet = init_defaults(registry("recognizer").load("triplet-cnn"))
    emg = init_defaults(registry("recognizer").load("emg-cnn"))
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        params = screen.query_one("#params-recognizer")
        assert "nearest-mean has no parameters" in text(params.query_one(".field-help"))
        await choose(screen, pilot, "#field-recognizer", "triplet-cnn")
        width = screen.query_one("#field-recognizer--width", Input)
        assert width.value == str(triplet["width"])
        assert not screen.query("#field-recognizer--seed")  # from `seed`
        assert "≥ 1" in text(params.query_one(".param-range"))  # from param_ranges
        width.value = "8"
        await choose(screen, pilot, "#field-recognizer", "emg-cnn")
        assert screen.query_one("#field-recognizer--width", Input).value == str(emg["width"])
        assert screen.query_one("#field-recognizer--lr", Input).value == str(emg["lr"])
        assert not screen.query("#field-recognizer--learning_rate")
        await choose(screen, pilot, "#field-recognizer", "triplet-cnn")
        assert screen.query_one("#field-recognizer--width", Input).value == \
            str(triplet["width"])  # the new class's defaults, not the earlier edit
        assert screen.query_one(ConfigForm).config().recognizer.name == "triplet-cnn"


@pytest.mark.parametrize(("key", "value", "says"), [
    ("recognizer.batch_size", "0", "recognizer.batch_size: 0 is outside its range (≥ 1)"),
    ("recognizer.learning_rate", "-0.01", "recognizer.learning_rate: -0.01 is outside"),
    ("gamma", "1.5", "field 'gamma': 1.5 is outside its range ([0, 1])"),
    ("learning_rate", "-1", "field 'learning_rate': -1.0 is outside its range (> 0)"),
])
async def test_a_value_out_of_range_is_shown_under_its_row_and_not_run(app, runs_dir, key,
                                                                      value, says):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        await choose(screen, pilot, "#field-recognizer", "triplet-cnn")
        row_id = key.replace(".", "--")
        screen.query_one(f"#field-{row_id}", Input).value = value
        await pilot.pause()
        error = screen.query_one(f"#error-{row_id}")
        assert text(error).startswith(says)
        assert error.has_class("shown")
        assert len(text(error).splitlines()) == 1
        await pilot.press("ctrl+r")
        await pilot.pause()
        assert isinstance(app.screen, ConfigureScreen)
        assert not runs_dir.exists()
        assert any(n.title == "not started" and n.message.startswith(says)
                   for n in app._notifications)


async def test_typing_a_bad_number_shows_the_message_as_you_type(app):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        field = screen.query_one("#field-gamma", Input)
        field.focus()
        field.value = ""
        await pilot.press(*"fast")
        await pilot.pause()
        assert "expected a number" in text(screen.query_one("#error-gamma"))
        field.value = "0.5"
        await pilot.pause()
        assert not screen.query_one("#error-gamma").has_class("shown")


async def test_a_mistake_in_a_collapsed_section_opens_it_on_run(app):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        protocol = screen.query_one("#section-protocol", Collapsible)
        protocol.collapsed = True
        screen.query_one("#field-gamma", Input).value = "2"
        await pilot.pause()
        await pilot.press("ctrl+r")
        await pilot.pause()
        assert isinstance(app.screen, ConfigureScreen)
        assert not protocol.collapsed
        assert app.focused is screen.query_one("#field-gamma")


async def test_check_in_post_init_is_shown_at_its_field(app):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        screen.query_one("#field-episodes", Input).value = "600"  # in range, but not with
        await pilot.pause()                                          # render on
        await pilot.press("ctrl+r")
        await pilot.pause()
        assert isinstance(app.screen, ConfigureScreen)
        assert "at most 500" in text(screen.query_one("#error-episodes"))


def test_messages_name_the_row_they_are_about():
    keys = ["gamma", "embedder", "embedder.batch_size"]
    assert message_key("field 'gamma': 2 is outside its range", keys) == "gamma"
    assert message_key("embedder.batch_size: 0 is outside its range (≥ 1)", keys) == \
        "embedder.batch_size"
    assert message_key("embedder: unknown parameter 'x' of TripletCNN", keys) == "embedder"
    assert message_key("field 'embedder': unknown recognizer 'x'", keys) == "embedder"
    assert message_key("something else went wrong", keys) is None


async def test_preset_select_refills_the_form_components_included(app):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        await choose(screen, pilot, "#preset", "paper")
        assert screen.query_one("#field-episodes", Input).value == "50"
        assert screen.query_one("#field-recognizer", Select).value == "triplet-cnn"
        assert screen.query_one("#field-recognizer--max_epochs", Input).value == "5"
        await choose(screen, pilot, "#preset", "quick")
        assert screen.query_one("#field-recognizer", Select).value == "nearest-mean"
        assert not screen.query("#field-recognizer--max_epochs")


async def test_save_then_load_toml_round_trips(app, tmp_path: Path):
    target = tmp_path / "cfg" / "demo.toml"
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        form = screen.query_one(ConfigForm)
        screen.query_one("#field-label", Input).value = "saved"
        screen.query_one("#field-engine", Select).value = "pybullet"
        await choose(screen, pilot, "#field-recognizer", "triplet-cnn")
        screen.query_one("#field-recognizer--batch_size", Input).value = "64"
        await pilot.pause()
        saved = form.config()
        screen._save(str(target))
        toml = target.read_text()
        assert 'label = "saved"' in toml and "[recognizer]" in toml
        assert "batch_size = 64" in toml
        await form.fill(screen.scenario.make_config())
        assert form.config() != saved
        await screen._load(str(target))
        await pilot.pause()
        assert form.config() == saved
        assert screen.query_one("#field-recognizer--batch_size", Input).value == "64"


async def test_loading_a_bad_toml_file_notifies_and_keeps_the_form(app, tmp_path: Path):
    bad = tmp_path / "bad.toml"
    bad.write_text("episodes = [1, 2\n")
    wrong = tmp_path / "wrong.toml"
    wrong.write_text('engine = "unity"\n')
    zero = tmp_path / "zero.toml"
    zero.write_text('[recognizer]\nname = "triplet-cnn"\nbatch_size = 0\n')
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_demo(app, pilot)
        for path in (bad, wrong, zero, tmp_path / "missing.toml"):
            await screen._load(str(path))
        await pilot.pause()
        messages = [n.message for n in app._notifications]
        assert any("not valid TOML" in m for m in messages)
        assert any("'unity' is not one of" in m for m in messages)
        assert any(m.startswith(f"{zero}: recognizer.batch_size: 0") for m in messages)
        assert any("does not exist" in m for m in messages)
        assert screen.query_one("#field-episodes", Input).value == "4"
        assert screen.query_one("#field-recognizer", Select).value == "nearest-mean"


async def test_ctrl_r_with_valid_values_opens_the_run_screen(app):
    async with app.run_test(size=(80, 24)) as pilot:
        await open_demo(app, pilot)
        await pilot.press("ctrl+r")
        await pilot.pause()
        assert isinstance(app.screen, RunScreen)
        await app.workers.wait_for_complete()
