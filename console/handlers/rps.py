"""`hri data rps`: synthetic rock-paper-scissors subjects in the real device formats.

Writes, per subject and gesture, a Leap WebSocket JSON v6 recording (one frame a line)
and a Myo raw-EMG CSV: `DIR/subjectNN/<gesture>.leap.jsonl` and `<gesture>.myo.csv`,
plus `DIR/subjects.json` with every subject's drawn parameters (hand size, gains,
armband rotation, …) so a recording can be explained.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

import numpy as np

from common.errors import UserError
from performers.rps import make_subjects, record_session
from sensors.leap import write_leap
from sensors.myo import write_myo_csv


def cmd_data_rps(args: argparse.Namespace) -> int:
    if args.subjects < 1 or args.seconds <= 0:
        raise UserError("--subjects must be at least 1 and --seconds positive")
    out = Path(args.out)
    rng = np.random.default_rng(args.seed)
    people = make_subjects(args.subjects, rng, occlusion=args.occlusion)
    for person in people:
        folder = out / f"subject{person.id:02d}"
        for rec in record_session(person, args.seconds, rng):
            write_leap(folder / f"{rec.gesture}.leap.jsonl", rec.leap)
            write_myo_csv(folder / f"{rec.gesture}.myo.csv", rec.myo)
    (out / "subjects.json").write_text(json.dumps(
        {"seed": args.seed, "seconds": args.seconds,
         "subjects": [dataclasses.asdict(p) for p in people]}, indent=1))
    print(f"wrote {len(people)} subjects × 3 gestures to {out}")
    return 0
