"""The one exception type that means "the user asked for something wrong".

The CLI turns a `UserError` into one line on stderr and exit code 2; the TUI turns it into
a notification. Everything else that escapes is a bug or a failed experiment (exit 1).
"""


class UserError(ValueError):
    """A bad file, name, value or shape supplied by the user; the message names it."""


def choices_message(kind: str, name: str, choices: list[str] | tuple[str, ...]) -> str:
    """`unknown robot 'x' (choices: a, b, c)` — the one wording used for unknown names."""
    return f"unknown {kind} {name!r} (choices: {', '.join(sorted(choices))})"
