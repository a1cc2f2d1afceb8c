"""`hri data rps`: synthetic rock-paper-scissors subjects in the real device formats.

Writes, per subject and gesture, a Leap WebSocket JSON v6 recording (one frame a line)
and a Myo raw-EMG CSV: `DIR/subjectNN/<gesture>.leap.jsonl` and `<gesture>.myo.csv`,
plus `DIR/subjects.json` with every subject's drawn parameters (hand size, gains,
armband rotation, …) so a recording can be explained.
"""

from __future__ import annotations

import argparse


def register_data(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("rps", help="Leap JSON + Myo CSV of synthetic RPS subjects (rps-match)")
    p.add_argument("--subjects", type=int, default=12, help="how many people (default 12)")
    p.add_argument("--seconds", type=float, default=60.0,
                   help="how long each gesture is held (default 60)")
    p.add_argument("--occlusion", type=float, default=0.0,
                   help="finger-occlusion episodes per second (default 0)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", required=True, help="output folder")
    p.set_defaults(handler="console.handlers.rps:cmd_data_rps")
