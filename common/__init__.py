"""Pieces every layer needs: the user-error type, lazy registries, settings."""

from common.errors import UserError
from common.registry import Registry

__all__ = ["Registry", "UserError"]
