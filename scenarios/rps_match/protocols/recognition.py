"""recognition: Table 1 — the ensemble and its members on new people (paper §5).

The subjects (`train_subjects` synthetic people holding each gesture for `seconds`, or
the `recordings` folder) are cut into fused windows: 15 Kalman-filtered Leap finger
angles beside 100 samples of 8-channel Myo sEMG. It trains, as jobs of the run's batch,
the `fusion` ensemble (shared key `ensemble`: the `vision` member — the paper's k-NN —
on the fully tracked windows' angles, the `emg` member — the DCNN — on the raw sEMG, each
timed) and beside it the `emg_baseline` on the sEMG alone (shared key `emg_baseline`).
Interference, occlusion, leap-eval and the robot use the same fitted ensemble.

Scoring: each model's accuracy and testing time on the `test_subjects` new people.
Reports table `table1` (Ensemble, k-NN, DCNN and the baseline's row, the paper's figures
beside), the metrics `ensemble.accuracy`, `knn.accuracy`, `<emg>.accuracy` and
`<baseline>.accuracy` (`config.model_keys`: `dcnn`, `lda` by default), and the DCNN's
weights as the run's model `<emg>`. It draws nothing from the run's generator.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from scenarios.events import Events
from scenarios.result import Result
from scenarios.rps_match.baseline import baseline_row
from scenarios.rps_match.config import RPSMatchConfig, model_keys
from scenarios.rps_match.recognition import table1
from scenarios.rps_match.run_data import RPSData
from scenarios.rps_match.shared import BASELINE, ENSEMBLE, RPSProtocol


class Recognition(RPSProtocol):
    name = "recognition"
    help = ("Table 1: the Leap k-NN, the sEMG DCNN, their ensemble and the emg_baseline, "
            "trained on the training subjects, tested on new ones")
    tables = ("table1",)
    reads = frozenset({"subjects"})
    checks = ("emg_baseline",)
    uses = (ENSEMBLE, BASELINE)

    def report(self, config: RPSMatchConfig, data: RPSData, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        ensemble = trained[ENSEMBLE]
        rows = table1(ensemble, data.test)
        rows.append(baseline_row(config.emg_baseline, trained[BASELINE], ensemble.model,
                                 data.test))
        result.tables["table1"] = rows
        events.table("table1", rows)
        (emg, _), (base, _) = model_keys(config).items()
        for row, key in zip(rows, ("ensemble", "knn", emg, base), strict=True):
            result.metrics[f"{key}.accuracy"] = row["accuracy"]
        if hasattr(ensemble.model.emg_, "state_dict"):  # a torch member: keep its weights
            result.models[emg] = ensemble.model.emg_.state_dict()


PROTOCOL = Recognition()
