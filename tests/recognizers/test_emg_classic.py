"""The classic sEMG pipelines: each feature against hand arithmetic, every registered
pipeline under the recognizer contract, per-person standardisation (`adapt`),
`calibrate` and the errors at the edge."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sklearn.exceptions import NotFittedError

import recognizers
from common.errors import UserError
from common.params import check_params
from recognizers import emg_feature_sets as fs
from recognizers.check import check_recognizer
from recognizers.emg_classic import VARIANTS, EmgClassicPipeline, EmgHtdLda, EmgTdarRf
from recognizers.emg_features import EmgTdLda, emg_example

# one channel, five samples; differences Δ = [-4, -1, 4, 0]
WINDOW = np.array([[[3.0, -1.0, -2.0, 2.0, 2.0]]])


def test_amplitude_features_by_hand():
    assert fs.mav(WINDOW)[0, 0] == pytest.approx((3 + 1 + 2 + 2 + 2) / 5)  # 2
    assert fs.iav(WINDOW)[0, 0] == pytest.approx(10)
    assert fs.rms(WINDOW)[0, 0] == pytest.approx(math.sqrt((9 + 1 + 4 + 4 + 4) / 5))
    # mean 0.8: (2.2² + 1.8² + 2.8² + 1.2² + 1.2²) / 5 = 18.8 / 5
    assert fs.var(WINDOW)[0, 0] == pytest.approx(3.76)
    assert fs.wl(WINDOW)[0, 0] == pytest.approx(4 + 1 + 4 + 0)
    assert fs.dasdv(WINDOW)[0, 0] == pytest.approx(math.sqrt((16 + 1 + 16 + 0) / 4))
    assert fs.mfl(WINDOW)[0, 0] == pytest.approx(math.log10(9))
    # √ of the positive samples 3, 2, 2 real, of the negative -1, -2 imaginary
    re, im = (math.sqrt(3) + 2 * math.sqrt(2)) / 5, (1 + math.sqrt(2)) / 5
    assert fs.msr(WINDOW)[0, 0] == pytest.approx(math.hypot(re, im))


def test_l_scale_is_half_the_mean_pairwise_distance():
    # sorted -2, -1, 2, 2, 3; b0 = 0.8, b1 = (0·-2 + ¼·-1 + ½·2 + ¾·2 + 1·3) / 5 = 1.05
    assert fs.ls(WINDOW)[0, 0] == pytest.approx(2 * 1.05 - 0.8)  # 1.3
    # λ2 = Σ_{i<j} |x_i - x_j| / (2·C(5, 2)): the pairs' distances add up to 26
    assert fs.ls(WINDOW)[0, 0] == pytest.approx(26 / 20)
    assert fs.ls(np.ones((1, 1, 1)))[0, 0] == 0


def test_counts_by_hand():
    # sign flips 3→-1 (step 4) and -2→2 (step 4)
    assert fs.zc(WINDOW)[0, 0] == 2 and fs.zc(WINDOW, 4.0)[0, 0] == 2
    assert fs.zc(WINDOW, 4.5)[0, 0] == 0
    # (x_i - x_i-1)(x_i - x_i+1) at -1, -2, 2: (-4)(1) = -4, (-1)(-4) = 4, (4)(0) = 0
    assert fs.ssc(WINDOW)[0, 0] == 2 and fs.ssc(WINDOW, 1.0)[0, 0] == 1
    assert fs.ssc(WINDOW, 5.0)[0, 0] == 0
    # |Δ| = 4, 1, 4, 0
    assert fs.wamp(WINDOW, 4.0)[0, 0] == 2 and fs.wamp(WINDOW, 1.0)[0, 0] == 3


def test_burg_ar_coefficients_by_hand():
    x = np.array([[[1.0, 2.0, 3.0]]])
    # stage 1: f = [2, 3], b = [1, 2]: k1 = -2·8 / (13 + 5) = -8/9
    assert fs.ar(x, 1)[0, 0, 0] == pytest.approx(-8 / 9)
    # errors f = 3 - 8/9·2 = 11/9, b = 1 - 8/9·2 = -7/9: k2 = -2·(-77/81) / (170/81)
    # = 77/85, and a1 = k1 + k2·k1 = -8/9 · 162/85 = -144/85
    np.testing.assert_allclose(fs.ar(x, 2)[0, 0], [-144 / 85, 77 / 85])
    rng = np.random.default_rng(0)  # a long AR(2) series gives its own coefficients back
    e, s = rng.normal(size=20000), np.zeros(20000)
    for t in range(2, len(s)):
        s[t] = 1.2 * s[t - 1] - 0.5 * s[t - 2] + e[t]
    np.testing.assert_allclose(fs.ar(s[None, None], 2)[0, 0], [-1.2, 0.5], atol=0.02)


def _psd_reference(w: list[float]) -> list[float]:
    """Al-Timemy et al.'s descriptors of one signal, as LibEMG writes them, in scalars."""
    n = len(w)
    d1 = [w[i + 1] - w[i] for i in range(n - 1)]
    d2 = [d1[i + 1] - d1[i] for i in range(n - 2)]
    m0 = (math.sqrt(sum(v * v for v in w)) / (n - 1)) ** 0.1 / 0.1
    m2 = math.sqrt(sum(v * v for v in d1) / (n - 1)) ** 0.1 / 0.1
    m4 = math.sqrt(sum(v * v for v in d2) / (n - 1)) ** 0.1 / 0.1
    return [math.log(m0), math.log(abs(m0 - m2)), math.log(abs(m0 - m4)),
            math.log(math.sqrt(abs((m0 - m2) * (m0 - m4))) / m0),
            math.log(m2 / math.sqrt(m0 * m4)),
            math.log(math.sqrt(sum(map(abs, d1)) / sum(map(abs, d2))))]


