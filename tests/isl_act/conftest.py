"""A private cache folder for the isl-act tests (videos and models rendered there, once),
and the one quick-preset run every test of a run's tables, metrics or model shares."""

from __future__ import annotations

import os

import pytest
from isl_runs import SCENARIO, tiny

import scenarios.isl_act.model as model_module
from scenarios.events import Recorder


@pytest.fixture(scope="session")
def isl_cache(tmp_path_factory):
    folder = tmp_path_factory.mktemp("hri-cache")
    before = os.environ.get("HRI_CACHE_DIR")
    os.environ["HRI_CACHE_DIR"] = str(folder)
    yield folder
    if before is None:
        os.environ.pop("HRI_CACHE_DIR", None)
    else:
        os.environ["HRI_CACHE_DIR"] = before


@pytest.fixture(scope="session")
def quick_run(isl_cache):
    """`hri run isl-act --preset quick`, once per session: (config, result, events).

    The default model's preset is made `quick` for the run, so the run keeps its model as
    the default one the way a `standard` run does (`model.keep_default_model`)."""
    config = SCENARIO.make_config("quick")
    events = Recorder()
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(model_module, "DEFAULT_MODEL_PRESET", "quick")
        result = SCENARIO.run(config, events)
    return config, result, events


@pytest.fixture(scope="session")
def quick_model(quick_run, tmp_path_factory):
    """The quick run's `model/` folder, written out."""
    folder = tmp_path_factory.mktemp("model")
    for name, data in quick_run[1].files.items():
        if name.startswith("model/"):
            (folder / name.split("/", 1)[1]).write_bytes(data)
    return folder


@pytest.fixture(scope="session")
def tiny_run(isl_cache):
    """The tiny config with every protocol, once per session: (config, result, events)."""
    return tiny()
