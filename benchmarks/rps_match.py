"""rps-match speed figures, printed as one JSON object (never asserted in tests).

1. ensemble inference latency per window (k-NN + DCNN on one fused window);
2. DCNN training time on the 10-subject set (60 s per gesture, the paper's 121.48 s);
3. RL training time for 5000 epochs (Q-learning and Sarsa);
4. reaction latency: from a complete sensor window (raw Leap frames + 100 Myo samples)
   through angles, Kalman filter, alignment, the ensemble and the responder's answer to
   the uHand's joint command (the paper's protocol, `robot_play = "answer"`; in fair
   play the hand has committed before, so only recognition is on this path).

Every model is built from rps-match's default config (its `vision`, `emg`, `fusion` and
`responder` specs), as a run builds them. The fair-play agents' figures are
`benchmarks/rps_agents.py`. The conditions (load average, cores, CPU seconds) are
measured and printed beside the figures (`benchmarks/_common.py`).

Run: `MUJOCO_GL=egl .venv/bin/python benchmarks/rps_match.py [--seconds 60]`.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

# benchmarks/engines.py would shadow the `engines` package when run from this folder:
# keep it off the path (the repository root goes first instead, for `benchmarks._common`)
sys.path = [os.path.dirname(os.path.dirname(os.path.abspath(__file__)))] + [
    p for p in sys.path if os.path.abspath(p or ".") != os.path.dirname(
        os.path.abspath(__file__))]
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("OMP_NUM_THREADS", "1")  # as `make bench` runs it

import numpy as np  # noqa: E402
import torch  # noqa: E402

torch.set_num_threads(1)

import scenarios  # noqa: E402
from benchmarks._common import Conditions  # noqa: E402
from performers.rps import make_subjects, perform  # noqa: E402
from recognizers.rps_windows import fused_windows  # noqa: E402
from scenarios.rps_match.config import (  # noqa: E402
    fusion_model,
    kalman,
    robot_responder,
    table3_responders,
)
from scenarios.rps_match.recognition import subject_windows  # noqa: E402
from scenarios.rps_match.robot import RobotHand  # noqa: E402


def _median_ms(fn, repeats: int) -> float:
    fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return 1000 * float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--engine", default="mujoco")
    args = parser.parse_args()
    conditions = Conditions()
    config = scenarios.get("rps-match").make_config(overrides={"seconds": args.seconds,
                                                               "engine": args.engine})
    rng = np.random.default_rng(config.seed)
    filt = kalman(config)
    train_set = subject_windows(make_subjects(10, rng), config.seconds, filt, rng)
    ensemble = fusion_model(config)
    _, emg = ensemble.split(train_set.X)
    start = time.perf_counter()
    ensemble.fit(train_set.X, train_set.y)
    fit_s = time.perf_counter() - start
    start = time.perf_counter()
    ensemble.make_members()[1].fit(emg, train_set.y)
    dcnn_s = time.perf_counter() - start

    row = train_set.X[:1]
    infer_ms = _median_ms(lambda: ensemble.predict_proba(row), 300)
    rl = {agent.method: _median_ms(lambda a=agent: a.train("3:2:1", 5000,
                                                          np.random.default_rng(1)), 5) / 1000
          for _, agent in table3_responders(config)}

    responder = robot_responder(config)
    rec = perform(make_subjects(1, rng)[0], "paper", 0.5, rng)  # exactly one window
    with RobotHand(config.engine) as hand:

        def react() -> None:
            X = fused_windows(rec.leap, rec.myo, filt)[-1:]
            hand.command(responder.answer(str(ensemble.predict(X)[0])))

        reaction_ms = _median_ms(react, 100)
    print(json.dumps({
        "windows_train": len(train_set.y),
        "ensemble_inference_ms_per_window": round(infer_ms, 4),
        "dcnn_training_s_10_subjects": round(dcnn_s, 2),
        "dcnn_training_paper_s": 121.48,
        "dcnn_training_ratio_to_paper": round(dcnn_s / 121.48, 4),
        "ensemble_training_s_10_subjects": round(fit_s, 2),
        "rl_5000_epochs_s": {m: round(v, 4) for m, v in rl.items()},
        "reaction_latency_ms": round(reaction_ms, 3),
        "myo_sample_period_ms": 5.0,
        "torch_threads": torch.get_num_threads(),
        "engine": config.engine,
        "conditions": conditions.report(),
    }, indent=1))


if __name__ == "__main__":
    main()
