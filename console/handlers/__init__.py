"""What `hri` subcommands do, kept apart from `console/commands/` (which only declares
them): the parser imports every command module, and these import torch, OpenCV and the
scenarios, so they load only when their command runs — `hri tui` starts fast."""
