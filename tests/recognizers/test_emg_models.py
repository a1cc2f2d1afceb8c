"""The sEMG models: TD features + LDA, and what makes the DCNN hold on new people
(normalisation, AdaBN `adapt`, `calibrate`, pretraining and its cache)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

import recognizers
from common.errors import UserError
from recognizers.check import check_recognizer
from recognizers.emg_cnn import EmgCNN
from recognizers.emg_features import EmgTdLda, TDFeatures, emg_example, td_features
from recognizers.updating import UpdatingModule
from tests.sensors.test_myo_pretraining import write_person

torch.set_num_threads(1)
SMALL = {"width": 8, "epochs": 15, "batch_size": 16}


def person(seed: int, gains: np.ndarray | None = None, shift: int = 0, n: int = 30):
    """emg_example's three patterns (one fixed set for everyone), as worn by one person:
    per-channel `gains` (contact, muscle bulk) and the armband turned by `shift`."""
    X, y = emg_example(0, n=n)
    rng = np.random.default_rng(seed)
    X = X.reshape(len(X), 8, -1)
    X = np.round(rng.permutation(X, axis=2) * (1 if gains is None else gains[:, None]))
    return np.roll(np.clip(X, -128, 127), shift, axis=1).astype(np.float32), y


def test_td_features_measure_amplitude_and_frequency():
    t = np.arange(100)
    slow = 20 * np.sin(2 * np.pi * t / 20 + 0.1)  # whole periods: 5 and 10 of them
    fast = 20 * np.sin(2 * np.pi * t / 10 + 0.1)
    x = np.stack([slow, 2 * slow, fast, np.zeros(100)])[None]
    f = td_features(x).reshape(5, 4)  # MAV, RMS, WL, ZC, SSC × channel
    mav, rms, wl, zc, ssc = f
    assert mav[1] == pytest.approx(2 * mav[0]) and rms[1] == pytest.approx(2 * rms[0])
    assert mav[0] == pytest.approx(40 / np.pi, rel=0.02)
    assert rms[0] == pytest.approx(20 / np.sqrt(2), rel=0.02)
    assert wl[2] > 1.8 * wl[0] and zc[2] > 1.8 * zc[0] and zc[0] == pytest.approx(zc[1])
    assert ssc[2] > 1.8 * ssc[0] > 0
    assert not f[:, 3].any()  # a silent channel: every feature zero
    small = (fast / 50)[None, None]  # below threshold
    assert td_features(small, threshold=1.0)[0, 3] == 0 < td_features(small, 0.0)[0, 3]


def test_td_lda_is_registered_and_keeps_the_recognizer_contract():
    assert recognizers.get("emg-td-lda") is EmgTdLda
    check_recognizer(EmgTdLda())
    X, y = EmgTdLda.example_data(0)
    model = EmgTdLda().fit(X, y)
    np.testing.assert_allclose(model.predict_proba(X.reshape(len(X), 8, -1)),
                               model.predict_proba(X))
    assert TDFeatures().fit(X).transform(X).shape == (len(X), 40)


def test_td_lda_calibration_learns_a_new_person():
    X, y = person(1)
    model = EmgTdLda().fit(X, y)
    Xn, yn = person(2, shift=3)  # the armband worn turned by three electrodes
    before = model.score(Xn, yn)
    model.calibrate(Xn[::3], yn[::3])
    assert model.score(Xn[1::3], yn[1::3]) >= max(before + 0.3, 0.9)
    with pytest.raises(UserError, match="unseen classes"):
        model.calibrate(Xn[:2], np.array(["rock", "lizard"]))


@pytest.mark.parametrize("model", [EmgTdLda(), EmgCNN(**SMALL)])
def test_bad_windows_are_user_errors(model):
    X, y = person(1)
    with pytest.raises(UserError, match=r"\[n, 8, samples\]"):
        model.fit(X[:, :6], y)
    with pytest.raises(UserError, match="multiple of 8"):
        model.fit(X.reshape(len(X), -1)[:, :-3], y)
    with pytest.raises(UserError, match="NaN"):
        model.fit(np.full_like(X, np.nan), y)


def test_dcnn_normalisation_ignores_overall_gain():
    X, y = person(1)
    Xq, yq = person(2)
    quieter = np.round(0.2 * Xq)  # a weaker person, or a looser armband
    for normalise in ("window", "session"):
        model = EmgCNN(**SMALL, normalise=normalise).fit(X, y)
        assert model.score(X, y) > 0.9 and model.score(quieter, yq) > 0.9
    raw = EmgCNN(**SMALL, normalise="none", batch_norm=False).fit(X, y)
    assert raw.score(X, y) > 0.9 and raw.score(quieter, yq) < 0.6  # what it fixes


def test_adapt_brings_back_a_person_with_other_channel_gains():
    X, y = person(1)
    gains = np.array([4.0, 0.3, 2.5, 0.4, 3.0, 0.35, 2.0, 0.5])
    Xn, yn = person(2, gains=gains)
    model = EmgCNN(**SMALL).fit(X, y)
    before = model.score(Xn, yn)
    weights = [p.detach().clone() for p in model.module_.parameters()]
    model.adapt(Xn)  # unlabelled: statistics only
    assert all(torch.equal(a, b) for a, b in zip(weights, model.module_.parameters(),
                                                  strict=True))
    assert model.score(Xn, yn) >= max(before + 0.2, 0.85)
    with pytest.raises(UserError, match="0 sample"):
        model.adapt(Xn[:0])


def test_calibrate_learns_a_turned_armband_from_a_few_windows():
    X, y = person(1)
    Xn, yn = person(2, shift=2)
    model = EmgCNN(**SMALL).fit(X, y)
    before = model.score(Xn, yn)
    few = np.concatenate([np.flatnonzero(yn == c)[:5] for c in np.unique(yn)])
    rest = np.setdiff1d(np.arange(len(yn)), few)
    model.calibrate(Xn[few], yn[few])
    assert model.score(Xn[rest], yn[rest]) >= max(before + 0.3, 0.9)


def test_realign_finds_the_turn_without_changing_what_was_learnt():
    X, y = person(1)
    model = EmgCNN(**SMALL).fit(X, y)
    weights = [p.detach().clone() for p in model.module_.parameters()]
    Xn, yn = person(2, shift=3)
    assert model.score(Xn, yn) < 0.7
    assert model.realign(Xn[::4], yn[::4]) == 3
    assert model.score(Xn, yn) > 0.9 and model.score(np.roll(X, 3, axis=1), y) > 0.9
    assert all(torch.equal(a, b) for a, b in zip(weights, model.module_.parameters(),
                                                  strict=True))
    assert model.realign(X[::4], y[::4]) == 0  # the armband put back straight


def test_realign_of_an_adapted_model_retakes_its_statistics_under_the_turn():
    X, y = person(1)
    model = EmgCNN(**SMALL).fit(X, y)
    gains = np.array([3.0, 0.4, 2.0, 0.5, 2.5, 0.4, 2.0, 0.6])
    Xn, yn = person(2, gains=gains, shift=2)
    model.adapt(Xn)  # statistics taken in the unturned frame: wrong until realigned
    assert model.realign(Xn[::2], yn[::2]) == 2
    assert model.score(Xn[1::2], yn[1::2]) > 0.85


def test_saved_dcnn_carries_the_input_normalisation_its_weights_need():
    from recognizers.emg_cnn import network, window_normalise

    X, y = person(0, shift=2)
    model = EmgCNN(**SMALL, seed=0).fit(*person(1))
    model.realign(X, y)
    state = model.state_dict()
    shift = int(state["input.channel_shift"])
    assert shift == model.channel_shift_ != 0
    net = network(8, SMALL["width"], len(model.classes_), model.batch_norm).eval()
    net.load_state_dict({k[4:]: v for k, v in state.items() if k.startswith("net.")})
    x = np.roll(window_normalise(X.reshape(len(X), 8, -1)), -shift, axis=1)
    x = x / state["input.channel_scale"].numpy()[None, :, None]
    with torch.no_grad():
        proba = torch.softmax(net(torch.from_numpy(x.astype(np.float32))), dim=1).numpy()
    np.testing.assert_allclose(proba, model.predict_proba(X), atol=1e-5)


def test_updating_module_realigns_and_keeps_the_old_windows():
    X, y = person(1)
    model = EmgCNN(**SMALL).fit(X, y)
    Xn, yn = person(2, shift=1)
    module = UpdatingModule(model, X, y, eta=10, finetune_epochs=5)
    for start in range(0, 60, 10):
        module.observe_labels(Xn[start::6][:10], yn[start::6][:10])
    assert module.retrains >= 1 and module.dcnn is not model
    assert module.dcnn.channel_shift_ == 1 and model.channel_shift_ == 0  # a copy moved
    assert module.dcnn.score(Xn, yn) > 0.9
    assert module.dcnn.score(np.roll(X, 1, axis=1), y) > 0.9  # the old data, turned
    lda = UpdatingModule(EmgTdLda().fit(X, y), X, y, eta=10, mode="scratch")
    Xt, yt = person(3, shift=3)
    lda.observe_labels(Xt[::2], yt[::2])  # no realign: refit on old ∪ stream
    assert lda.retrains == 1 and isinstance(lda.dcnn, EmgTdLda)


def test_session_groups_in_fit():
    X, y = person(1)
    model = EmgCNN(**SMALL).fit(X, y, groups=np.arange(len(X)) % 3)
    assert model.score(X, y) > 0.9
    with pytest.raises(UserError, match="groups"):
        EmgCNN(**SMALL).fit(X, y, groups=np.zeros(3))
    with pytest.raises(UserError, match="normalise"):
        EmgCNN(normalise="per-moon").fit(X, y)


def test_dcnn_is_deterministic_and_leaves_the_global_rng():
    X, y = person(1)
    state = torch.random.get_rng_state()
    a = EmgCNN(**SMALL, roll=1, gain_jitter=0.2, noise=0.05).fit(X, y).predict_proba(X)
    b = EmgCNN(**SMALL, roll=1, gain_jitter=0.2, noise=0.05).fit(X, y).predict_proba(X)
    np.testing.assert_allclose(a, b, atol=1e-6)
    assert torch.equal(state, torch.random.get_rng_state())


def test_pretraining_is_cached_as_safetensors_and_loaded(tmp_path, monkeypatch):
    monkeypatch.setenv("HRI_CACHE_DIR", str(tmp_path / "cache"))
    for i, name in enumerate(("Female0", "Male0")):
        write_person(tmp_path / "data" / "myo-pretraining", name, samples=200, files=28,
                     seed=i)
    X, y = person(1)
    params = {**SMALL, "pretrain": str(tmp_path / "data"), "pretrain_epochs": 1}
    first = EmgCNN(**params).fit(X, y)
    cached = list((tmp_path / "cache" / "emg-pretrain").glob("dcnn-*.safetensors"))
    assert len(cached) == 1
    stamp = cached[0].stat().st_mtime_ns
    second = EmgCNN(**params).fit(X, y)  # read back, not trained again
    assert cached[0].stat().st_mtime_ns == stamp
    np.testing.assert_allclose(first.predict_proba(X), second.predict_proba(X), atol=1e-6)
    plain = EmgCNN(**SMALL).fit(X, y)
    assert not np.allclose(plain.predict_proba(X), first.predict_proba(X))
    from safetensors.torch import load_file

    state = load_file(cached[0])
    start = EmgCNN(**{**params, "epochs": 1})
    start._init_network(y)  # the network before fine-tuning: the pretrained layers
    assert torch.equal(start.module_[0].weight, state["0.weight"])


def test_pretraining_without_the_data(tmp_path, monkeypatch):
    X, y = person(1)
    with pytest.raises(UserError, match=str(tmp_path)):
        EmgCNN(**SMALL, pretrain=str(tmp_path)).fit(X, y)
    monkeypatch.setenv("HRI_DATA_DIR", str(tmp_path))
    with pytest.warns(UserWarning, match="without pretraining"):
        model = EmgCNN(**SMALL, pretrain="auto").fit(X, y)
    assert model.score(X, y) > 0.9
    with pytest.raises(UserError, match="8 channels"):
        EmgCNN(n_channels=1, pretrain="auto").fit(X.reshape(len(X), -1), y)


@pytest.mark.slow
def test_on_roshambo_adabn_and_calibration_beat_the_baseline(data_dir):
    from scenarios.rps_match.roshambo import session_windows
    from sensors.roshambo import read_roshambo

    d = session_windows(read_roshambo(data_dir))
    train, test = d.subject != 3, d.subject == 3
    lda = EmgTdLda().fit(d.emg[train], d.y[train]).score(d.emg[test], d.y[test])
    model = EmgCNN(epochs=15).fit(d.emg[train], d.y[train], groups=d.subject[train])
    plain = model.score(d.emg[test], d.y[test])
    adapted = model.adapt(d.emg[test]).score(d.emg[test], d.y[test])
    assert adapted > max(plain, lda) + 0.05
    first, later = test & (d.session == 1), test & (d.session > 1)
    model.calibrate(d.emg[first], d.y[first])
    assert model.score(d.emg[later], d.y[later]) > adapted
