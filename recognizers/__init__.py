"""Recognizers: feature extractors and scikit-learn style models, registered by name.

A scenario's config names its recognizer by string; `recognizers.get(name)` returns the
estimator class. Register new models in `REGISTRY` below; `check_recognizer` (in
`recognizers.check`) runs the conformance checks over every registered one in the tests.

Models from outside the repo: an installed package's entry points in the group
`hri.recognizers` (`name = "module:Class"`) are listed beside these, read the first time
the registry is listed or asked for a name; `load_plugin("my_pkg.module")` (the CLI's
`--plugin`) imports a module that calls `REGISTRY.register(...)` itself.
"""

from __future__ import annotations

from common.registry import Registry, load_plugin

__all__ = ["ENTRY_POINT_GROUP", "REGISTRY", "get", "load_plugin", "names"]

ENTRY_POINT_GROUP = "hri.recognizers"

REGISTRY: Registry[type] = Registry("recognizer", entry_point_group=ENTRY_POINT_GROUP)
REGISTRY.register("nearest-mean", "recognizers.nearest_mean:NearestMeanClassifier")
REGISTRY.register("1nn", "recognizers.nearest_mean:OneNearestNeighbour")
REGISTRY.register("angle-knn", "recognizers.angle_knn:AngleKNN")
REGISTRY.register("emg-cnn", "recognizers.emg_cnn:EmgCNN")
REGISTRY.register("emg-td-lda", "recognizers.emg_features:EmgTdLda")
REGISTRY.register("emg-classic", "recognizers.emg_classic:EmgClassicPipeline")
REGISTRY.register("emg-htd-lda", "recognizers.emg_classic:EmgHtdLda")
REGISTRY.register("emg-htd-svm", "recognizers.emg_classic:EmgHtdSvm")
REGISTRY.register("emg-htd-rf", "recognizers.emg_classic:EmgHtdRf")
REGISTRY.register("emg-tdar-lda", "recognizers.emg_classic:EmgTdarLda")
REGISTRY.register("emg-tdar-svm", "recognizers.emg_classic:EmgTdarSvm")
REGISTRY.register("emg-tdar-rf", "recognizers.emg_classic:EmgTdarRf")
REGISTRY.register("emg-ls9-lda", "recognizers.emg_classic:EmgLs9Lda")
REGISTRY.register("emg-ls9-svm", "recognizers.emg_classic:EmgLs9Svm")
REGISTRY.register("emg-ls9-rf", "recognizers.emg_classic:EmgLs9Rf")
REGISTRY.register("emg-tdpsd-lda", "recognizers.emg_classic:EmgTdpsdLda")
REGISTRY.register("emg-tdpsd-svm", "recognizers.emg_classic:EmgTdpsdSvm")
REGISTRY.register("emg-tdpsd-rf", "recognizers.emg_classic:EmgTdpsdRf")
REGISTRY.register("fusion-ensemble", "recognizers.fusion_ensemble:FusionEnsemble")

REGISTRY.register("triplet-cnn", "recognizers.triplet_cnn:TripletCNN")
REGISTRY.register("dtw-1nn", "recognizers.nearest_neighbour:DtwOneNN")
REGISTRY.register("raw-1nn", "recognizers.nearest_neighbour:RawOneNN")


def get(name: str) -> type:
    """The estimator class registered as `name`; unknown names raise `UserError`."""
    return REGISTRY.load(name)


def names() -> list[str]:
    """Every registered name, plugins' entry points included."""
    return REGISTRY.names()
