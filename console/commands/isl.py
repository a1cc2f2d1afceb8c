"""isl-act commands: `hri data isl-video`, `hri classify --video`, `hri act --gesture`.

`hri data isl-video` renders synthetic signers into real video files plus a manifest;
`hri classify` reads any mp4/avi (or a camera) and prints the recognised gesture, its
Euclidean distance and the HOAP-2 action the lookup table maps it to; `hri act` makes
HOAP-2 perform the action mapped to a gesture and saves its frames and motion.
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

import numpy as np

from common.errors import UserError, choices_message
from console.commands.run import ConsoleEvents
from console.frames import save_png
from performers.isl_gestures import NAMES
from performers.isl_signer import ILLUMINATIONS
from performers.isl_videos import VideoSetSpec, write_isl_videos
from recognizers.isl_model import load_model
from robots import get_robot, motion_csv
from robots.hoap2_actions import LABELS, action_file
from scenarios.isl_act_data import default_model, default_model_folder
from scenarios.isl_lookup import load_lookup, perform_action
from sensors.video import camera_frames, read_video


def register_data(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("isl-video", help="synthetic ISL gesture videos + manifest (isl-act)")
    p.add_argument("--per-gesture", type=int, default=10, help="videos per gesture (10)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--engine", default="mujoco", choices=("mujoco", "pybullet"))
    p.add_argument("--performers", type=int, default=5, help="distinct performers (5)")
    p.add_argument("--width", type=int, default=320)
    p.add_argument("--height", type=int, default=240)
    p.add_argument("--fps", type=float, default=15.0)
    p.add_argument("--format", default="mp4", choices=("mp4", "avi"), help="container")
    p.add_argument("--gestures", help=f"comma-separated subset of: {', '.join(NAMES)}")
    p.set_defaults(handler=cmd_data_isl_video)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("classify", help="recognise the ISL gesture in a video (isl-act)")
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--video", help="mp4/avi file")
    source.add_argument("--camera", type=int, help="camera device index (records --frames)")
    p.add_argument("--frames", type=int, default=30, help="frames taken from --camera (30)")
    p.add_argument("--model", help="model folder (a run's model/ folder); default: the "
                                   "model trained on the default synthetic set, cached")
    p.add_argument("--lookup", help="gesture → action TOML (default: the shipped table)")
    p.set_defaults(handler=cmd_classify)

    p = sub.add_parser("act", help="HOAP-2 performs the action mapped to a gesture (isl-act)")
    p.add_argument("--gesture", required=True, help=f"one of: {', '.join(NAMES)}")
    p.add_argument("--engine", default="mujoco", choices=("mujoco", "pybullet"))
    p.add_argument("--out", required=True, help="folder for frames/*.png and the motion CSVs")
    p.add_argument("--lookup", help="gesture → action TOML (default: the shipped table)")
    p.add_argument("--frames", type=int, default=8, help="frames to save (8)")
    p.add_argument("--width", type=int, default=320)
    p.add_argument("--height", type=int, default=240)
    p.set_defaults(handler=cmd_act)


def cmd_data_isl_video(args: argparse.Namespace) -> int:
    gestures = tuple(g.strip() for g in args.gestures.split(",")) if args.gestures else NAMES
    spec = VideoSetSpec(args.per_gesture, args.seed, args.engine, args.width, args.height,
                        args.fps, 2.0, args.performers, tuple(ILLUMINATIONS), gestures,
                        args.format)
    with ConsoleEvents() as events:
        entries = write_isl_videos(args.out, spec, events.progress)
    print(f"wrote {len(entries)} videos ({len(gestures)} gestures × {args.per_gesture}) "
          f"and manifest.csv to {args.out}")
    return 0


def cmd_classify(args: argparse.Namespace) -> int:
    if args.video is not None:
        video = read_video(args.video)
        source = args.video
    else:
        if args.frames < 2:
            raise UserError("--frames must be at least 2 (motion needs two frames)")
        video = np.stack(list(camera_frames(args.camera, args.frames)))
        source = f"camera {args.camera}"
    if len(video) < 2:
        raise UserError(f"{source}: a gesture video needs at least two frames")
    if args.model:
        model = load_model(args.model)
    else:
        with ConsoleEvents() as events:
            if not default_model_folder().is_dir():
                events.log(f"training the default model once (cached in "
                           f"{default_model_folder()})")
            model = default_model(events.progress)
    prediction = model.predict_video(video)
    lookup = load_lookup(args.lookup)
    action = lookup.get(prediction.gesture)
    if getattr(args, "json", False):
        print(json.dumps({"video": source, "gesture": prediction.gesture,
                          "distance": prediction.distance, "action": action,
                          "distances": prediction.distances}))
    else:
        label = LABELS[action] if action else "(no action mapped)"
        print(f"{prediction.gesture}\tdistance {prediction.distance:.4f}\t→ {label}")
    return 0


def cmd_act(args: argparse.Namespace) -> int:
    lookup = load_lookup(args.lookup)
    if args.gesture not in lookup:
        raise UserError(choices_message("gesture of the lookup table", args.gesture,
                                        list(lookup)))
    if args.frames < 1:
        raise UserError("--frames must be at least 1")
    action = lookup[args.gesture]
    out = Path(args.out)
    measured, frames = perform_action(action, args.engine, args.frames, args.width,
                                      args.height)
    for i, frame in enumerate(frames):
        save_png(frame, out / "frames" / f"{i:03d}_{action}.png")
    shutil.copyfile(action_file(action), out / f"{action}.csv")
    motion_csv.write(get_robot("hoap2"), measured, out / f"{action}.measured.csv")
    summary = {"gesture": args.gesture, "action": action, "label": LABELS[action],
               "engine": args.engine, "frames": len(frames), "out": str(out)}
    if getattr(args, "json", False):
        print(json.dumps(summary))
    else:
        print(f"{args.gesture} → {LABELS[action]} on {args.engine}: {len(frames)} frames, "
              f"{action}.csv (commanded) and {action}.measured.csv in {out}")
    return 0
