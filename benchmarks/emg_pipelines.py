"""The field's classic sEMG pipelines on new people (Roshambo), with and without adapt.

Every registered `emg-<features>-<classifier>` pipeline (recognizers/emg_classic.py) on
the rps-match scenario's Roshambo windows (100 samples every 50, pure gestures), per
held-out person (leave one subject out, training on the others):

- `plain`: `adapt_features=False` — features standardised once over the training
  windows (what `emg-td-lda` does);
- `person.not_adapted`: `adapt_features=True`, trained on each training person's
  features standardised on themselves (`groups` = person), the held-out person on the
  average training person's statistics;
- `person.adapted`: the same after `adapt` with all the held-out person's unlabelled
  windows (what the DCNN's AdaBN `adapt` gets in the scenario's loso protocol);
- `calibrated` / `person.calibrated`: `calibrate` with the person's first session (the
  adapted model adapted to it first, as the scenario's calibration protocol does), tested
  on their later sessions.

The random forests are run with seeds 0, 1, 2 (`--seeds`); the LDA and the SVM draw
nothing (the SVM's Platt scaling is fitted on unshuffled folds), so one seed is theirs.
Each figure is the mean over people; `mean ± sd` is over seeds (0 for one seed) and
`sd_people` the spread over people of the per-person means. Then each feature set's
extraction time per window, one thread: in a batch of 1000 windows and alone.

Run: `OMP_NUM_THREADS=1 .venv/bin/python benchmarks/emg_pipelines.py [--data-dir DIR]
[--pipelines emg-htd-lda,...] [--seeds 0,1,2] [--set power_floor=1]`; a line per pipeline
on stderr, one JSON object on stdout (about 9 minutes for all twelve on one quiet core,
most of it the forests).
"""

from __future__ import annotations

import argparse
import copy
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

from benchmarks._common import Conditions  # noqa: E402
from recognizers.emg_classic import VARIANTS  # noqa: E402
from recognizers.emg_feature_sets import FEATURE_SETS  # noqa: E402
from scenarios.rps_match.roshambo import EmgWindows, person_split, session_windows  # noqa: E402
from sensors.roshambo import read_roshambo  # noqa: E402

COLUMNS = ("plain", "person.not_adapted", "person.adapted", "calibrated",
           "person.calibrated")


def _acc(model, data: EmgWindows) -> float:
    return float(np.mean(model.predict(data.emg) == data.y))


def person_scores(cls: type, params: dict, data: EmgWindows, subject: int
                  ) -> dict[str, float]:
    """Every column of `COLUMNS` for one held-out person."""
    train, test, first, later = person_split(data, subject)
    plain = cls(**params).fit(train.emg, train.y)
    person = cls(**params, adapt_features=True).fit(train.emg, train.y,
                                                     groups=train.subject)
    out = {"plain": _acc(plain, test), "person.not_adapted": _acc(person, test)}
    out["person.adapted"] = _acc(copy.deepcopy(person).adapt(test.emg), test)
    if len(later.y):
        out["calibrated"] = _acc(copy.deepcopy(plain).calibrate(first.emg, first.y), later)
        adapted = copy.deepcopy(person).adapt(first.emg)
        out["person.calibrated"] = _acc(adapted.calibrate(first.emg, first.y), later)
    return out


def pipeline_scores(name: str, data: EmgWindows, seeds: list[int],
                    params: dict | None = None) -> dict:
    """`{column: {mean, sd, sd_people, per_seed}}` for one registered pipeline."""
    cls = VARIANTS[name]
    seeds = seeds if cls.classifier == "rf" else seeds[:1]
    people = [int(s) for s in np.unique(data.subject)]
    table = {s: {p: person_scores(cls, {**(params or {}), "seed": s}, data, p)
                 for p in people} for s in seeds}
    out = {}
    for col in COLUMNS:
        rows = [[table[s][p][col] for p in people if col in table[s][p]] for s in seeds]
        per_seed = [float(np.mean(r)) for r in rows]
        per_person = np.mean(np.array(rows), axis=0)
        out[col] = {"mean": round(float(np.mean(per_seed)), 4),
                    "sd": round(float(np.std(per_seed, ddof=1)) if len(seeds) > 1 else 0.0, 4),
                    "sd_people": round(float(np.std(per_person, ddof=1)), 4),
                    "per_seed": [round(v, 4) for v in per_seed]}
    out["per_person_adapted"] = {p: round(float(np.mean([table[s][p]["person.adapted"]
                                                          for s in seeds])), 4)
                                 for p in people}
    return out


def feature_speed(data: EmgWindows) -> dict:
    """Microseconds per window of each feature set (float64 windows, one thread)."""
    batch = np.asarray(data.emg[:1000], dtype=np.float64)
    one = batch[:1]
    out = {}
    for name, fn in FEATURE_SETS.items():
        fn(batch)
        reps = 5
        t = time.perf_counter()
        for _ in range(reps):
            fn(batch)
        per_batch = (time.perf_counter() - t) / reps / len(batch) * 1e6
        t = time.perf_counter()
        for _ in range(200):
            fn(one)
        alone = (time.perf_counter() - t) / 200 * 1e6
        out[name] = {"us_per_window_in_batch": round(per_batch, 1),
                     "us_one_window": round(alone, 1)}
    return out


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--data-dir", default=os.environ.get(
        "HRI_DATA_DIR", str(Path(__file__).resolve().parents[2] / "shared" / "data")))
    parser.add_argument("--pipelines", default="", help="comma-separated names (all)")
    parser.add_argument("--seeds", default="0,1,2", help="the random forests' seeds")
    parser.add_argument("--set", action="append", default=[], metavar="PARAM=NUMBER",
                        help="a parameter of every pipeline, e.g. power_floor=1")
    args = parser.parse_args()
    params = {k: float(v) for k, v in (item.split("=", 1) for item in args.set)}
    conditions = Conditions()
    data = session_windows(read_roshambo(args.data_dir))
    names = [n for n in args.pipelines.split(",") if n] or list(VARIANTS)
    seeds = [int(s) for s in args.seeds.split(",")]
    results = {}
    for name in names:
        t = time.perf_counter()
        results[name] = pipeline_scores(name, data, seeds, params)
        print(f"{name}: " + ", ".join(f"{c} {results[name][c]['mean']:.3f}"
                                      f"±{results[name][c]['sd']:.3f}" for c in COLUMNS)
              + f" ({time.perf_counter() - t:.0f} s)", file=sys.stderr, flush=True)
    best = {c: max(results, key=lambda n, c=c: results[n][c]["mean"]) for c in COLUMNS}
    print(json.dumps({"windows": len(data.y), "people": len(np.unique(data.subject)),
                      "seeds": seeds, "params": params, "pipelines": results, "strongest": best,
                      "feature_speed": feature_speed(data),
                      "conditions": conditions.report()}, indent=1))


if __name__ == "__main__":
    main()
