"""Real-terminal smoke test: `hri tui` under tmux, run a scenario by keys, read the screen.

Pilot tests drive the app inside pytest's event loop; this one proves the installed
command starts in a real terminal, takes keys and paints the finished table.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(shutil.which("tmux") is None, reason="tmux is not installed"),
]
HRI = Path(sys.executable).with_name("hri")


SOCKET = f"hri-test-{uuid.uuid4().hex[:8]}"  # a private tmux server: others' are untouched


def tmux(*args: str) -> str:
    return subprocess.run(["tmux", "-L", SOCKET, *args], check=True, capture_output=True,
                          text=True).stdout


def screen(session: str) -> str:
    return tmux("capture-pane", "-p", "-t", session)


def field(session: str, label: str) -> tuple[int, str]:
    """The screen row of the list field labelled `label`, and the value it shows."""
    lines = screen(session).splitlines()
    index = next(i for i, line in enumerate(lines) if f"{label} list of str" in line)
    return index, (lines[index].split("list of str")[1].split() or [""])[0]


def type_into(session: str, label: str, keys: list[str], text: str) -> None:
    """Move focus to the field labelled `label` with `keys`, then replace its text.

    A key sent while the app is still handling the Tab before it goes to the widget that
    had focus, so each step waits for what it changes: the terminal's cursor moves into
    the field (it has focus, its text selected), then the field shows `text`.
    """
    for key in keys:
        tmux("send-keys", "-t", session, key)
    deadline = time.monotonic() + 60
    while int(tmux("display", "-p", "-t", session, "#{cursor_y}")) != field(session, label)[0]:
        assert time.monotonic() < deadline, f"the {label!r} field never took focus"
        time.sleep(0.1)
    tmux("send-keys", "-t", session, "-l", text)  # typing replaces the selected text
    while field(session, label)[1] != text:
        assert time.monotonic() < deadline, f"{label!r} never showed {text!r}:\n{screen(session)}"
        time.sleep(0.1)


def alive(session: str) -> bool:
    return subprocess.run(["tmux", "-L", SOCKET, "has-session", "-t", session],
                          capture_output=True).returncode == 0


def wait_for(session: str, text: str, timeout: float) -> str:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        shown = screen(session)
        if text in shown:
            return shown
        time.sleep(0.3)
    raise AssertionError(f"{text!r} never appeared; the screen shows:\n{screen(session)}")


def test_hri_tui_runs_a_scenario_in_a_real_terminal(tmp_path: Path):
    session = f"hri-test-{uuid.uuid4().hex[:8]}"
    runs = tmp_path / "runs"
    env = f"MUJOCO_GL=egl OMP_NUM_THREADS=1 HRI_RUNS_DIR={runs}"
    tmux("new-session", "-d", "-s", session, "-x", "100", "-y", "30",
         f"cd {os.getcwd()} && env {env} {HRI} tui robot-gallery")
    try:
        # a detached session's first window may start at the 80×24 default size
        subprocess.run(["tmux", "-L", SOCKET, "resize-window", "-t", session, "-x", "100",
                        "-y", "30"], capture_output=True)
        wait_for(session, "robots list", timeout=60)  # the Configure form painted
        type_into(session, "robots", ["Tab"] * 3, "uhand")
        type_into(session, "engines", ["Tab"], "mujoco")
        tmux("send-keys", "-t", session, "C-r")
        wait_for(session, "robot-gallery — ok", timeout=180)
        shown = wait_for(session, "tracking_rms_deg", timeout=10)  # the finished table
        row = next(line for line in shown.splitlines() if "uhand" in line)
        assert "mujoco" in row
        (run_dir,) = runs.iterdir()
        assert (run_dir / "results.json").is_file()
        tmux("send-keys", "-t", session, "q")
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and alive(session):
            time.sleep(0.2)
        assert not alive(session), "q did not quit the app"
    finally:
        subprocess.run(["tmux", "-L", SOCKET, "kill-server"], capture_output=True)


def _descendants(pid: int) -> list[int]:
    found, todo = [], [pid]
    while todo:
        here = todo.pop()
        for task in Path(f"/proc/{here}/task").glob("*/children"):
            kids = [int(k) for k in task.read_text().split()]
            found += kids
            todo += kids
    return found


def _running(pid: int) -> bool:
    status = Path(f"/proc/{pid}/status")
    try:
        return "\nState:\tZ" not in status.read_text()
    except OSError:  # gone
        return False


def test_hri_tui_quits_when_its_terminal_hangs_up(tmp_path: Path):
    """Closing the terminal ends the app even when the hang-up signal does not reach it
    (`make tui`: make takes it; here a shell that ignores it, as its child then does),
    instead of leaving it reading end-of-file in a loop on one core."""
    socket = f"hri-hup-{uuid.uuid4().hex[:8]}"
    env = f"MUJOCO_GL=egl OMP_NUM_THREADS=1 HRI_RUNS_DIR={tmp_path / 'runs'}"
    run = ["tmux", "-L", socket]
    subprocess.run([*run, "new-session", "-d", "-s", "hup", "-x", "100", "-y", "30",
                    f"sh -c 'trap \"\" HUP; cd {os.getcwd()} && env {env} {HRI} tui; true'"],
                   check=True)
    try:
        shell = int(subprocess.run([*run, "list-panes", "-t", "hup", "-F", "#{pane_pid}"],
                                   check=True, capture_output=True, text=True).stdout)
        deadline = time.monotonic() + 60
        while "Scenarios" not in subprocess.run([*run, "capture-pane", "-p", "-t", "hup"],
                                                capture_output=True, text=True).stdout:
            assert time.monotonic() < deadline, "the home screen never painted"
            time.sleep(0.3)
        (app,) = [p for p in _descendants(shell) if b"tui" in Path(
            f"/proc/{p}/cmdline").read_bytes()]
    finally:
        subprocess.run([*run, "kill-server"], capture_output=True)  # the terminal hangs up
    deadline = time.monotonic() + 20
    while _running(app) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not _running(app), "the app outlived its terminal"
