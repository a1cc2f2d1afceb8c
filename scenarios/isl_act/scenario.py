"""`isl-act`: recognise Indian Sign Language gestures in video and make HOAP-2 act on them.

Nandy et al., "Recognizing & Interpreting Indian Sign Language Gesture for Human Robot
Interaction": webcam video of a signer against a dark background → grayscale, histogram
equalisation, Gaussian filter → one motion vector per 60×40-pixel cell between frames →
a histogram of motion directions (18 or 36 bins) averaged over the video → the nearest
class mean in Euclidean distance → a lookup table names the HOAP-2 action (a CSV motion
file) that the robot performs. The paper's videos are private, so synthetic signers are
rendered by the engines (`performers.isl_signer`); `data_dir` points at real videos with
a `manifest.csv` instead.

A run reads the data (`data.read`: the videos, the lookup table, every video's motion per
flow method, on the executor), gathers the selected protocols' trainings (one batch on
the executor: held-out-performer cells, the illumination split, the model, the demo
videos' renders) and lets each protocol report, in run order
(`scenarios.protocols.run_protocols`). The protocols, one module each in `protocols/`:
`held-out-performer`, `held-out-illumination`, `flow-comparison`, `bin-comparison`,
`robot`.
"""

from __future__ import annotations

from executors import Execution
from scenarios.events import Events
from scenarios.isl_act.config import (
    PRESET_HELP,
    PRESET_SECONDS,
    PRESETS,
    SCENARIO_NAME,
    IslActConfig,
)
from scenarios.isl_act.data import read
from scenarios.protocols import run_protocols
from scenarios.result import Result
from scenarios.spec import Scenario


def run(config: IslActConfig, events: Events,
        execution: Execution | None = None) -> Result:
    """Read the data, then the selected protocols' trainings as one batch on `execution`'s
    executor, then each protocol's report."""
    result = Result(SCENARIO_NAME, config)
    with (execution or Execution()).resolved().make() as executor:
        data = read(config, executor, events)
        run_protocols(SCENARIO_NAME, config, data, executor, events, result)
    return result


SCENARIO = Scenario(
    name=SCENARIO_NAME,
    title="Indian Sign Language video → orientation histograms → HOAP-2 acts",
    paper="Recognizing & Interpreting Indian Sign Language Gesture for Human Robot "
          "Interaction (Nandy, Mondal, Prasad, Chakraborty, Nandi)",
    summary="20 dynamic ISL gestures on synthetic video, per-cell motion direction "
            "histograms (18/36 bins), Euclidean nearest mean vs 1-NN, lookup table → "
            "HOAP-2 CSV actions",
    config_class=IslActConfig,
    run=run,
    presets=PRESETS,
    key_metric="accuracy",
    preset_help=PRESET_HELP,
    preset_seconds=PRESET_SECONDS,
    read=read,
)

__all__ = ["SCENARIO", "IslActConfig", "run"]
