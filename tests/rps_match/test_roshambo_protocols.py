"""The Myo-user protocols: leave-one-subject-out, a new person's calibration (and its
curve), interference with the updating module — on small synthetic arrays, then once end
to end on Roshambo 01–05."""

from __future__ import annotations

import numpy as np
import pytest
import torch

import scenarios
from common.errors import UserError
from recognizers.nearest_mean import NearestMeanClassifier
from scenarios.events import Recorder
from scenarios.rps_match.config import UpdateSettings, model_keys
from scenarios.rps_match.roshambo import (
    WHOLE,
    EmgWindows,
    adapted,
    calibrated,
    curve_rows,
    fit_job,
    fitted,
    loso_fits,
    per_gesture,
    person_protocols,
)
from scenarios.rps_match.roshambo_interference import (
    GAINS,
    NEW_PERSON,
    ROTATION,
    interference_fits,
    interference_rows,
)

torch.set_num_threads(1)
GESTURES = np.array(["paper", "rock", "scissors"])


def people(n_subjects: int = 3, per_session: int = 12, size: int = 10, noise: float = 6.0,
           seed: int = 0) -> EmgWindows:
    """Every person has their own amplitude pattern per gesture: nothing learnt on the
    others carries over, a few of their own windows tell the gestures apart."""
    rng = np.random.default_rng(seed)
    parts = []
    for subject in range(1, n_subjects + 1):
        patterns = rng.uniform(0.0, 20.0, (3, 8))
        for session in (1, 2, 3):
            k = np.tile(np.arange(3), per_session)
            emg = patterns[k][:, :, None] + rng.normal(0.0, noise, (len(k), 8, size))
            n = len(k)
            parts.append((emg.astype(np.float32), GESTURES[k], np.full(n, subject),
                          np.full(n, session), np.arange(n) / (n - 1)))
    return EmgWindows(*(np.concatenate([p[i] for p in parts]) for i in range(5)))


def _flat(X: np.ndarray) -> np.ndarray:
    return X.reshape(len(X), -1)


class WindowMeans(NearestMeanClassifier):
    """Nearest mean over `[n, 8, samples]` windows (flattened): a small sEMG classifier."""

    def fit(self, X: np.ndarray, y: np.ndarray) -> WindowMeans:
        return super().fit(_flat(X), y)

    def predict(self, X: np.ndarray) -> np.ndarray:
        return super().predict(_flat(X))


class OwnMeans(WindowMeans):
    """Calibrated, it keeps only the new person's class means."""

    def calibrate(self, X: np.ndarray, y: np.ndarray) -> OwnMeans:
        self.means_ = np.stack([_flat(X)[y == c].mean(axis=0) for c in self.classes_])
        return self


class Adapting(WindowMeans):
    """Records the unlabelled windows it was adapted to."""

    def adapt(self, X: np.ndarray) -> Adapting:
        self.adapted_to_ = X
        return self


class Grouped(WindowMeans):
    """Records the groups its `fit` was given."""

    def fit(self, X: np.ndarray, y: np.ndarray, groups: np.ndarray | None = None) -> Grouped:
        self.groups_ = groups
        return super().fit(X, y)


def test_a_fit_that_takes_groups_gets_every_person_or_session_apart():
    data = people(n_subjects=2)
    model = fitted(Grouped(), data, per_session=True)
    pairs = set(zip(data.subject, data.session, strict=True))
    assert len(np.unique(model.groups_)) == len(pairs) == 6
    np.testing.assert_array_equal(fitted(Grouped(), data).groups_, data.subject)
    assert fitted(WindowMeans(), data).means_.shape == (3, 80)  # no groups: plain fit


def test_per_gesture_draws_k_of_every_gesture():
    y = np.array(["rock"] * 5 + ["paper"] * 2 + ["scissors"] * 4)
    idx = per_gesture(y, 3, np.random.default_rng(0))
    assert sorted(np.unique(y[idx], return_counts=True)[1]) == [2, 3, 3]  # paper has 2


def test_the_calibration_curve_rises_with_windows():
    data = people()
    loso, calibration, curve = person_protocols(data, {"own": OwnMeans},
                                                np.random.default_rng(0))
    assert [r["held_out_subject"] for r in loso] == [1, 2, 3]
    points = {p["windows_per_gesture"]: p["own"] for p in curve_rows(curve, calibration)}
    assert list(points) == [0, 1, 2, 5, 10, 12.0]  # the whole first session: 12 each
    assert points[0] < 0.6  # the others' means do not fit a new person
    assert points[0] < points[1] < points[10] and points[5] >= points[1]
    assert points[12.0] > 0.9
    assert all(r["own.calibrated"] > r["own.uncalibrated"] for r in calibration)


