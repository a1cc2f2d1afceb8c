"""`TuiEvents`: a scenario's events, carried from its worker thread to a screen.

A scenario may report thousands of progress steps, Q-table updates and frames a second;
posting each as a Textual message would flood the event loop and stall the UI. Instead
the worker stores only the latest value per (kind, name) and posts one `Pending` message
when there was none waiting; the screen drains whatever has accumulated when it handles
it. So the UI refreshes as fast as it can paint and the worker never waits for it.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from textual.message import Message
from textual.message_pump import MessagePump

from console.frames import TextFrame, to_text
from console.tui.widgets.frame_view import fit
from scenarios.events import Figure, Recorder


class Pending(Message):
    """There are events waiting in `TuiEvents.drain()`."""


@dataclass
class Batch:
    """Everything reported since the last drain (latest value per name)."""

    logs: list[str] = field(default_factory=list)
    progress: tuple[float, float, str] | None = None
    tables: dict[str, list[dict]] = field(default_factory=dict)
    frames: dict[str, tuple[np.ndarray, TextFrame | None]] = field(default_factory=dict)
    figures: dict[str, Figure] = field(default_factory=dict)


class TuiEvents(Recorder):
    """Records every event (so a cancelled run keeps its partial tables) and wakes `target`.

    `Recorder` keeps the run's complete state; the `Batch` holds what the screen has not
    drawn yet. `post_message` is thread-safe in Textual, so no `call_from_thread` (which
    would block the worker until the UI caught up).
    """

    # one live channel per run: identity, not the recorded contents, says which run it is
    __eq__ = object.__eq__
    __hash__ = object.__hash__

    def __init__(self, target: MessagePump) -> None:
        super().__init__()
        self._target = target
        self._lock = threading.Lock()
        self._batch = Batch()
        self._posted = False
        # the frame pane's size in cells, set by the screen; frames are turned into text
        # for it here, on the worker thread, so the UI thread only has to paint them
        self.frame_cells: tuple[int, int] | None = None
        self.on_cancel: Callable[[], None] | None = None

    def _wake(self) -> None:
        if not self._posted:
            self._posted = True
            self._target.post_message(Pending())

    def progress(self, done: float, total: float, label: str = "") -> None:
        with self._lock:
            self._batch.progress = (float(done), float(total), label)
            self._wake()

    def log(self, message: str) -> None:
        with self._lock:
            self.logs.append(message)
            self._batch.logs.append(message)
            self._wake()

    def table(self, name: str, rows: list[dict]) -> None:
        rows = [dict(r) for r in rows]  # the scenario may keep mutating its own
        with self._lock:
            self.tables[name] = rows
            self._batch.tables[name] = rows
            self._wake()

    def frame(self, name: str, rgb: np.ndarray) -> None:
        rgb = np.array(rgb, dtype=np.uint8, copy=True)
        cells = self.frame_cells
        text = to_text(fit(rgb, *cells)) if cells else None
        with self._lock:
            self.frames[name] = rgb
            self._batch.frames[name] = (rgb, text)
            self._wake()

    def figure(self, name: str, figure: Figure) -> None:
        with self._lock:
            self.figures[name] = figure
            self._batch.figures[name] = figure
            self._wake()

    def cancel(self) -> None:
        """Stop the run: set the flag, and tell a child process running it (`on_cancel`)."""
        super().cancel()
        if self.on_cancel is not None:
            self.on_cancel()

    def drain(self) -> Batch:
        """Take what arrived since the last call; the next event posts a new `Pending`."""
        with self._lock:
            batch, self._batch = self._batch, Batch()
            self._posted = False
        return batch
