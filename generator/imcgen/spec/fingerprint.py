"""Wire fingerprints: a short hash of exactly what decides a message's bytes.

Two builds whose fingerprints for a message agree lay that message's payload out
the same way; two builds whose spec fingerprints agree exchange every packet the
same way. Names, units, descriptions, min/max, defaults, categories and flags do not
count, so renaming a field or fixing a typo leaves every fingerprint as it was.

Format
------
A fingerprint is the first 16 lowercase hex digits of the SHA-256 of a canonical
text (UTF-8, one item per line, each line ending in "\\n"). For a message:

    imc-layout/1
    message <id>
    field <wire type>                      one line per field, in order
    field message <constraint>             for an inline message field
    field message-list <constraint>        for an inline message list

where <wire type> is the spec's type name (uint8_t, fp64_t, plaintext, rawdata, ...)
and <constraint> is the set of messages the field may hold, resolved to ids: `*` for
any message, or the ids in ascending decimal order joined by commas, in braces
(`{651,652}`; `{}` if it names nothing). A group counts as its member set, and a
message counts by id, so renaming a message, a group or its members changes nothing,
while adding a message to a group does (the field then accepts another id).

For the whole spec:

    imc-spec/2
    sync <0xHHHH>                          the header's sync number (uppercase hex)
    header <type> <type> ...               the header's field types, in order
    footer <type> ...
    <id> <message fingerprint>             one line per message, ascending id

What is left out, and why
-------------------------
- Enumeration and bitfield values. They do not move any byte: an enumerated field
  is its integer type on the wire whatever its values are called or how many there
  are. Removing or renumbering a value is still wire-breaking in meaning, and
  `imcgen diff` reports it as such; the fingerprint stays purely about layout.
- The layout of the messages an inline field may hold. `message_fingerprint` is the
  layout of the message's own level: an inline field counts by the ids it accepts,
  not by those messages' fields. A TrexOperation packet's bytes do depend on
  TrexToken's layout too, but that change is TrexToken's, and it shows in
  TrexToken's fingerprint; folding it into every holder would make each message with
  an "any message" field change whenever any message in the spec changes, which
  says nothing the spec fingerprint does not. When the question is "can these two
  builds exchange this packet, nested contents included", use
  `message_closure_fingerprint`, which hashes the layout fingerprints of the message
  and of every message reachable from it through inline fields (any message: all of
  them), or compare `spec_fingerprint`.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable

from imcgen.spec.model import Field, Message, Spec

#: hex digits kept from the SHA-256
FINGERPRINT_LENGTH = 16
LAYOUT_TAG = "imc-layout/1"
SPEC_TAG = "imc-spec/2"
CLOSURE_TAG = "imc-closure/1"


def _digest(lines: Iterable[str]) -> str:
    text = "".join(line + "\n" for line in lines)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:FINGERPRINT_LENGTH]


def allowed_ids(spec: Spec, f: Field) -> tuple[int, ...] | None:
    """The ids an inline field may hold, ascending; None for any message.

    Names the spec does not define are dropped (the checker reports them)."""
    if f.allowed is None:
        return None
    return tuple(sorted({spec.by_abbrev[a].id for a in f.allowed if a in spec.by_abbrev}))


def constraint_text(spec: Spec, f: Field) -> str:
    ids = allowed_ids(spec, f)
    if ids is None:
        return "*"
    return "{" + ",".join(str(i) for i in ids) + "}"


def field_layout(spec: Spec, f: Field) -> str:
    """One field's line in the canonical text."""
    if f.type.is_inline:
        return f"field {f.type_name} {constraint_text(spec, f)}"
    return f"field {f.type_name}"


def _layout_lines(spec: Spec, msg: Message) -> list[str]:
    return [LAYOUT_TAG, f"message {msg.id}"] + [field_layout(spec, f) for f in msg.fields]


def message_layout_text(spec: Spec, msg: Message) -> str:
    """The canonical text `message_fingerprint` hashes (for docs and debugging)."""
    return "".join(line + "\n" for line in _layout_lines(spec, msg))


def message_fingerprint(spec: Spec, msg: Message) -> str:
    """The layout fingerprint of one message (16 hex digits)."""
    return _digest(_layout_lines(spec, msg))


def message_fingerprints(spec: Spec) -> dict[int, str]:
    """Every message's layout fingerprint, by id."""
    return {m.id: message_fingerprint(spec, m) for m in sorted(spec.messages, key=lambda m: m.id)}


def reachable(spec: Spec, msg: Message) -> tuple[Message, ...]:
    """The message and every message reachable from it through inline fields,
    ascending id (an "any message" field reaches every message)."""
    seen: dict[int, Message] = {}
    todo = [msg]
    while todo:
        m = todo.pop()
        if m.id in seen:
            continue
        seen[m.id] = m
        for f in m.fields:
            if f.type.is_inline:
                todo.extend(spec.allowed_messages(f))
    return tuple(seen[i] for i in sorted(seen))


def message_closure_fingerprint(spec: Spec, msg: Message) -> str:
    """The fingerprint of a message with everything it may carry inline: equal in two
    specs exactly when every packet of this message is laid out the same way."""
    lines = [CLOSURE_TAG, f"message {msg.id}"]
    lines += [f"{m.id} {message_fingerprint(spec, m)}" for m in reachable(spec, msg)]
    return _digest(lines)


def spec_fingerprint(spec: Spec) -> str:
    """The fingerprint of the whole spec: sync number, header, footer and every
    message's layout."""
    lines = [
        SPEC_TAG,
        f"sync 0x{spec.sync:04X}",
        " ".join(["header"] + [f.type_name for f in spec.header]),
        " ".join(["footer"] + [f.type_name for f in spec.footer]),
    ]
    lines += [f"{i} {fp}" for i, fp in message_fingerprints(spec).items()]
    return _digest(lines)


__all__ = [
    "FINGERPRINT_LENGTH",
    "allowed_ids",
    "message_closure_fingerprint",
    "message_fingerprint",
    "message_fingerprints",
    "message_layout_text",
    "reachable",
    "spec_fingerprint",
]
