"""A log's own spec: what the reader needs of an IMC.xml (names, field types,
enumeration names, inline targets, each message's wire fingerprint), read with
the standard library alone.
"""

from __future__ import annotations

import gzip
import hashlib
import os
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from xml.etree import ElementTree

from .base import LogError

# -- the log's own spec ----------------------------------------------------------------


@dataclass
class LogSpec:
    """What the log reader reads of an IMC.xml (a log's own spec): message names, field
    types, enumeration names, and each message's wire fingerprint (the format of
    ``imcgen.spec.fingerprint``, computed here with the standard library: the package
    cannot import the generator; tests/test_lsf.py checks that the two agree)."""

    version: str
    md5: str
    #: id -> abbrev
    names: dict[int, str]
    #: id -> wire fingerprint
    fingerprints: dict[int, str]
    #: abbrev -> field abbrev -> {value: name} for enumerated and bitfield fields
    enums: dict[str, dict[str, dict[int, str]]]
    #: the XML itself
    xml: bytes = b""
    #: id -> the ids its inline fields may hold (None: any message), for those with any
    inline: dict[int, frozenset[int] | None] = field(default_factory=dict)

    @classmethod
    def parse(cls, xml: bytes) -> LogSpec:
        if b"<!DOCTYPE" in xml[:4096] or b"<!ENTITY" in xml:
            raise LogError("the spec holds a DTD or entity declaration")
        try:
            root = ElementTree.fromstring(xml)
        except ElementTree.ParseError as e:
            raise LogError(f"the spec is not well-formed XML ({e})") from None
        if root.tag != "messages":
            raise LogError(f"the spec's root element is <{root.tag}>, not <messages>")
        ids: dict[str, int] = {}
        for m in root.findall("message"):
            try:
                ids[m.get("abbrev", "")] = int(m.get("id", ""), 0)
            except ValueError:
                raise LogError(f"message {m.get('abbrev')!r} has no numeric id") from None
        groups = {
            g.get("abbrev", ""): [t.get("abbrev", "") for t in g.findall("message-type")]
            for g in root.findall("message-groups/message-group")
        }
        defs: dict[str, dict[int, str]] = {}
        for kind in ("enumerations", "bitfields"):
            for d in root.findall(f"{kind}/def"):
                defs[f"{kind}:{d.get('abbrev')}"] = _values(d)
        names: dict[int, str] = {}
        prints: dict[int, str] = {}
        inline: dict[int, frozenset[int] | None] = {}
        enums: dict[str, dict[str, dict[int, str]]] = {}
        for m in root.findall("message"):
            abbrev = m.get("abbrev", "")
            ident = ids[abbrev]
            names[ident] = abbrev
            lines = ["imc-layout/1", f"message {ident}"]
            for f in m.findall("field"):
                wire = f.get("type", "")
                if wire in ("message", "message-list"):
                    c = _constraint(f.get("message-type"), ids, groups)
                    lines.append(f"field {wire} {c}")
                    held = None if c == "*" else frozenset(int(i) for i in c[1:-1].split(",") if i)
                    before = inline.get(ident, frozenset())
                    inline[ident] = None if held is None or before is None else before | held
                else:
                    lines.append(f"field {wire}")
                values = _values(f)
                if f.get("enum-def"):
                    values = defs.get(f"enumerations:{f.get('enum-def')}", {})
                elif f.get("bitfield-def"):
                    values = defs.get(f"bitfields:{f.get('bitfield-def')}", {})
                if values:
                    enums.setdefault(abbrev, {})[f.get("abbrev", "")] = values
            text = "".join(line + "\n" for line in lines)
            prints[ident] = hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]
        return cls(
            version=root.get("version", "?"),
            md5=hashlib.md5(xml).hexdigest(),
            names=names,
            fingerprints=prints,
            inline=inline,
            enums=enums,
            xml=xml,
        )

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> LogSpec:
        data = Path(path).read_bytes()
        if data[:2] == b"\x1f\x8b":
            try:
                data = gzip.decompress(data)
            except (OSError, EOFError, zlib.error) as e:
                raise LogError(f"{path}: corrupt gzip ({e})") from None
        return cls.parse(data)


def _holds(targets: frozenset[int] | None, ids: set[int]) -> bool:
    """Whether an inline field of these targets (None: any message) may hold one of ids."""
    return targets is None or bool(targets & ids)


def _values(el: ElementTree.Element) -> dict[int, str]:
    out: dict[int, str] = {}
    for v in el.findall("value"):
        try:
            out[int(v.get("id", ""), 0)] = v.get("abbrev", "")
        except ValueError:
            continue
    return out


def _constraint(target: str | None, ids: dict[str, int], groups: dict[str, list[str]]) -> str:
    if target is None:
        return "*"
    if target in groups and target not in ids:
        members = sorted({ids[a] for a in groups[target] if a in ids})
    elif target in ids:
        members = [ids[target]]
    else:
        members = []
    return "{" + ",".join(str(i) for i in members) + "}"
