"""The embedder a sign library keeps: which one, trained how, stored and loaded back.

Interactive teaching (`hri teach`, the TUI's Teach screen) builds its embedder from the
scenario's own component spec — the `standard` preset's `embedder` unless told otherwise
(the quick preset's is the same) —
so there is no second trainer with constants of its own. It trains on the broad
pseudo-sign vocabulary (as the strict-unseen protocol does), so the signs a user teaches
are as new to it as the paper signs are in that protocol, and it is cached under the user
cache folder after the first training. The library stores the spec
(name and every parameter) beside the checkpoint and the open-set threshold, so what
made the embeddings is on record and embeddings are never compared across networks.
A scenario run that trains the same network (its strict-unseen protocol on a vocabulary
drawn the same way) keeps it in that cache instead of leaving it to be trained again.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import recognizers
from common.errors import UserError
from common.settings import cache_dir, write_cache_file
from executors import make_executor
from executors.auto import free_cores
from executors.jobs import torch_threads
from recognizers.score_norm import CohortNorm
from scenarios.components import Component
from scenarios.config import build_config
from scenarios.teach_a_sign.config import PRESETS, TeachASignConfig
from scenarios.teach_a_sign.data import read_session
from scenarios.teach_a_sign.library import SignLibrary
from scenarios.teach_a_sign.protocol import train_fold
from scenarios.teach_a_sign.unseen import (
    SIGNERS,
    OpenSet,
    Vocabulary,
    vocabulary_embedder,
    vocabulary_open_set,
    vocabulary_split,
)

#: the preset whose embedder (and vocabulary size) `hri teach` trains, and whose runs keep
#: their strict-unseen network as that embedder (`keep_run_embedder`); the quick preset
#: has the same embedder spec
DEFAULT_PRESET = "standard"
#: part of the cache key: bump when what the default embedder trains on changes
#: (2: the vocabulary signed by `unseen.SIGNERS` people; the open-set threshold by
#: `unseen.open_set_threshold`'s recall rule; 3: the S-norm cohort and its threshold;
#: 4: the key names the vocabulary's size, so a run that trained the same can keep it;
#: 5: far positives, `unseen.vocabulary_embedder`; 6: the threshold at `config.RECALL`
#: 0.95)
CACHE_VERSION = 6
#: how `train_embedder` draws its vocabulary, besides its size, people and seed: the
#: config fields of a run that draws it the same way (their defaults)
DRAW = {"dataset": "synthetic", "vocabulary_repeats": 1, "validation_fraction": 0.2,
        "bad_rate": 0.12, "variability": 1.0, "velocity": False,
        "vocabulary_positives": "farthest"}


def preset_embedder(preset: str = DEFAULT_PRESET) -> Component:
    """The embedder spec of one of the scenario's presets."""
    return build_config(TeachASignConfig, PRESETS[preset]).embedder


def default_vocabulary(seed: int = 0, performers: int = 6, vocabulary: int | None = None,
                       signers: int = SIGNERS, workers: int = 1) -> Vocabulary:
    """The pseudo-sign demonstrations `train_embedder` trains on and calibrates with,
    drawn as `DRAW` says: generating them is a part of a cold cache's wait of its own.
    With `workers` > 1 a local pool of that many processes reads the sessions back once
    this one has drawn them (`data.synthetic_demos`): the same demonstrations, sooner."""
    with make_executor("local" if workers > 1 else "serial", workers=workers) as executor:
        executor.prestart((read_session.__module__,))  # starts while the draws are made
        return vocabulary_split(_count(vocabulary), performers, DRAW["vocabulary_repeats"],
                                seed, DRAW["validation_fraction"], DRAW["bad_rate"],
                                DRAW["variability"], signers=signers,
                                velocity=DRAW["velocity"], executor=executor)


def train_embedder(spec: Component | None = None, seed: int = 0, performers: int = 6,
                   vocabulary: int | None = None, signers: int = SIGNERS, threads: int = 1,
                   positives: str = DRAW["vocabulary_positives"]) -> tuple[Any, OpenSet]:
    """An embedder trained on the broad pseudo-sign vocabulary (the standard preset's
    `vocabulary` unless told; none of the 16 paper signs; signed by `signers` people, the
    standard preset's `performers` first; far positives unless `positives` says "random",
    `unseen.vocabulary_embedder`) and its open set: a cohort of its training
    demonstrations (`unseen.training_cohort`) and the threshold on S-norm scores against
    it, calibrated on pseudo-signs it did not train on (deterministic for the seed). The
    threshold does not depend on how many signs a library will hold
    (`unseen.open_set_threshold`): this one is for every library `hri teach` starts.
    Trained on `threads` torch threads: one gives the network a scenario run's
    strict-unseen protocol trains (each of its folds has one thread), bit for bit; more
    give the same recipe sooner, with float rounding of their own (same threads, same
    bits); the vocabulary is read on as many processes (`default_vocabulary`)."""
    spec = spec or preset_embedder()
    v = default_vocabulary(seed, performers, vocabulary, signers, workers=threads)
    d = v.demos
    with torch_threads(threads):
        model = train_fold(vocabulary_embedder(spec.build(seed=seed), positives),
                           d.images[v.train], d.labels[v.train], d.images[v.val],
                           d.labels[v.val])
    return model, vocabulary_open_set(model, v, seed)


