"""An interactive teaching session (the TUI's Teach screen): demonstrations, the library,
the robot, each call one step a person asks for.

A synthetic demonstration is a simulated performer's glove session written as BVH and read
back through `demonstration_from_file`, exactly the path a real recording takes. A new
library's embedder is the scenario's own component spec (`TeachConfig.embedder`, default
the standard preset's, the same as quick's), trained once and kept in the library with
the spec that made it.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from common.errors import UserError
from scenarios.components import Component
from scenarios.teach_a_sign.embedder import preset_embedder

PERFORMERS = 12  # the paper's participants; synthetic performer n is person n of these


@dataclass(frozen=True)
class TeachConfig:
    """What a Teach session's run directory records as its config."""

    library: str = "signs.db"
    robot: str = "rasa"
    engine: str = "mujoco"
    embedder: Component = field(default_factory=preset_embedder)
    """Trained for a library that has none yet (the standard preset's embedder)."""


@dataclass(frozen=True)
class DemoSource:
    """A BVH file, or synthetic performer `performer` (1–12) signing `sign` (take `take`)."""

    path: str = ""
    sign: str = ""
    performer: int = 1
    take: int = 1

    def describe(self) -> str:
        return self.path or f"{self.sign} by synthetic performer P{self.performer:02d}" \
                            f" (take {self.take})"


def sign_names() -> tuple[str, ...]:
    from performers.signs import SIGN_NAMES

    return SIGN_NAMES


def demonstration(source: DemoSource, library: str = ""):
    """The demonstration (a `HandTrack`) that `source` names, a file read as `library`'s
    embedder reads them (`reading`; a new library's default embedder reads BVH);
    `UserError` if it cannot."""
    from scenarios.teach_a_sign.lfd import demonstration_from_file
    from scenarios.teach_a_sign.reading import NEURON, library_reading

    reading = (library_reading(library) if library else None) or NEURON
    if source.path:
        if source.path.startswith("live:"):  # e.g. live:glove://127.0.0.1:7001, 5 s
            return demonstration_from_file(source.path, reading=reading)
        path = Path(source.path).expanduser()
        if not path.is_file():
            raise UserError(f"demonstration file {str(path)!r} does not exist")
        return demonstration_from_file(path, reading=reading)
    from performers.glove import record_session
    from performers.people import make_performers
    from performers.signs import sign
    from sensors.bvh import write_bvh

    if reading != NEURON:
        raise UserError(f"{source.describe()}: synthetic performers sign with the Neuron "
                        f"glove, and this library's embedder reads {reading.describe()}")
    if not 1 <= source.performer <= PERFORMERS:
        raise UserError(f"performer must be 1..{PERFORMERS}, got {source.performer}")
    rng = np.random.default_rng(1000 * source.take + source.performer)
    person = make_performers(PERFORMERS, np.random.default_rng(0))[source.performer - 1]
    session = record_session(person, [sign(source.sign)], source.take, rng, bad_rate=0.0)
    with tempfile.TemporaryDirectory() as tmp:
        return demonstration_from_file(write_bvh(session.motion, Path(tmp) / "demo.bvh"))


def library_model(library, config: TeachConfig):
    """The library's embedder; a new library gets `config.embedder` (a few minutes, once)."""
    from scenarios.teach_a_sign.embedder import library_embedder

    return library_embedder(library, spec=config.embedder)


def open_library(path: str):
    from scenarios.teach_a_sign.library import SignLibrary

    return SignLibrary(path)


def teach_sign(config: TeachConfig, name: str, source: DemoSource) -> str:
    """Teach `name` from `source`; one line saying what was stored."""
    from scenarios.teach_a_sign.lfd import teach

    if not name.strip():
        raise UserError("type the sign's name first")
    track = demonstration(source, config.library)
    with open_library(config.library) as library:
        done = teach(library, library_model(library, config), name.strip(), track,
                     source.describe(), config.robot)
    error_cm = 100 * float(np.mean(done.imitation.position_error_m))
    return (f"taught {done.name!r} ({done.examples} example{'s' * (done.examples > 1)}) "
            f"from {source.describe()}; imitation error {error_cm:.1f} cm")


def recognise_sign(config: TeachConfig, source: DemoSource) -> tuple[str, str]:
    """(sign recognised or "unknown", one line explaining the match)."""
    from scenarios.teach_a_sign.lfd import recognize

    if not Path(config.library).is_file():
        raise UserError(f"sign library {config.library!r} does not exist: teach a sign first")
    track = demonstration(source, config.library)
    with open_library(config.library) as library:
        if not library.names():
            raise UserError(f"{config.library}: no signs taught yet")
        match = recognize(library, library_model(library, config), track)
    runner = f"; runner-up {match.runner_up} ({match.runner_up_distance:.3f})" \
        if match.runner_up else ""
    return match.sign, (f"{source.describe()} → {match.sign} (nearest {match.nearest}, "
                        f"distance {match.distance:.3f}{runner})")


def perform_sign(config: TeachConfig, name: str) -> list[np.ndarray]:
    """Frames of the robot performing the stored sign `name`."""
    from scenarios.teach_a_sign.lfd import perform, stored_trajectory

    with open_library(config.library) as library:
        trajectory = stored_trajectory(library, name)
    return perform(trajectory, config.robot, config.engine).frames


def taught_signs(config: TeachConfig) -> list[str]:
    if not Path(config.library).is_file():
        return []
    with open_library(config.library) as library:
        return library.names()
