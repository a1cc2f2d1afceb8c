"""teach-a-sign: one-shot learning from demonstration toward a reciprocal sign-language HRI.

A teacher wearing a data glove names a new sign and performs it once; the robot embeds the
demonstration's state image with a triplet-trained CNN, keeps the embedding and an
imitation trajectory in its long-term memory, recognises the sign later and performs it.
A run reads the demonstrations (`run_data.read`), then runs the protocols its config names
(`protocols/`: the paper's leave-one-class-out Tables 1-2, the stricter held-out ones,
strict-unseen on pseudo-signs, cross-session on Auslan, teach → recognise → perform
episodes on the robot and their bound): every protocol's trainings go to the executor as
one batch, then each reports its tables. The embedder and the baselines are components
named in the config.
"""

from __future__ import annotations

import torch

from executors import Execution
from recognizers.state_image import state_image_rgb
from scenarios.events import Events
from scenarios.protocols import run_protocols
from scenarios.result import Result
from scenarios.spec import Scenario
from scenarios.teach_a_sign.config import (
    ALIASES,
    PRESET_HELP,
    PRESET_SECONDS,
    PRESETS,
    TeachASignConfig,
)
from scenarios.teach_a_sign.run_data import SCENARIO as NAME
from scenarios.teach_a_sign.run_data import RunData, load_demos, read

#: state images of the first demonstrations shown as frames
STATE_FRAMES = 4


def run(config: TeachASignConfig, events: Events,
        execution: Execution | None = None) -> Result:
    """Read the data, run the selected protocols (their trainings as one batch of jobs on
    `execution`'s executor, serial by default), let each report."""
    torch.set_num_threads(1)
    result = Result(NAME, config)
    with (execution or Execution()).make() as executor:
        data = read(config, executor, events)
        _report_data(data, result)
        run_protocols(NAME, config, data, executor, events, result)
    return result


def _report_data(data: RunData, result: Result) -> None:
    """What the data read says of itself: the cut's and the bad-take rule's scores (or
    the Auslan palm references) and a few state images."""
    demos = data.demos
    result.metrics.update({k: float(v) for k, v in demos.stats.items()})
    for k in range(min(STATE_FRAMES, len(demos))):
        result.frames[f"state_image_{k}_{demos.labels[k]}"] = state_image_rgb(demos.images[k])


SCENARIO = Scenario(
    name="teach-a-sign",
    title="Teach a sign: one-shot LfD with a data glove",
    paper="One-shot Learning from Demonstration Approach Toward a Reciprocal Sign "
          "Language-based HRI (RASA robot, Iranian Sign Language)",
    summary="glove demo → state image → triplet CNN embedding → memory → recognise → "
            "imitate on the robot; CNN vs DTW vs raw 1-NN under leave-one-class-out",
    config_class=TeachASignConfig,
    run=run,
    presets=PRESETS,
    key_metric="cnn.test.4way",
    aliases=ALIASES,
    preset_help=PRESET_HELP,
    preset_seconds=PRESET_SECONDS,
    read=read,
)

__all__ = ["PRESETS", "SCENARIO", "TeachASignConfig", "load_demos", "read", "run"]
