"""`hri teach`, `hri recognize`, `hri perform` and `hri data glove` (teach-a-sign).

The robot's memory is a sign library file (SQLite, `--library`, default `signs.db`). A new
library takes its embedder from `--model` (a checkpoint in a teach-a-sign run's `models/`;
the run gives its open set, spec and glove: `scenarios.teach_a_sign.reading`) or, without
one, trains the scenario's embedder spec (`--preset`, default `standard`; `--set
embedder.width=16`...) on synthetic performers first, on the free cores (about two
minutes on two, once).
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch

from common.errors import UserError
from console.frames import save_png
from robots import get_robot
from scenarios.components import Component
from scenarios.config import build_config
from scenarios.teach_a_sign.config import TeachASignConfig
from scenarios.teach_a_sign.data import write_glove_recordings
from scenarios.teach_a_sign.embedder import library_embedder, load_checkpoint
from scenarios.teach_a_sign.lfd import (
    demonstration_from_file,
    perform,
    recognize,
    stored_trajectory,
    teach,
)
from scenarios.teach_a_sign.library import SignLibrary
from scenarios.teach_a_sign.reading import (
    NEURON,
    RunCheckpoint,
    library_reading,
    run_checkpoint,
)
from scenarios.teach_a_sign.scenario import SCENARIO
from scenarios.teach_a_sign.unseen import OpenSet


def _emit(args: argparse.Namespace, info: dict, text: str) -> None:
    if args.json:
        print(json.dumps(info))
    else:
        print(text)


def _embedder_spec(args: argparse.Namespace) -> Component:
    """The embedder a new library gets: the scenario's preset, with `--set` overrides."""
    from console.commands.run import parse_overrides

    overrides = parse_overrides(getattr(args, "set", []), [])
    return SCENARIO.make_config(args.preset, overrides=overrides).embedder


def _library_model(library: SignLibrary, args: argparse.Namespace,
                   run: RunCheckpoint | None = None):
    """The library's embedder, with the command line's rules for a new library (`run`:
    `--model`'s, from `_model_run`)."""
    if library.model() is not None:
        if getattr(args, "model", None):
            raise UserError(f"{library.path} already has its embedder; --model is only for "
                            "a new library")
        return library_embedder(library)
    if not hasattr(args, "model"):
        raise UserError(f"{library.path}: no signs taught yet (hri teach first)")
    if run is not None:  # a new library given --model
        spec = (build_config(TeachASignConfig, {"embedder": run.spec}, str(args.model)
                             ).embedder if run.spec else _embedder_spec(args))
        return library_embedder(library, (load_checkpoint(args.model, spec.name),
                                          run.open_set), spec, run.reading.record())
    spec = _embedder_spec(args)
    print(f"hri: new library: the {args.preset} preset's embedder ({spec.name}) from the "
          "cache, else trained (about two minutes on two free cores, once; a standard "
          "teach-a-sign run keeps its own)", file=sys.stderr)
    return library_embedder(library, spec=spec)


def _model_run(args: argparse.Namespace) -> RunCheckpoint:
    """What `--model`'s run folder says of it, its open set `--threshold`'s when given."""
    run = run_checkpoint(args.model)
    if args.threshold is not None:
        run = replace(run, open_set=OpenSet(args.threshold))
    if run.open_set is None:
        raise UserError(f"--model {args.model}: give --threshold (no run of this "
                        "checkpoint calibrated one: a run calibrates the network its "
                        "episodes used)")
    return run


def cmd_teach(args: argparse.Namespace) -> int:
    torch.set_num_threads(1)
    # the demo is read as the library's embedder reads files, or, for a new library, as
    # the one it is given does; all checked before any library file is made
    reading = library_reading(args.library)
    run = _model_run(args) if reading is None and args.model else None
    track = demonstration_from_file(args.demo, args.seconds,
                                    reading or (run.reading if run else NEURON))
    mode = "replace" if args.replace else "new" if args.new else "add"
    with SignLibrary(args.library) as library:
        model = _library_model(library, args, run)
        done = teach(library, model, args.name, track, str(args.demo), args.robot, mode)
    err = done.imitation
    info = {"sign": done.name, "examples": done.examples, "library": args.library,
            "hand_position_error_m": float(np.mean(err.position_error_m)),
            "hand_orientation_error_deg": float(np.mean(err.orientation_error_deg))}
    _emit(args, info, f"taught {done.name!r} ({done.examples} example"
          f"{'s' if done.examples > 1 else ''}) to {args.library}; imitation error "
          f"{100 * info['hand_position_error_m']:.1f} cm, "
          f"{info['hand_orientation_error_deg']:.1f}°")
    return 0


def cmd_recognize(args: argparse.Namespace) -> int:
    torch.set_num_threads(1)
    if not Path(args.library).is_file():
        raise UserError(f"sign library {args.library!r} does not exist (hri teach first)")
    track = demonstration_from_file(args.demo, args.seconds,
                                    library_reading(args.library) or NEURON)
    with SignLibrary(args.library) as library:
        match = recognize(library, _library_model(library, args), track)
    info = {"sign": match.sign, "nearest": match.nearest, "distance": match.distance,
            "runner_up": match.runner_up, "runner_up_distance": match.runner_up_distance,
            "threshold": match.threshold, "score": match.score}
    runner = (f"; runner-up {match.runner_up} ({match.runner_up_distance:.3f})"
              if match.runner_up else "")
    cut = ("distance" if match.score == match.distance else
           f"normalised score {match.score:.3f}")  # a library with a cohort cuts the score
    why = (f" (nearest {match.nearest} at {match.distance:.3f}; {cut} > threshold "
           f"{match.threshold:.3f})" if match.sign == "unknown" else
           f" (distance {match.distance:.3f})")
    _emit(args, info, f"{match.sign}{why}{runner}")
    return 0


def cmd_perform(args: argparse.Namespace) -> int:
    if not Path(args.library).is_file():
        raise UserError(f"sign library {args.library!r} does not exist (hri teach first)")
    with SignLibrary(args.library) as library:
        trajectory = stored_trajectory(library, args.sign)
    playback = perform(trajectory, args.robot, args.engine, args.width, args.height, args.fps)
    out = Path(args.out)
    for k, frame in enumerate(playback.frames):
        save_png(frame, out / "frames" / f"{args.sign}_{k:03d}.png")
    lines = ["time," + ",".join(get_robot(args.robot).joint_names)]
    lines += [f"{t:.4f}," + ",".join(f"{v:.5f}" for v in row)
              for t, row in zip(playback.times, playback.positions, strict=True)]
    (out / "joints.csv").write_text("\n".join(lines) + "\n")
    info = {"sign": args.sign, "engine": args.engine, "frames": len(playback.frames),
            "out": str(out), "max_tracking_error_rad": float(playback.tracking_error.max())}
    _emit(args, info, f"{args.robot} performed {args.sign!r} on {args.engine}: "
          f"{len(playback.frames)} frames in {out / 'frames'}")
    return 0


def cmd_data_glove(args: argparse.Namespace) -> int:
    info = write_glove_recordings(args.out, args.performers, args.repeats, args.seed,
                                  args.bad_rate, args.variability, args.split)
    _emit(args, info, f"wrote {info['sessions']} sessions ({info['demonstrations']} "
          f"demonstrations, {info['bad']} bad) to {args.out}")
    return 0
