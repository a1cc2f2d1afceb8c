"""The paper's one-shot embedder: a CNN trained with a cosine triplet loss on state images.

Training as in §2.3.4: SGD without momentum (lr 0.001), batch 128 triplets, the learning
rate × 0.2 after 4 epochs without a better validation loss, early stopping after 10, the
best epoch's weights kept; the negative of each triplet is the image of another class
nearest to the anchor under the current network (searched among `negative_pool` random
candidates; 0 searches all), the positive a random image of its class (the paper) or the
farthest of `positive_pool` (0: of all). An epoch uses every training image
`anchor_repeats` times as an anchor. Same seed, thread count and precision → the same
weights, bit for bit.

Speed: a batch of 128 triplets names 384 images but only the distinct ones are embedded
(once each) and the triplets gathered from those embeddings — the same loss and
gradient, about half the convolutions. `precision = "bfloat16"` trains under
`torch.autocast` (1.9× a float32 step on CPUs with AVX-512 bf16 / AMX); `"auto"` picks it
where the CPU has those instructions and float32 elsewhere. Embeddings given to callers
(`transform`, the gallery) are always float32 computations.

`derivatives = True` feeds the net each state image with its rows' rate of change
(`state_image.time_derivative`) stacked below it, 24 × 50: on signs the net never trained
on, told apart across people, that is what carries a shake or a twist (strict-unseen
16-way 0.82 → 0.92 at the quick budget). Callers still give 12 × 50 state images.

`transform` gives 512-d embeddings; `predict` is 1-NN by d(x, y) against the fitted data,
so a sign taught once is recognised by comparing embeddings.
"""

from __future__ import annotations

import json
from contextlib import nullcontext
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
import torch
from safetensors.torch import load, save
from sklearn.base import BaseEstimator, ClassifierMixin, TransformerMixin
from sklearn.model_selection import train_test_split
from sklearn.utils import Tags

from common.errors import UserError
from common.params import check_ranges
from common.ranges import AT_LEAST_ONE, NON_NEGATIVE, POSITIVE, Range
from recognizers.embedding_net import StateImageNet, triplet_loss
from recognizers.metrics import cosine_distances
from recognizers.state_image import COLUMNS, ROWS, time_derivative

PRECISIONS = ("auto", "float32", "bfloat16")


def bf16_supported() -> bool:
    """Whether this CPU computes bfloat16 natively (AVX-512 bf16 or AMX); elsewhere
    autocast would emulate it and be slower than float32."""
    probes = ("_is_avx512_bf16_supported", "_is_amx_tile_supported")
    return any(getattr(torch.cpu, name, lambda: False)() for name in probes)


def resolve_precision(precision: str) -> str:
    """`"auto"` → `"bfloat16"` where the CPU supports it, else `"float32"`."""
    if precision not in PRECISIONS:
        raise UserError(f"TripletCNN.precision: {precision!r} is not one of "
                        f"{', '.join(PRECISIONS)}")
    if precision == "auto":
        return "bfloat16" if bf16_supported() else "float32"
    return precision


def warm_up() -> None:
    """What a process's first `fit` pays before it trains: torch imports `torch._dynamo`
    (about 2 s, hundreds of modules) when the first optimizer is built. A pool worker
    calls this as it starts (`executors.jobs.preload`), while its submitter prepares jobs."""
    torch.optim.SGD([torch.zeros(1, requires_grad=True)], lr=0.1)


def as_images(X: np.ndarray, rows: int | None = None) -> np.ndarray:
    """Accept (n, 12k, 50) state images — one hand's 12 rows, or k gloves' stacked — or a
    flattened one hand's (n, 600); return them float32. `rows`: what the net was fitted on."""
    X = np.asarray(X, dtype=np.float32)
    if X.ndim == 2 and X.shape[1] == (rows or ROWS) * COLUMNS:
        X = X.reshape(len(X), rows or ROWS, COLUMNS)
    if X.ndim != 3 or X.shape[2] != COLUMNS or X.shape[1] % ROWS or not X.shape[1]:
        raise UserError(f"expected state images of shape (n, {ROWS}, {COLUMNS}) (or {ROWS} "
                        f"rows a glove), got {X.shape}")
    if rows is not None and X.shape[1] != rows:
        raise UserError(f"state images of {X.shape[1]} rows for an embedder trained on "
                        f"{rows} ({rows // ROWS} glove(s))")
    if not np.isfinite(X).all():
        raise UserError("state images contain NaN or infinite values")
    return X


