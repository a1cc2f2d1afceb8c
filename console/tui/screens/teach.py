"""Teach (teach-a-sign): teach a sign from one demonstration, recognise another, and
watch the robot imitate it.

A demonstration is a BVH file or a synthetic performer signing one of the 16 signs. The
work (training the library's embedder the first time, teaching, recognising, rendering
the robot) runs in a worker thread; the screen only shows what it reports. Leaving the
screen writes a `teach-session` run directory with the actions and the kept frames.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from rich.text import Text
from textual import work
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal
from textual.screen import Screen
from textual.widgets import Button, Footer, Header, Input, Label, RichLog, Select

from common.errors import UserError
from console.tui.widgets.frame_view import FrameView
from scenarios import Result
from scenarios.components import registry
from scenarios.teach_a_sign import session as ts

FPS = 8.0  # the imitation plays at the rate `perform` renders it


class TeachScreen(Screen):
    BINDINGS = [
        Binding("ctrl+t", "teach", "Teach"),
        Binding("ctrl+r", "recognise", "Recognise"),
        Binding("ctrl+e", "perform", "Perform"),
        Binding("ctrl+s", "save_frame", "Save PNG"),
        Binding("escape", "app.back", "Back"),
    ]

    def __init__(self) -> None:
        super().__init__()
        self.signs = ts.sign_names()
        self.actions: list[dict] = []
        self.kept: dict[str, np.ndarray] = {}
        self.busy = False
        self._frames: list[np.ndarray] = []
        self._frame_name = ""

    def compose(self) -> ComposeResult:
        yield Header()
        yield Label("Teach a sign from one demonstration, recognise another, watch the "
                    "robot imitate it", classes="heading")
        with Horizontal(classes="teach-row"):
            yield Label("demo", classes="teach-label")
            yield Select([("synthetic performer", "synthetic"), ("glove file", "file")],
                         value="synthetic", allow_blank=False, id="source", compact=True)
            yield Select([(s, s) for s in self.signs], value=self.signs[0],
                         allow_blank=False, id="sign", compact=True)
            yield Input("1", id="performer", compact=True, placeholder="performer 1-12",
                        tooltip="synthetic performer 1–12")
            yield Input("1", id="take", compact=True, tooltip="which take (any number)")
        with Horizontal(classes="teach-row"):
            yield Label("file", classes="teach-label")
            yield Input("", id="path", compact=True,
                        placeholder="demo.bvh, live:glove://127.0.0.1:7001, or an Auslan "
                                    ".tsd for a library made from an Auslan run",
                        disabled=True)
        with Horizontal(classes="teach-row"):
            yield Label("name", classes="teach-label")
            yield Input(self.signs[0], id="name", compact=True,
                        placeholder="the sign's name, e.g. Hi")
            yield Button("Teach", id="teach", variant="success", compact=True)
            yield Button("Recognise", id="recognise", compact=True)
            yield Button("Perform", id="perform", compact=True)
        with Horizontal(classes="teach-row"):
            yield Label("library", classes="teach-label")
            yield Input("signs.db", id="library", compact=True)
            names = registry("engine").names()
            yield Select([(e, e) for e in names], value=ts.TeachConfig.engine,
                         allow_blank=False, id="engine", compact=True)
        with Horizontal(id="teach-main"):
            yield RichLog(id="teach-log", wrap=True, markup=False, min_width=20)
            yield FrameView("the robot appears here when it performs a sign",
                            id="teach-frame")
        yield Footer()

    def on_mount(self) -> None:
        self.call_after_refresh(self._intro)  # after layout, so the log wraps to its width
        self._refresh_taught()

    def _intro(self) -> None:
        self._say("1. pick a demonstration (a synthetic performer signing one of the 16 "
                  "signs, or a glove file: BVH, or Auslan .tsd for a library made from an "
                  "Auslan run)  2. type its name, Teach (ctrl+t)  3. pick another "
                  "take or performer, Recognise (ctrl+r): the robot performs what it "
                  "recognised.  The first Teach trains the library's embedder (about "
                  "two minutes on two free cores, once: then it is cached; after a standard "
                  "teach-a-sign run it is that run's).")

    # -- reading the form ----------------------------------------------------------------
    def _config(self) -> ts.TeachConfig:
        return ts.TeachConfig(self.query_one("#library", Input).value.strip() or "signs.db",
                              engine=str(self.query_one("#engine", Select).value))

    def _source(self) -> ts.DemoSource:
        if self.query_one("#source", Select).value == "file":
            path = self.query_one("#path", Input).value.strip()
            if not path:
                raise UserError("type the path of a glove file (BVH, live:…, or an Auslan .tsd)")
            return ts.DemoSource(path=path)
        try:
            performer = int(self.query_one("#performer", Input).value)
            take = int(self.query_one("#take", Input).value)
        except ValueError:
            raise UserError("performer and take must be whole numbers") from None
        return ts.DemoSource(sign=str(self.query_one("#sign", Select).value),
                             performer=performer, take=take)

    def on_select_changed(self, event: Select.Changed) -> None:
        if event.select.id == "source":
            synthetic = event.value == "synthetic"
            for widget_id in ("#sign", "#performer", "#take"):
                self.query_one(widget_id).disabled = not synthetic
            self.query_one("#path", Input).disabled = synthetic
        elif event.select.id == "sign":
            self.query_one("#name", Input).value = str(event.value)

    def on_input_changed(self, event: Input.Changed) -> None:
        if event.input.id == "library":  # the subtitle shows the library the form names
            self._refresh_taught(say_errors=False)  # not a red line per keystroke

    def on_button_pressed(self, event: Button.Pressed) -> None:
        {"teach": self.action_teach, "recognise": self.action_recognise,
         "perform": self.action_perform}[event.button.id]()

    # -- actions ---------------------------------------------------------------------------
    def action_teach(self) -> None:
        name = self.query_one("#name", Input).value
        self._start("teach", lambda c, s: (ts.teach_sign(c, name, s), None))

    def action_recognise(self) -> None:
        def job(config: ts.TeachConfig, source: ts.DemoSource) -> tuple[str, Any]:
            sign, line = ts.recognise_sign(config, source)
            if sign == "unknown":
                return line + " — not one of the taught signs", None
            return line, (sign, ts.perform_sign(config, sign))

        self._start("recognise", job)

    def action_perform(self) -> None:
        name = self.query_one("#name", Input).value.strip()
        self._start("perform", lambda c, s: (f"performing {name!r}",
                                             (name, ts.perform_sign(c, name))),
                    needs_source=False)

    def _start(self, action: str, job: Callable, needs_source: bool = True) -> None:
        if self.busy:
            self.notify("still working on the previous step", timeout=3)
            return
        try:
            config = self._config()
            source = self._source() if needs_source else None
        except UserError as exc:
            self.notify(str(exc), severity="error", timeout=6)
            return
        self.busy = True
        self._say(f"{action}…", style="dim")
        self._work(action, job, config, source)

    @work(thread=True, group="teach", exit_on_error=False)
    def _work(self, action: str, job: Callable, config, source) -> None:
        try:
            line, performance = job(config, source)
            self.app.call_from_thread(self._done, action, line, performance)
        except Exception as exc:  # a bad file or value becomes a notification
            message = str(exc) if isinstance(exc, UserError) else f"{type(exc).__name__}: {exc}"
            self.app.call_from_thread(self._failed, action, message)

    def _done(self, action: str, line: str, performance) -> None:
        self.busy = False
        self.actions.append({"action": action, "result": line})
        self._say(line, style="bold")
        if performance is not None:
            name, frames = performance
            self._play(name, frames)
        self._refresh_taught()

    def _failed(self, action: str, message: str) -> None:
        self.busy = False
        self.actions.append({"action": action, "result": f"error: {message}"})
        self._say(f"{action}: {message}", style="red")
        self.notify(message, title=f"{action} failed", severity="error", timeout=8)
        self._refresh_taught()  # a step can fail after the library changed (its embedder)

    def _say(self, text: str, style: str = "") -> None:
        self.query_one("#teach-log", RichLog).write(Text(text, style=style))

    def _refresh_taught(self, say_errors: bool = True) -> None:
        try:
            names = ts.taught_signs(self._config())
        except UserError as exc:
            self.sub_title = "library: cannot be read"
            if say_errors:
                self._say(str(exc), style="red")
            return
        self.sub_title = f"library: {len(names)} sign(s)" + (
            f" — {', '.join(names)}" if names else "")

    # -- the frame pane ----------------------------------------------------------------------
    def _play(self, name: str, frames: list[np.ndarray]) -> None:
        self._frames, self._frame_name = list(frames), name
        if frames:
            self.set_interval(1 / FPS, self._next_frame, repeat=len(frames))

    def _next_frame(self) -> None:
        if self._frames:
            self.query_one("#teach-frame", FrameView).show(self._frame_name,
                                                           self._frames.pop(0))

    def action_save_frame(self) -> None:
        view = self.query_one("#teach-frame", FrameView)
        if view.rgb is None:
            self.notify("no frame to save yet: Recognise or Perform a sign", timeout=4)
            return
        self.kept[f"saved-{len(self.kept) + 1:02d}-{view.name_shown}"] = view.rgb
        self.notify("kept: written to frames/ in this session's run directory when you "
                    "leave", timeout=4)

    # -- run directory ---------------------------------------------------------------------
    def on_unmount(self) -> None:
        self.before_quit()

    def before_quit(self) -> None:
        if not self.actions:
            return
        from console.rundir import write_run

        result = Result("teach-session", ts.TeachConfig(), tables={"actions": self.actions},
                        frames=dict(self.kept))
        self.actions, self.kept = [], {}
        try:
            path = write_run(result, self.app.runs_dir)
            self.app.notify(f"teach session written to {path}", timeout=4)
        except OSError as exc:
            self.app.notify(f"could not write the session: {exc}", severity="error")
