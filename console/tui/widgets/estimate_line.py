"""`EstimateLine`: under the Run button, how long the form's config would take here.

The figure is `hri run S --plan`'s (`scenarios.plan.make_plan`): measured, not looked up —
the data is read and a sample of each protocol step timed — so it takes seconds and runs
in a child process from a worker thread (`console.tui.session.PlanJob`), for the
execution the TUI runs with. A change to the form re-estimates once the form has been
still for `DEBOUNCE_S`; the estimate it overtakes is cancelled (its child stopped). An
estimate already made for the same config is shown again at once. A config with a
mistake, or one the data cannot serve (a `UserError`), gets its one line instead.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from rich.text import Text
from textual.message import Message
from textual.timer import Timer
from textual.widgets import Static

from common.errors import UserError
from console.commands.plan import duration
from console.tui.session import PlanJob
from scenarios.config import to_toml

DEBOUNCE_S = 0.8
"""How long the form must be still before it is estimated (typing does not re-plan)."""
ESTIMATING = "estimating the wall time on this machine…"


def about(seconds: float) -> str:
    """`40 s`, `5 min`, `1 h 05 min`: an estimate is said in round figures."""
    if seconds < 59.5:
        return f"{max(round(seconds), 1)} s"
    if seconds < 3570:
        return f"{round(seconds / 60)} min"
    return duration(round(seconds / 60) * 60)


def plural(count: int, word: str) -> str:
    return f"{count} {word}{'s' * (count != 1)}"


def estimate_text(plan: dict) -> str:
    """`estimated wall time: about 5 min on this machine (12 trainings on 1 worker)`, and
    the checked protocols the config's own budget turns off (`; off: strict`)."""
    off = "; off: " + ", ".join(plan["skipped"]) if plan.get("skipped") else ""
    return (f"estimated wall time: about {about(plan['estimate_seconds'])} on this machine "
            f"({plural(plan['trainings'], 'training')} on "
            f"{plural(plan['workers'], 'worker')}{off})")


class EstimateLine(Static):
    """The estimate of the config `read_config()` gives (it raises `UserError` on a
    mistake); `schedule()` after every change, `stop()` when the screen is left."""

    DEFAULT_CSS = """
    EstimateLine { height: auto; max-height: 2; padding: 0 1; color: $text-muted; }
    EstimateLine.-error { color: $warning; }
    """

    job_class: Callable[..., Any] = PlanJob
    """Makes an estimate: `job_class(target, config, on_log)` with `run()` and `cancel()`
    (tests swap in one that does not start a process)."""

    class Done(Message):
        """An estimate ended (`result` None: it was cancelled)."""

        def __init__(self, job: Any, key: str, result: dict | None) -> None:
            super().__init__()
            self.job, self.key, self.result = job, key, result

    class Progress(Message):
        """What the estimate is timing now."""

        def __init__(self, job: Any, line: str) -> None:
            super().__init__()
            self.job, self.line = job, line

    def __init__(self, target: str, read_config: Callable[[], Any], **kwargs: Any) -> None:
        super().__init__("", **kwargs)
        self.target = target
        self.read_config = read_config
        self.job: Any = None
        self.known: dict[str, dict] = {}  # a config's TOML → its plan
        self._timer: Timer | None = None

    def schedule(self) -> None:
        """Estimate once the form has been still for `DEBOUNCE_S`."""
        if self._timer is not None:
            self._timer.stop()
        self._timer = self.set_timer(DEBOUNCE_S, self.estimate)

    def stop(self) -> None:
        """No estimate pending or running (the screen is left, a run starts)."""
        if self._timer is not None:
            self._timer.stop()
            self._timer = None
        self._cancel()

    def _cancel(self) -> None:
        if self.job is not None:
            self.job.cancel()
            self.app.running.discard(self.job)
            self.job = None

    def estimate(self) -> None:
        """Estimate the form's config now (cancelling an estimate of an earlier one)."""
        self._timer = None
        self._cancel()
        try:
            config = self.read_config()
        except UserError as exc:
            self._say(f"no estimate until the form is fixed: {first_line(str(exc))}", True)
            return
        key = to_toml(config)
        if key in self.known:
            self._say(estimate_text(self.known[key]))
            return
        job = self.job = self.job_class(self.target, config,
                                        lambda line: self.post_message(self.Progress(job,
                                                                                     line)))
        self.app.running.add(job)
        self._say(ESTIMATING)
        self.run_worker(lambda: self._work(job, key), thread=True, group="estimate",
                        exit_on_error=False, name="estimate wall time")

    def _work(self, job: Any, key: str) -> None:
        """(worker thread) The estimate, or why there is none (the child could not even
        start: said, not an endless "estimating…")."""
        try:
            result = job.run()
        except Exception as exc:
            result = {"error": f"{type(exc).__name__}: {exc}"}
        self.post_message(self.Done(job, key, result))

    def on_estimate_line_progress(self, message: Progress) -> None:
        if message.job is self.job:
            self._say(f"{ESTIMATING} ({first_line(message.line)})")

    def on_estimate_line_done(self, message: Done) -> None:
        self.app.running.discard(message.job)
        if message.job is not self.job or message.result is None:
            return  # overtaken by a newer estimate, or cancelled
        self.job = None
        if "error" in message.result:
            self._say(f"no estimate: {first_line(message.result['error'])}", True)
            return
        self.known[message.key] = message.result
        self._say(estimate_text(message.result))

    def _say(self, line: str, error: bool = False) -> None:
        self.update(Text(line))
        self.set_class(error, "-error")

    def on_unmount(self) -> None:
        self.stop()


def first_line(message: str) -> str:
    return message.strip().splitlines()[0] if message.strip() else message
