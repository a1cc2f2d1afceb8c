"""strict: k signs held out together, the test rounds drawn from them alone.

Stricter than leave-one-class-out, whose test rounds draw their negatives from signs the
network trained on: here `strict_k` signs (a seeded order of the 16, dealt into blocks)
are left out of a fold's training together and every image of a test round — anchor,
positive and negatives — comes from them. `strict_folds` such folds (0: off). Synthetic
signs only: the Auslan folds are class-disjoint already.

Reports the table `strict` (Test and Train rows per recognizer) and `strict.<rec>.<n>way`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from scenarios.teach_a_sign.folds import FoldProtocol
from scenarios.teach_a_sign.protocol import Fold, class_folds
from scenarios.teach_a_sign.run_data import RunData


class Strict(FoldProtocol):
    name = "strict"
    help = "strict_k signs held out together, every test image from them (synthetic)"
    tables = ("strict",)
    kind = table = "strict"
    budget_field = "strict_folds"
    synthetic = "the Auslan folds are class-disjoint already: strict is for the synthetic signs"

    def folds(self, config: Any, data: RunData) -> list[Fold]:
        c, classes = config, data.demos.classes
        order = list(np.random.default_rng(c.seed).permutation(classes))
        blocks = [sorted(order[i:i + c.strict_k]) for i in range(0, len(order), c.strict_k)]
        return class_folds(data.demos, blocks[:c.strict_folds], c.validation_fraction,
                           c.seed, strict=True)


PROTOCOL = Strict()