def cached_embedder(spec: Component | None = None, seed: int = 0, performers: int = 6,
                    vocabulary: int | None = None, signers: int = SIGNERS,
                    threads: int | None = None) -> tuple[Any, OpenSet]:
    """`train_embedder`'s result, trained once per spec and seed and kept under the user
    cache folder (`<cache>/teach-a-sign/embedder-<key>.safetensors`, its threshold beside
    it in JSON and its cohort in `.cohort.npy`: all loaded without pickle). An embedder
    without a checkpoint format is trained every time. A training here has the cores
    nobody else is using (`threads`, default: the free cores, at least one): a user
    waiting on `hri teach` gets the network in about two thirds of one thread's time on
    two cores; the entry records how many threads trained it."""
    spec = spec or preset_embedder()
    cls = recognizers.get(spec.name)
    keeps = hasattr(cls, "load")
    stem, recipe = _entry(spec, seed, performers, _count(vocabulary), signers)
    kept = _load(cls, stem) if keeps else None
    if kept is not None:
        return kept
    threads = threads or max(1, free_cores())
    model, open_set = train_embedder(spec, seed, performers, vocabulary, signers, threads)
    if keeps:
        _keep(stem, recipe | {"threads": threads}, model, open_set)
    return model, open_set


def keep_run_embedder(config: TeachASignConfig, model: Any, vocabulary: Vocabulary) -> bool:
    """Keep a run's strict-unseen network in the cache as `cached_embedder` would have
    trained it, when the run drew its vocabulary as `train_embedder` does (`DRAW`), so
    `hri teach` after `hri run teach-a-sign --preset standard` does not train the same
    network again (minutes); whether the run's network is that one."""
    if any(getattr(config, field) != value for field, value in DRAW.items()) or not hasattr(
            model, "to_bytes"):
        return False
    stem, recipe = _entry(config.embedder, config.seed, config.performers, config.vocabulary,
                          SIGNERS)
    if _load(type(model), stem) is None:
        _keep(stem, recipe | {"threads": 1}, model,
              vocabulary_open_set(model, vocabulary, config.seed))
    return True


def _count(vocabulary: int | None) -> int:
    return vocabulary or build_config(TeachASignConfig, PRESETS[DEFAULT_PRESET]).vocabulary


def _entry(spec: Component, seed: int, performers: int, vocabulary: int, signers: int
           ) -> tuple[Path, dict]:
    """The cache entry's path stem and the recipe it is keyed by."""
    recipe = {"version": CACHE_VERSION, "spec": spec.record(), "seed": seed,
              "performers": performers, "signers": signers, "vocabulary": vocabulary,
              "positives": DRAW["vocabulary_positives"]}  # `unseen.vocabulary_embedder`'s
    key = hashlib.sha256(json.dumps(recipe, sort_keys=True).encode()).hexdigest()[:16]
    return cache_dir() / "teach-a-sign" / f"embedder-{key}", recipe


def _files(stem: Path) -> tuple[Path, Path, Path]:
    weights, meta, cohort = (stem.with_name(stem.name + end) for end in (
        ".safetensors", ".json", ".cohort.npy"))
    return weights, meta, cohort


def _load(cls: Any, stem: Path) -> tuple[Any, OpenSet] | None:
    """The kept embedder and its open set; None when there is none or it is damaged (a
    damaged cache entry is trained again, not trusted)."""
    weights, meta, cohort = _files(stem)
    if not (weights.exists() and meta.exists() and cohort.exists()):
        return None
    try:
        kept = json.loads(meta.read_text())
        return cls.load(weights), OpenSet(float(kept["threshold"]), CohortNorm.load(
            cohort, int(kept["cohort_top_k"])))
    except (OSError, ValueError, KeyError, UserError):
        return None


def _keep(stem: Path, recipe: dict, model: Any, open_set: OpenSet) -> None:
    weights, meta, cohort = _files(stem)
    for path, data in ((weights, model.to_bytes()), (cohort, open_set.cohort.npy_bytes()), (
            meta, json.dumps(recipe | {"threshold": open_set.threshold,
                                       "cohort_top_k": open_set.cohort.top_k},
                             indent=1).encode())):
        write_cache_file(path, data)


def store_embedder(library: SignLibrary, model: Any, open_set: OpenSet,
                   spec: Component, reading: str = "") -> None:
    """Keep `model` (its checkpoint), its open set, its spec and how its demonstration
    files are read (`reading.GloveReading.record`; none: the Neuron glove's) in
    `library`."""
    if not hasattr(model, "to_bytes"):
        raise UserError(f"embedder {spec.name!r} cannot be kept in a sign library: it has "
                        "no checkpoint (to_bytes / from_bytes)")
    library.set_model(model.to_bytes(), open_set.threshold,
                      int(getattr(model, "embedding_dim", 0)),
                      embedder=json.dumps(spec.record()), cohort=open_set.cohort,
                      reading=reading)


def library_embedder(library: SignLibrary, new: tuple[Any, OpenSet] | None = None,
                     spec: Component | None = None, reading: str = "") -> Any:
    """The embedder stored in `library`; a library without one stores `new` (a trained
    model and its open set, made from `spec`, reading files as `reading` says), else
    trains `spec` (default: the standard preset's embedder, on the broad vocabulary, cached
    after the first time) first."""
    stored = library.model()
    if stored is not None:
        name = json.loads(library.embedder() or '{"name": "triplet-cnn"}')["name"]
        return recognizers.get(name).from_bytes(stored, library.path)
    spec = spec or preset_embedder()
    model, open_set = new if new is not None else cached_embedder(spec)
    store_embedder(library, model, open_set, spec, reading)
    return model


def load_checkpoint(path: str | Path, name: str = "triplet-cnn") -> Any:
    """A trained embedder from a run's `models/*.safetensors` (no pickle involved)."""
    cls = recognizers.get(name)
    if not hasattr(cls, "load"):
        raise UserError(f"recognizer {name!r} has no checkpoint format")
    return cls.load(path)
