"""`hri list`, `hri render` and `hri doctor`: what is installed, and what it looks like."""

from __future__ import annotations

import argparse
import json
import os

from rich.console import Console
from rich.table import Table

import engines
import robots
import scenarios
from common.errors import UserError, choices_message
from scenarios.components import REGISTRIES, registry

LISTED_KINDS = tuple(kind for kind in REGISTRIES if kind not in ("engine", "robot"))
"""Component kinds `hri list` shows as names (engines and robots have tables of their own)."""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("list", help="engines, robots (joints, poses, cameras), scenarios and "
                       "the components a config can name (recognizers, agents, ...)")
    p.set_defaults(handler=cmd_list)

    p = sub.add_parser("render", help="render a robot pose to PNG or to terminal text")
    p.add_argument("--robot", required=True)
    p.add_argument("--engine", default="mujoco")
    p.add_argument("--pose", default="neutral")
    p.add_argument("--camera", default="front")
    p.add_argument("--width", type=int, default=320)
    p.add_argument("--height", type=int, default=240)
    out = p.add_mutually_exclusive_group(required=True)
    out.add_argument("--out", help="PNG file to write")
    out.add_argument("--text", action="store_true", help="print half-block text")
    p.set_defaults(handler=cmd_render)

    p = sub.add_parser("doctor", help="which render backend each engine really uses")
    p.set_defaults(handler=cmd_doctor)


def _engine_name(name: str) -> str:
    if name not in engines.names():
        raise UserError(choices_message("engine", name, engines.names()))
    return name


def cmd_list(args: argparse.Namespace) -> int:
    engine_status = engines.REGISTRY.status()
    info = {
        "engines": {n: {"ok": err is None, "error": err} for n, err in engine_status.items()},
        "robots": {},
        "scenarios": {},
        "components": {kind: _components(kind) for kind in LISTED_KINDS},
    }
    for name in robots.names():
        robot = robots.get_robot(name)
        info["robots"][name] = {"joints": len(robot.joint_names), "summary": robot.summary,
                                "poses": sorted(robot.poses), "cameras": sorted(robot.cameras)}
    for name, err in scenarios.REGISTRY.status().items():
        info["scenarios"][name] = {"ok": err is None, "error": err}
    if args.json:
        print(json.dumps(info))
        return 0
    console = Console()
    console.print(_status_table("engine", info["engines"]))
    table = Table(title="robots")
    for col in ("robot", "joints", "poses", "cameras", "what"):
        table.add_column(col)
    for name, item in info["robots"].items():
        table.add_row(name, str(item["joints"]), ", ".join(item["poses"]),
                      ", ".join(item["cameras"]), item["summary"])
    console.print(table)
    console.print(_status_table("scenario", info["scenarios"]))
    console.print(_components_table(info["components"]))
    return 0


def _components(kind: str) -> dict[str, dict]:
    """Each registered name of `kind`: whether it imports, and its `help` line (a
    protocol's) or its docstring's first paragraph, shortened."""
    reg = registry(kind)
    items = {}
    for name, err in reg.status().items():
        part = None if err else reg.load(name)
        items[name] = {"ok": err is None, "error": err,
                       "summary": "" if err else _summary(getattr(part, "help", None)
                                                          or part.__doc__)}
    return items


def _summary(doc: str | None, limit: int = 100) -> str:
    paragraph = " ".join((doc or "").strip().split("\n\n")[0].split())
    return paragraph if len(paragraph) <= limit else paragraph[:limit - 1].rstrip() + "…"


def _components_table(components: dict[str, dict[str, dict]]) -> Table:
    """What `--set FIELD=NAME` can pick: every registered recognizer, agent, responder, ..."""
    table = Table(title="components (--set FIELD=NAME)")
    for col in ("kind", "name", "what"):
        table.add_column(col)
    for kind, items in components.items():
        for name, item in items.items():
            table.add_row(kind, name, item["summary"] if item["ok"] else f"[red]{item['error']}")
    return table


def _status_table(kind: str, items: dict[str, dict]) -> Table:
    """Names and whether each imports (else the reason), for lazily registered things."""
    table = Table(title=f"{kind}s")
    table.add_column(kind)
    table.add_column("status")
    for name, item in items.items():
        table.add_row(name, "ok" if item["ok"] else f"[red]{item['error']}")
    return table


def cmd_render(args: argparse.Namespace) -> int:
    from console.frames import save_png, to_text

    robot = robots.get_robot(args.robot)
    q, camera = robot.pose(args.pose), robot.camera(args.camera)
    if not (8 <= args.width <= 4096 and 8 <= args.height <= 4096):
        raise UserError("--width and --height must be between 8 and 4096 pixels")
    with engines.make_engine(_engine_name(args.engine)) as engine:
        engine.load(robot)
        engine.reset(q)
        engine.set_targets(q)
        engine.step(120)  # settle under gravity: what the servo really holds
        rgb = engine.render(camera, args.width, args.height)
    if args.text:
        console = Console()
        columns = min(args.width, console.width)
        console.print(to_text(rgb, columns))
        return 0
    path = save_png(rgb, args.out)
    if args.json:
        print(json.dumps({"png": str(path)}))
    else:
        print(path)
    return 0


def cmd_doctor(args: argparse.Namespace) -> int:
    """Render one small frame on each engine and say which GL backend did it."""
    import numpy as np

    report: dict[str, dict] = {"MUJOCO_GL": os.environ.get("MUJOCO_GL")}
    robot = robots.get_robot("uhand")
    for name in engines.names():
        entry: dict = {}
        try:
            with engines.make_engine(name) as engine:
                engine.load(robot)
                rgb = engine.render(robot.camera("front"), 64, 48)
                entry["ok"] = bool(np.ptp(rgb) > 0)
                entry["backend"] = _backend(name)
        except Exception as exc:
            entry = {"ok": False, "error": f"{type(exc).__name__}: {exc}"}
        report[name] = entry
    if args.json:
        print(json.dumps(report))
    else:
        for name in engines.names():
            entry = report[name]
            state = "ok" if entry.get("ok") else "FAILED"
            print(f"{name:9s} {state:6s} {entry.get('backend') or entry.get('error')}")
    return 0 if all(report[n].get("ok") for n in engines.names()) else 1


def _backend(engine: str) -> str:
    if engine == "pybullet":
        return "TinyRenderer (software, DIRECT mode)"
    gl = os.environ.get("MUJOCO_GL", "glfw")
    try:
        from OpenGL import GL

        vendor = GL.glGetString(GL.GL_VENDOR)
        renderer = GL.glGetString(GL.GL_RENDERER)
        detail = f"{vendor.decode()} {renderer.decode()}" if vendor and renderer else ""
    except Exception:
        detail = ""
    return f"MUJOCO_GL={gl}" + (f" ({detail})" if detail else "")

