"""One check's result, and the reply that makes a check not applicable: shared by
the runner and the modules that add columns to it (streams)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from testee import NoReply

#: the reply of a testee that cannot express a request (an API its implementation
#: lacks): the check is counted as not applicable, never as a pass
UNSUPPORTED = "unsupported"


@dataclass
class Result:
    row: str  # a backend, a peer, a testee command, or imcpy's serializer
    spec: str
    check: str
    case: str
    ok: bool
    detail: str = ""
    expected_fail: bool = False  # listed in the failure list
    na: bool = False  # the testee cannot express it: neither a pass nor a failure

    @property
    def miss(self) -> bool:
        """A failure not listed, or a listed case that passes."""
        return not self.na and self.ok == self.expected_fail


def unsupported(*replies: dict[str, Any] | NoReply) -> str:
    """Why the testee cannot express one of these requests ('' if it can)."""
    for r in replies:
        if isinstance(r, dict) and not r.get("ok") and r.get("error") == UNSUPPORTED:
            return f"not applicable: {str(r.get('detail', ''))[:100]}"
    return ""
