"""The layering in DESIGN.md, beyond what import-linter's contracts check.

`pyproject.toml`'s `[tool.importlinter]` contracts say which package may import which;
this adds what they cannot say: no module imports itself back through others (no import
cycles between modules, issue 11), and importing `scenarios` does not load the UI.
"""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

import grimp
import pytest

ROOT = Path(__file__).resolve().parents[1]
ROOT_PACKAGES = tomllib.loads((ROOT / "pyproject.toml").read_text())[
    "tool"]["importlinter"]["root_packages"]


def import_cycles(graph: grimp.ImportGraph) -> list[tuple[str, ...]]:
    """Every shortest cycle that one direct import closes, each listed once.

    For each import `a -> b` the shortest chain back from `b` to `a`, if there is one,
    closes the cycle `a -> b -> ... -> a`. A cycle is found once from each of its imports,
    so it is kept in one rotation (its smallest module name first).
    """
    found = set()
    for importer in graph.modules:
        for imported in graph.find_modules_directly_imported_by(importer):
            back = graph.find_shortest_chain(importer=imported, imported=importer)
            if back:
                cycle = (importer, *back[:-1])
                first = cycle.index(min(cycle))
                found.add(cycle[first:] + cycle[:first])
    return sorted(found)


def describe_cycle(graph: grimp.ImportGraph, cycle: tuple[str, ...]) -> str:
    """`a (l.12) → b (l.3) → a`: each module with the line(s) of its import of the next."""
    hops = []
    for importer, imported in zip(cycle, cycle[1:] + cycle[:1], strict=True):
        details = graph.get_import_details(importer=importer, imported=imported)
        lines = ", ".join(f"l.{d['line_number']}" for d in details)
        hops.append(f"{importer} ({lines})" if lines else importer)
    return " → ".join([*hops, cycle[0]])


def test_no_import_cycles_between_modules():
    """Every import counts: at module top, inside a function, or under TYPE_CHECKING.

    A function-local import still makes the two modules depend on each other (it only
    delays when the cycle bites), and a type needed by both sides belongs in a third
    module or a Protocol. `grimp` is the graph import-linter itself builds.
    """
    graph = grimp.build_graph(*ROOT_PACKAGES, cache_dir=None)
    cycles = [describe_cycle(graph, c) for c in import_cycles(graph)]
    assert not cycles, "import cycles between modules:\n  " + "\n  ".join(cycles)


def test_cycle_finder_reports_each_cycle_once_with_its_lines():
    """The finder itself: a 3-cycle found from all three of its imports is one entry."""
    graph = grimp.ImportGraph()
    for importer, imported, line in (("p.b", "p.c", 4), ("p.c", "p.a", 5), ("p.a", "p.b", 3),
                                     ("p.a", "p.d", 9), ("p.e", "p.e2", 1)):
        graph.add_import(importer=importer, imported=imported, line_number=line,
                         line_contents=f"import {imported}")
    cycles = import_cycles(graph)
    assert cycles == [("p.a", "p.b", "p.c")]
    assert describe_cycle(graph, cycles[0]) == "p.a (l.3) → p.b (l.4) → p.c (l.5) → p.a"


def test_importing_scenarios_does_not_load_textual():
    code = ("import sys, scenarios\n"
            "for name in scenarios.names():\n"
            "    try: scenarios.get(name)\n"
            "    except Exception: pass\n"
            "print('textual' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip().splitlines()[-1] == "False"


def test_a_fold_worker_does_not_load_tslearn():
    """What a teach-a-sign fold's worker preloads (`executors.Executor.prestart`) leaves
    tslearn out: it trains a CNN, and tslearn costs each worker's start-up ~0.3 s."""
    code = ("import sys, scenarios.teach_a_sign.protocol, recognizers.triplet_cnn\n"
            "print('tslearn' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=ROOT)
    assert out.stdout.strip().splitlines()[-1] == "False"


@pytest.mark.parametrize("contract", ["console reaches sensors, performers, recognizers "
                                      "only via scenarios",
                                      "scenario packages are independent of each other"])
def test_issue_11_contracts_are_declared(contract):
    """The contracts issue 11 asks for stay in pyproject.toml (lint-imports keeps them)."""
    contracts = tomllib.loads((ROOT / "pyproject.toml").read_text())[
        "tool"]["importlinter"]["contracts"]
    assert contract in [c["name"] for c in contracts]


def test_import_contracts_hold():
    """`lint-imports` as `make lint` runs it (`python -m importlinter.cli` runs nothing)."""
    lint = subprocess.run([sys.executable, "-c", "from importlinter.cli import "
                           "lint_imports_command as lint; lint()"],
                          capture_output=True, text=True, cwd=ROOT)
    assert lint.returncode == 0, lint.stdout + lint.stderr