def test_a_model_without_calibrate_is_refitted_on_training_and_calibration_windows():
    data = people()
    train, first = data.take(data.subject != 1), data.take((data.subject == 1)
                                                           & (data.session == 1))
    model = WindowMeans().fit(train.emg, train.y)
    before = model.means_.copy()
    out = calibrated(model, first, train)
    union = WindowMeans().fit(np.concatenate([train.emg, first.emg]),
                                        np.concatenate([train.y, first.y]))
    np.testing.assert_allclose(out.means_, union.means_)
    np.testing.assert_array_equal(model.means_, before)  # the fitted model is untouched
    own = OwnMeans().fit(train.emg, train.y)
    assert not np.allclose(calibrated(own, first, train).means_, union.means_)


def test_adapt_gets_unlabelled_windows_only_when_the_model_has_it():
    data = people(n_subjects=2)
    plain = WindowMeans().fit(data.emg, data.y)
    assert adapted(plain, data.emg) is plain
    model = Adapting().fit(data.emg, data.y)
    out = adapted(model, data.emg[:5])
    assert out is not model and not hasattr(model, "adapted_to_")
    np.testing.assert_array_equal(out.adapted_to_, data.emg[:5])
    loso, _, _ = person_protocols(data, {"a": Adapting}, np.random.default_rng(0))
    assert len(loso) == 2


def test_interference_rows_for_every_model():
    data = people(noise=2.0)
    rows = interference_rows(data, {"nm": WindowMeans, "ad": Adapting},
                             UpdateSettings(eta=5), np.random.default_rng(0))
    assert [r["interference"] for r in rows] == [ROTATION, GAINS, NEW_PERSON]
    rotation, _, newcomer = rows
    assert rotation["nm.clean"] > 0.9 and rotation["nm.interfered"] < 0.7
    assert "ad.adapted" in rotation and "nm.adapted" not in rotation
    assert newcomer["nm.interfered"] < newcomer["nm.clean"]  # nobody's patterns carry over
    assert rotation["nm.retrains"] >= 1  # no partial_fit: updated from scratch


def test_a_person_with_one_session_is_scored_but_not_calibrated():
    data = people()
    data = data.take((data.subject != 1) | (data.session == 1))  # person 1: one session
    loso, calibration, curve = person_protocols(data, {"own": OwnMeans},
                                                np.random.default_rng(0))
    assert [r["held_out_subject"] for r in loso] == [1, 2, 3]
    assert [r["held_out_subject"] for r in calibration] == [2, 3]
    assert all(len(v) == 2 for v in curve["own"].values())
    rows = interference_rows(data, {"nm": WindowMeans}, UpdateSettings(eta=5),
                             np.random.default_rng(0))
    assert [r["interference"] for r in rows] == [ROTATION, GAINS, NEW_PERSON]


class _Maker:
    """A component stand-in for `fit_job`: builds a fresh model, as a config's would."""

    def __init__(self, cls: type) -> None:
        self.cls = cls

    def build(self, seed: int = 0):
        return self.cls()


def test_models_fitted_beforehand_as_jobs_score_as_models_fitted_in_place():
    """The protocol fits every model as a job of the run's batch (`loso_fits`,
    `interference_fits`), then scores them: the same tables as fitting them in place,
    the run's generator drawn alike."""
    data = people(noise=2.0)
    data = data.take((data.subject != 1) | (data.session == 1))
    models = {"nm": WindowMeans, "ad": Adapting}
    plan = loso_fits(data) + interference_fits(data)
    assert [fit for fit, _, _ in plan] == [("loso", 1), ("loso", 2), ("loso", 3), (ROTATION,),
                                           (NEW_PERSON, 1), (NEW_PERSON, 2), (NEW_PERSON, 3)]
    assert interference_fits(data.take(data.session == 1)) == []  # one session: none
    fits = {(*fit, key): fit_job(_Maker(cls), 0, windows, per_session)
            for key, cls in models.items() for fit, windows, per_session in plan}
    settings = UpdateSettings(eta=5)
    for kwargs in ({}, {"fits": fits}):
        rng = np.random.default_rng(0)
        out = (person_protocols(data, models, rng, **kwargs),
               interference_rows(data, models, settings, rng, **kwargs), rng.random())
        if not kwargs:
            in_place = out
    assert out == in_place


