"""S-norm of one-shot distances against a cohort (`recognizers.score_norm`)."""

from __future__ import annotations

import numpy as np
import pytest

from common.errors import UserError
from recognizers.metrics import cosine_distances
from recognizers.score_norm import CohortNorm


def test_scores_are_the_mean_of_both_sides_standard_scores() -> None:
    rng = np.random.default_rng(1)
    cohort = CohortNorm(rng.normal(size=(40, 8)), top_k=10)
    a, b = rng.normal(size=(3, 8)), rng.normal(size=(5, 8))
    sa, sb = cohort.stats(a), cohort.stats(b)
    near = np.sort(cosine_distances(a, cohort.cohort), axis=1)[:, :10]
    np.testing.assert_allclose(sa[:, 0], near.mean(axis=1))
    np.testing.assert_allclose(sa[:, 1], near.std(axis=1) + 1e-6)
    d = cosine_distances(a, b)
    z = cohort.normalise(d, sa, sb)
    np.testing.assert_allclose(z[2, 3], 0.5 * ((d[2, 3] - sa[2, 0]) / sa[2, 1]
                                               + (d[2, 3] - sb[3, 0]) / sb[3, 1]))
    assert CohortNorm(rng.normal(size=(5, 8)), top_k=200).top_k == 5  # at most the cohort


@pytest.mark.parametrize(("cohort", "top_k", "message"), [
    (np.zeros((1, 4)), 10, "n ≥ 2"),
    (np.zeros(4), 10, "n ≥ 2"),
    (np.full((3, 4), np.nan), 10, "finite"),
    (np.ones((3, 4)), 1, "top_k must be at least 2"),
])
def test_bad_cohorts_are_refused(cohort, top_k, message) -> None:
    with pytest.raises(UserError, match=message):
        CohortNorm(cohort, top_k)


def test_embeddings_of_another_size_are_refused() -> None:
    with pytest.raises(UserError, match="cohort's embeddings have 4 values, these have 3"):
        CohortNorm(np.ones((3, 4))).stats(np.ones((2, 3)))
