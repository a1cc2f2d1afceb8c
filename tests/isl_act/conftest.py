"""A private cache folder for the isl-act tests: videos and models rendered here, once."""

from __future__ import annotations

import os

import pytest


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
