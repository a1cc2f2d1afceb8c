"""interference: the updating module (Algorithm 1) against three disturbances — Table 2.

The test subjects' windows are disturbed three ways: the armband rotated by one
electrode (the sEMG channels rolled by one), new electrode gains (each channel times
exp(N(0, 1))), and a very different newcomer recorded afresh. Each disturbed recording
is split in time: its first half streams, in a shuffled order, through the updating
module around the ensemble trained for Table 1 (shared key `ensemble`), which keeps the
windows whose sEMG label disagrees with the vision label and, past `eta` of them,
retrains the DCNN (`update_mode`, `finetune_epochs`); the second half measures the DCNN
and the ensemble before and after. The `emg_baseline` (shared key `emg_baseline`) meets
the same streams, labelled the same way, with a stream order of its own
(`baseline.baseline_update`). The retraining depends on the fitted ensemble, so it runs
in the run's own process once the batch is done.

Reports table `interference` (one row per disturbance: clean, interfered and updated
accuracy of the DCNN and the baseline, the ensemble's, windows kept, retrainings),
table `table2` (the paper's Table 2 after updating, armband rotation) and the metrics
`<emg>.accuracy.interfered` and `<emg>.accuracy.updated`. Draws the gains, the newcomer
and the streams' order from the run's generator.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from performers.rps import make_subject
from scenarios.events import Events
from scenarios.protocols import Step
from scenarios.result import Result
from scenarios.rps_match.baseline import baseline_update, emg_windows
from scenarios.rps_match.config import (
    RPSMatchConfig,
    emg_model,
    fusion_model,
    kalman,
    model_keys,
    update_settings,
)
from scenarios.rps_match.recognition import (
    interferences,
    subject_windows,
    table2,
    update_experiment,
)
from scenarios.rps_match.run_data import RPSData
from scenarios.rps_match.shared import (
    BASELINE,
    ENSEMBLE,
    RPSProtocol,
    scaled_fit,
    scratch_rng,
)

KEPT = {"emg": 0.07, "emg_baseline": 0.25}
"""The share of a stream's windows each model's updating module keeps, as measured on
the standard preset: `--plan` counts this share of a stream over η + 1 retrainings (at
least one), each on about half the stream and as many old windows."""


class Interference(RPSProtocol):
    name = "interference"
    help = ("Table 2: armband rotation, new electrode gains and a newcomer; the updating "
            "module retrains the DCNN (and the emg_baseline) from the disagreeing windows")
    tables = ("interference", "table2")
    reads = frozenset({"subjects"})
    checks = ("emg_baseline",)
    uses = (ENSEMBLE, BASELINE)

    def report(self, config: RPSMatchConfig, data: RPSData, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        ensemble, baseline = trained[ENSEMBLE].model, trained[BASELINE].model
        train, test = data.train, data.test
        emg, base = model_keys(config)
        base_rng = np.random.default_rng([config.seed, 2])  # the baseline's: others' stay
        settings = update_settings(config)
        n_people = config.train_subjects + config.test_subjects
        rows = []
        for name, disturbed in interferences(test, n_people, config.seconds, kalman(config),
                                             data.rng).items():
            events.check_cancelled()
            row, module, later = update_experiment(name, ensemble, train, test, disturbed,
                                                   settings, data.rng)
            row.update(baseline_update(base, baseline, ensemble, train, test, disturbed,
                                       settings, base_rng))
            rows.append(row)
            events.table("interference", rows)
            if name.startswith("armband"):
                result.metrics[f"{emg}.accuracy.interfered"] = row["dcnn.interfered"]
                result.metrics[f"{emg}.accuracy.updated"] = row["dcnn.updated"]
                result.tables["table2"] = table2(row, module, later)
                events.table("table2", result.tables["table2"])
        result.tables["interference"] = rows

    def steps(self, config: RPSMatchConfig, data: RPSData) -> list[Step]:
        """The newcomer's recording, then each model's retrainings for the three
        disturbances: the DCNN's fine-tuning (`finetune_epochs`) on the stream so far —
        about half of it — and as many old windows (with `update_mode = "scratch"`, a
        fit afresh on old ∪ stream), the baseline's fit afresh on old ∪ stream."""
        fusion = fusion_model(config)
        stream = data.test.take(data.test.position < 0.5)
        _, s_stream = fusion.split(stream.X)
        _, s_old = fusion.split(data.train.X)
        n_people = config.train_subjects + config.test_subjects

        def newcomer() -> None:
            rng = scratch_rng()
            subject_windows([make_subject(n_people + 1, rng, variability=3.0)],
                            config.seconds, kalman(config), rng)

        k = len(s_stream) // 2
        if config.update_mode == "finetune":
            X = np.concatenate([s_stream[:k], s_old[:k]])
            y = np.concatenate([stream.y[:k], data.train.y[:k]])
            epochs = config.finetune_epochs
        else:
            X = np.concatenate([s_old, s_stream])
            y = np.concatenate([data.train.y, stream.y])
            epochs = None
        dcnn, dcnn_units, dcnn_unit = scaled_fit(lambda: emg_model(config), len(y),
                                                 lambda m, i: m.fit(X[i], y[i]), epochs)
        old = np.concatenate([emg_windows(fusion, data.train), emg_windows(fusion, stream)])
        both = np.concatenate([data.train.y, stream.y])
        base, base_units, base_unit = scaled_fit(
            lambda: config.emg_baseline.build(seed=config.seed), len(both),
            lambda m, i: m.fit(old[i], both[i]))
        return [*super().steps(config, data), Step("record the newcomer", 1, newcomer,
                                                   "subject"),
                Step("retrain the DCNN (Algorithm 1)",
                     3 * self._retrains(config, "emg", len(stream.y)) * dcnn_units, dcnn,
                     dcnn_unit, epochs=epochs or 0),
                Step("retrain the emg_baseline",
                     3 * self._retrains(config, "emg_baseline", len(stream.y)) * base_units,
                     base, base_unit)]

    @staticmethod
    def _retrains(config: RPSMatchConfig, model: str, stream: int) -> float:
        return float(max(1, int(KEPT[model] * stream / (config.eta + 1))))


PROTOCOL = Interference()
