"""The isl-act config: presets resolve, every field is documented, bad values name their
field — from overrides, the command line and TOML alike, before any video is rendered."""

from __future__ import annotations

import dataclasses

import pytest

import scenarios
from common.errors import UserError
from console.cli import main
from performers.isl_gestures import PAPER_GESTURES
from scenarios.components import Component
from scenarios.config import config_to_dict
from scenarios.fields import SECTIONS, describe
from scenarios.isl_act.config import PRESETS, PROTOCOLS, IslActConfig

SCENARIO = scenarios.get("isl-act")


def test_presets_resolve():
    quick, paper = SCENARIO.make_config("quick"), SCENARIO.make_config("paper")
    assert quick.per_gesture < paper.per_gesture and len(paper.gestures) == 20
    assert SCENARIO.key_metric == "accuracy"
    assert set(SCENARIO.preset_help) == set(SCENARIO.presets) == set(SCENARIO.preset_seconds)
    assert all(seconds > 0 for seconds in SCENARIO.preset_seconds.values())
    assert SCENARIO.read is not None
    for name in SCENARIO.presets:
        assert SCENARIO.preset_protocols(name) == PROTOCOLS, name


def test_standard_is_the_earlier_quick_and_quick_a_smoke_run():
    """`standard` is what `quick` was before presets said what they cost (the docs'
    figures are measured on it); `quick` signs the paper's 8 gestures on smaller frames."""
    assert PRESETS["standard"] == {"per_gesture": 4, "performers": 4, "fps": 10.0,
                                   "demo_videos": 2}
    quick, standard = SCENARIO.make_config("quick"), SCENARIO.make_config("standard")
    assert quick.gestures == PAPER_GESTURES and len(standard.gestures) == 20
    assert (quick.width, quick.height, quick.fps) == (240, 180, 8.0) and standard.fps == 10


def test_an_earlier_config_without_protocols_still_loads(tmp_path):
    """A recorded config.toml of an earlier version: every protocol, `compare_flow`
    turning the flow comparison off as it did."""
    path = tmp_path / "config.toml"
    path.write_text("per_gesture = 4\nperformers = 4\nfps = 10.0\ndemo_videos = 2\n"
                    "compare_flow = false\n")
    config = SCENARIO.make_config(config_file=path)
    assert config.protocols == PROTOCOLS and not config.compare_flow
    assert SCENARIO.make_config("standard", overrides={"compare_flow": "false"}) == config


def test_every_field_has_help_a_section_and_a_constraint():
    for doc in describe(IslActConfig):
        assert doc.help and doc.section in SECTIONS, doc.name
        numeric = doc.type_name in ("int", "float") and not doc.choices
        assert not numeric or doc.range is not None, f"{doc.name} has no range"
    fields = {f.name: f for f in dataclasses.fields(IslActConfig)}
    assert fields["engine"].metadata["registry"] == "engine"
    assert fields["compare_classifiers"].metadata["registry"] == "recognizer"


def test_the_classifier_is_a_registered_component():
    config = SCENARIO.make_config("quick", overrides={"classifier": "angle-knn",
                                                      "classifier.n_neighbors": "3"})
    assert config.classifier == Component("recognizer", "angle-knn", (("n_neighbors", 3),))
    assert config.classifier.build(seed=0).n_neighbors == 3
    assert list(config.classifiers()) == ["angle-knn", "nearest-mean", "1nn"]
    assert config_to_dict(config)["classifier"] == {"name": "angle-knn", "n_neighbors": 3,
                                                   "impute_missing": False,
                                                   "missing": "mean"}
    # one named in both is scored once, with the run's parameters
    same = SCENARIO.make_config(overrides={"classifier": "1nn"})
    assert list(same.classifiers()) == ["1nn", "nearest-mean"]


@pytest.mark.parametrize(("overrides", "message"), [
    ({"bins": "24"}, "field 'bins': 24 is not one of 18, 36"),
    ({"flow": "lucas"}, "field 'flow'"),
    ({"gestures": "go,wave"}, "field 'gestures': 'wave' is not one of"),
    ({"gestures": "go"}, "at least two different gestures"),
    ({"performers": "1"}, r"field 'performers': 1 is outside its range \(≥ 2\)"),
    ({"per_gesture": "1"}, r"field 'per_gesture': 1 is outside its range \(≥ 2\)"),
    ({"fps": "0"}, r"field 'fps': 0.0 is outside its range \(> 0\)"),
    ({"sigma": "-1"}, r"field 'sigma': -1.0 is outside its range \(> 0\)"),
    ({"min_magnitude": "-0.5"}, "field 'min_magnitude'"),
    ({"cell_width": "0"}, r"field 'cell_width': 0 is outside its range \(≥ 1\)"),
    ({"demo_videos": "-1"}, "field 'demo_videos'"),
    ({"width": "50"}, "holds no 60×40 grid cell"),
    ({"engine": "webots"}, "field 'engine': 'webots' is not one of mujoco"),
    ({"classifier": "svm"}, "field 'classifier': unknown recognizer 'svm'"),
    ({"classifier.foo": "1"}, r"^(?=.*foo)classifier.*unknown parameter.*NearestMean"),
    ({"classifier": "angle-knn", "classifier.n_neighbors": "0"},
     r"classifier.n_neighbors: 0 is outside its range \(≥ 1\)"),
    ({"compare_classifiers": "1nn,svm"}, "field 'compare_classifiers': 'svm' is not one of"),
])
def test_bad_values_name_the_field(overrides, message):
    with pytest.raises(UserError, match=message):
        SCENARIO.make_config("quick", overrides=overrides)


@pytest.mark.parametrize("flag", ["fps=0", "classifier=svm", "classifier.foo=1", "bins=20"])
def test_hri_run_refuses_in_one_line(flag, tmp_path, capsys):
    assert main(["run", "isl-act", "--preset", "quick", "--runs-dir", str(tmp_path),
                 "--set", flag]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and flag.split("=")[0].split(".")[0] in err
    assert not list(tmp_path.iterdir())  # refused before anything ran


def test_toml_tables_set_the_classifier(tmp_path, capsys):
    good = tmp_path / "good.toml"
    good.write_text('bins = 36\n[classifier]\nname = "angle-knn"\nn_neighbors = 1\n')
    config = SCENARIO.make_config("quick", good)
    assert config.bins == 36 and config.classifier.param_dict() == {"n_neighbors": 1}
    bad = tmp_path / "bad.toml"
    bad.write_text('[classifier]\nname = "nearest-mean"\nk = 3\n')
    with pytest.raises(UserError, match=r"bad\.toml: classifier(\.k)?: unknown parameter"):
        SCENARIO.make_config("quick", bad)


def test_the_old_command_line_still_parses():
    """docs/isl-act.md: `--bins 36 --flow block --classifier 1nn`."""
    config = SCENARIO.make_config("quick", overrides={"bins": "36", "flow": "block",
                                                      "classifier": "1nn"})
    assert (config.bins, config.flow, config.classifier.name) == (36, "block", "1nn")
