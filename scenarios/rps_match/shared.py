"""What rps-match's protocols have in common: their base class and the two trainings
several of them share.

`RPSProtocol` adds to `scenarios.protocols.Protocol` what the data reader needs to know
(`reads`: the parts of `run_data.RPSData`; `checks`: the sEMG model fields tried before
any work; `jobs`: whether it trains as jobs at all) and which shared trainings a
protocol uses (`uses`).

The shared trainings, by key (one training, run once, whichever protocols ask for it):

- `ensemble` — the `fusion` ensemble of `vision` and `emg` fitted on the training
  subjects (`recognition.ensemble_job`): Table 1 scores it, interference updates it,
  occlusion, leap-eval and the robot read gestures with it;
- `emg_baseline` — the `emg_baseline` fitted on their sEMG (`baseline.baseline_job`):
  Table 1 and the interference table score it beside the DCNN.

Their `--plan` steps are listed by the first selected protocol that uses them
(`owner`), so a plan counts each training once.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from executors import Job
from scenarios import protocols as registry
from scenarios.protocols import Protocol, Step, Training
from scenarios.rps_match.baseline import baseline_job, emg_windows
from scenarios.rps_match.config import RPSMatchConfig, emg_model, fusion_model
from scenarios.rps_match.recognition import ensemble_job
from scenarios.rps_match.run_data import SCENARIO_NAME, RPSData

ENSEMBLE = "ensemble"
BASELINE = "emg_baseline"
SAMPLE_WINDOWS = 512
SAMPLE_EPOCHS = 3
"""What `--plan` times of a fit: this many epochs on this many windows (`scaled_fit`)."""
DCNN_S_PER_WINDOW_EPOCH = 4e-4
"""Rough seconds of one DCNN epoch per window here: orders the batch, heaviest first."""


class RPSProtocol(Protocol):
    """A protocol of rps-match (see the module doc for `reads`, `checks`, `uses`)."""

    reads: frozenset[str] = frozenset()
    checks: tuple[str, ...] = ()
    uses: tuple[str, ...] = ()
    jobs: bool = True
    """False for a protocol that never trains as a job (the reader need not start the
    executor's workers for it)."""

    def trains(self, config: RPSMatchConfig, data: RPSData) -> list[Training]:
        """The shared trainings this protocol uses (`uses`), as jobs; a protocol with
        trainings of its own adds them."""
        return [SHARED[key][0](config, data) for key in self.uses]

    def steps(self, config: RPSMatchConfig, data: RPSData) -> list[Step]:
        """The `--plan` steps of the shared trainings this protocol is the owner of; a
        protocol with work of its own adds its steps after them."""
        return [step for key in self.uses if owner(config, key) == self.name
                for step in SHARED[key][1](config, data)]


def owner(config: RPSMatchConfig, key: str) -> str:
    """The first selected protocol that uses the shared training `key`."""
    for protocol in registry.selected(SCENARIO_NAME, config):
        if key in getattr(protocol, "uses", ()):
            return protocol.name
    return ""


def _ensemble_training(config: RPSMatchConfig, data: RPSData) -> Training:
    return Training(ENSEMBLE, Job(ensemble_job, (config, data.train), "ensemble"),
                    weight=DCNN_S_PER_WINDOW_EPOCH * len(data.train.y)
                    * epochs_of(emg_model(config)))


def _baseline_training(config: RPSMatchConfig, data: RPSData) -> Training:
    return Training(BASELINE, Job(baseline_job, (config, data.train), "emg_baseline"),
                    weight=DCNN_S_PER_WINDOW_EPOCH * len(data.train.y))


def epochs_of(model: Any) -> int:
    """A model's training epochs (1 for one that does not train by epochs)."""
    return int(model.get_params().get("epochs", 1) or 1)


def few_epochs(model: Any) -> Any:
    """`model` set to train for `SAMPLE_EPOCHS` epochs (at most its own), where it trains
    by epochs."""
    if "epochs" not in model.get_params():
        return model
    return model.set_params(epochs=min(SAMPLE_EPOCHS, epochs_of(model)))


def spread(n: int, k: int = SAMPLE_WINDOWS) -> np.ndarray:
    """`k` indices spread over `n` windows (so every gesture and person is among them)."""
    return np.unique(np.linspace(0, n - 1, min(k, n)).astype(int))


def scaled_fit(make: Callable[[], Any], n: int, fit: Callable[[Any, np.ndarray], Any],
               epochs: int | None = None) -> tuple[Callable[[], Any], float, str]:
    """A `--plan` sample, how many of it a whole fit is and what it is called: a new
    model (`make`) fitted
    (`fit(model, indices)`) for a few epochs (`few_epochs`) on `SAMPLE_WINDOWS` of the `n`
    windows — a fit's time grows with windows × epochs (`epochs`, default the model's
    own), and a few epochs share its fixed costs as a whole fit does. A sample that short
    is timed twice and the faster taken, so a burst of the machine's other work weighs
    on it less."""
    idx = spread(n)
    whole, few = (epochs or epochs_of(make())) * n, epochs_of(few_epochs(make()))
    unit = (f"{few} epochs of " if few > 1 else "a fit on ") + f"{len(idx)} windows"
    return (lambda: fit(few_epochs(make()), idx)), whole / (len(idx) * few), unit


def _ensemble_steps(config: RPSMatchConfig, data: RPSData) -> list[Step]:
    """The ensemble's fit, timed as its EMG member's (the k-NN's fit beside it is a few
    milliseconds)."""
    _, emg = fusion_model(config).split(data.train.X)
    y = data.train.y
    sample, units, unit = scaled_fit(lambda: emg_model(config), len(y),
                                     lambda m, i: m.fit(emg[i], y[i]))
    return [Step("fit the ensemble's emg member (DCNN)", units, sample, unit, jobs=1,
                 epochs=epochs_of(emg_model(config)))]


def _baseline_steps(config: RPSMatchConfig, data: RPSData) -> list[Step]:
    windows, y = emg_windows(fusion_model(config), data.train), data.train.y
    sample, units, unit = scaled_fit(lambda: config.emg_baseline.build(seed=config.seed),
                                     len(y), lambda m, i: m.fit(windows[i], y[i]))
    return [Step("fit the emg_baseline", units, sample, unit, jobs=1)]


SHARED: dict[str, tuple[Callable[[RPSMatchConfig, RPSData], Training],
                        Callable[[RPSMatchConfig, RPSData], list[Step]]]] = {
    ENSEMBLE: (_ensemble_training, _ensemble_steps),
    BASELINE: (_baseline_training, _baseline_steps),
}


def scratch_rng() -> np.random.Generator:
    """A generator for `--plan` samples: timing a step never draws from the run's."""
    return np.random.default_rng(0)
