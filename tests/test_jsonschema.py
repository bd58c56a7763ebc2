"""The jsonschema backend: every corpus message's canonical JSON validates against its
message's schema (self-contained, as a generated file with the bundle, and the bundle
itself); mutated JSON does not."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import jsonschema
import pytest
import referencing
from conftest import EDGE_SPEC, IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen.codegen.backends import jsonschema as backend
from imcgen.codegen.layout import FieldLayout, Layout, MessageLayout, layout
from imcgen.spec import load

CORPUS = ROOT / "conformance" / "corpus"
CORPORA = {
    "imc": PROJECT_SPEC,
    "edge": EDGE_SPEC,
    "imc55": ROOT / "spec" / "tests" / "imc55.xml",
    "IMC-5.4.30": IMC_5_4_30,
    "IMC-5.4.31": IMC_5_4_31,
}

Validator = jsonschema.Draft202012Validator


def messages(corpus: str) -> list[tuple[str, dict[str, Any]]]:
    out = []
    for path in sorted((CORPUS / corpus).glob("*.json")):
        meta = json.loads(path.read_text())
        if meta.get("op") == "decode" and "message" in meta:
            out.append((meta["case"], meta["message"]))
    return out


class Schemas:
    """The schemas of one spec: each message's (self-contained), the rendered files
    (each message's file with the bundle in a registry), the bundle."""

    def __init__(self, spec_path: Path) -> None:
        self.lay = layout(load(spec_path))
        files = backend.render(self.lay)
        self.files = {rel: json.loads(text) for rel, text in files.items()}
        bundle = self.files["imc.schema.json"]
        Validator.check_schema(bundle)
        resource = referencing.Resource.from_contents(bundle)
        self.registry: referencing.Registry[Any] = referencing.Registry().with_resource(
            bundle["$id"], resource
        )
        self.bundle = Validator(bundle)
        self.own: dict[str, jsonschema.protocols.Validator] = {}
        self.file: dict[str, jsonschema.protocols.Validator] = {}

    def validators(self, abbrev: str) -> list[jsonschema.protocols.Validator]:
        if abbrev not in self.own:
            # (made of the same parts as the bundle and the files, checked against the
            # meta-schema there)
            own = backend.message_schema(self.lay, abbrev)
            self.own[abbrev] = Validator(own)
            data = self.files[f"messages/{abbrev}.schema.json"]
            Validator.check_schema(data)
            self.file[abbrev] = Validator(data, registry=self.registry)
        return [self.own[abbrev], self.file[abbrev], self.bundle]


def _spec(corpus: str) -> Path:
    path = CORPORA[corpus]
    if not path.exists():
        pytest.skip(f"{path} is not there")
    return path


@pytest.mark.parametrize("corpus", list(CORPORA))
def test_every_corpus_message_validates(corpus: str) -> None:
    schemas = Schemas(_spec(corpus))
    ms = messages(corpus)
    assert ms
    for i, (case, m) in enumerate(ms):
        # the bundle tries each message's abbrev in turn: every eighth vector there
        for v in schemas.validators(m["abbrev"])[: 3 if i % 8 == 0 else 2]:
            errors = list(v.iter_errors(m))
            assert not errors, (case, errors[0].message, list(errors[0].path))


# --- mutations -----------------------------------------------------------------------


def default_value(lay: Layout, f: FieldLayout) -> Any:
    if f.shape in ("int", "enum", "bitfield"):
        return 0
    if f.shape == "float":
        return 0.0
    if f.shape in ("plaintext", "rawdata"):
        return ""
    if f.is_list:
        return []
    return None


def default_inline(lay: Layout, m: MessageLayout) -> dict[str, Any]:
    return {"abbrev": m.abbrev, "fields": {f.abbrev: default_value(lay, f) for f in m.fields}}


def mutations(lay: Layout, m: dict[str, Any]) -> list[tuple[str, dict[str, Any]]]:
    """Each way to make the message wrong that its fields allow."""
    out: list[tuple[str, dict[str, Any]]] = []

    def changed(what: str, path: list[Any], value: Any, delete: bool = False) -> None:
        mm = copy.deepcopy(m)
        node: Any = mm
        for key in path[:-1]:
            node = node[key]
        if delete:
            del node[path[-1]]
        else:
            node[path[-1]] = value
        out.append((what, mm))

    changed("src out of range", ["src"], 65536)
    changed("dst_ent negative", ["dst_ent"], -1)
    changed("timestamp a string", ["timestamp"], "1.5")
    changed("unknown header key", ["nope"], 1)
    changed("a missing header key", ["src"], None, delete=True)
    changed("unknown field", ["fields", "no_such_field"], 0)
    changed("abbrev of another message", ["abbrev"], m["abbrev"] + "X")
    ml = lay.by_abbrev[m["abbrev"]]
    by_id = {x.id: x for x in lay.messages}
    for f in ml.fields:
        at = ["fields", f.abbrev]
        if f.shape in ("int", "enum", "bitfield"):
            changed(f"{f.abbrev} above its type", at, f.wire.max_value + 1)
            changed(f"{f.abbrev} below its type", at, f.wire.min_value - 1)
            changed(f"{f.abbrev} a float", at, 1.5)
            changed(f"{f.abbrev} a string", at, "1")
            changed(f"{f.abbrev} a boolean", at, True)
        elif f.shape == "float":
            changed(f"{f.abbrev} a string", at, "1.0")
            changed(f"{f.abbrev} null", at, None)
            if f.wire.size == 4:
                changed(f"{f.abbrev} past fp32", at, 1e39)
        elif f.shape == "plaintext":
            changed(f"{f.abbrev} a number", at, 5)
            changed(f"{f.abbrev} past Latin-1", at, "\u0100")
        elif f.shape == "rawdata":
            changed(f"{f.abbrev} uppercase hex", at, "AB")
            changed(f"{f.abbrev} odd hex", at, "abc")
        elif f.holds_messages:
            allowed = set(f.allowed_ids) if f.allowed_ids is not None else set(by_id)
            outside = [x for i, x in sorted(by_id.items()) if i not in allowed]
            inside = [x for i, x in sorted(by_id.items()) if i in allowed]
            wrap = (lambda v: [v]) if f.is_list else (lambda v: v)
            if outside:
                changed(
                    f"{f.abbrev} holds {outside[0].abbrev}",
                    at,
                    wrap(default_inline(lay, outside[0])),
                )
            if inside:
                bad = default_inline(lay, inside[0])
                bad["header"] = 1
                changed(f"{f.abbrev} with a key an inline message lacks", at, wrap(bad))
            changed(f"{f.abbrev} a string", at, "x")
    return out


def controls(lay: Layout, m: dict[str, Any]) -> list[dict[str, Any]]:
    """Changes that keep the message valid (so that a rejection is the mutation's)."""
    out = []
    ml = lay.by_abbrev[m["abbrev"]]
    by_id = {x.id: x for x in lay.messages}
    for f in ml.fields:
        if f.holds_messages:
            ids = f.allowed_ids if f.allowed_ids is not None else tuple(by_id)
            if ids:
                mm = copy.deepcopy(m)
                v = default_inline(lay, by_id[ids[-1]])
                mm["fields"][f.abbrev] = [v, None] if f.is_list else v
                out.append(mm)
        if f.shape in ("int", "enum", "bitfield"):
            for limit in (f.wire.min_value, f.wire.max_value):
                mm = copy.deepcopy(m)
                mm["fields"][f.abbrev] = limit
                out.append(mm)
        if f.shape == "float":
            for special in ("NaN", "-Infinity", -0.0):
                mm = copy.deepcopy(m)
                mm["fields"][f.abbrev] = special
                out.append(mm)
    return out


@pytest.mark.parametrize("corpus", ["imc", "edge", "IMC-5.4.31"])
def test_mutated_json_is_rejected(corpus: str) -> None:
    schemas = Schemas(_spec(corpus))
    seen: set[str] = set()
    kinds: set[str] = set()
    for case, m in messages(corpus):
        if m["abbrev"] in seen:  # one vector of each message is enough
            continue
        seen.add(m["abbrev"])
        # the message's own schema; the file with the bundle and the bundle (slower: a
        # validator resolves references there) for the first few messages
        validators = schemas.validators(m["abbrev"])[: 3 if len(seen) <= 5 else 1]
        for good in controls(schemas.lay, m):
            for v in validators:
                assert v.is_valid(good), (case, next(iter(v.iter_errors(good))).message)
        for what, bad in mutations(schemas.lay, m):
            kinds.add(what.split(" ", 1)[-1] if "holds" not in what else "holds")
            for v in validators:
                assert not v.is_valid(bad), (case, what)
    assert "holds" in kinds, "no inline field of a type not allowed was tried"


def test_strict_values_allow_only_named_values() -> None:
    lay = layout(load(PROJECT_SPEC))
    m = next(x for x in lay.by_id if any(f.shape == "enum" for f in x.fields))
    f = next(f for f in m.fields if f.shape == "enum")
    assert f.values is not None
    named = {v.id for v in f.values.values}
    unnamed = next(i for i in range(256) if i not in named)
    msg = {
        "abbrev": m.abbrev,
        "timestamp": 0.0,
        "src": 0,
        "src_ent": 0,
        "dst": 0,
        "dst_ent": 0,
        "fields": default_inline(lay, m)["fields"],
    }
    msg["fields"][f.abbrev] = unnamed
    assert Validator(backend.message_schema(lay, m.abbrev)).is_valid(msg)
    assert not Validator(backend.message_schema(lay, m.abbrev, strict_values=True)).is_valid(msg)
    msg["fields"][f.abbrev] = min(named)
    assert Validator(backend.message_schema(lay, m.abbrev, strict_values=True)).is_valid(msg)


def test_message_schema_names_its_message() -> None:
    lay = layout(load(EDGE_SPEC))
    for m in lay.by_id:
        s = backend.message_schema(lay, m.abbrev)
        assert s["$id"] == backend.schema_id(lay.spec, m.abbrev)
        assert s["properties"]["abbrev"] == {"const": m.abbrev}
        assert s["additionalProperties"] is False
    with pytest.raises(KeyError, match="no message"):
        backend.message_schema(lay, "NoSuchMessage")