def _class_members(y: np.ndarray) -> dict:
    """label → (indices of that label, indices of every other label), for mining."""
    return {label: (np.flatnonzero(y == label), np.flatnonzero(y != label))
            for label in np.unique(y)}


class TripletCNN(ClassifierMixin, TransformerMixin, BaseEstimator):
    """Siamese / triplet CNN embedder with a 1-NN decision on top (scikit-learn API)."""

    param_ranges: ClassVar[dict[str, Range]] = {
        "width": AT_LEAST_ONE, "embedding_dim": AT_LEAST_ONE,
        "margin": NON_NEGATIVE,  # cosine distances lie in [0, 2]; 0 is plain ranking
        "learning_rate": POSITIVE, "momentum": Range(0, 1, high_open=True),
        "batch_size": AT_LEAST_ONE, "max_epochs": AT_LEAST_ONE,
        "lr_patience": NON_NEGATIVE, "lr_factor": Range(0, 1, low_open=True, high_open=True),
        "stop_patience": NON_NEGATIVE,  # 0: stop after the first epoch that is no better
        "validation_fraction": Range(0, 1, low_open=True, high_open=True),
        "negative_pool": NON_NEGATIVE,  # 0 searches every other-class image
        "positive_pool": NON_NEGATIVE,  # 1 draws a random one, 0 searches every one
        "anchor_repeats": AT_LEAST_ONE, "seed": NON_NEGATIVE,
    }

    def __init__(self, width: int = 32, embedding_dim: int = 512, margin: float = 0.2,
                 learning_rate: float = 0.001, momentum: float = 0.0, batch_size: int = 128,
                 max_epochs: int = 200, lr_patience: int = 4, lr_factor: float = 0.2,
                 stop_patience: int = 10, validation_fraction: float = 0.2,
                 negative_pool: int = 0, anchor_repeats: int = 1, seed: int = 0,
                 precision: Literal["auto", "float32", "bfloat16"] = "auto",
                 derivatives: bool = False, positive_pool: int = 1) -> None:
        self.width = width
        self.embedding_dim = embedding_dim
        self.margin = margin
        self.learning_rate = learning_rate
        self.momentum = momentum
        self.batch_size = batch_size
        self.max_epochs = max_epochs
        self.lr_patience = lr_patience
        self.lr_factor = lr_factor
        self.stop_patience = stop_patience
        self.validation_fraction = validation_fraction
        self.negative_pool = negative_pool
        self.anchor_repeats = anchor_repeats
        self.seed = seed
        self.precision = precision
        self.derivatives = derivatives
        self.positive_pool = positive_pool

    def __sklearn_tags__(self) -> Tags:
        tags = super().__sklearn_tags__()
        # input is 12×50 state images, (n, 12, 50) or flattened to exactly 600 columns —
        # not an arbitrary feature matrix, which is what every data-driven common check
        # of scikit-learn generates; `check_recognizer` covers it on state images instead
        tags.input_tags.two_d_array = False
        tags.input_tags.three_d_array = True
        tags.transformer_tags.preserves_dtype = ["float32"]  # embeddings are float32
        return tags

    @classmethod
    def example_data(cls, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
        from recognizers.nearest_neighbour import RawOneNN

        return RawOneNN.example_data(seed)

    # -- training ---------------------------------------------------------------------------
    def fit(self, X: np.ndarray, y: np.ndarray, X_val: np.ndarray | None = None,
            y_val: np.ndarray | None = None, progress=None, cancelled=None) -> TripletCNN:
        """Train on (X, y); validate on (X_val, y_val) or on a stratified split of X.

        `progress(epoch, max_epochs, losses)` is called after each epoch; `cancelled()` is
        polled between batches (it raises to stop).
        """
        check_ranges(self)
        self.precision_ = resolve_precision(self.precision)
        X, y = as_images(X), np.asarray(y)
        if X_val is None:
            try:
                X, X_val, y, y_val = train_test_split(
                    X, y, test_size=self.validation_fraction, random_state=self.seed,
                    stratify=y)
            except ValueError:  # too few items per class to stratify
                X, X_val, y, y_val = train_test_split(
                    X, y, test_size=self.validation_fraction, random_state=self.seed)
        X_val, y_val = as_images(X_val, X.shape[1]), np.asarray(y_val)
        names, counts = np.unique(y, return_counts=True)
        if len(names) < 2:
            raise UserError("triplet training needs at least two classes")
        if counts.max() < 2:  # no anchor would have a positive: not one triplet to learn
            raise UserError("triplet training needs a class with at least two examples")
        torch.manual_seed(self.seed)
        rng = np.random.default_rng(self.seed)
        self.classes_ = np.unique(y)
        self.rows_ = X.shape[1]
        inputs = self._inputs(X)
        self.mean_ = inputs.mean(axis=(0, 2)).astype(np.float32)
        self.std_ = (inputs.std(axis=(0, 2)) + 1e-3).astype(np.float32)
        self.model_ = self._network()
        optimizer = torch.optim.SGD(self.model_.parameters(), lr=self.learning_rate,
                                    momentum=self.momentum)
        scheduler = torch.optim.lr_scheduler.ReduceLROnPlateau(
            optimizer, factor=self.lr_factor, patience=self.lr_patience)
        tx, tv = self._standardised(inputs), self._tensor(X_val)
        best, best_state, waited = np.inf, None, 0
        self.history_: dict[str, list[float]] = {"train_loss": [], "val_loss": [], "lr": []}
        classes, val_classes = _class_members(y), _class_members(y_val)
        for epoch in range(self.max_epochs):
            triplets = self._mine(self._embed(tx, autocast=True), y, classes, rng,
                                  self.anchor_repeats)
            losses = self._train_epoch(tx, triplets, optimizer, cancelled)
            val_loss = self._loss(tv, y_val, val_classes, np.random.default_rng(self.seed + 1))
            self.history_["train_loss"].append(float(np.mean(losses)))
            self.history_["val_loss"].append(val_loss)
            self.history_["lr"].append(optimizer.param_groups[0]["lr"])
            scheduler.step(val_loss)
            if val_loss < best - 1e-6:
                best, waited = val_loss, 0
                best_state = {k: v.clone() for k, v in self.model_.state_dict().items()}
            else:
                waited += 1
            if progress is not None:
                progress(epoch + 1, self.max_epochs, self.history_)
            if waited >= self.stop_patience:
                break
        if best_state is not None:
            self.model_.load_state_dict(best_state)
        self.model_.eval()
        self.gallery_ = self.transform(X)
        self.gallery_labels_ = y
        return self

    def _autocast(self):
        """bfloat16 autocast when training in that precision, else nothing."""
        if getattr(self, "precision_", "float32") == "bfloat16":
            return torch.autocast("cpu", dtype=torch.bfloat16)
        return nullcontext()

    def _train_epoch(self, tx: torch.Tensor, triplets: np.ndarray, optimizer,
                     cancelled) -> list[float]:
        """One pass over the mined triplets; each batch embeds its distinct images once and
        gathers the anchor / positive / negative rows from them (the gather's backward sums
        a repeated image's gradients, so the update is the one of the stacked batch)."""
        self.model_.train()
        losses = []
        for start in range(0, len(triplets), self.batch_size):
            if cancelled is not None:
                cancelled()
            batch = triplets[start:start + self.batch_size]
            distinct, where = np.unique(batch.T.ravel(), return_inverse=True)
            with self._autocast():
                emb = self.model_(tx[torch.from_numpy(distinct)]).float()
            emb = emb[torch.from_numpy(where)]
            k = len(batch)
            loss = triplet_loss(emb[:k], emb[k:2 * k], emb[2 * k:], self.margin)
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
            losses.append(float(loss.detach()))
        return losses

    def _network(self) -> StateImageNet:
        """The net in `channels_last` layout: measured on these CPUs (oneDNN), a training
        epoch takes 0.83× the time of the default layout in float32 and 0.67× in bfloat16,
        embedding 380 images 0.51× (`benchmarks/teach_a_sign.py`); results agree with the
        default layout to ~1e-7 and are bit-identical run to run."""
        rows = self.rows_ * (2 if self.derivatives else 1)
        return StateImageNet(self.width, self.embedding_dim, rows).to(
            memory_format=torch.channels_last)

    def _inputs(self, X: np.ndarray) -> np.ndarray:
        """What the net reads of 12 × 50 state images: them, or with their rows' rates of
        change below (`derivatives`)."""
        return np.concatenate([X, time_derivative(X)], axis=1) if self.derivatives else X

    def _tensor(self, X: np.ndarray) -> torch.Tensor:
        return self._standardised(self._inputs(X))

    def _standardised(self, inputs: np.ndarray) -> torch.Tensor:
        """Net input, standardised row by row with the training statistics."""
        return torch.from_numpy((inputs - self.mean_[None, :, None]) / self.std_[None, :, None])

    def _embed(self, t: torch.Tensor, autocast: bool = False) -> np.ndarray:
        """Embeddings of `t` in eval mode; `autocast` (mining and validation during fit)
        uses the training precision, callers' embeddings are float32."""
        was_training = self.model_.training
        self.model_.eval()
        with torch.no_grad(), self._autocast() if autocast else nullcontext():
            out = torch.cat([self.model_(t[i:i + 512]).float() for i in range(0, len(t), 512)])
        self.model_.train(was_training)
        return out.numpy()

    def _mine(self, emb: np.ndarray, y: np.ndarray, classes: dict, rng: np.random.Generator,
              repeats: int) -> np.ndarray:
        """(anchor, positive, negative) index rows: the positive a random take of the
        anchor's class (`positive_pool` 1, the paper) or the farthest of its candidates,
        the negative the nearest of its candidates (`negative_pool`).

        Why a far positive can help: one sign taught by one person must be recognised when others
        show it, so what the embedding must pull together is a sign's most different
        takes (another person's signing space, glove); a random positive is mostly one
        that is already close. On hundreds of pseudo-signs it does (True/False across
        people AUC 0.84 → 0.93); on the paper's 16 signs the farthest take is an outlier
        the embedding chases (leave-one-performer-out 16-way 0.915 → 0.777), so the
        paper's random positive stays the default. `classes` maps a label to its members
        and non-members (`_class_members`), built once per fit, so an anchor costs its
        random draws and one row lookup; `emb` is `_embed(images, autocast=True)`."""
        dist = cosine_distances(emb)
        rows = []
        anchors = np.concatenate([rng.permutation(len(y)) for _ in range(repeats)])
        for a in anchors:
            members, others = classes[y[a]]
            same = members[members != a]
            if len(same) == 0:
                continue
            if 0 < self.negative_pool < len(others):
                others = rng.choice(others, self.negative_pool, replace=False)
            negative = others[np.argmin(dist[a, others])]
            rows.append((a, self._positive(same, dist[a], rng), negative))
        return np.asarray(rows, dtype=np.int64).reshape(-1, 3)

    def _positive(self, same: np.ndarray, dist: np.ndarray, rng: np.random.Generator
                  ) -> int:
        """The positive among `same` (the anchor's class): random, or the farthest of
        `positive_pool` random ones (0: of all) under the anchor's distances `dist`."""
        if self.positive_pool == 1:  # the paper's draw: runs before the pool keep their bits
            return int(rng.choice(same))
        if 0 < self.positive_pool < len(same):
            same = rng.choice(same, self.positive_pool, replace=False)
        return int(same[np.argmax(dist[same])])

    def _loss(self, t: torch.Tensor, y: np.ndarray, classes: dict,
              rng: np.random.Generator) -> float:
        emb = self._embed(t, autocast=True)  # mined and scored: embedded once
        triplets = self._mine(emb, y, classes, rng, 1)
        if len(triplets) == 0:
            return 0.0
        a, p, n = triplets.T
        e = torch.from_numpy(emb)
        return float(triplet_loss(e[a], e[p], e[n], self.margin))

    # -- using it ---------------------------------------------------------------------------
    def transform(self, X: np.ndarray) -> np.ndarray:
        """State images → embeddings (n × embedding_dim)."""
        self._check_fitted()
        return self._embed(self._tensor(as_images(X, self.rows_)))

    def pairwise(self, X: np.ndarray, Y: np.ndarray | None = None) -> np.ndarray:
        """d(x, y) of Eq. 2 between the embeddings of every X and every Y."""
        return cosine_distances(self.transform(X), None if Y is None else self.transform(Y))

    def predict(self, X: np.ndarray) -> np.ndarray:
        if not hasattr(self, "gallery_"):
            raise UserError("no examples to compare with: fit the embedder first")
        dist = cosine_distances(self.transform(X), self.gallery_)
        return self.gallery_labels_[np.argmin(dist, axis=1)]

    def _check_fitted(self) -> None:
        if not hasattr(self, "model_"):
            raise UserError("the embedder is not trained yet (call fit or load a checkpoint)")

    # -- checkpoints ------------------------------------------------------------------------
    def state_dict(self) -> dict[str, torch.Tensor]:
        """Network weights plus the input normalisation, as plain tensors (safetensors)."""
        self._check_fitted()
        state = {f"net.{k}": v.detach().clone(memory_format=torch.contiguous_format)
                 for k, v in self.model_.state_dict().items()}  # safetensors: contiguous
        state["input.mean"] = torch.from_numpy(self.mean_.copy())
        state["input.std"] = torch.from_numpy(self.std_.copy())
        return state

    def to_bytes(self) -> bytes:
        """The checkpoint as safetensors bytes (hyper-parameters in its metadata)."""
        return save(self.state_dict(), metadata={"params": json.dumps(dict(self.get_params()))})

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(self.to_bytes())
        return path

    @classmethod
    def from_bytes(cls, data: bytes, source: str = "checkpoint") -> TripletCNN:
        """A trained embedder from safetensors bytes (no pickle involved)."""
        try:
            header_len = int.from_bytes(data[:8], "little")
            header = json.loads(data[8:8 + header_len])
            params = json.loads(header.get("__metadata__", {}).get("params", "{}"))
            state = load(data)
            model = cls(**params)
            # the input statistics have a row per input row: one glove's 12 or more
            model.rows_ = len(state["input.mean"]) // (2 if model.derivatives else 1)
        except Exception as exc:  # any decoding failure means a bad file
            raise UserError(f"{source}: not a teach-a-sign checkpoint ({exc})") from None
        model.model_ = model._network()
        try:
            model.model_.load_state_dict({k[4:]: v for k, v in state.items()
                                          if k.startswith("net.")})
            model.mean_ = state["input.mean"].numpy()
            model.std_ = state["input.std"].numpy()
        except (RuntimeError, KeyError) as exc:
            raise UserError(f"{source}: weights do not fit the network ({exc})") from None
        model.model_.eval()
        return model

    @classmethod
    def load(cls, path: str | Path) -> TripletCNN:
        path = Path(path)
        if not path.is_file():
            raise UserError(f"checkpoint {str(path)!r} does not exist")
        return cls.from_bytes(path.read_bytes(), str(path))