def test_tdpsd_by_hand():
    x = WINDOW[0, 0].tolist()
    got = fs.tdpsd(WINDOW)[:, 0, 0]
    # M0: m0 = (√22 / 4)^0.1 / 0.1 = 10.1605 of the window; of its log-power
    # [ln 9, 0, ln 4, ln 4, ln 4]: (√(ln²9 + 3 ln²4) / 4)^0.1 / 0.1 = 9.7959;
    # -2·ln 10.1605·ln 9.7959 / (ln² 10.1605 + ln² 9.7959) = -0.99987
    assert got[0] == pytest.approx(-0.99987, abs=1e-5)
    for floor in (0.0, 1.0):  # LibEMG's ε, and one count² under a zero sample's power
        got = fs.tdpsd(WINDOW, floor)[:, 0, 0]
        a = _psd_reference(x)
        b = _psd_reference([math.log(v * v + max(floor, np.spacing(1))) for v in x])
        expected = [-2 * p * q / (p * p + q * q) for p, q in zip(a, b, strict=True)]
        np.testing.assert_allclose(got, expected, rtol=1e-9)
    assert np.all(np.abs(fs.tdpsd(np.random.default_rng(0).normal(0, 9, (4, 8, 100)))) <= 1)


@pytest.mark.parametrize("name", list(fs.FEATURE_SETS))
def test_feature_sets_are_finite_on_degenerate_windows(name):
    per_channel = {"htd": 4, "tdar": 8, "ls9": 9, "tdpsd": 6}[name]
    windows = np.stack([np.zeros((3, 100)), np.full((3, 100), 5.0),
                        np.random.default_rng(0).normal(0, 20, (3, 100))])
    F = fs.FEATURE_SETS[name](windows)
    assert F.shape == (3, per_channel * 3) and np.isfinite(F).all()
    for size in (1, 2, 3):  # what scikit-learn's checks feed a one-channel model
        assert np.isfinite(fs.FEATURE_SETS[name](np.ones((2, 1, size)))).all()


def test_every_combination_is_registered_and_td_lda_stays():
    assert recognizers.get("emg-td-lda") is EmgTdLda
    assert recognizers.get("emg-classic") is EmgClassicPipeline
    assert len(VARIANTS) == 12
    for name, cls in VARIANTS.items():
        assert recognizers.get(name) is cls
        features, classifier = name.removeprefix("emg-").split("-")
        assert (cls.features, cls.classifier) == (features, classifier)


@pytest.mark.parametrize("name", ["emg-classic", *VARIANTS])
def test_registered_pipelines_keep_the_recognizer_contract(name):
    cls = recognizers.get(name)
    check_recognizer(cls())
    check_recognizer(cls(adapt_features=True))


def test_a_registered_name_is_the_class_with_its_parameters():
    X, y = emg_example(0)
    other, _ = emg_example(1)
    fixed = EmgTdarRf(n_estimators=20, seed=3).fit(X, y)
    free = EmgClassicPipeline("tdar", "rf", n_estimators=20, seed=3).fit(X, y)
    np.testing.assert_array_equal(fixed.predict_proba(other), free.predict_proba(other))
    assert "features" not in fixed.get_params()
    with pytest.raises(UserError, match="features"):
        check_params(EmgTdarRf, {"features": "htd"}, "emg")
    with pytest.raises(UserError, match=r"emg\.features"):
        check_params(EmgClassicPipeline, {"features": "wavelets"}, "emg")
    assert check_params(EmgClassicPipeline, {"classifier": "svm", "C": "10"}, "emg") == {
        "classifier": "svm", "C": 10.0}


def test_forest_follows_its_seed_and_3d_windows_equal_rows():
    X, y = emg_example(0)
    other, _ = emg_example(1)
    a = EmgTdarRf(n_estimators=10, seed=0).fit(X, y)
    b = EmgTdarRf(n_estimators=10, seed=1).fit(X, y)
    assert not np.array_equal(a.predict_proba(other), b.predict_proba(other))
    np.testing.assert_allclose(a.predict_proba(other.reshape(len(other), 8, -1)),
                               a.predict_proba(other))


