"""roshambo: the sEMG models on real Myo recordings, as a new Myo user meets them.

The Roshambo sessions (`data_dir`/roshambo, or `HRI_DATA_DIR`) are cut into pure
gesture windows of 100 samples every 50. Both sEMG models (`emg`, the DCNN, and
`emg_baseline`) are fitted, as jobs of the run's batch, once per held-out person on the
others' windows (leave-one-subject-out and calibration share that fit) and, with two
sessions or more, once on every session before the last (armband rotation and gains)
and once per new person on the others' earlier sessions (`roshambo.loso_fits`,
`roshambo_interference.interference_fits`). Then, in the run's own process: each held-out
person is scored (adapted to their unlabelled windows where the model can `adapt`),
calibrated with 1, 2, 5, 10 windows per gesture and their whole first session and
tested on their later sessions; each disturbance streams the last session's first half
through the updating module and measures its second half (`roshambo`,
`roshambo_interference` module docs).

Turned on by `emg_dataset = "roshambo"` (off otherwise); refused on a folder of fewer
than two people. Reports tables `roshambo_loso`, `roshambo_calibration`,
`roshambo_calibration_curve` (+ figure `roshambo_calibration`) and
`roshambo_interference`, and the metrics `roshambo.<model>.…` (`roshambo_stage`). Draws
the calibration windows, the gains and the streams' order from the run's generator.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from executors import Job
from scenarios.events import Events
from scenarios.protocols import Step, Training
from scenarios.result import Result
from scenarios.rps_match.config import RPSMatchConfig, model_keys, update_settings
from scenarios.rps_match.roshambo import (
    EmgWindows,
    calibration_draws,
    calibration_scores,
    fit_job,
    fitted,
    loso_fits,
    person_split,
)
from scenarios.rps_match.roshambo_interference import interference_fits, scale
from scenarios.rps_match.roshambo_interference import update_scores as updated_scores
from scenarios.rps_match.roshambo_stage import roshambo_stage
from scenarios.rps_match.run_data import RPSData, too_few_people
from scenarios.rps_match.shared import (
    DCNN_S_PER_WINDOW_EPOCH,
    RPSProtocol,
    epochs_of,
    scaled_fit,
    scratch_rng,
)


def _fits(data: EmgWindows) -> list[tuple[tuple, EmgWindows, bool]]:
    return loso_fits(data) + interference_fits(data)


def _key(fit: tuple, model: str) -> str:
    return "roshambo." + ".".join(map(str, fit)) + f".{model}"


class Roshambo(RPSProtocol):
    name = "roshambo"
    help = ("real Myo sEMG (Roshambo): leave-one-subject-out, a new person's calibration, "
            "interference and the updating module for emg and emg_baseline (on with "
            "emg_dataset=roshambo)")
    tables = ("roshambo_loso", "roshambo_calibration", "roshambo_calibration_curve",
              "roshambo_interference")
    reads = frozenset({"roshambo"})
    checks = ("emg", "emg_baseline")

    def off(self, config: RPSMatchConfig) -> str:
        if config.emg_dataset == "roshambo":
            return ""
        return "emg_dataset is synthetic (set emg_dataset=roshambo, or --preset roshambo)"

    def missing(self, config: RPSMatchConfig, data: RPSData) -> str:
        return too_few_people(data)

    def trains(self, config: RPSMatchConfig, data: RPSData) -> list[Training]:
        out = []
        for key, component in model_keys(config).items():
            epochs = epochs_of(component.build(seed=config.seed))
            out += [Training(_key(fit, key), Job(fit_job, (component, config.seed, windows,
                                                           per_session), _key(fit, key)),
                             weight=DCNN_S_PER_WINDOW_EPOCH * len(windows.y) * epochs)
                    for fit, windows, per_session in _fits(data.roshambo)]
        return out

    def report(self, config: RPSMatchConfig, data: RPSData, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        fits = {(*fit, key): trained[_key(fit, key)] for key in model_keys(config)
                for fit, _, _ in _fits(data.roshambo)}
        roshambo_stage(config, data.roshambo, events, data.rng, result, fits)

    def steps(self, config: RPSMatchConfig, data: RPSData) -> list[Step]:
        """Each model's fits (`scaled_fit` on the first person's), then in the run's
        process a person's calibration and a disturbance's updating (new gains: about
        the retrainings of the average disturbance), timed with the first person's model
        fitted whole beforehand (untimed; it also pays what a process's first fit pays
        once)."""
        fits, updating = _fits(data.roshambo), interference_fits(data.roshambo)
        _, train, _ = fits[0]
        people = len(np.unique(data.roshambo.subject))
        out = []
        for key, component in model_keys(config).items():
            model = fitted(component.build(seed=config.seed), train)  # untimed

            def make(c: Any = component) -> Any:
                return c.build(seed=config.seed)

            fit, units, unit = scaled_fit(make, len(train.y),
                                          lambda m, i: fitted(m, train.take(i)))
            out += [Step(f"fit {key} (per person, per disturbance)", units, fit, unit,
                         jobs=len(fits), epochs=make().get_params().get("epochs", 0)),
                    Step(f"calibrate {key} to a new person", people,
                         self._calibration(data.roshambo, model), "person")]
            if updating:  # rotation, gains, each new person
                out.append(Step(f"update {key} (Algorithm 1)", len(updating) + 1,
                                self._update(config, data.roshambo, updating[0][1], model),
                                "disturbance"))
        return out

    @staticmethod
    def _calibration(data: EmgWindows, model: Any) -> Any:
        train, _, first, later = person_split(data, np.unique(data.subject)[0])
        draws = calibration_draws(first, scratch_rng())
        return lambda: calibration_scores(model, train, first, later, draws)

    @staticmethod
    def _update(config: RPSMatchConfig, data: EmgWindows, train: EmgWindows,
                model: Any) -> Any:
        test = data.take(data.session == data.session.max())
        stream, later = test.take(test.position < 0.5), test.take(test.position >= 0.5)
        gains = np.exp(scratch_rng().normal(0.0, 1.0, data.emg.shape[1]))
        return lambda: updated_scores(model, train, later, scale(stream, gains),
                                      scale(later, gains), update_settings(config),
                                      scratch_rng())


PROTOCOL = Roshambo()
