"""Recognizers: feature extractors and scikit-learn style models, registered by name.

A scenario's config names its recognizer by string; `recognizers.get(name)` returns the
estimator class. Register new models in `REGISTRY` below; `check_recognizer` (in
`recognizers.check`) runs the conformance checks over every registered one in the tests.
"""

from __future__ import annotations

from common.registry import Registry

REGISTRY: Registry[type] = Registry("recognizer")
REGISTRY.register("nearest-mean", "recognizers.nearest_mean:NearestMeanClassifier")
REGISTRY.register("1nn", "recognizers.nearest_mean:OneNearestNeighbour")
REGISTRY.register("angle-knn", "recognizers.angle_knn:AngleKNN")
REGISTRY.register("emg-cnn", "recognizers.emg_cnn:EmgCNN")
REGISTRY.register("fusion-ensemble", "recognizers.fusion_ensemble:FusionEnsemble")

REGISTRY.register("triplet-cnn", "recognizers.triplet_cnn:TripletCNN")
REGISTRY.register("dtw-1nn", "recognizers.nearest_neighbour:DtwOneNN")
REGISTRY.register("raw-1nn", "recognizers.nearest_neighbour:RawOneNN")


def get(name: str) -> type:
    return REGISTRY.load(name)


def names() -> list[str]:
    return REGISTRY.names()
