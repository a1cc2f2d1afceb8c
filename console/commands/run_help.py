"""`hri run SCENARIO --help`: every config field by section, the protocols, the presets.

All of it comes from the config's field metadata and the registries, so a new field,
component or protocol is documented by declaring it.
"""

from __future__ import annotations

import dataclasses
import shutil
import textwrap

from common.params import init_defaults
from console.commands.plan import duration
from scenarios.components import CONTEXT, fitting_names, registry
from scenarios.fields import SECTIONS, FieldDoc, describe
from scenarios.spec import Scenario

# -- hri run SCENARIO --help ----------------------------------------------------------------
HELP_WIDTH = 100
"""Help lines are wrapped to the terminal, at most this wide (80 when piped)."""
FLAG_COLUMN = 24


def scenario_help(scenario: Scenario, width: int | None = None) -> str:
    """Every config field by section — type, choices or range, default, help line — with
    each component's choices and parameters, then the presets and what each changes, and
    the earlier flat names still accepted. All of it from the config's field metadata."""
    width = width or min(shutil.get_terminal_size().columns, HELP_WIDTH)
    lines = [f"{scenario.name}: {scenario.title}", *_wrap(scenario.summary, width, 0),
             "", *_wrap("config fields (--FIELD VALUE or --set FIELD=VALUE; in a TOML file "
                        "FIELD = VALUE, a component's parameters in its [FIELD] table):",
                        width, 0)]
    docs = describe(scenario.config_class)
    needs = {f.name: f.metadata.get("needs", ())
             for f in dataclasses.fields(scenario.config_class)}
    for section in dict.fromkeys([*SECTIONS, *(d.section for d in docs)]):
        shown = [d for d in docs if d.section == section]
        if shown:
            lines += ["", f"{section}:"]
        for doc in shown:
            lines += _field_lines(doc, needs[doc.name], width)
    protocols = scenario.protocols()
    if protocols:
        lines += ["", *_wrap("protocols (--set protocols=A,B: the ones a run does; --plan "
                             "shows what each would do and cost here):", width, 0)]
        for name, what in protocols:
            lines += _wrap(f"  {name}: {what}", width, 6)
    if scenario.presets:
        lines += ["", "presets (--preset NAME; --config and flags override them):"]
        for name, values in scenario.presets.items():
            lines += _wrap(_preset_line(scenario, name), width, 6)
            lines += _wrap(", ".join(f"{k}={_show(v)}" for k, v in values.items()),
                           width, 6, 6)
    if scenario.aliases:
        lines += ["", "earlier flat names, still accepted:"]
        lines += [f"  {_flag(old)} → {_flag(new)}" if new else
                  f"  {_flag(old)}: retired, ignored in old configs (an option of hri run now)"
                  for old, new in scenario.aliases.items()]
    return "\n".join(lines) + "\n"


def _preset_line(scenario: Scenario, name: str) -> str:
    """`  quick: what it is (38 s on the reference machine; protocols a, b)`."""
    facts = []
    if scenario.preset_seconds.get(name):
        facts.append(f"{duration(scenario.preset_seconds[name])} on the reference machine")
    chosen = scenario.preset_protocols(name)
    if chosen:
        facts.append("protocols " + ", ".join(chosen))
    what = scenario.preset_help.get(name, "")
    tail = f" ({'; '.join(facts)})" if facts else ""
    return f"  {name}: {what}{tail}" if what else f"  {name}{tail}"


def _field_lines(doc: FieldDoc, needs: tuple[str, ...], width: int) -> list[str]:
    facts = [doc.component or doc.type_name, "" if doc.component else doc.constraint(),
             f"default {_show(doc.default)}"]
    lines = _wrap(f"  {_flag(doc.name):<{FLAG_COLUMN - 2}} " + "; ".join(filter(None, facts)),
                  width, FLAG_COLUMN + 1)
    lines += _wrap(doc.help, width, 6, 6)
    if doc.component:
        reg = registry(doc.component)
        fitting = fitting_names(doc.component, needs)
        lines += _wrap(f"choices: {', '.join(fitting)} (the registered {doc.component}s"
                       + (f" with {', '.join(needs)})" if needs else ")"), width, 8, 6)
        lines += _wrap(f"{doc.default} parameters ({_flag(doc.name)}.PARAM VALUE):", width,
                       8, 6)
        cls = reg.load(doc.default)
        ranges = getattr(cls, "param_ranges", {})
        members = getattr(cls, "default_members", {})  # estimators, set as components
        for param, default in init_defaults(cls).items():
            if param in members:
                continue
            facts = [type(default).__name__ if default is not None else "",
                     str(ranges[param]) if param in ranges else "",
                     "default: the config's " + param if param in CONTEXT
                     else f"default {_show(default)}"]
            lines += _wrap(f"        {param.replace('_', '-'):<{FLAG_COLUMN - 8}} "
                           + "; ".join(filter(None, facts)), width, FLAG_COLUMN + 1)
    return lines


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


def _show(value: object) -> str:
    if value is None:
        return "blank"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, tuple | list):
        return ", ".join(map(str, value)) or '""'
    return str(value) if value != "" else '""'


def _wrap(text: str, width: int, indent: int, first: int | None = None) -> list[str]:
    """`text` wrapped to `width`; continuation lines indented by `indent`, the first by
    `first` (None: as it is)."""
    return textwrap.wrap(text, width, initial_indent=" " * (first or 0),
                         subsequent_indent=" " * indent, break_on_hyphens=False,
                         break_long_words=False) or [""]
