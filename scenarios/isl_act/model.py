"""isl-act's model from the scenario's config: what a run saves in `model/` and what
`hri classify` uses without `--model`.

Both are built by `fit_model` from an `IslActConfig` (its features and its `classifier`
component), and the model folder records that config, so a model says what trained it
and the interactive path has no trainer with settings of its own. The default model is
the `standard` preset's (20 gestures; `quick` is a smoke run on the paper's 8): the same
videos, features and classifier as `hri run isl-act --preset standard`, so it equals
that run's `model/` folder (the `robot` protocol saves it), and such a run keeps its
model as the default one when none is kept yet. Which protocols a run does changes no
model, so `protocols` is left out of the comparison and of the folder's name.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from common.settings import cache_dir
from recognizers.isl_model import IslModel, load_model
from recognizers.isl_model import describe as describe_model
from scenarios.config import build_config, config_to_dict
from scenarios.isl_act.config import PRESETS, IslActConfig
from scenarios.isl_act.data import histograms, set_motion, synthetic_set

Progress = Callable[[int, int, str], None]
DEFAULT_MODEL_PRESET = "standard"


def fit_model(config: IslActConfig, X: np.ndarray, y: np.ndarray,
              frame_size: tuple[int, int]) -> IslModel:
    """`config`'s classifier (seeded by `config.seed`) fitted on histograms `X`, with
    `config`'s features for new videos and the config recorded."""
    return IslModel(config.features(), config.classifier.name,
                    config.classifier.build(seed=config.seed), X, y, frame_size,
                    config_to_dict(config))


def default_model_config() -> IslActConfig:
    return build_config(IslActConfig, PRESETS[DEFAULT_MODEL_PRESET],
                        f"preset {DEFAULT_MODEL_PRESET}")


def default_model_folder(config: IslActConfig | None = None) -> Path:
    """The cache folder of the model `config` (default: the preset's) trains: named by its
    video set and a hash of the whole config, so a changed preset trains a new model."""
    config = config or default_model_config()
    text = json.dumps(_model_settings(config), sort_keys=True)
    digest = hashlib.sha256(text.encode()).hexdigest()[:12]
    return cache_dir() / "isl-model" / f"{config.video_spec().key()}-{digest}"


def default_model(progress: Progress | None = None) -> IslModel:
    """The model `hri classify` uses without `--model`: the `standard` preset's, trained
    (rendering its videos if needed) on first use and cached."""
    config = default_model_config()
    folder = default_model_folder(config)
    if folder.is_dir():
        return load_model(folder)
    videos = synthetic_set(config.video_spec(), progress)
    motions, _ = set_motion(videos, config.features(), progress)
    X = histograms(motions, config.bins, config.min_magnitude)
    model = fit_model(config, X, videos.labels, videos.frame_size)
    _store(model, folder)
    return model


def keep_default_model(config: IslActConfig, model: IslModel) -> bool:
    """Keep a run's `model` as the default model when the run's config is the default
    model's (`hri run isl-act --preset standard`, whichever protocols besides `robot`) and
    none is kept yet, so `hri classify` uses it without computing every video's motion
    again; whether `config` is that one."""
    if _model_settings(config) != _model_settings(default_model_config()):
        return False
    folder = default_model_folder(config)
    if not folder.is_dir():
        _store(model, folder)
    return True


def _model_settings(config: IslActConfig) -> dict:
    """`config` as plain values, less what does not change its model (`protocols`): a
    config without protocols (an earlier version's) names the same folder."""
    return {k: v for k, v in config_to_dict(config).items() if k != "protocols"}


def _store(model: IslModel, folder: Path) -> None:
    """Save `model` as `folder`, atomically (a half-written model is never found)."""
    folder.parent.mkdir(parents=True, exist_ok=True)
    partial = Path(tempfile.mkdtemp(prefix=f".{folder.name}-", dir=folder.parent))
    try:
        model.save(partial)
        partial.rename(folder)  # another process may have won the race: theirs is as good
    except OSError:
        if not folder.is_dir():
            raise
    finally:
        shutil.rmtree(partial, ignore_errors=True)


__all__ = ["DEFAULT_MODEL_PRESET", "IslModel", "default_model", "default_model_config",
           "default_model_folder", "describe_model", "fit_model", "keep_default_model",
           "load_model"]
