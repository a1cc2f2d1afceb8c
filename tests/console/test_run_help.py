"""`hri run SCENARIO --help`: every field by section, with its type, range or choices,
default and help line; components with their choices and parameters; presets; aliases."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import run_scenarios

import executors
import scenarios
from console.cli import main
from console.commands.run_help import scenario_help
from scenarios.fields import SECTIONS, describe

SCRIPT = Path(__file__).with_name("run_scenarios.py")


@pytest.fixture(scope="module")
def probe_help() -> str:
    """The help as a pipe gets it, in an 80-column terminal's environment."""
    proc = subprocess.run([sys.executable, str(SCRIPT), "run", "probe", "--help"],
                          capture_output=True, text=True, timeout=120,
                          env={**__import__("os").environ, "COLUMNS": "80"})
    assert proc.returncode == 0 and not proc.stderr, proc.stderr
    return proc.stdout


def lines_of(text: str, field: str) -> list[str]:
    """The lines of one field's entry: its flag line and the indented lines below it."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"  --{field} "))
    end = next((i for i in range(start + 1, len(lines))
                if not lines[i].startswith("     ")), len(lines))
    return lines[start:end]


def test_fields_come_grouped_by_section_in_order(probe_help):
    headings = [line[:-1] for line in probe_help.splitlines() if line[:-1] in SECTIONS]
    assert headings == list(SECTIONS)
    for doc in describe(run_scenarios.ProbeConfig):
        section = probe_help.index(f"\n{doc.section}:\n")
        entry = probe_help.index(f"\n  --{doc.name.replace('_', '-')} ")
        later = [probe_help.index(f"\n{s}:\n") for s in SECTIONS[SECTIONS.index(doc.section)
                                                                 + 1:]]
        assert section < entry < min(later, default=len(probe_help)), doc.name


def test_each_field_shows_type_constraint_default_and_help(probe_help):
    assert lines_of(probe_help, "steps") == [
        "  --steps                int; ≥ 1; default 3",
        "      steps run before the run ends"]
    assert "one of: memory, disk; default memory" in lines_of(probe_help, "source")[0]
    assert "one of: mujoco, pybullet" in lines_of(probe_help, "engine")[0]  # a registry
    assert "float; ≥ 0; default 0.0" in lines_of(probe_help, "step-delay")[0]


def test_a_component_shows_its_choices_and_its_parameters_defaults(probe_help):
    entry = "\n".join(lines_of(probe_help, "classifier"))
    assert "recognizer; default angle-knn" in entry and "decides the class" in entry
    assert "choices: 1nn, angle-knn," in entry
    assert "angle-knn parameters (--classifier.PARAM VALUE):" in entry
    assert "n-neighbors      int; ≥ 1; default 5" in entry
    assert "impute-missing   bool; default false" in entry


def test_presets_say_what_they_change_and_aliases_where_they_point(probe_help):
    presets = probe_help[probe_help.index("presets (--preset NAME"):]
    assert "  quick: two steps\n      steps=2, classifier.n_neighbors=3\n" in presets
    assert "  --neighbours → --classifier.n-neighbors" in presets


def test_help_fits_80_columns_and_keeps_the_run_options(probe_help):
    assert max(map(len, probe_help.splitlines())) <= 80
    for option in ("--preset", "--config", "--set", "--runs-dir", "--executor", "--address",
                   "--workers"):
        assert option in probe_help


def test_run_help_without_a_scenario_lists_options_and_scenarios(capsys):
    assert main(["run", "--help"]) == 0
    out = capsys.readouterr().out
    choices = ",".join(executors.REGISTRY.names())
    assert f"--executor {{{choices}}}" in out and "teach-a-sign" in out
    assert "config fields (" not in out


def test_teach_a_sign_help_lists_every_field_and_the_embedders_parameters():
    scenario = scenarios.get("teach-a-sign")
    text = scenario_help(scenario, width=80)
    assert max(map(len, text.splitlines())) <= 80
    for doc in describe(scenario.config_class):
        entry = lines_of(text, doc.name.replace("_", "-"))
        assert doc.help.split()[0] in "\n".join(entry), doc.name
    assert "triplet-cnn parameters (--embedder.PARAM VALUE):" in text
    assert "learning-rate    float; > 0; default 0.001" in text
    assert "raw-1nn" in "\n".join(lines_of(text, "embedder"))
