"""`imcgen diff`'s library: the engine (``engine.diff_specs``), the change model
(``model``) and the formats (``format``)."""

from imcgen.diff.engine import diff_specs

__all__ = ["diff_specs"]
