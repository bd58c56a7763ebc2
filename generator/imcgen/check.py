"""Checker: consistency rules run on the model before any output."""

from __future__ import annotations

from .diagnostics import Diagnostic
from .model import Spec


def check_spec(spec: Spec) -> list[Diagnostic]:
    """Every rule's diagnostics for a loaded spec (the loader's own are separate)."""
    return []
