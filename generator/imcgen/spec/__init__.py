"""The spec: IMC.xml loaded into the immutable model, checked, fingerprinted and cached.

- ``loader``: IMC.xml to the model (``load``, ``parse``, ``parse_bytes``), source lines kept;
- ``model``: the frozen dataclasses, with every wire fact computed once;
- ``check``: the consistency rules; ``diagnostics``: ``file:line: severity: message``;
- ``fingerprint``: wire fingerprints; ``cache``: loaded and checked specs on disk.
"""

from imcgen.spec.loader import load, parse, parse_bytes
from imcgen.spec.source import MAX_SPEC_BYTES

__all__ = ["MAX_SPEC_BYTES", "load", "parse", "parse_bytes"]
