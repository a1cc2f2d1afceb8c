"""How a sign library reads a demonstration file: which glove, in which frame.

A library's embedder learned the state images of one glove, so a library reads that
glove's files and refuses the other's. The Neuron glove's BVH (and a live glove) is read
in the body frame and needs nothing more. An Auslan recording (`.tsd`: 5DT gloves with
Flock-of-Birds trackers) is read in the tracker's own frame, with each palm quaternion's
sign chosen against the mean rotation of the recordings the embedder trained on: read
against another rotation, the same palm orientation would come out as other numbers
(`recognizers.hand_track.continuous_quaternions`). So a library made from an Auslan run's
checkpoint keeps the run's hand and that rotation (`GloveReading`, JSON in the library),
and the run's folder says what a library needs to know of its checkpoint
(`run_checkpoint`): the glove, the threshold the run calibrated for it, the spec.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from common.errors import UserError
from recognizers.hand_track import HandTrack, track_from_auslan
from recognizers.score_norm import TOP_K, CohortNorm
from scenarios.teach_a_sign.data import OTHER_REFERENCE_METRIC, REFERENCE_METRIC
from scenarios.teach_a_sign.library import SignLibrary
from scenarios.teach_a_sign.unseen import OpenSet
from sensors.auslan import read_tsd


@dataclass(frozen=True)
class GloveReading:
    """`glove` "neuron" (BVH files, live gloves) or "auslan" (`.tsd` files, `hand`'s
    glove, palm quaternions signed against `reference`, x y z w; `hand` "both": the right
    glove's and the left's, eight numbers)."""

    glove: str = "neuron"
    hand: str = "right"
    reference: tuple[float, ...] | None = None

    def record(self) -> str:
        return json.dumps({"glove": self.glove, "hand": self.hand,
                           "reference": self.reference})

    @classmethod
    def from_record(cls, text: str | None) -> GloveReading:
        """The stored reading; a library from before readings were stored is Neuron's
        (nothing else could be taught then)."""
        if text is None:
            return NEURON
        kept = json.loads(text)
        reference = kept.get("reference")
        return cls(kept["glove"], kept["hand"], None if reference is None else tuple(reference))

    def describe(self) -> str:
        if self.glove != "auslan":
            return "the Neuron glove (BVH files, live gloves)"
        hands = "both hands" if self.hand == "both" else f"the {self.hand} hand"
        return f"Auslan recordings (.tsd, {hands})"

    def check(self, path: str | Path) -> None:
        """Refuse a file of the other glove, naming it and what to do instead."""
        auslan_file = str(path).lower().endswith(".tsd")
        if auslan_file == (self.glove == "auslan"):
            return
        if auslan_file:
            raise UserError(
                f"{path}: an Auslan recording, and this library's embedder reads "
                f"{self.describe()}; teach Auslan recordings into a new library made from "
                "an Auslan run's checkpoint (hri run teach-a-sign --preset auslan, then hri "
                "teach --library NEW.db --model runs/<that run>/models/cnn.safetensors)")
        raise UserError(f"{path}: not an Auslan recording (.tsd), and this library's "
                        f"embedder reads {self.describe()}; BVH files and live gloves need "
                        "a library of their own (another --library)")

    def read_auslan(self, path: str | Path) -> HandTrack:
        """A `.tsd` file as one demonstration (a recording holds one sign)."""
        reference = np.asarray(self.reference)
        return track_from_auslan(read_tsd(path), self.hand, reference[:4],
                                 reference[4:] if self.hand == "both" else None)


NEURON = GloveReading()


def library_reading(path: str | Path) -> GloveReading | None:
    """The reading of the library at `path`; None when it has no embedder yet (a new
    library reads what the embedder it is given reads)."""
    if not Path(path).is_file():
        return None
    with SignLibrary(path) as library:
        if library.model() is None:
            return None
        try:
            return GloveReading.from_record(library.reading())
        except (ValueError, KeyError, TypeError) as exc:
            raise UserError(f"{path}: its record of how files are read is damaged "
                            f"({exc!r})") from None


@dataclass(frozen=True)
class RunCheckpoint:
    """What a library takes from the run a checkpoint came from."""

    reading: GloveReading
    open_set: OpenSet | None  # what the run's episodes cut this checkpoint's matches with
    spec: dict | None         # the run's embedder record (name and parameters)


def run_checkpoint(path: str | Path) -> RunCheckpoint:
    """`runs/<run>/models/<name>.safetensors`'s run, from its `results.json`: Auslan or
    synthetic, the hand, the palm reference, and the open set when the checkpoint is the
    one the run's episodes cut with (an Auslan run's `cnn`, a synthetic run's
    `cnn_strict_unseen`: the one the run keeps its cohort beside, `<name>.cohort.npy`)
    — that cohort and `open_set.normalised_threshold`. A checkpoint outside a run folder
    reads the Neuron glove and has no open set."""
    path = Path(path)
    results = path.parent.parent / "results.json"
    if path.parent.name != "models" or not results.is_file():
        return RunCheckpoint(NEURON, None, None)
    try:
        run = json.loads(results.read_text())
        config, metrics = dict(run["config"]), dict(run["metrics"])
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise UserError(f"{results}: not a run's results.json ({exc})") from None
    changed = [f"{k} = {config[k]!r}" for k, plain in (("velocity", False), ("drift", "none"))
               if config.get(k, plain) != plain]
    if changed:
        raise UserError(f"{path}: its run's network reads recordings changed by "
                        f"{', '.join(changed)}, which teach and recognize do not apply; "
                        "make the library from a run without them")
    auslan = config.get("dataset") == "auslan"
    reading = NEURON
    if auslan:
        hand = str(config.get("hand", "right"))
        names = [REFERENCE_METRIC] + ([OTHER_REFERENCE_METRIC] if hand == "both" else [])
        keys = [f"{name}.{axis}" for name in names for axis in "xyzw"]
        missing = [k for k in keys if k not in metrics]
        if missing:
            raise UserError(f"{results}: no {missing[0].rsplit('.', 1)[0]}.x … .w metrics "
                            "(a run from before they were recorded): run it again")
        reading = GloveReading("auslan", hand, tuple(float(metrics[k]) for k in keys))
    spec = config.get("embedder")
    cohort, open_set = path.with_name(f"{path.stem}.cohort.npy"), None
    if cohort.is_file() and "open_set.normalised_threshold" in metrics:
        top_k = int(metrics.get("open_set.cohort_top_k", TOP_K))
        open_set = OpenSet(float(metrics["open_set.normalised_threshold"]),
                           CohortNorm.load(cohort, top_k))
    return RunCheckpoint(reading, open_set, spec if isinstance(spec, dict) else None)