def test_one_person_is_refused_in_one_line(tmp_path):
    rng = np.random.default_rng(0)
    np.save(tmp_path / "subject01_session01_emg.npy", rng.integers(-50, 50, (600, 8)))
    np.save(tmp_path / "subject01_session01_ann.npy", np.repeat(["rock", "paper"], 300))
    scenario = scenarios.get("rps-match")
    config = scenario.make_config("roshambo", overrides={"data_dir": str(tmp_path)})
    with pytest.raises(UserError, match="of 1 person; leave-one-subject-out needs two"):
        scenario.run(config, Recorder())


def test_metric_keys_name_the_model_not_the_field():
    scenario = scenarios.get("rps-match")
    assert list(model_keys(scenario.make_config())) == ["dcnn", "lda"]  # the defaults
    config = scenario.make_config(overrides={"emg_baseline": "nearest-mean"})
    assert list(model_keys(config)) == ["dcnn", "nearest-mean"]
    same = scenario.make_config(overrides={"emg_baseline": "emg-cnn"})
    assert list(model_keys(same)) == ["dcnn", "baseline"]


@pytest.mark.parametrize("field", ["emg_baseline", "emg"])
def test_a_model_that_is_not_an_emg_classifier_is_refused_before_any_work(field, tmp_path):
    scenario = scenarios.get("rps-match")
    config = scenario.make_config("roshambo", overrides={
        "data_dir": str(tmp_path), field: "angle-knn", "update_mode": "scratch"})
    with pytest.raises(UserError, match=f"^field '{field}': 'angle-knn' is not an sEMG"):
        scenario.run(config, Recorder())


@pytest.mark.slow
@pytest.mark.data
def test_every_protocol_on_roshambo(roshambo_run):
    config, result, events = roshambo_run.config, roshambo_run.result, roshambo_run.events
    assert "table1" not in result.tables and "table3" not in result.tables  # Roshambo alone
    keys = list(model_keys(config))
    assert len(result.tables["roshambo_loso"]) == 5
    assert len(result.tables["roshambo_calibration"]) == 5
    assert [r["interference"] for r in result.tables["roshambo_interference"]] == [
        ROTATION, GAINS, NEW_PERSON]
    for key in keys:
        for name in ("loso_accuracy", "calibrated_accuracy", "accuracy.clean",
                     "accuracy.interfered", "accuracy.updated"):
            assert 0.0 <= result.metrics[f"roshambo.{key}.{name}"] <= 1.0, (key, name)
    dcnn = "roshambo." + keys[0]
    assert result.metrics[f"{dcnn}.loso_accuracy"] > 0.45  # chance is 1/3
    assert 0.0 <= result.metrics[f"{dcnn}.loso_accuracy.not_adapted"] <= 1.0
    assert f"roshambo.{keys[1]}.loso_accuracy.not_adapted" not in result.metrics  # no adapt
    assert result.metrics[f"{dcnn}.accuracy.updated"] > (
        result.metrics[f"{dcnn}.accuracy.interfered"] + 0.2)
    figure = events.figures["roshambo_calibration"]
    assert [s.x[:5] for s in figure.series] == [(0, 1, 2, 5, 10)] * 2
    for line in figure.series:  # a new person's own windows help, more help more
        assert line.y[4] > line.y[0] and line.y[-1] > line.y[1], line
    assert events.progress_calls[-1][0] == events.progress_calls[-1][1]
    assert WHOLE not in [p["windows_per_gesture"]
                         for p in result.tables["roshambo_calibration_curve"]]


@pytest.mark.slow
def test_a_classic_pipeline_adapted_to_each_person_is_the_baseline_of_every_protocol(
        data_dir):
    """The field's strongest classic pipeline given the DCNN's unlabelled windows
    (`adapt_features`): scored in leave-one-subject-out, calibration and interference, and
    standardising a new person's features on their own windows lifts it (0.734 → 0.863 at
    the roshambo preset; issue 35)."""
    from rps_runs import ROSHAMBO, run_scenario

    run = run_scenario({**ROSHAMBO, "data_dir": str(data_dir), "emg_baseline": "emg-htd-lda",
                        "emg_baseline.adapt_features": True}, preset="roshambo")
    m = run.result.metrics
    key = "roshambo.emg-htd-lda"
    assert m[f"{key}.loso_accuracy"] > m[f"{key}.loso_accuracy.not_adapted"] + 0.05
    assert m[f"{key}.calibrated_accuracy"] > 0.5 and m[f"{key}.accuracy.clean"] > 0.5
    assert all(any(k.startswith("emg-htd-lda") for k in run.result.tables[t][0])
               for t in ("roshambo_loso", "roshambo_calibration", "roshambo_interference"))