def people(gains: list[np.ndarray], n: int = 30) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """emg_example's three patterns worn by one person per entry of `gains`: their own
    noise and their per-channel gain (contact, muscle bulk)."""
    X, y = emg_example(0, n=n)
    windows, labels, groups = [], [], []
    for i, gain in enumerate(gains):
        x = np.random.default_rng(i + 1).permutation(X.reshape(len(X), 8, -1), axis=2)
        windows.append(x * gain[None, :, None])
        labels.append(y)
        groups.append(np.full(len(y), i))
    return (np.concatenate(windows).astype(np.float32), np.concatenate(labels),
            np.concatenate(groups))


GAINS = np.random.default_rng(7).uniform(0.8, 1.25, (3, 8))
PATTERNS = np.random.default_rng(0).uniform(5.0, 60.0, (3, 8))  # emg_example(0)'s
NEW = PATTERNS[1] / PATTERNS[0]  # the new person's rock is everyone else's paper


def test_adapt_standardises_the_new_person_on_their_own_windows():
    X, y, groups = people(list(GAINS))
    new, new_y, _ = people([NEW])
    model = EmgHtdLda(adapt_features=True).fit(X, y, groups=groups)
    per_group = model.train_features_[groups == 1]  # each training person z-scored
    np.testing.assert_allclose(per_group.mean(axis=0), 0, atol=1e-9)
    sd = per_group.std(axis=0)  # 1, or 0 for a feature constant within the person
    assert np.all(np.isclose(sd, 1) | np.isclose(sd, 0)) and np.isclose(sd, 1).any()
    before = model.score(new, new_y)
    assert model.adapt(new) is model
    after = model.score(new, new_y)
    assert after >= 0.95 and after > before + 0.2
    # a per-channel gain scales the amplitude features and leaves the counts: the
    # person's own statistics take it out, whatever the gain
    plain, _, _ = people([np.ones(8)])
    np.testing.assert_allclose(model.predict_proba(new),
                               EmgHtdLda(adapt_features=True).fit(X, y, groups=groups)
                               .adapt(plain).predict_proba(plain), atol=1e-6)


def test_adapt_is_a_no_op_without_adapt_features():
    X, y, groups = people(list(GAINS))
    new, _, _ = people([NEW])
    model = EmgHtdLda().fit(X, y, groups=groups)
    before = model.predict_proba(new)
    assert model.adapt(new) is model
    np.testing.assert_array_equal(model.predict_proba(new), before)
    ungrouped = EmgHtdLda().fit(X, y)  # groups only matter to adapt_features
    np.testing.assert_array_equal(ungrouped.predict_proba(new), before)


def test_calibrate_learns_the_new_person_and_refuses_unseen_classes():
    X, y, groups = people(list(GAINS))
    new, new_y, _ = people([NEW])
    first, later = slice(0, None, 2), slice(1, None, 2)
    # plain, the person's rock contradicts the others' paper: their half of the windows
    # pulls the refit some way; standardised on their own windows, all the way
    for params, least in (({}, 0.6), ({"adapt_features": True}, 0.95)):
        model = EmgHtdLda(**params).fit(X, y, groups=groups)
        before = model.score(new[later], new_y[later])
        model.calibrate(new[first], new_y[first])
        assert model.score(new[later], new_y[later]) >= least > before
        model.calibrate(new[:1], new_y[:1])  # one window of one seen class
        model.calibrate(new[new_y == "rock"][:3], new_y[new_y == "rock"][:3])
        with pytest.raises(UserError, match="unseen classes"):
            model.calibrate(new[:2], np.array(["rock", "lizard"]))
    fresh = EmgHtdLda(adapt_features=True).fit(X, y, groups=groups)
    fresh.calibrate(new[:1], new_y[:1])  # unadapted, one window: no spread to adapt to


def test_bad_input_is_a_user_error_naming_it():
    X, y = emg_example(0)
    bad = X.copy()
    bad[0, 0] = np.nan
    with pytest.raises(UserError, match="sEMG windows"):
        EmgHtdLda().fit(bad, y)
    with pytest.raises(UserError, match=r"\[n, 8, samples\]"):
        EmgHtdLda().fit(X.reshape(len(X), 4, -1), y)
    with pytest.raises(UserError, match="groups: 3 labels for 60 windows"):
        EmgHtdLda().fit(X, y, groups=[1, 2, 3])
    with pytest.raises(UserError, match="at least 2 classes"):
        EmgHtdLda().fit(X, np.full(len(y), "rock"))
    with pytest.raises(UserError, match=r"EmgClassicPipeline\.classifier"):
        EmgClassicPipeline(classifier="knn").fit(X, y)
    with pytest.raises(UserError, match=r"EmgHtdLda\.C"):
        EmgHtdLda(C=0.0).fit(X, y)
    with pytest.raises(NotFittedError):
        EmgHtdLda(adapt_features=True).adapt(X)
    model = EmgHtdLda(adapt_features=True).fit(X, y)
    with pytest.raises(UserError, match="at least 2 windows"):
        model.adapt(X[:1])
    with pytest.raises(UserError, match="sEMG windows"):
        model.adapt(bad)
    with pytest.raises(UserError, match="800 features"):
        model.predict(X[:, :400])
