"""`hri teach`, `hri recognize`, `hri perform` and `hri data glove` (teach-a-sign).

The robot's memory is a sign library file (SQLite, `--library`, default `signs.db`). A new
library takes its embedder from `--model` (a checkpoint from a teach-a-sign run's
`models/`: the run's folder gives its open set and which glove's files it reads — an
Auslan run's reads `.tsd`) or, without one, trains the small default embedder on
synthetic performers first (about two minutes on two free cores, once; deterministic for
the seed and thread count).
"""

from __future__ import annotations

import argparse

import engines


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("teach", help="teach the robot a sign from one glove demonstration")
    p.add_argument("--name", required=True, help="the sign's name")
    p.add_argument("--demo", required=True,
                   help="BVH file, a live glove address (live:glove://HOST:PORT), or an "
                        "Auslan .tsd for a library made from an Auslan run")
    p.add_argument("--seconds", type=float, default=5.0,
                   help="how long to listen to a live glove (default 5)")
    p.add_argument("--library", default="signs.db", help="sign library (default signs.db)")
    p.add_argument("--model", help="a run's embedder checkpoint (runs/<run>/models/"
                                   "*.safetensors) for a new library")
    p.add_argument("--threshold", type=float,
                   help="open-set threshold for --model (default: the one its run "
                        "calibrated for it)")
    p.add_argument("--preset", default="standard",
                   help="teach-a-sign preset whose embedder a new library trains "
                        "(default standard: the one the docs' figures are measured on)")
    p.add_argument("--set", action="append", default=[], metavar="embedder.PARAM=VALUE",
                   help="change the new library's embedder (e.g. embedder.width=16)")
    p.add_argument("--robot", default="rasa")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--replace", action="store_true",
                      help="replace the sign's examples instead of adding one")
    mode.add_argument("--new", action="store_true", help="refuse a name already taught")
    p.set_defaults(handler="console.handlers.teach:cmd_teach")

    p = sub.add_parser("recognize", help="which taught sign is this demonstration?")
    p.add_argument("--demo", required=True,
                   help="BVH file, a live glove address (live:glove://HOST:PORT), or an "
                        "Auslan .tsd (the glove the library's embedder reads)")
    p.add_argument("--seconds", type=float, default=5.0,
                   help="how long to listen to a live glove (default 5)")
    p.add_argument("--library", default="signs.db")
    p.set_defaults(handler="console.handlers.teach:cmd_recognize")

    p = sub.add_parser("perform", help="the robot performs a taught sign; frames to --out")
    p.add_argument("--sign", required=True)
    p.add_argument("--library", default="signs.db")
    p.add_argument("--robot", default="rasa")
    p.add_argument("--engine", default="mujoco", choices=engines.names())
    p.add_argument("--out", required=True, help="folder for frames/*.png and joints.csv")
    p.add_argument("--fps", type=float, default=8.0, help="frames per second to save")
    p.add_argument("--width", type=int, default=320)
    p.add_argument("--height", type=int, default=240)
    p.set_defaults(handler="console.handlers.teach:cmd_perform")


def register_data(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("glove", help="BVH glove sessions of synthetic performers (teach-a-sign)")
    p.add_argument("--performers", type=int, default=12)
    p.add_argument("--repeats", type=int, default=3, help="sessions per performer")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--variability", type=float, default=1.0)
    p.add_argument("--bad-rate", type=float, default=0.12)
    p.add_argument("--split", action="store_true",
                   help="also write every demonstration as its own BVH under demos/")
    p.add_argument("--out", required=True)
    p.set_defaults(handler="console.handlers.teach:cmd_data_glove")
