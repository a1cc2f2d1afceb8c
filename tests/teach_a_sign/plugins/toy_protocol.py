"""A protocol from outside the repo: `toy-share`, registered as `teach-a-sign/toy-share`.

It stands for a user's own experiment beside the built-in ones: it asks for loco's first
fold's network by loco's training key (so it shares that training rather than training
again) and reports how many demonstrations each person gave and the network's
embedding size. Tests register it with `monkeypatch`, a user with `--plugin`.
"""

from __future__ import annotations

from scenarios.protocols import Protocol
from scenarios.teach_a_sign.protocols.loco import loco_trainings


class ToyShare(Protocol):
    name = "toy-share"
    help = "demonstrations per person, with loco's first network"
    tables = ("toy_people",)

    def trains(self, config, data):
        return loco_trainings(config, data, first_only=True)

    def report(self, config, data, trained, result, events):
        (model,) = trained.values()
        people = sorted(set(data.demos.groups.tolist()))
        result.tables["toy_people"] = [
            {"person": p, "demos": int((data.demos.groups == p).sum())} for p in people]
        result.metrics["toy.embedding_dim"] = float(model.transform(data.demos.images[:1])
                                                    .shape[1])


PROTOCOL = ToyShare()
