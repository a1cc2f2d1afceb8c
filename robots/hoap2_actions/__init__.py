"""The eight HOAP-2 actions of the isl-act paper, shipped as HOAP-2 motion files (pulses).

`load_action(name)` reads `<name>.csv` through `robots.motion_csv`, so the robot performs
exactly what a user could edit or replace; `robots.hoap2_actions.design` holds the
keyframes the files were written from.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from common.errors import UserError, choices_message
from robots import get_robot, motion_csv
from robots.trajectory import Trajectory

# file stem → the paper's label (§V: a) BYE BYE … h) MARTIAL ART)
LABELS: dict[str, str] = {
    "bye_bye": "BYE BYE",
    "walking": "WALKING",
    "may_i_please": "MAY I PLEASE",
    "greeting": "GREETING",
    "drinking": "DRINKING",
    "traffic": "TRAFFIC",
    "making_phone_call": "MAKING PHONE CALL",
    "martial_art": "MARTIAL ART",
}
ACTIONS: tuple[str, ...] = tuple(LABELS)


def action_file(name: str) -> Path:
    """Path of the shipped motion file of an action (unknown names → `UserError`)."""
    if name not in LABELS:
        raise UserError(choices_message("HOAP-2 action", name, ACTIONS))
    return Path(str(resources.files(__package__).joinpath(f"{name}.csv")))


def load_action(name: str) -> Trajectory:
    """The action's trajectory on `hoap2`'s joints (radians), read from its motion file."""
    return motion_csv.read(get_robot("hoap2"), action_file(name))
