"""Teach (teach-a-sign): teach a synthetic demonstration, recognise another take, and the
robot performs the recognised sign in the frame pane; bad input is a notification."""

from __future__ import annotations

import json

import pytest
from conftest import wait_until
from textual.widgets import Input, Select

from console.tui.screens.teach import TeachScreen

pytestmark = pytest.mark.slow  # renders the robot performing a sign (a few seconds)


@pytest.fixture
def library(tmp_path):
    """A sign library whose embedder is tiny (the default one trains for a minute)."""
    import numpy as np

    from recognizers.triplet_cnn import TripletCNN
    from scenarios.teach_a_sign.data import synthetic_demos
    from scenarios.teach_a_sign.library import SignLibrary

    demos = synthetic_demos(performers=2, repeats=1, seed=0)
    model = TripletCNN(width=4, embedding_dim=16, max_epochs=2, seed=0)
    model.fit(demos.images, demos.labels)
    path = tmp_path / "signs.db"
    with SignLibrary(path) as lib:
        lib.set_model(model.to_bytes(), 2.0, model.embedding_dim)  # 2.0: nothing is unknown
    assert np.isfinite(model.transform(demos.images[:1])).all()
    return path


async def open_teach(app, pilot, library) -> TeachScreen:
    app.action_open_teach()
    await pilot.pause()
    screen = app.screen
    assert isinstance(screen, TeachScreen)
    screen.query_one("#library", Input).value = str(library)
    return screen


async def test_teach_recognise_and_watch_the_robot_imitate(app, library, runs_dir):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot, library)
        screen.query_one("#sign", Select).value = "Black"
        await pilot.pause()
        assert screen.query_one("#name", Input).value == "Black"  # named after the sign
        await pilot.press("ctrl+t")
        await wait_until(pilot, lambda: not screen.busy and screen.actions, timeout=120)
        assert screen.actions[-1]["result"].startswith("taught 'Black' (1 example)")
        assert screen.sub_title == "library: 1 sign(s) — Black"
        screen.query_one("#take", Input).value = "2"  # another take of the same sign
        await pilot.press("ctrl+r")
        await wait_until(pilot, lambda: not screen.busy and len(screen.actions) == 2,
                         timeout=120)
        assert "→ Black" in screen.actions[-1]["result"]
        await wait_until(pilot, lambda: screen.query_one("#teach-frame").rgb is not None,
                         timeout=30)
        await pilot.press("ctrl+s", "escape")
        await pilot.pause()
    (run_dir,) = runs_dir.iterdir()
    data = json.loads((run_dir / "results.json").read_text())
    assert data["scenario"] == "teach-session" and len(data["tables"]["actions"]) == 2
    # the config that ran names the embedder spec a new library would train
    assert data["config"]["embedder"]["name"] == "triplet-cnn"
    assert data["config"]["embedder"]["width"] == 8  # the quick preset's
    assert list((run_dir / "frames").glob("saved-01-Black.png"))


async def test_bad_input_is_a_notification_not_a_crash(app, library, tmp_path):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot, tmp_path / "none.db")
        await pilot.press("ctrl+r")  # no library yet
        await wait_until(pilot, lambda: not screen.busy and screen.actions, timeout=60)
        assert "does not exist" in screen.actions[-1]["result"]
        screen.query_one("#performer", Input).value = "x"
        await pilot.press("ctrl+t")
        await pilot.pause()
        screen.query_one("#source", Select).value = "file"
        await pilot.pause()
        screen.query_one("#path", Input).value = str(tmp_path / "missing.bvh")
        await pilot.press("ctrl+t")
        await wait_until(pilot, lambda: not screen.busy and len(screen.actions) == 2,
                         timeout=60)
        messages = [n.message for n in app._notifications]
        assert any("whole numbers" in m for m in messages)
        assert "missing.bvh" in screen.actions[-1]["result"]
        assert app.screen is screen
        # the subtitle follows the library path as it is typed, without a red line a key
        screen.query_one("#library", Input).value = str(library)
        await pilot.pause()
        assert screen.sub_title == "library: 0 sign(s)"
        lines = len(screen.query_one("#teach-log").lines)
        screen.query_one("#library", Input).value = str(tmp_path / "missing.bvh")
        damaged = tmp_path / "damaged.db"
        damaged.write_text("not a library")
        screen.query_one("#library", Input).value = str(damaged)
        await pilot.pause()
        assert screen.sub_title == "library: cannot be read"
        assert len(screen.query_one("#teach-log").lines) == lines
