"""isl-act's config: the videos, the classifier by name, the feature protocol, the robot,
and the protocols a run does.

The classifier is a component (`--set classifier=1nn`, `[classifier]` in TOML): any
registered recognizer with `fit` and `predict` decides the gesture from the histogram,
and `compare_classifiers` names the others scored beside it in the accuracy table.

The orientation-histogram settings (bins, cells, flow, threshold, filter) stay protocol
fields rather than a swappable `features` component: they are what the paper studies
and what this scenario's tables compare (18 vs 36 bins and Farneback vs block matching,
taken from one shared motion pass per flow method), so a different feature extractor
would not be a swap but a different protocol with other tables. What a researcher
swaps on top of fixed features is the classifier.

**Protocols.** `protocols` names what a run does (`scenarios/isl_act/protocols/`, one
module each), kept in run order whatever order it is given in: `held-out-performer`,
`held-out-illumination`, `flow-comparison`, `bin-comparison`, `robot`. The older switch
stays: `compare_flow = false` turns `flow-comparison` off (logged), and the other flow's
motion is then not computed, as before.
"""

from __future__ import annotations

from dataclasses import dataclass

from common.errors import UserError
from common.ranges import AT_LEAST_ONE, NON_NEGATIVE, POSITIVE, Range
from performers.isl_gestures import NAMES, PAPER_GESTURES
from performers.isl_signer import ILLUMINATIONS
from performers.isl_videos import VideoSetSpec
from recognizers.orientation_histogram import FLOW_METHODS, OrientationHistogramFeatures
from scenarios.components import Component, make_component
from scenarios.fields import component, component_list, protocol_list, setting

BIN_COUNTS = (18, 36)
"""The paper's two histogram sizes; every run scores both (table `bins_18_vs_36`)."""
CLASSIFIER_NEEDS = ("fit", "predict")
SCENARIO_NAME = "isl-act"
PROTOCOLS = ("held-out-performer", "held-out-illumination", "flow-comparison",
             "bin-comparison", "robot")
"""The built-in protocols in run order (the illumination row follows the performer rows
of the `accuracy` table)."""


