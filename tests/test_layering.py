"""The layering in DESIGN.md, beyond what import-linter checks statically."""

from __future__ import annotations

import subprocess
import sys


def test_importing_scenarios_does_not_load_textual():
    code = ("import sys, scenarios\n"
            "for name in scenarios.names():\n"
            "    try: scenarios.get(name)\n"
            "    except Exception: pass\n"
            "print('textual' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip().splitlines()[-1] == "False"


def test_import_contracts_hold():
    lint = subprocess.run([sys.executable, "-m", "importlinter.cli", "lint-imports"],
                          capture_output=True, text=True)
    if lint.returncode != 0 and "No module named" in lint.stderr:
        lint = subprocess.run(["lint-imports"], capture_output=True, text=True)
    assert lint.returncode == 0, lint.stdout + lint.stderr
