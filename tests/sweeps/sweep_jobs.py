"""Module-level jobs for the executor tests (workers import them by name)."""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

from executors import job_events


def square(x: int) -> int:
    return x * x


def report_progress(steps: int) -> int:
    events = job_events()
    events.log("hello from the worker")
    for i in range(steps):
        events.progress(i + 1, steps, f"step {i + 1}")
    return os.getpid()


def fail(message: str) -> None:
    raise ValueError(message)


def die_once(marker: str, value: int) -> int:
    """Kills its own worker process mid-job the first time it runs, returns `value` after.

    The pause lets the worker's "started" message leave first, as in a real mid-cell death.
    """
    path = Path(marker)
    if not path.exists():
        path.write_text("died")
        time.sleep(0.5)
        os.kill(os.getpid(), signal.SIGKILL)
    return value


def die_always() -> None:
    time.sleep(0.2)
    os.kill(os.getpid(), signal.SIGKILL)


def fit_fold(held_out: int, seed: int) -> dict:
    """A leave-one-class-out fold in miniature: the real TripletCNN, tiny data and budget.

    Returns the weights and the loss history as numpy arrays, to compare bit for bit.
    """
    import numpy as np

    from recognizers.triplet_cnn import TripletCNN

    rng = np.random.default_rng(seed)
    classes = 5
    prototypes = rng.normal(size=(classes, 12, 50)).astype(np.float32)
    X = np.concatenate([p + 0.3 * rng.normal(size=(6, 12, 50)) for p in prototypes])
    y = np.repeat([f"sign{c}" for c in range(classes)], 6)
    keep = y != f"sign{held_out}"
    model = TripletCNN(width=2, embedding_dim=8, batch_size=16, max_epochs=3,
                       learning_rate=0.05, seed=seed)
    events = job_events()
    model.fit(X[keep], y[keep], progress=lambda e, t, _: events.progress(e, t, "epoch"),
              cancelled=events.check_cancelled)
    weights = {k: v.detach().numpy().copy() for k, v in model.model_.state_dict().items()}
    return {"weights": weights, "val_loss": np.array(model.history_["val_loss"])}


WARMED: list[int] = []


def warm_up() -> None:
    """Called by `executors.jobs.preload` when a worker prestarts with this module."""
    WARMED.append(os.getpid())


def warmed_here() -> bool:
    return os.getpid() in WARMED


SEEN_BY_SUBMITTER: list[str] = []


def progress_seen_while_running(steps: int) -> int:
    """Reports `steps` progress events, then says how many the submitter had seen."""
    events = job_events()
    for i in range(steps):
        events.progress(i + 1, steps, f"step {i + 1}")
    return len(SEEN_BY_SUBMITTER)


RAN: list[int] = []


def note_run(x: int) -> int:
    RAN.append(x)
    return x
