"""`python -m console.tui [SCENARIO]`: the console without building the whole `hri` CLI.

`hri tui` first imports every command module (some import torch); this entry point
imports only what the app needs, which is what `benchmarks/tui.py` compares against.
"""

from __future__ import annotations

import os
import sys

from common.errors import UserError


def main() -> int:
    os.environ.setdefault("MUJOCO_GL", "egl")
    from console.tui.app import HriApp

    try:
        app = HriApp(scenario=sys.argv[1] if len(sys.argv) > 1 else None)
    except UserError as exc:
        print(f"hri: error: {exc}", file=sys.stderr)
        return 2
    app.run()
    return 0


if __name__ == "__main__":
    sys.exit(main())
