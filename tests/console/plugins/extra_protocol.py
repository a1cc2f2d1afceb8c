"""A protocol from outside the repo: `--plugin extra_protocol` registers it under `tally`
and under isl-act, beside their built-in protocols."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from scenarios import Events, Result
from scenarios.protocols import Protocol, register


class Extra(Protocol):
    name, help, tables = "extra", "a plugin's protocol: counts what the data holds", ("extra",)

    def report(self, config: Any, data: Any, trained: Mapping[str, Any], result: Result,
               events: Events) -> None:
        size = len(getattr(data, "values", None) or getattr(data, "labels", ()))
        result.tables["extra"] = [{"items": size}]
        result.metrics["extra.items"] = float(size)


PROTOCOL = Extra()
register("tally", "extra", "extra_protocol:PROTOCOL")
register("isl-act", "extra", "extra_protocol:PROTOCOL")
