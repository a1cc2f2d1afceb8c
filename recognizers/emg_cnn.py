"""A 1-D convolutional network on raw 8-channel sEMG windows (the paper's DCNN).

Input rows are `[8, W]` windows (or the same flattened channel-major, `8·W` columns),
raw Myo int8 values. Three convolution blocks and a global average pool: a rectified
convolution followed by averaging is a learnt band-limited energy per channel, which is
what separates grip from extension. Training is deterministic for a `seed` at one thread
(`torch.random.fork_rng` keeps the caller's global RNG untouched). `partial_fit`
continues from the current weights, which the updating module uses to fine-tune.

What makes it hold on people it never saw (each measured in benchmarks/roshambo_emg.py):

- `normalise`: `"window"` divides a window by its RMS over all channels (a person's or a
  session's overall gain goes, the pattern across channels stays); `"session"` then
  divides each channel by its RMS over one group of windows — each `groups` value in
  `fit` (a person or a session), the new person's windows in `adapt` — so one
  electrode's contact or one muscle's bulk does not read as a gesture;
- augmentation, off by default (on Roshambo it did not help): circular channel `roll`
  (the armband turned by up to that many electrodes), per-channel `gain_jitter`
  (log-normal σ) and `noise` (Gaussian, a fraction of the window's RMS);
- `batch_norm` and `adapt(X)`: AdaBN — the new person's unlabelled windows replace the
  normalisation statistics, nothing else changes;
- `pretrain`: the convolution layers start from a 7-gesture network trained on the 22
  people of the Myo pre-training set (`load_pretrained`, cached as safetensors);
- `calibrate(X, y)`: a few labelled windows of the new person fine-tune the fitted
  network with its statistics frozen (adapted first to `X` unless `adapt` ran since);
- `realign(X, y)`: the updating module's first answer to a turned armband — the
  electrode shift under which the network explains the labelled windows.
"""

from __future__ import annotations

import hashlib
import json
import warnings
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
import torch
from sklearn.utils.validation import check_is_fitted
from torch import nn

from common.errors import UserError
from common.params import check_ranges
from common.ranges import AT_LEAST_ONE, NON_NEGATIVE, POSITIVE, Range
from common.settings import cache_dir, data_dir, write_cache_file
from recognizers.emg_features import EmgClassifier, emg_example, validate_windows
from sensors.myo_pretraining import (
    CHANNELS,
    GESTURES,
    pretraining_root,
    pretraining_windows,
    read_myo_pretraining,
)

__all__ = ["EmgCNN", "emg_example", "load_pretrained", "network"]

NORMALISATIONS = ("none", "window", "session")
#: part of the pretraining cache key: bump when what pretraining does changes
PRETRAIN_VERSION = 1


def network(channels: int, width: int, classes: int, batch_norm: bool = False) -> nn.Module:
    """The DCNN; with `batch_norm` each convolution is followed by a BatchNorm."""
    def norm(c: int) -> nn.Module:
        return nn.BatchNorm1d(c) if batch_norm else nn.Identity()

    # ceil_mode pooling keeps a window of any length ≥ 1 alive through both poolings; on
    # the 100-sample windows in use (100 → 50 → 25) it pools exactly as floor mode does
    return nn.Sequential(
        nn.Conv1d(channels, width, 7, padding=3), norm(width), nn.ReLU(),
        nn.MaxPool1d(2, ceil_mode=True),
        nn.Conv1d(width, 2 * width, 5, padding=2), norm(2 * width), nn.ReLU(),
        nn.MaxPool1d(2, ceil_mode=True),
        nn.Conv1d(2 * width, 2 * width, 3, padding=1), norm(2 * width), nn.ReLU(),
        nn.AdaptiveAvgPool1d(1), nn.Flatten(), nn.Linear(2 * width, classes),
    )


def window_normalise(x: np.ndarray) -> np.ndarray:
    """`[n, c, W]` / each window's RMS over channels and samples (+1 count, so silence
    stays silence instead of amplified noise)."""
    return x / (np.sqrt((x ** 2).mean(axis=(1, 2), keepdims=True)) + 1.0)


def channel_rms(x: np.ndarray) -> np.ndarray:
    """Per-channel RMS of `[n, c, W]` windows (a floor keeps a dead channel finite)."""
    return np.maximum(np.sqrt((x ** 2).mean(axis=(0, 2))), 1e-3).astype(np.float32)


