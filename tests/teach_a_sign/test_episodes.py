"""The episodes' design: every person teaches in turn, queries never use the teacher's takes."""

from __future__ import annotations

import numpy as np

from scenarios.teach_a_sign.data import Demos
from scenarios.teach_a_sign.episodes import (
    _queries,
    _unseen_signs,
    draw_lessons,
    recognised_at_rejection,
)
from scenarios.teach_a_sign.library import Example, SignLibrary
from scenarios.teach_a_sign.protocol import Fold


def _demos() -> Demos:
    """4 signs × 3 people × 2 takes; P3 has no take of sign D (both were bad)."""
    rows = [(s, p) for p in ("P1", "P2", "P3") for s in "ABCD" for _ in range(2)
            if (s, p) != ("D", "P3")]
    labels = np.array([s for s, _ in rows])
    groups = np.array([p for _, p in rows])
    images = np.zeros((len(rows), 12, 50), np.float32)
    images[:, 0, 0] = [ord(s) - ord("A") for s in labels]  # one axis per sign below
    return Demos(labels, groups, images, [np.zeros((5, 12))] * len(rows), 60.0)


def test_every_person_teaches_their_own_demonstrations_and_the_first_starts_as_told() -> None:
    demos = _demos()
    lessons = draw_lessons(demos, 2, ["C"], seed=0)
    assert [who for who, _, _ in lessons] == ["P1", "P2", "P3"]
    assert next(iter(lessons[0][1])) == "C"
    for who, taught, never in lessons:
        assert len(taught) == 2 and sorted([*taught, *never]) == list("ABCD")
        for name, i in taught.items():  # the teacher's first take of that sign
            assert demos.groups[i] == who and demos.labels[i] == name
            assert i == np.flatnonzero((demos.labels == name) & (demos.groups == who))[0]
    assert "D" not in lessons[2][1]  # P3 cannot teach a sign they never showed well
    assert draw_lessons(demos, 2, ["C"], seed=0) == lessons  # deterministic from the seed


def test_each_person_gives_as_many_lessons_as_asked_each_its_own_draw() -> None:
    demos = _demos()
    one = draw_lessons(demos, 2, ["C"], seed=0)
    lessons = draw_lessons(demos, 2, ["C"], seed=0, lessons=8)  # 3 people: 3 each
    assert [who for who, _, _ in lessons] == ["P1"] * 3 + ["P2"] * 3 + ["P3"] * 3
    assert lessons[0] == one[0] and next(iter(lessons[0][1])) == "C"
    for who, taught, never in lessons:
        assert len(taught) == 2 and sorted([*taught, *never]) == list("ABCD")
        assert all(demos.groups[i] == who for i in taught.values())
    for k in range(0, 9, 3):  # one person's lessons do not all teach the same signs
        assert len({tuple(sorted(taught)) for _, taught, _ in lessons[k:k + 3]}) > 1


def test_queries_show_taught_signs_by_others_and_untaught_ones_by_everybody() -> None:
    demos = _demos()
    embeddings = np.eye(4)[[ord(s) - ord("A") for s in demos.labels]]
    taught = {"A": 0, "B": 2}  # P1's first takes
    with SignLibrary(":memory:") as library:
        library.set_model(None, 0.5, 4)
        for name, i in taught.items():
            library.teach(name, Example(name, embeddings[i], demos.images[i], (),
                                        np.zeros(0), np.zeros((0, 0)), f"demo {i}"))
        rows = _queries(library, embeddings, demos, "P1", taught, ["C", "D"])
    known = [r for r in rows if not r["taught"].startswith("(")]
    unknown = [r for r in rows if r["taught"].startswith("(")]
    # every take by the others, none of the teacher's own
    assert sorted((r["taught"], r["shown_by"]) for r in known) == [
        ("A", "P2"), ("A", "P2"), ("A", "P3"), ("A", "P3"),
        ("B", "P2"), ("B", "P2"), ("B", "P3"), ("B", "P3")]
    assert all(r["recognised"] == r["taught"] for r in known)
    # every take of C by all three, of D by the two who showed it; far from A and B
    assert len(unknown) == 10 and all(r["recognised"] == "unknown" for r in unknown)
    assert {r["teacher"] for r in rows} == {"P1"}


def _row(taught: str, nearest: str, score: float) -> dict:
    return {"taught": taught, "nearest": nearest, "score": score}


def test_the_best_cut_recognises_what_scores_under_the_untaught_share_it_rejects() -> None:
    # 10 untaught queries scored 1..10: rejecting 90 % cuts at the second lowest (2)
    untaught = [_row("(never taught: X)", "A", float(k)) for k in range(1, 11)]
    taught = [_row("A", "A", 0.5), _row("A", "A", 1.5), _row("A", "A", 2.5),
              _row("B", "A", 0.1)]  # the last is nearest to the wrong sign: never counted
    assert recognised_at_rejection(taught + untaught) == 0.5
    # rejecting less lets more through: 50 % cuts at 6, all three right ones pass
    assert recognised_at_rejection(taught + untaught, rejected=0.5) == 0.75
    assert np.isnan(recognised_at_rejection(taught))


def test_a_fold_holding_out_enough_signs_is_taught_only_those() -> None:
    """An Auslan fold holds out a quarter of the classes: the episodes teach and ask only
    them (the network never trained on them); a leave-one-class-out fold's one sign is
    too few for lessons, so every sign is used."""
    demos = _demos()
    idx = np.arange(len(demos))
    held = np.isin(demos.labels, ["A", "B", "C"])
    fold = Fold("A+B+C", idx[~held], idx[~held][:1], idx[held], idx[held])
    asked = _unseen_signs(demos, fold, 2)
    assert asked.classes == ["A", "B", "C"] and len(asked) == held.sum()
    one = Fold("D", idx[~held], idx[~held][:1], idx[demos.labels == "D"], idx)
    assert _unseen_signs(demos, one, 2) is demos
    assert _unseen_signs(demos, fold, 3) is demos  # three signs cannot leave one untaught
    assert _unseen_signs(demos, None, 2) is demos
