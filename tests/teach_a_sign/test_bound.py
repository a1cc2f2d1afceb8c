"""The episodes' bound: one network per person, never trained on that person's takes
(its whole run: `test_scenario.py`, on the shared `micro` run)."""

from __future__ import annotations

import numpy as np

from scenarios.teach_a_sign.bound import bound_jobs, people
from scenarios.teach_a_sign.data import Demos
from scenarios.teach_a_sign.unseen import Vocabulary


def _demos(labels: list[str], groups: list[str], first: int) -> Demos:
    """Demonstrations whose image carries its own number (`first` + index) in pixel 0."""
    images = np.zeros((len(labels), 12, 50), np.float32)
    images[:, 0, 0] = first + np.arange(len(labels))
    return Demos(np.array(labels), np.array(groups), images, [np.zeros((5, 12))] * len(labels),
                 60.0)


def test_each_persons_network_trains_on_the_pseudo_signs_and_only_the_others_takes() -> None:
    paper = _demos(["A", "B"] * 3, ["P1", "P1", "P2", "P2", "P3", "P3"], first=0)
    pseudo = _demos(["x", "y", "z", "x", "y", "z"], ["P1"] * 3 + ["P2"] * 3, first=100)
    vocabulary = Vocabulary(pseudo, train=np.array([0, 1, 3, 4]), val=np.array([2, 5]))
    jobs = bound_jobs(vocabulary, paper, "prototype")
    assert people(paper) == ["P1", "P2", "P3"] and len(jobs) == 3
    for who, (prototype, X, y, X_val, y_val) in zip(people(paper), jobs, strict=True):
        ids = X[:, 0, 0].astype(int)
        mine = set(np.flatnonzero(paper.groups == who))
        others = set(range(len(paper))) - mine
        assert prototype == "prototype"
        assert set(ids) == {100, 101, 103, 104} | others  # never a take by `who`
        assert list(y) == [pseudo.labels[i - 100] if i >= 100 else paper.labels[i]
                           for i in ids]
        assert list(X_val[:, 0, 0].astype(int)) == [102, 105] and list(y_val) == ["z", "z"]
