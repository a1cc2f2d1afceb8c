"""What each generalisation step of the DCNN buys on real people (Roshambo), beside TD+LDA.

Each step is scored in the same run on the same windows (the rps-match scenario's: 100
samples every 50, pure-gesture windows); see `STEPS` for what each adds to which:

- `loso`: leave one subject out — train on the others (their subject as `groups`),
  test on the held-out one; `loso_adapted` calls `adapt` with the held-out person's
  unlabelled windows first (for models that have it);
- `calibrated`: the same split, then `calibrate` with the held-out person's session 1,
  tested on their sessions 2–3 (the last step also gives the curve for 1, 2, 5, 10
  windows per gesture);
- `rotation`: train on sessions 1–2 of everyone, test on session 3: clean, with the
  armband turned by one electrode (channels rolled by one), and after the updating
  module streamed the first half of session 3 (the annotation plays the vision label);
  `updated_finetune_only` is the module without `realign` (today's: fine-tuning on the
  stream alone), `updated_old_sessions` the updated model on sessions 1–2 as the turned armband
  reads them (what it kept of the old data), `shift_found` the turn `realign` found.

The TD+LDA baseline has no `adapt`; its update is a refit on old ∪ stream
(`mode="scratch"`). Last: the default DCNN's training time on 10 synthetic subjects and
its inference time per window (one thread).

Run: `OMP_NUM_THREADS=1 .venv/bin/python benchmarks/roshambo_emg.py [--data-dir DIR]`
(default `HRI_DATA_DIR`, else `../shared/data`; `--steps "+pretraining"` runs one step,
`--seed N` reseeds every DCNN); prints a line per step to stderr and one JSON object to
stdout. The figures of one seed move by a few points from seed to seed: compare steps
that differ by more than that.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

sys.path = [p for p in sys.path
            if os.path.abspath(p or ".") != os.path.dirname(os.path.abspath(__file__))]
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import torch  # noqa: E402

torch.set_num_threads(1)

from benchmarks._common import Conditions  # noqa: E402
from recognizers.emg_cnn import EmgCNN  # noqa: E402
from recognizers.emg_features import EmgTdLda  # noqa: E402
from recognizers.updating import UpdatingModule  # noqa: E402
from scenarios.rps_match.roshambo import EmgWindows, session_windows  # noqa: E402
from sensors.roshambo import read_roshambo  # noqa: E402

TODAY = {"normalise": "none", "batch_norm": False, "epochs": 15}
BN = {**TODAY, "normalise": "session", "batch_norm": True}
STEPS = [  # (name, EmgCNN params): the first four add up; the augmentations are each
    ("today", TODAY),  # tried on "+batchnorm/AdaBN", and pretraining builds on it too
    ("+window norm", {**TODAY, "normalise": "window"}),
    ("+session norm", {**TODAY, "normalise": "session"}),
    ("+batchnorm/AdaBN", BN),
    ("+roll", {**BN, "roll": 1}),
    ("+gain jitter", {**BN, "gain_jitter": 0.2}),
    ("+noise", {**BN, "noise": 0.05}),
    ("+all augmentation", {**BN, "roll": 1, "gain_jitter": 0.2, "noise": 0.05}),
    ("+pretraining", {**BN, "pretrain": "PRETRAIN"}),
]
CURVE = (1, 2, 5, 10)


def _acc(model, X: np.ndarray, y: np.ndarray) -> float:
    return round(float(np.mean(model.predict(X) == y)), 4)


def _fit(make, X, y, groups):
    model = make()
    return model.fit(X, y, groups=groups) if isinstance(model, EmgCNN) else model.fit(X, y)


def loso(make, d: EmgWindows) -> dict:
    rows = {"loso": {}, "loso_adapted": {}, "calibrated": {}}
    for s in np.unique(d.subject):
        train, test = d.subject != s, d.subject == s
        model = _fit(make, d.emg[train], d.y[train], d.subject[train])
        rows["loso"][int(s)] = _acc(model, d.emg[test], d.y[test])
        if hasattr(model, "adapt"):
            model.adapt(d.emg[test])
            rows["loso_adapted"][int(s)] = _acc(model, d.emg[test], d.y[test])
            model = _fit(make, d.emg[train], d.y[train], d.subject[train])
        first, later = test & (d.session == 1), test & (d.session > 1)
        model.calibrate(d.emg[first], d.y[first])
        rows["calibrated"][int(s)] = _acc(model, d.emg[later], d.y[later])
    return {k: {"mean": round(float(np.mean(list(v.values()))), 4), "per_subject": v}
            for k, v in rows.items() if v}


def curve(make, d: EmgWindows, rng: np.random.Generator) -> dict:
    out = {}
    for k in CURVE:
        accs = []
        for s in np.unique(d.subject):
            train, test = d.subject != s, d.subject == s
            model = _fit(make, d.emg[train], d.y[train], d.subject[train])
            first = np.flatnonzero(test & (d.session == 1))
            pick = np.concatenate([rng.choice(first[d.y[first] == c], k, replace=False)
                                   for c in np.unique(d.y)])
            model.calibrate(d.emg[pick], d.y[pick])
            later = test & (d.session > 1)
            accs.append(_acc(model, d.emg[later], d.y[later]))
        out[k] = round(float(np.mean(accs)), 4)
    return out


def _update(model, d: EmgWindows, train, stream, rolled, mode: str, realign: bool,
            seed: int) -> UpdatingModule:
    module = UpdatingModule(model, d.emg[train], d.y[train], eta=20, mode=mode,
                            realign=realign)
    order = np.random.default_rng(seed).permutation(np.flatnonzero(stream))
    for start in range(0, len(order), 10):
        idx = order[start:start + 10]
        module.observe_labels(rolled[idx], d.y[idx])
    return module


def rotation(make, d: EmgWindows, mode: str) -> dict:
    train, test = d.session < 3, d.session == 3
    key = d.subject * 10 + d.session  # each training session normalised by its own
    model = _fit(make, d.emg[train], d.y[train], key[train])
    rolled = np.roll(d.emg, 1, axis=1)
    stream, later = test & (d.position < 0.5), test & (d.position >= 0.5)
    plain = _update(model, d, train, stream, rolled, mode, False, 0)
    module = _update(model, d, train, stream, rolled, mode, True, 0)
    clean = _acc(model, d.emg[later], d.y[later])
    updated = _acc(module.dcnn, rolled[later], d.y[later])
    return {"clean": clean, "interfered": _acc(model, rolled[later], d.y[later]),
            "updated_finetune_only": _acc(plain.dcnn, rolled[later], d.y[later]),
            "finetune_only_old_sessions": _acc(plain.dcnn, rolled[train], d.y[train]),
            "updated": updated, "updated_over_clean": round(updated / clean, 3),
            "updated_old_sessions": _acc(module.dcnn, rolled[train], d.y[train]),
            "shift_found": int(getattr(module.dcnn, "channel_shift_", 0)),
            "retrains": module.retrains}


def speed() -> dict:
    from performers.rps import make_subjects
    from recognizers.rps_windows import KalmanSettings, split_fused
    from scenarios.rps_match.recognition import subject_windows

    rng = np.random.default_rng(0)
    data = subject_windows(make_subjects(10, rng), 60.0, KalmanSettings(), rng)
    _, emg = split_fused(data.X)
    start = time.perf_counter()
    model = EmgCNN().fit(emg, data.y)
    fit_s = time.perf_counter() - start
    model.predict_proba(emg[:1])
    times = []
    for i in range(200):
        start = time.perf_counter()
        model.predict_proba(emg[i:i + 1])
        times.append(time.perf_counter() - start)
    return {"synthetic_windows": len(emg), "fit_10_subjects_s": round(fit_s, 2),
            "inference_ms_per_window": round(1000 * float(np.median(times)), 3)}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--data-dir", default=os.environ.get(
        "HRI_DATA_DIR", str(Path(__file__).resolve().parents[2] / "shared" / "data")))
    parser.add_argument("--steps", default="", help="comma-separated step names (all)")
    parser.add_argument("--seed", type=int, default=0, help="every DCNN's seed")
    args = parser.parse_args()
    conditions = Conditions()
    d = session_windows(read_roshambo(args.data_dir))
    pretrain = str(Path(args.data_dir) / "myo-pretraining")
    chosen = [s for s in STEPS if not args.steps or s[0] in args.steps.split(",")]
    out = {"seed": args.seed, "windows": len(d.y),
           "subjects": sorted(int(s) for s in np.unique(d.subject))}
    models = [("td-lda", EmgTdLda, "scratch")]
    for name, params in chosen:
        params = {**{k: pretrain if v == "PRETRAIN" else v for k, v in params.items()},
                  "seed": args.seed}
        models.append((name, lambda p=params: EmgCNN(**p), "finetune"))
    for name, make, mode in models:
        start = time.perf_counter()
        row = {**loso(make, d), "rotation": rotation(make, d, mode)}
        if name in ("td-lda", models[-1][0]):
            row["calibration_curve"] = curve(make, d, np.random.default_rng(0))
        row["seconds"] = round(time.perf_counter() - start, 1)
        out[name] = row
        adapted = row.get("loso_adapted", {}).get("mean", "-")
        print(f"{name:18s} loso {row['loso']['mean']:.3f} adapted {adapted} calibrated "
              f"{row['calibrated']['mean']:.3f} rotation {row['rotation']}",
              file=sys.stderr, flush=True)
    out["speed"] = speed()
    out["conditions"] = conditions.report()
    print(json.dumps(out))


if __name__ == "__main__":
    main()
