"""The Roshambo tables (the protocol roshambo): `emg` and `emg_baseline` on real Myo data.

Tables `roshambo_loso` (per held-out person), `roshambo_calibration` (per person),
`roshambo_calibration_curve` (+ figure `roshambo_calibration`) and
`roshambo_interference` (rotation, gains, new person); the protocols are in `roshambo`
and `roshambo_interference`.

Metric names say which model, not which field: `roshambo.<model>.…` with the key of
`config.model_keys` (`dcnn` for `emg-cnn`, `lda` for `emg-td-lda`, else the name).
"""

from __future__ import annotations

import numpy as np

from common.errors import UserError
from scenarios.components import Component
from scenarios.events import Events, Figure
from scenarios.result import Result
from scenarios.rps_match.config import RPSMatchConfig, model_keys, update_settings
from scenarios.rps_match.roshambo import EmgWindows, Fits, curve_rows, person_protocols
from scenarios.rps_match.roshambo_interference import ROTATION, interference_rows


def check_emg_classifier(component: Component, field: str, seed: int) -> None:
    """Refuse, in one line, a recognizer that cannot fit and predict `[n, 8, samples]`
    sEMG windows — what the protocols feed it (tried on 12 random ones: cheap;
    a classifier of flat feature rows, e.g. `angle-knn`, refuses 3-D input)."""
    rng = np.random.default_rng(seed)
    X = np.round(rng.normal(0.0, 20.0, (12, 8, 100))).astype(np.float32)
    y = np.repeat(np.array(["rock", "paper", "scissors"]), 4)
    try:
        component.build(seed=seed).fit(X, y).predict(X)
    except Exception as exc:  # whatever a non-EMG model raises on these rows
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise UserError(f"field {field!r}: {component.name!r} is not an sEMG classifier "
                        f"(fitting 8-channel windows failed: {first})") from None


def _publish(name: str, rows: list[dict], events: Events, result: Result) -> None:
    result.tables[name] = rows
    events.table(name, rows)


def _calibration(keys: dict[str, Component], calibration: list[dict],
                 curve: dict[str, dict[int, list[float]]], events: Events,
                 result: Result) -> None:
    """The calibration table, its curve (table and figure) and metrics."""
    _publish("roshambo_calibration", calibration, events, result)
    points = curve_rows(curve, calibration)
    _publish("roshambo_calibration_curve", points, events, result)
    figure = Figure.lines(
        "new person: accuracy on later sessions against calibration windows",
        {f"{key} ({keys[key].name})": ([p["windows_per_gesture"] for p in points],
                                       [p[key] for p in points]) for key in keys},
        "calibration windows per gesture (first session)", "accuracy")
    result.figures["roshambo_calibration"] = figure
    events.figure("roshambo_calibration", figure)
    for key in keys:
        for kind in ("uncalibrated", "calibrated"):
            result.metrics[f"roshambo.{key}.{kind}_accuracy"] = float(
                np.mean([r[f"{key}.{kind}"] for r in calibration]))


def roshambo_stage(config: RPSMatchConfig, data: EmgWindows, events: Events,
                   rng: np.random.Generator, result: Result, fits: Fits | None = None
                   ) -> None:
    """Every protocol for both models (fitted beforehand in `fits`, or here); tables and
    metrics as soon as each exists."""
    tick = events.check_cancelled
    keys = model_keys(config)
    models = {key: (lambda c=c: c.build(seed=config.seed)) for key, c in keys.items()}
    events.log(f"roshambo: {len(data.y)} pure gesture windows from "
               f"{len(np.unique(data.subject))} subjects; models "
               + ", ".join(f"{k} = {c.name}" for k, c in keys.items()))
    loso, calibration, curve = person_protocols(data, models, rng, tick, fits)
    _publish("roshambo_loso", loso, events, result)
    for key in keys:
        result.metrics[f"roshambo.{key}.loso_accuracy"] = float(np.mean([r[key]
                                                                         for r in loso]))
        if f"{key}.not_adapted" in loso[0]:  # transductive AdaBN above; this one is not
            result.metrics[f"roshambo.{key}.loso_accuracy.not_adapted"] = float(
                np.mean([r[f"{key}.not_adapted"] for r in loso]))
    if calibration:
        _calibration(keys, calibration, curve, events, result)
    else:
        events.log("roshambo: nobody has two sessions, so no calibration protocol")

    if len(np.unique(data.session)) < 2:
        events.log("roshambo: one session only, so no interference protocol")
        return
    settings = update_settings(config)
    rows = interference_rows(data, models, settings, rng, tick, fits)
    _publish("roshambo_interference", rows, events, result)
    rotation = next(r for r in rows if r["interference"] == ROTATION)
    for key in keys:
        for column in ("clean", "interfered", "updated"):
            result.metrics[f"roshambo.{key}.accuracy.{column}"] = rotation[f"{key}.{column}"]