def augment(x: torch.Tensor, gen: torch.Generator, roll: int, gain: float,
            noise: float) -> torch.Tensor:
    """Random electrode shift (circular roll within ±`roll`), per-channel gain and noise."""
    n, c = x.shape[:2]
    if roll:
        shift = torch.randint(-roll, roll + 1, (n,), generator=gen)
        idx = (torch.arange(c)[None, :] - shift[:, None]) % c
        x = torch.gather(x, 1, idx[:, :, None].expand_as(x))
    if gain:
        x = x * torch.exp(gain * torch.randn(n, c, 1, generator=gen))
    if noise:
        rms = x.pow(2).mean(dim=(1, 2), keepdim=True).sqrt()
        x = x + noise * rms * torch.randn(x.shape, generator=gen)
    return x


def batches(n: int, size: int, order: torch.Tensor) -> list[torch.Tensor]:
    """`order` cut into ⌈n/size⌉ near-equal batches: none is left with a single window,
    which a BatchNorm could not normalise."""
    return list(torch.tensor_split(order, max(1, -(-n // size)))) if n else []


class EmgCNN(EmgClassifier):
    """DCNN on sEMG windows; `scale` maps int8 counts to about unit range (`normalise =
    "none"`; the other normalisations bring windows to unit range themselves).

    A row is one window flattened channel-major (`n_channels · samples` columns), so a
    2-D feature matrix of any width is `n_channels` series of `width / n_channels`
    samples; with `n_channels=1` scikit-learn's common checks run on it unchanged.
    """

    param_ranges: ClassVar[dict[str, Range]] = {
        "n_channels": AT_LEAST_ONE, "width": AT_LEAST_ONE, "epochs": AT_LEAST_ONE,
        "batch_size": AT_LEAST_ONE, "lr": POSITIVE, "scale": POSITIVE, "seed": NON_NEGATIVE,
        "roll": NON_NEGATIVE, "gain_jitter": NON_NEGATIVE, "noise": NON_NEGATIVE,
        "pretrain_epochs": AT_LEAST_ONE, "calibration_epochs": AT_LEAST_ONE,
    }

    def __init__(self, n_channels: int = 8, width: int = 16, epochs: int = 12,
                 batch_size: int = 64, lr: float = 3e-3, scale: float = 1 / 32,
                 seed: int = 0, normalise: Literal["none", "window", "session"] = "session",
                 batch_norm: bool = True, roll: int = 0, gain_jitter: float = 0.0,
                 noise: float = 0.0, pretrain: str = "", pretrain_epochs: int = 5,
                 calibration_epochs: int = 30) -> None:
        self.n_channels = n_channels
        self.width = width
        self.epochs = epochs
        self.batch_size = batch_size
        self.lr = lr
        self.scale = scale
        self.seed = seed
        self.normalise = normalise
        self.batch_norm = batch_norm
        self.roll = roll
        self.gain_jitter = gain_jitter
        self.noise = noise
        self.pretrain = pretrain
        self.pretrain_epochs = pretrain_epochs
        self.calibration_epochs = calibration_epochs

    def _check_params(self) -> None:
        check_ranges(self)
        if self.normalise not in NORMALISATIONS:
            raise UserError(f"EmgCNN.normalise: must be one of {', '.join(NORMALISATIONS)}"
                            f", got {self.normalise!r}")

    def _validate(self, X: np.ndarray, y: np.ndarray | str | None = "no_validation",
                  reset: bool = False) -> tuple[np.ndarray, np.ndarray | None]:
        return validate_windows(self, X, y, reset)

    def _scaled(self, X: np.ndarray) -> np.ndarray:
        """Validated rows → `[n, n_channels, samples]` after the window normalisation."""
        x = X.reshape(len(X), self.n_channels, -1)
        return x * np.float32(self.scale) if self.normalise == "none" else window_normalise(x)

    def _turned(self, X: np.ndarray) -> np.ndarray:
        """`_scaled`, its channels turned back by the armband's `channel_shift_`."""
        x = self._scaled(X)
        return np.roll(x, -self.channel_shift_, axis=1) if self.channel_shift_ else x

    def _windows(self, X: np.ndarray) -> torch.Tensor:
        """Validated rows → the network's input: normalised by the channel RMS fitted or
        adapted, turned back by the armband's `channel_shift_`."""
        x = self._turned(X)
        if self.normalise == "session":
            x = x / self.channel_scale_[None, :, None]
        return torch.from_numpy(np.ascontiguousarray(x, dtype=np.float32))

    def _session_windows(self, X: np.ndarray, groups: np.ndarray | None) -> torch.Tensor:
        """Training input: each group normalised by its own channel RMS, and the RMS of
        all of them kept for windows whose session is not known."""
        if groups is not None and np.shape(groups) != (len(X),):
            raise UserError(f"groups: {np.size(groups)} labels for {len(X)} windows")
        x = self._scaled(X)
        if self.normalise != "session":
            return torch.from_numpy(np.ascontiguousarray(x, dtype=np.float32))
        self.channel_scale_ = channel_rms(x)
        if groups is None:
            return self._windows(X)
        groups = np.asarray(groups)
        out = np.empty_like(x, dtype=np.float32)
        for g in np.unique(groups):
            mask = groups == g
            out[mask] = x[mask] / channel_rms(x[mask])[None, :, None]
        return torch.from_numpy(out)

    def _init_network(self, classes: np.ndarray) -> None:
        self.classes_ = np.unique(classes)
        with torch.random.fork_rng():
            torch.manual_seed(self.seed)
            self.module_ = network(self.n_channels, self.width, len(self.classes_),
                                   self.batch_norm)
        self.channel_shift_ = 0
        if self.pretrain:
            load_pretrained(self)

    def fit(self, X: np.ndarray, y: np.ndarray, groups: np.ndarray | None = None) -> EmgCNN:
        """Train afresh; `groups` (a person or session per window) lets `normalise =
        "session"` normalise each group's channels by its own statistics."""
        self._check_params()
        X, y = self._validate(X, y, reset=True)
        self._init_network(y)
        xs = self._session_windows(X, groups)
        return self._train(xs, y, self.epochs, self.seed)

    def partial_fit(self, X: np.ndarray, y: np.ndarray, classes: np.ndarray | None = None,
                    epochs: int | None = None) -> EmgCNN:
        """Fine-tune the fitted network on `X, y` (classes must be known ones).

        Unfitted, it starts a network for `classes` (default: those in `y`), as
        scikit-learn's incremental learners do, so `partial_fit` alone can train it.
        """
        first = not hasattr(self, "module_")
        X, y = self._validate(X, y, reset=first)
        if first:
            self._check_params()
            self._init_network(y if classes is None else classes)
            xs = self._session_windows(X, None)
        else:
            xs = self._windows(X)
        self._check_known(y)
        return self._train(xs, y, epochs or self.epochs, self.seed if first else self.seed + 1)

    def adapt(self, X: np.ndarray) -> EmgCNN:
        """AdaBN: the statistics of a new person's (or session's) unlabelled windows
        replace the fitted ones — the channel RMS of `normalise="session"` and the
        running mean and variance of every BatchNorm. Weights are untouched."""
        check_is_fitted(self)
        X, _ = self._validate(X)
        if self.normalise == "session":
            self.channel_scale_ = channel_rms(self._turned(X))
        norms = [m for m in self.module_.modules() if isinstance(m, nn.BatchNorm1d)]
        if norms:
            torch.set_num_threads(1)
            momenta = [m.momentum for m in norms]
            for m in norms:
                m.reset_running_stats()
                m.momentum = None  # a cumulative average: exactly the statistics of X
            self.module_.train()
            try:
                with torch.no_grad():
                    self.module_(self._windows(X))
            except ValueError as exc:  # one value per channel: no variance to take
                raise UserError(f"adapt(): {exc}") from None
            finally:
                for m, momentum in zip(norms, momenta, strict=True):
                    m.momentum = momentum
                self.module_.eval()
        self.adapted_ = True
        return self

    def realign(self, X: np.ndarray, y: np.ndarray) -> int:
        """The armband turned: the circular channel shift under which the fitted network
        best explains labelled windows `X, y` becomes `channel_shift_` (kept as is when no
        other shift explains them better); returns it. The weights are not changed, so
        what the network knew still holds, read through the turned electrodes; adapted
        statistics are re-taken from `X` under each shift tried (they depend on it)."""
        check_is_fitted(self)
        X, y = self._validate(X, y)
        current, readapt = self.channel_shift_, getattr(self, "adapted_", False)
        scores = []
        for shift in range(self.n_channels):
            self.channel_shift_ = shift
            if readapt:
                self.adapt(X)
            scores.append(float(np.mean(self.predict(X) == y)))
        best = int(np.argmax(scores))
        self.channel_shift_ = best if scores[best] > scores[current] else current
        if readapt:
            self.adapt(X)
        return self.channel_shift_

    def calibrate(self, X: np.ndarray, y: np.ndarray) -> EmgCNN:
        """Fine-tune the fitted network on a new person's few labelled windows
        (`calibration_epochs` passes, statistics frozen: a handful of windows cannot
        estimate them, so they come from `adapt` — on `X` itself unless it ran)."""
        check_is_fitted(self)
        X, y = self._validate(X, y)
        self._check_known(y)
        if not getattr(self, "adapted_", False):
            self.adapt(X)
        return self._train(self._windows(X), y, self.calibration_epochs, self.seed + 2,
                           freeze_statistics=True)

    def _check_known(self, y: np.ndarray) -> None:
        unknown = set(np.unique(y)) - set(self.classes_)
        if unknown:
            raise UserError(f"cannot fine-tune on unseen classes {sorted(unknown)}")

    def _train(self, xs: torch.Tensor, y: np.ndarray, epochs: int, seed: int,
               freeze_statistics: bool = False) -> EmgCNN:
        if self.batch_norm and not freeze_statistics and len(xs) < 2:
            raise UserError("sEMG windows: batch_norm needs at least 2 windows to train its "
                            f"statistics, got {len(xs)} sample")
        torch.set_num_threads(1)
        ys = torch.from_numpy(np.searchsorted(self.classes_, y).astype(np.int64))
        self.adapted_ = freeze_statistics and getattr(self, "adapted_", False)
        gen = torch.Generator().manual_seed(seed)
        opt = torch.optim.Adam(self.module_.parameters(), lr=self.lr)
        loss_fn = nn.CrossEntropyLoss()
        self.module_.train(not freeze_statistics)
        for _ in range(epochs):
            for idx in batches(len(xs), self.batch_size, torch.randperm(len(xs), generator=gen)):
                opt.zero_grad()
                x = augment(xs[idx], gen, self.roll, self.gain_jitter, self.noise)
                loss_fn(self.module_(x), ys[idx]).backward()
                opt.step()
        self.module_.eval()
        return self

    def predict_proba(self, X: np.ndarray) -> np.ndarray:
        check_is_fitted(self)
        X, _ = self._validate(X)
        torch.set_num_threads(1)
        with torch.no_grad():
            return torch.softmax(self.module_(self._windows(X)), dim=1).numpy()

    def state_dict(self) -> dict[str, torch.Tensor]:
        """Weights (`net.*`) and what windows pass before them (`input.*`: the session
        channel RMS, the armband's shift) as tensors: the weights alone predict wrongly."""
        check_is_fitted(self)
        state = {f"net.{k}": v.detach().clone() for k, v in self.module_.state_dict().items()}
        state["input.channel_shift"] = torch.tensor([self.channel_shift_])
        if self.normalise == "session":
            state["input.channel_scale"] = torch.from_numpy(np.float32(self.channel_scale_))
        return state


def pretrain_folder(setting: str) -> Path | None:
    """`EmgCNN.pretrain` → the pre-training people's folder. `"auto"`: the data folder's
    `myo-pretraining/` (`HRI_DATA_DIR`), or None with a warning when there is none; any
    other value is a folder that must hold the recordings (else `UserError`)."""
    if setting == "auto":
        try:
            return pretraining_root(data_dir())
        except UserError:
            warnings.warn("EmgCNN.pretrain='auto': no myo-pretraining/ in HRI_DATA_DIR; "
                          "training without pretraining", stacklevel=3)
            return None
    return pretraining_root(setting)


def load_pretrained(model: EmgCNN) -> None:
    """Start `model.module_`'s layers below its head from a network trained on the Myo
    pre-training people's seven gestures (trained once per recipe, then read from
    `<cache>/emg-pretrain/dcnn-<key>.safetensors`, no pickle involved)."""
    if model.n_channels != CHANNELS:
        raise UserError(f"EmgCNN.pretrain: the pre-training set has 8 channels, the model "
                        f"{model.n_channels}")
    root = pretrain_folder(model.pretrain)
    if root is None:
        return
    from safetensors.torch import load_file, save

    files = sorted(root.glob("*/training0/classe_*.dat"))
    recipe = {"version": PRETRAIN_VERSION, "files": len(files),
              "bytes": sum(f.stat().st_size for f in files),
              **{k: getattr(model, k) for k in ("width", "normalise", "batch_norm", "seed",
                                                "pretrain_epochs", "batch_size", "lr",
                                                "roll", "gain_jitter", "noise", "scale")}}
    key = hashlib.sha256(json.dumps(recipe, sort_keys=True).encode()).hexdigest()[:16]
    path = cache_dir() / "emg-pretrain" / f"dcnn-{key}.safetensors"
    try:
        state = load_file(path)
    except Exception:  # absent or unreadable: (re)train and store it
        state = _pretrained_state(model, root)
        write_cache_file(path, save(state, metadata={"recipe": json.dumps(recipe)}))
    head = str(len(model.module_) - 1)
    model.module_.load_state_dict({k: v for k, v in state.items()
                                   if not k.startswith(head + ".")}, strict=False)


def _pretrained_state(model: EmgCNN, root: Path) -> dict[str, torch.Tensor]:
    X, y, person = pretraining_windows(read_myo_pretraining(root))
    names = np.array(GESTURES)
    source = EmgCNN(**{**model.get_params(), "pretrain": "", "epochs": model.pretrain_epochs})
    source.fit(X, names[y], groups=person)
    return {k: v.detach().clone().contiguous() for k, v in source.module_.state_dict().items()}