@dataclass(frozen=True)
class IslActConfig:
    """Every field has a default that runs (the paper's set); presets shrink it."""

    per_gesture: int = setting(10, "synthetic videos per gesture", "data", Range(2))
    performers: int = setting(5, "synthetic performers (one is held out per fold; video j "
                              "is signed by performer j mod performers)", "data", Range(2))
    gestures: tuple[str, ...] = setting(NAMES, "the gesture classes of the synthetic videos "
                                        "(a subset of the 20)", "data", choices=NAMES)
    width: int = setting(320, "video width (pixels)", "data", Range(16))
    height: int = setting(240, "video height (pixels)", "data", Range(16))
    fps: float = setting(15.0, "video frame rate", "data", POSITIVE)
    duration: float = setting(2.0, "seconds per sign at speed 1 (a performer's speed "
                              "divides it)", "data", POSITIVE)
    data_dir: str | None = setting(None, "folder of real videos with manifest.csv, instead "
                                   "of synthetic ones", "data")

    classifier: Component = component(
        "nearest-mean", "decides the gesture from its histogram (the paper: the nearest "
        "class mean; any registered recognizer with fit and predict)",
        needs=CLASSIFIER_NEEDS)
    compare_classifiers: tuple[str, ...] = component_list(
        ("nearest-mean", "1nn"), "classifiers also scored in the accuracy table, each with "
        "its defaults (one equal to classifier is scored once, as configured)",
        needs=("fit", "predict"))

    protocols: tuple[str, ...] = protocol_list(
        PROTOCOLS, "what the run does, in run order: held-out-performer (the accuracy "
        "table, per-gesture, confusion and per-performer tables, the figures), "
        "held-out-illumination, flow-comparison (Farneback vs block matching), "
        "bin-comparison (18 vs 36 bins), robot (the model kept for hri classify and the "
        "demo: held-out videos → class → action → HOAP-2 frames)", SCENARIO_NAME)
    seed: int = setting(0, "seeds every random draw (performers, camera shake)", "protocol",
                        NON_NEGATIVE)
    bins: int = setting(18, "direction histogram bins of the run's main model", "protocol",
                        choices=BIN_COUNTS)
    cell_width: int = setting(60, "grid cell width (pixels)", "protocol", AT_LEAST_ONE)
    cell_height: int = setting(40, "grid cell height (pixels)", "protocol", AT_LEAST_ONE)
    flow: str = setting("farneback", "motion per cell: Farneback flow or block matching",
                        "protocol", choices=FLOW_METHODS)
    min_magnitude: float = setting(2.0, "cell motion (pixels/frame) below this is not "
                                   "counted: camera shake stays out", "protocol",
                                   NON_NEGATIVE)
    sigma: float = setting(1.0, "Gaussian filter sigma (pixels)", "protocol", POSITIVE)
    compare_flow: bool = setting(True, "also measure the other flow method (accuracy and "
                                 "frames/s tables)", "protocol")

    engine: str = setting("mujoco", "physics backend: renders the signer and HOAP-2",
                          "robot", registry="engine")
    demo_videos: int = setting(3, "held-out test videos taken through class → action → "
                               "robot frames", "robot", NON_NEGATIVE)
    lookup: str | None = setting(None, "gesture → action TOML (default: the shipped "
                                 "scenarios/isl_act/actions.toml)", "robot")

    def __post_init__(self) -> None:
        if not self.protocols:
            raise UserError("field 'protocols': name at least one protocol (choices: "
                            f"{', '.join(PROTOCOLS)})")
        order = {name: k for k, name in enumerate(PROTOCOLS)}  # a plugin's go last
        object.__setattr__(self, "protocols", tuple(sorted(
            dict.fromkeys(self.protocols), key=lambda n: order.get(n, len(order)))))
        if len(set(self.gestures)) < 2:
            raise UserError("field 'gestures': at least two different gestures are needed")
        if self.width < self.cell_width or self.height < self.cell_height:
            raise UserError(f"a {self.width}×{self.height} video holds no "
                            f"{self.cell_width}×{self.cell_height} grid cell")
        for name in self.compare_classifiers:
            make_component("recognizer", name, {}, "compare_classifiers", CLASSIFIER_NEEDS)

    def video_spec(self) -> VideoSetSpec:
        return VideoSetSpec(self.per_gesture, self.seed, self.engine, self.width, self.height,
                            self.fps, self.duration, self.performers, tuple(ILLUMINATIONS),
                            self.gestures)

    def features(self, flow: str | None = None) -> OrientationHistogramFeatures:
        return OrientationHistogramFeatures(self.bins, self.cell_width, self.cell_height,
                                            flow or self.flow, self.min_magnitude, self.sigma)

    def classifiers(self) -> dict[str, Component]:
        """Every classifier the accuracy table scores, by name: `classifier` (with its
        parameters) first, then the compared ones with their defaults."""
        out = {self.classifier.name: self.classifier}
        for name in self.compare_classifiers:
            out.setdefault(name, Component("recognizer", name))
        return out


STANDARD = {"per_gesture": 4, "performers": 4, "fps": 10.0, "demo_videos": 2}
"""The preset the docs' figures are measured on (the `quick` preset before issue 33)."""
QUICK = {**STANDARD, "gestures": PAPER_GESTURES, "width": 240, "height": 180, "fps": 8.0}
"""A smoke run: the paper's own 8 gestures on smaller, fewer frames (32 videos)."""
PRESETS = {"quick": QUICK, "standard": STANDARD,
           "paper": {"per_gesture": 10, "performers": 5}}
PRESET_SECONDS = {"quick": 21.7, "standard": 102.5, "paper": 279.4}
"""Measured `wall_time_s` from an empty cache on the 2-core reference machine, shared with
other jobs (load 1.3–2.2 for quick, about 4 for the others; docs/isl-act.md, Presets)."""
PRESET_HELP = {
    "quick": "a smoke run: the paper's 8 gestures × 4 videos, 4 performers, 240×180, 8 fps "
             "(32 videos); every table, the figures, HOAP-2 frames",
    "standard": "80 videos (20 gestures × 4, 4 performers, 320×240, 10 fps): the docs' "
                "figures (the quick preset before issue 33); its model is hri classify's",
    "paper": "the paper's set: 200 videos (20 × 10, 5 performers, 320×240, 15 fps)"}
