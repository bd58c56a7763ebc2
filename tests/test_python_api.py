"""The pure-Python backend's package `imc`: API behaviour, the codec, canonical JSON,
errors, agreement with imcpy (DUNE's serializer), and the generated code passing
ruff, ruff format and mypy --strict.

Each spec's package is generated into a temporary folder and imported under a
name of its own (imc_project, imc_edge, ...), so several specs live side by side.
"""

from __future__ import annotations

import copy
import importlib.util
import json
import math
import os
import pickle
import random
import struct
import subprocess
import sys
import time
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
from conftest import EDGE_SPEC, IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen.codegen.backends import python as backend
from imcgen.codegen.generate import generate
from imcgen.codegen.layout import Layout
from imcgen.codegen.render import GENERATED_MARK
from imcgen.spec import load as load_spec
from imcgen.tools import packages as pkgcache

sys.path.insert(0, str(ROOT / "conformance" / "lib"))
from compare import canonical_text  # the reference text (conformance/lib)

RUFF = [sys.executable, "-m", "ruff"]


def _load(folder: Path, name: str) -> ModuleType:
    """The package in folder/imc, imported anew as `name` (a test may load another
    implementation or spec under a name used before)."""
    return pkgcache.load(folder, name, fresh=True)


@pytest.fixture(scope="session")
def built(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The python package of every spec, generated once: name -> folder holding imc/."""
    out: dict[str, Path] = {}
    for name, path in (
        ("project", PROJECT_SPEC),
        ("edge", EDGE_SPEC),
        ("lsts30", IMC_5_4_30),
        ("lsts31", IMC_5_4_31),
    ):
        base = tmp_path_factory.mktemp(name)
        generate(path, base, ["python"])
        out[name] = base / "python"
    return out


@pytest.fixture(scope="session")
def imc(built: dict[str, Path]) -> ModuleType:
    return _load(built["project"], "imc_project")


@pytest.fixture(scope="session")
def edge(built: dict[str, Path]) -> ModuleType:
    return _load(built["edge"], "imc_edge")


@pytest.fixture(scope="session")
def lsts(built: dict[str, Path]) -> ModuleType:
    return _load(built["lsts30"], "imc_lsts30")


def kind_of(excinfo: pytest.ExceptionInfo[BaseException]) -> str:
    return str(getattr(excinfo.value, "kind", "?"))


def packet(mod: ModuleType, ident: int, payload: bytes, order: str = "<") -> bytes:
    """A packet built by hand, with a correct CRC."""
    head = struct.pack(order + "HHHdHBHB", 0xFE54, ident, len(payload), 1.0, 1, 2, 3, 4)
    body = head + payload
    return body + struct.pack(order + "H", mod.crc16(body))


def crc_reference(data: bytes) -> int:
    crc = 0
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ 0xA001 if crc & 1 else crc >> 1
    return crc


# -- CRC, defaults, repr, equality ---------------------------------------------------------


def test_crc16_check_value_and_reference(imc: ModuleType) -> None:
    assert imc.crc16(b"123456789") == 0xBB3D
    rng = random.Random(7)
    # short inputs go through the word table, from 100 bytes the polynomial is
    # folded, and inputs over 32767 bits (4096 bytes) are first folded by the period
    for n in (0, 1, 2, 3, 17, 99, 100, 101, 108, 127, 1001, 4095, 4096, 4097, 9001, 65533):
        data = rng.randbytes(n)
        assert imc.crc16(data) == crc_reference(data), n
        assert imc.crc16(bytearray(data)) == imc.crc16(memoryview(data)) == imc.crc16(data)
        assert imc.crc16(data[n // 2 :], imc.crc16(data[: n // 2])) == imc.crc16(data)


def test_crc16_fold_schedule_covers_every_length(imc: ModuleType) -> None:
    """Folding must reach 32 bits from every length the CRC can be asked for (longer
    inputs are first folded onto the 32767-bit period), each fold shortening."""
    runtime = importlib.import_module(imc.__name__ + "._pure.runtime")
    for bits in range(33, 32768):
        left = bits
        for h, mask, _a, _b, c in runtime._crc_folds(bits):
            assert mask == (1 << h) - 1 and h < left
            left, before = max(h, left - h + c + 1), left
            assert left < before
        assert left <= 32, bits


def test_defaults_and_header(imc: ModuleType, edge: ModuleType) -> None:
    op = imc.TrexOperation()
    assert (op.op, op.goal_id, op.token) == (0, "", None)
    assert (op.timestamp, op.src, op.src_ent, op.dst, op.dst_ent) == (
        -1.0,
        0xFFFF,
        0xFF,
        0xFFFF,
        0xFF,
    )
    assert op.extra == b""
    assert imc.TrexPlan().tokens == [] and imc.TrexPlan().tokens is not imc.TrexPlan().tokens
    floats = edge.Floats()
    assert (floats.f32, floats.step, floats.percent) == (0.0, 30.0, 50)
    assert isinstance(floats.step, float) and isinstance(floats.percent, int)
    assert edge.Blobs().data == b"" and edge.Blobs().text == ""
    # class attributes
    assert imc.TrexToken.ID == 657 and imc.TrexToken.ABBREV == "TrexToken"
    assert imc.TrexToken.NAME == "TREX Token"
    assert imc.TrexToken.FIXED_SIZE is None and imc.TrexToken.MIN_SIZE == 6
    assert edge.AllInts.FIXED_SIZE == edge.AllInts.MIN_SIZE == 1 + 1 + 2 + 2 + 4 + 4 + 8
    assert imc.TrexOperation.MIN_SIZE == 11  # 1 + 2 + inline TrexToken at its minimum (2 + 6)
    with pytest.raises(TypeError):
        imc.TrexToken(timeline="a", bogus=1)
    with pytest.raises(TypeError):
        imc.TrexToken("positional")


def test_json_missing_fields_are_zero_not_the_spec_value(lsts: ModuleType) -> None:
    # the keyword constructor takes the spec's `value` (Rows.hstep 30); the canonical
    # JSON's missing field is 0, as in a DUNE message never set, so bytes match imcpy
    assert lsts.Rows().hstep == 30.0 and lsts.Rows().alternation == 50
    rows = lsts.Rows.from_dict({"abbrev": "Rows"})
    assert rows.hstep == 0.0 and rows.alternation == 0
    import imcpy

    assert lsts.encode(rows) == bytes(imcpy.Packet.serialize(imcpy.Rows()))


def test_deprecated_and_flags(imc: ModuleType) -> None:
    assert imc.TrexObservation.DEPRECATED and imc.TrexCommand.DEPRECATED
    assert imc.TrexObservation.FLAGS == ("deprecated",)
    assert not imc.TrexOperation.DEPRECATED and imc.TrexOperation.FLAGS == ()
    assert [m.ABBREV for m in imc.MESSAGES if m.DEPRECATED] == ["TrexObservation", "TrexCommand"]


def test_repr_and_eq(imc: ModuleType, edge: ModuleType) -> None:
    tok = imc.TrexToken(timeline="t", predicate="p", attributes=[imc.TrexAttribute(name="a")])
    text = repr(tok)
    assert text.startswith(
        "TrexToken(timeline='t', predicate='p', attributes=[TrexAttribute(name='a'"
    )
    assert "src=" not in text  # header values at their defaults are left out
    assert "src=4660" in repr(imc.TrexToken(src=0x1234))
    same = imc.TrexToken(timeline="t", predicate="p", attributes=[imc.TrexAttribute(name="a")])
    assert tok == same
    same.attributes[0].max = "9"
    assert tok != same
    assert imc.TrexToken() != imc.TrexToken(src=1)
    assert imc.TrexObservation() != imc.Event()  # different types, same field values
    with pytest.raises(AttributeError):
        tok.not_a_field = 1  # __slots__
    with pytest.raises(TypeError):
        hash(tok)
    assert "extra=b'\\x01'" in repr(imc.decode(packet(imc, imc.Event.ID, b"\x00\x00\x00\x00\x01")))
    loop = edge.Nest()
    loop.child = loop  # an untyped inline field may hold its own message
    assert repr(loop) == "Nest(child=...)"


# -- copy and pickle ------------------------------------------------------------------------


def copy_samples(imc: ModuleType, edge: ModuleType) -> list[Any]:
    """Messages with a header, leftover bytes, a message-list of messages that
    hold lists themselves (with a null), inline messages of a group and of any
    type, enumerations and bitfields (one a value the enumeration lacks)."""
    plan = imc.TrexPlan(
        reactor="r",
        tokens=[
            imc.TrexToken(timeline="a", attributes=[imc.TrexAttribute(name="x", attr_type=2)]),
            None,
            imc.TrexToken(predicate="p"),
        ],
        src=7,
        dst_ent=3,
        timestamp=1.5,
    )
    plan.extra = b"\x01\x02"
    flagged = edge.Flagged(
        mode=edge.Mode.RUNNING,
        health=edge.HealthFlags.POWER | edge.HealthFlags.FAULT,
        level=edge.Flagged.Level.HIGH,
        b8=edge.Flagged.Bits8.LAST,
        b32=edge.Flagged.Bits32.FIRST | edge.Flagged.Bits32.LAST,
        other_mode=5,  # a value the enumeration does not define
    )
    drawing = edge.Drawing(
        main=edge.Circle(radius=2.5),
        shapes=[edge.Square(side=1.0), None],
        anything=[flagged, edge.Nest(child=edge.Empty())],
    )
    return [plan, flagged, drawing, edge.Empty(), edge.decode(edge.encode(drawing))]


def test_copy_and_deepcopy(imc: ModuleType, edge: ModuleType) -> None:
    for m in copy_samples(imc, edge):
        owner = imc if m.ABBREV == "TrexPlan" else edge
        for dup in (copy.copy(m), copy.deepcopy(m)):
            assert type(dup) is type(m) and dup is not m
            assert dup == m, (m, dup)
            assert owner.encode(dup) == owner.encode(m)
    plan, flagged, drawing = copy_samples(imc, edge)[:3]
    # a shallow copy shares the nested objects, a deep copy has its own
    shallow, deep = copy.copy(plan), copy.deepcopy(plan)
    assert shallow.tokens is plan.tokens
    assert deep.tokens is not plan.tokens and deep.tokens[0] is not plan.tokens[0]
    assert deep.tokens[0].attributes[0] is not plan.tokens[0].attributes[0]
    deep.tokens[0].attributes[0].name = "y"
    deep.tokens.append(None)
    assert plan.tokens[0].attributes[0].name == "x" and len(plan.tokens) == 3
    assert deep != plan and imc.decode(imc.encode(deep)) == deep
    inner = copy.deepcopy(drawing)
    assert inner.main == drawing.main and inner.main is not drawing.main
    inner.main.radius = 9.0
    assert drawing.main.radius == 2.5
    assert copy.copy(drawing).main is drawing.main
    # enumerations and bitfields read back as they read in the original (of
    # the same class), and values outside them stay
    for dup in (copy.copy(flagged), copy.deepcopy(flagged), pickle.loads(pickle.dumps(flagged))):
        for attr in ("mode", "health", "level", "b8", "b16", "b32", "other_mode"):
            assert type(getattr(dup, attr)) is type(getattr(flagged, attr)), attr
            assert getattr(dup, attr) == getattr(flagged, attr), attr
        assert dup.mode == edge.Mode.RUNNING and dup.other_mode == 5
        assert dup.health == edge.HealthFlags.POWER | edge.HealthFlags.FAULT


@pytest.mark.parametrize("protocol", range(2, pickle.HIGHEST_PROTOCOL + 1))
def test_pickle_round_trip(imc: ModuleType, edge: ModuleType, protocol: int) -> None:
    samples = copy_samples(imc, edge)
    for m in samples:
        back = pickle.loads(pickle.dumps(m, protocol))
        assert type(back) is type(m) and back == m, (m, back)
    # a list of messages pickles as one, nested messages and all
    back = pickle.loads(pickle.dumps(samples, protocol))
    assert back == samples
    assert back[2].anything[0] == samples[1] and back[2].anything[0].mode == edge.Mode.RUNNING


_UNPICKLE = """
import importlib.util, pickle, sys
names = sys.argv[2::2]
for folder, name in zip(sys.argv[1::2], names):
    spec = importlib.util.spec_from_file_location(
        name, folder + "/imc/__init__.py", submodule_search_locations=[folder + "/imc"]
    )
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
answers = []
for m in pickle.loads(sys.stdin.buffer.read()):
    # a class of a package this process loaded, not a look-alike
    mod = next(m_ for m_ in map(sys.modules.get, names) if getattr(m_, type(m).__name__, 0) is type(m))
    answers.append((mod.IMPLEMENTATION, mod.encode(m), m))
sys.stdout.buffer.write(pickle.dumps(answers))
"""


def test_pickle_in_another_process(imc: ModuleType, edge: ModuleType) -> None:
    """A pickled message unpickles equal in a fresh interpreter that has the
    same package, which encodes it to the same bytes and pickles it back."""
    samples = copy_samples(imc, edge)
    args = []
    for mod in (imc, edge):
        args += [str(Path(mod.__file__).parent.parent), mod.__name__]
    done = subprocess.run(
        [sys.executable, "-c", _UNPICKLE, *args],
        input=pickle.dumps(samples),
        capture_output=True,
        env=dict(os.environ),
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr.decode(errors="replace")
    answers = pickle.loads(done.stdout)
    assert len(answers) == len(samples)
    for m, (implementation, encoded, back) in zip(samples, answers, strict=True):
        assert implementation == imc.IMPLEMENTATION
        owner = imc if m.ABBREV == "TrexPlan" else edge
        assert encoded == owner.encode(m)
        assert type(back) is type(m) and back == m


# -- reference cycles -----------------------------------------------------------------------


class _Tag:
    """A plain Python object in (or held only by) a cycle: freed with the cycle."""

    back: Any = None


def _cycles(edge: ModuleType) -> dict[str, Any]:
    """Ways a message holds itself through the values it keeps, each a function
    giving the message (the one reference from outside the cycle) and a tag that
    lives as long as the cycle does."""

    class Sub(edge.Nest):  # type: ignore[name-defined,misc]
        """A user's subclass, with attributes of its own."""

    def inline_self() -> tuple[Any, _Tag]:
        n, tag = edge.Nest(), _Tag()
        n.child = n  # an inline field of any message type holding the message itself
        n.dst = tag
        return n, tag

    def inline_back() -> tuple[Any, _Tag]:
        outer, inner, tag = edge.Nest(), edge.Nest(), _Tag()
        outer.child = inner
        inner.src = tag  # the inline message holds an object that refers back
        tag.back = outer
        return outer, tag

    def list_self() -> tuple[Any, _Tag]:
        d, tag = edge.Drawing(), _Tag()
        d.anything = [d, tag]  # a message-list holding the message
        return d, tag

    def read_then_set() -> tuple[Any, _Tag]:
        n, tag = edge.decode(edge.encode(edge.Nest(child=edge.Nest()))), _Tag()
        n.child.child = n  # the child's object, made once read, holds its parent
        n.timestamp = tag
        return n, tag

    def read_list_then_append() -> tuple[Any, _Tag]:
        d, tag = edge.decode(edge.encode(edge.Drawing(anything=[edge.Empty()]))), _Tag()
        d.anything.append(d)
        d.anything[0].extra = tag
        return d, tag

    def header_back() -> tuple[Any, _Tag]:
        n, tag = edge.Nest(), _Tag()
        n.src_ent = tag  # a header value kept as given
        tag.back = n
        return n, tag

    def extra_back() -> tuple[Any, _Tag]:
        n, tag = edge.Empty(), _Tag()
        n.extra = tag
        tag.back = n
        return n, tag

    def scalar_back() -> tuple[Any, _Tag]:
        b, tag = edge.Blobs(), _Tag()
        b.text = tag  # a field value kept as given until encode
        tag.back = b
        return b, tag

    def subclass_attribute() -> tuple[Any, _Tag]:
        s, tag = Sub(), _Tag()
        s.me = s
        s.tag = tag
        return s, tag

    def subclass_field() -> tuple[Any, _Tag]:
        s, tag = Sub(), _Tag()
        s.child = edge.Nest(child=s)
        s.tag = tag
        return s, tag

    return {f.__name__: f for f in list(locals().values()) if callable(f) and f is not Sub}


def test_reference_cycles_are_collected(edge: ModuleType) -> None:
    """A message that holds itself through the values it keeps (inline and list
    fields, values kept as given, the header, a subclass's attributes) lives while
    referenced and is freed by the cycle collector once dropped, as any Python
    object (a collection while it is referenced leaves it, tag and all)."""
    import gc
    import weakref

    for name, make in _cycles(edge).items():
        msg, tag = make()
        ref = weakref.ref(tag)
        del tag
        gc.collect()
        assert ref() is not None, f"{name}: collected while referenced"
        del msg
        gc.collect()
        assert ref() is None, f"{name}: the cycle outlived its last reference"


def test_collections_while_fields_are_read_and_set(edge: ModuleType) -> None:
    """The cycle collector running while a message's fields are read, set and
    encoded (python-native: while the object is borrowed) neither fails nor
    frees what is in use, a cycle through the message among it."""
    import gc

    shapes = [edge.Square(side=float(i), label=str(i)) for i in range(200)]
    raw = edge.encode(edge.Drawing(shapes=shapes, anything=[edge.Nest(child=edge.Empty())]))
    threshold = gc.get_threshold()
    collections = sum(s["collections"] for s in gc.get_stats())
    gc.set_threshold(1)  # a collection at almost every allocation
    try:
        for _ in range(3):
            d = edge.decode(raw)
            d.anything.append(d)
            assert [s.label for s in d.shapes] == [str(i) for i in range(200)]
            d.shapes = [edge.Square(side=s.side * 2) for s in d.shapes]
            d.anything.pop()
            back = edge.decode(edge.encode(d))
            assert [s.side for s in back.shapes] == [2.0 * i for i in range(200)]
            assert type(back.anything[0].child) is edge.Empty
    finally:
        gc.set_threshold(*threshold)
    assert sum(s["collections"] for s in gc.get_stats()) > collections + 100


# -- enumerations, bitfields, groups --------------------------------------------------------


def test_enums_scoped_and_global(imc: ModuleType, edge: ModuleType) -> None:
    import enum

    cmd, oper = imc.TrexCommand.Command, imc.TrexOperation.Operation
    assert issubclass(cmd, enum.IntEnum) and issubclass(oper, enum.IntEnum)
    assert cmd is not oper
    assert cmd.POST_GOAL == 2 and oper.POST_TOKEN == 1 and not hasattr(cmd, "POST_TOKEN")
    assert not hasattr(imc, "Command") and not hasattr(imc, "Operation")
    assert imc.TrexAttribute.AttributeType.STRING == 4
    # global enumerations and bitfields are module-level and shared by every field naming them
    assert issubclass(edge.Mode, enum.IntEnum) and issubclass(edge.HealthFlags, enum.IntFlag)
    # inline bitfields are IntFlag, scoped to their message
    inline_flags = [
        v
        for v in vars(edge.Flagged).values()
        if isinstance(v, type) and issubclass(v, enum.IntFlag)
    ]
    assert len(inline_flags) == 3
    m = edge.Flagged(mode=next(iter(edge.Mode)), other_mode=list(edge.Mode)[-1])
    assert edge.decode(edge.encode(m)) == m
    # an undefined value is decoded, kept and shown as its integer
    raw = imc.encode(imc.TrexCommand(command=200))
    back = imc.decode(raw)
    assert back.command == 200 and back.to_dict()["fields"]["command"] == 200
    assert imc.encode(back) == raw
    member = imc.TrexCommand(command=cmd.ENABLE)
    assert member.to_dict()["fields"]["command"] == 1
    assert type(member.to_dict()["fields"]["command"]) is int


def test_enum_fields_read_back_as_members(
    imc: ModuleType, edge: ModuleType, lsts: ModuleType
) -> None:
    """An enumerated field reads back as its IntEnum member when the value is defined,
    as a plain int when not; set by int or by member, constructed, decoded or read
    from JSON alike."""
    state = lsts.VehicleState(op_mode=2)
    assert state.op_mode is lsts.VehicleState.OperationMode(2)
    assert lsts.decode(lsts.encode(state)).op_mode is lsts.VehicleState.OperationMode(2)
    cmd = imc.TrexCommand.Command
    msg = imc.TrexCommand()
    assert msg.command is cmd.DISABLE  # the default, 0
    for value in (2, cmd.POST_GOAL):
        msg.command = value
        assert msg.command is cmd.POST_GOAL
        assert imc.decode(imc.encode(msg)).command is cmd.POST_GOAL
        assert imc.from_json(msg.to_json()).command is cmd.POST_GOAL
        assert imc.from_dict(msg.to_dict()).command is cmd.POST_GOAL
    msg.command = 200  # no member: a plain int, kept as it is
    for got in (msg, imc.decode(imc.encode(msg)), imc.from_json(msg.to_json())):
        assert type(got.command) is int and got.command == 200
    # a global enumeration, in two fields; an inline one with a negative value
    flagged = edge.Flagged(mode=7, other_mode=1, level=-1)
    back = edge.decode(edge.encode(flagged))
    for m in (flagged, back):
        assert m.mode is edge.Mode.FAILED and m.other_mode is edge.Mode.RUNNING
        assert m.level is edge.Flagged.Level.LOW
    back.mode, back.level = 3, -2
    back = edge.decode(edge.encode(back))
    assert type(back.mode) is int and back.mode == 3
    assert type(back.level) is int and back.level == -2
    # what is not an int reads back as set, and fails when encoded
    msg.command = "2"
    assert msg.command == "2"
    with pytest.raises(imc.IMCError) as e:
        imc.encode(msg)
    assert kind_of(e) == "bad_value"


def test_bitfields_read_back_as_flags(edge: ModuleType) -> None:
    """A bitfield reads back as its IntFlag when every set bit is one of its flags
    (0, no flag set, too), as a plain int when any bit is undefined."""
    import enum

    bits8, bits32, health = edge.Flagged.Bits8, edge.Flagged.Bits32, edge.HealthFlags
    cases = [
        ("b8", bits8, 0x81, True),
        ("b8", bits8, 0x80, True),
        ("b8", bits8, 0, True),
        ("b8", bits8, 0x02, False),
        ("b8", bits8, 0x83, False),
        ("b32", bits32, 0x80000001, True),
        ("b32", bits32, 0x80000000, True),
        ("b32", bits32, 0x40000000, False),
        ("health", health, 0x8003, True),
        ("health", health, 0x0004, False),
    ]
    for attr, cls, value, defined in cases:
        msg = edge.Flagged(**{attr: value})
        back = edge.decode(edge.encode(msg))
        for got in (getattr(msg, attr), getattr(back, attr)):
            assert got == value, (attr, value)
            if defined:
                assert type(got) is cls and isinstance(got, enum.IntFlag), (attr, value)
            else:
                assert type(got) is int, (attr, value)
        assert edge.from_json(msg.to_json()) == msg
    msg = edge.Flagged(b8=bits8.FIRST | bits8.LAST)
    assert msg.b8 is bits8.FIRST | bits8.LAST and bits8.LAST in msg.b8
    msg.b8 = bits8.FIRST
    assert msg.b8 is bits8.FIRST


def test_json_text_and_dict(imc: ModuleType, edge: ModuleType) -> None:
    """to_json() is the canonical text, from_json() reads a text (str or bytes);
    to_dict() and from_dict() the same as a dict; neither takes the other's form."""
    msg = imc.Event(topic="t\u00e9", data="a=1")
    msg.src, msg.timestamp = 4, 2.0
    text = msg.to_json()
    assert text == (
        '{"abbrev":"Event","timestamp":2.0,"src":4,"src_ent":255,"dst":65535,"dst_ent":255,'
        '"fields":{"topic":"t\\u00c3\\u00a9","data":"a=1"}}'  # the UTF-8 bytes, as Latin-1
    )
    assert msg.to_dict() == json.loads(text)
    assert imc.from_json(text) == msg == imc.Event.from_json(bytearray(text, "ascii"))
    assert imc.from_dict(json.loads(text)) == msg
    floats = edge.Floats(f64=float("nan"), f32=-0.0)
    assert '"f64":"NaN"' in floats.to_json() and '"f32":-0.0' in floats.to_json()
    bad: list[tuple[str, Any, str]] = [
        ("bad_value", lambda: imc.from_json(json.loads(text)), "from_dict"),
        ("bad_value", lambda: imc.Event.from_json(json.loads(text)), "from_dict"),
        ("bad_value", lambda: imc.from_json(None), "NoneType"),
        ("bad_value", lambda: imc.from_json("{"), "not a JSON text"),
        ("bad_value", lambda: imc.from_json(b"\xff\xfe{"), "not a JSON text"),
        ("bad_value", lambda: imc.from_json('{"abbrev":"Event","timestamp":NaN}'), "NaN"),
        ("bad_value", lambda: imc.from_json("[]"), "object"),
        ("bad_value", lambda: imc.from_dict(text), "from_json"),
        ("unknown_message", lambda: imc.from_json('{"abbrev":"Nope"}'), "Nope"),
        ("bad_value", lambda: imc.TrexCommand.from_json(text), "not a TrexCommand"),
        ("too_deep", lambda: imc.from_json("[" * 100_000 + "]" * 100_000), "deep"),
    ]
    for kind, call, words in bad:
        with pytest.raises(imc.IMCError) as e:
            call()
        assert kind_of(e) == kind and words in str(e.value), (kind, str(e.value))


def test_groups_are_abstract_bases(edge: ModuleType, lsts: ModuleType) -> None:
    assert isinstance(edge.Circle(), edge.Shape) and isinstance(edge.Square(), edge.Shape)
    assert not isinstance(edge.AllInts(), edge.Shape)
    assert isinstance(lsts.Goto(), lsts.Maneuver) and not isinstance(
        lsts.EstimatedState(), lsts.Maneuver
    )
    with pytest.raises(TypeError):
        edge.Shape()
    with pytest.raises(TypeError):
        edge.Message()


def test_inline_fields_accept_only_allowed(imc: ModuleType, edge: ModuleType) -> None:
    with pytest.raises(imc.IMCError) as e:
        imc.TrexOperation(token=imc.Event())
    assert kind_of(e) == "bad_inline"
    op = imc.TrexOperation(token=imc.TrexToken(timeline="x"))
    with pytest.raises(imc.BadInline):
        op.token = imc.TrexAttribute()
    assert op.token == imc.TrexToken(timeline="x")
    op.token = None
    # lists are plain lists; a wrong element is caught on encode
    plan = imc.TrexPlan(tokens=[imc.TrexToken(), imc.Event()])
    with pytest.raises(imc.IMCError) as e:
        imc.encode(plan)
    assert kind_of(e) == "bad_inline"
    # a group field takes its members only; an untyped field takes any message
    drawing = edge.Drawing(
        main=edge.Circle(radius=1.0), shapes=[edge.Square(), None, edge.Circle()]
    )
    drawing.anything = [edge.AllInts(), edge.Nest(), None]
    assert edge.decode(edge.encode(drawing)) == drawing
    with pytest.raises(edge.BadInline):
        drawing.main = edge.AllInts()
    drawing.shapes.append(edge.AllInts())
    with pytest.raises(edge.BadInline):
        edge.encode(drawing)
    with pytest.raises(edge.BadInline):
        drawing.to_dict()


# -- round trips ---------------------------------------------------------------------------------

INT_RANGES = {
    "int8_t": (-(1 << 7), (1 << 7) - 1),
    "uint8_t": (0, 255),
    "int16_t": (-(1 << 15), (1 << 15) - 1),
    "uint16_t": (0, 65535),
    "int32_t": (-(1 << 31), (1 << 31) - 1),
    "uint32_t": (0, (1 << 32) - 1),
    "int64_t": (-(1 << 63), (1 << 63) - 1),
}


def random_message(mod: ModuleType, cls: type, rng: random.Random, depth: int = 0) -> Any:
    msg = cls()
    for f in cls._FIELDS:
        w = f.wire
        if w in INT_RANGES:
            lo, hi = INT_RANGES[w]
            v: Any = rng.choice([lo, hi, 0, rng.randint(lo, hi)])
        elif w == "fp32_t":
            v = struct.unpack("<f", struct.pack("<f", rng.uniform(-1e6, 1e6)))[0]
        elif w == "fp64_t":
            v = rng.choice([-0.0, 5e-324, 1.7976931348623157e308, rng.uniform(-1e9, 1e9)])
        elif w == "plaintext":
            v = bytes(rng.randrange(256) for _ in range(rng.randint(0, 12))).decode(
                "utf-8", "surrogateescape"
            )
        elif w == "rawdata":
            v = bytes(rng.randrange(256) for _ in range(rng.randint(0, 12)))
        else:
            choices = [c for c in mod.MESSAGES if issubclass(c, cls._registry.target(f.target))]
            if w == "message":
                v = (
                    None
                    if depth > 2 or rng.random() < 0.3
                    else random_message(mod, rng.choice(choices), rng, depth + 1)
                )
            else:
                v = [
                    None
                    if rng.random() < 0.2
                    else random_message(mod, rng.choice(choices), rng, depth + 1)
                    for _ in range(0 if depth > 2 else rng.randint(0, 3))
                ]
        setattr(msg, f.attr, v)
    return msg


SPEC_OF = {"imc": PROJECT_SPEC, "edge": EDGE_SPEC, "lsts": IMC_5_4_30}


@pytest.mark.parametrize("which", ["imc", "edge", "lsts"])
def test_round_trips_every_message(which: str, request: pytest.FixtureRequest) -> None:
    mod: ModuleType = request.getfixturevalue(which)
    spec = load_spec(SPEC_OF[which])
    rng = random.Random(which)
    for cls in mod.MESSAGES:
        for _ in range(3):
            msg = random_message(mod, cls, rng)
            msg.timestamp, msg.src, msg.src_ent, msg.dst, msg.dst_ent = 2.5, 1, 2, 3, 4
            for order in ("little", "big"):
                raw = mod.encode(msg, byte_order=order)
                assert raw[:2] == (b"\x54\xfe" if order == "little" else b"\xfe\x54")
                back = mod.decode(raw, strict=True)
                assert back == msg, cls.ABBREV
                assert mod.encode(back, byte_order=order) == raw
            # to_json: the canonical text (the conformance runner's reference), which
            # from_json reads back; to_dict: the same as a dict, which from_dict reads
            text = msg.to_json()
            assert type(text) is str
            data = msg.to_dict()
            assert text == canonical_text(spec, data), cls.ABBREV
            assert json.loads(text) == json.loads(json.dumps(data, allow_nan=False))
            assert mod.from_json(text) == msg == cls.from_json(text)
            assert mod.from_json(text.encode()) == msg
            assert mod.from_dict(data) == msg
            assert cls.from_dict(data) == msg
            assert mod.encode(mod.from_dict(data)) == mod.encode(msg)
            assert mod.from_json(text).to_json() == text
            if cls.FIXED_SIZE is not None:
                assert len(mod.encode(msg)) == 22 + cls.FIXED_SIZE


def test_big_endian_layout(imc: ModuleType) -> None:
    msg = imc.TrexCommand(command=1, goal_id="g", src=0x1234)
    le, be = imc.encode(msg), imc.encode(msg, byte_order="big")
    assert le[:6] == bytes.fromhex("54fe8c020600") and be[:6] == bytes.fromhex("fe54028c0006")
    assert be[-2:] == struct.pack(">H", imc.crc16(be[:-2]))
    assert le[-2:] == struct.pack("<H", imc.crc16(le[:-2]))
    assert imc.decode(be) == imc.decode(le) == msg
    with pytest.raises(imc.BadValue):
        imc.encode(msg, byte_order="middle")


def test_extra_bytes_kept_and_strict(imc: ModuleType) -> None:
    payload = imc.encode(imc.Event(topic="t", data="a=1;"))[20:-2] + b"\xa1\xb2"
    raw = packet(imc, imc.Event.ID, payload)
    msg = imc.decode(raw)
    assert msg.extra == b"\xa1\xb2" and msg.topic == "t"
    assert msg.to_dict()["extra"] == "a1b2"
    assert imc.encode(msg) == raw
    assert imc.encode(imc.from_dict(msg.to_dict())) == raw
    assert "extra" not in imc.decode(imc.encode(imc.Event())).to_dict()
    with pytest.raises(imc.IMCError) as e:
        imc.decode(raw, strict=True)
    assert kind_of(e) == "bad_payload"


def test_plaintext_is_lossless(imc: ModuleType) -> None:
    for data in (
        b"",
        b"plain",
        "ação".encode(),
        b"\xff\xfe\x80 bad \xed\xa0\x80",
        bytes(range(256)),
    ):
        raw = packet(imc, imc.Event.ID, struct.pack("<H", len(data)) + data + b"\x00\x00")
        msg = imc.decode(raw)
        assert isinstance(msg.topic, str)
        assert imc.encode(msg) == raw
        assert msg.to_dict()["fields"]["topic"] == data.decode("latin-1")
        assert imc.encode(imc.from_dict(msg.to_dict())) == raw
    assert (
        imc.decode(imc.encode(imc.Event(topic="ação"))).topic == "ação"
    )  # valid UTF-8 reads naturally
    with pytest.raises(imc.BadValue):
        imc.Event.from_dict({"abbrev": "Event", "fields": {"topic": "\u0100"}})  # not a byte


def test_float_json(edge: ModuleType) -> None:
    msg = edge.Floats(f32=0.1, f64=-0.0, bounded=math.nan, step=math.inf)
    j = msg.to_dict()["fields"]
    f32_of_0_1 = struct.unpack("<f", struct.pack("<f", 0.1))[0]
    assert j["f32"] == f32_of_0_1 and json.loads(json.dumps(j["f32"])) == f32_of_0_1
    assert math.copysign(1.0, j["f64"]) == -1.0
    assert j["bounded"] == "NaN" and j["step"] == "Infinity"
    back = edge.from_dict({"abbrev": "Floats", "fields": j})
    assert back.bounded != back.bounded and back.step == math.inf
    assert edge.encode(back) == edge.encode(msg)
    tiny = edge.decode(edge.encode(edge.Floats(f32=1e-45, f64=5e-324)))
    assert tiny.f32 == struct.unpack("<f", b"\x01\x00\x00\x00")[0] and tiny.f64 == 5e-324


# -- nesting limits -------------------------------------------------------------------------------


def nest_chain(edge: ModuleType, messages: int) -> bytes:
    """A packet of `messages` Nest messages, each inlining the next; the last holds null."""
    ident = struct.pack("<H", edge.Nest.ID)
    return packet(edge, edge.Nest.ID, ident * (messages - 1) + b"\xff\xff")


def test_too_deep(edge: ModuleType) -> None:
    assert edge.DEFAULT_MAX_DEPTH == 32
    assert edge.decode(nest_chain(edge, 32)).child is not None
    for depth in (33, 40):
        with pytest.raises(edge.IMCError) as e:
            edge.decode(nest_chain(edge, depth))
        assert kind_of(e) == "too_deep"
    # as deep as the largest packet allows: a clean error, no RecursionError
    deepest = (65535 - 22) // 2
    raw = nest_chain(edge, deepest)
    assert len(raw) == 65534  # the payload of a chain is even: one byte short of the limit
    with pytest.raises(edge.TooDeep):
        edge.decode(raw)
    # encoding and JSON check the depth too, also for a message that holds itself
    chain = edge.Nest()
    for _ in range(32):
        chain = edge.Nest(child=chain)
    for call in (edge.encode, lambda m: m.to_dict()):
        with pytest.raises(edge.TooDeep):
            call(chain)
    loop = edge.Nest()
    loop.child = loop
    with pytest.raises(edge.TooDeep):
        edge.encode(loop)
    with pytest.raises(edge.TooDeep):
        loop.to_dict()
    deep_json: Any = None
    for _ in range(40):
        deep_json = {"abbrev": "Nest", "fields": {"child": deep_json}}
    with pytest.raises(edge.TooDeep):
        edge.from_dict(deep_json)


# -- errors ---------------------------------------------------------------------------------------


def test_every_error_kind(imc: ModuleType, edge: ModuleType) -> None:
    good = imc.encode(imc.Event(topic="abc", data="x=1;"))
    cases: list[tuple[str, Any]] = [
        ("bad_sync", lambda: imc.decode(b"\x00" + good[1:])),
        ("truncated", lambda: imc.decode(good[:1])),
        ("truncated", lambda: imc.decode(good[:19])),
        ("truncated", lambda: imc.decode(good[:-1])),
        ("bad_crc", lambda: imc.decode(good[:-1] + bytes([good[-1] ^ 1]))),
        ("bad_crc", lambda: imc.decode(good[:8] + bytes([good[8] ^ 0x10]) + good[9:])),
        ("unknown_message", lambda: imc.decode(packet(imc, 9999, b""))),
        ("bad_payload", lambda: imc.decode(packet(imc, imc.Event.ID, b"\x05\x00ab\x00\x00"))),
        (
            "bad_payload",
            lambda: imc.decode(packet(imc, imc.TrexPlan.ID, b"\x00\x00\x09\x00\x91\x02")),
        ),
        ("bad_payload", lambda: imc.decode(packet(imc, imc.TrexCommand.ID, b""))),
        (
            "bad_inline",
            lambda: imc.decode(packet(imc, imc.TrexOperation.ID, b"\x01\x00\x00\x94\x02")),
        ),
        ("bad_inline", lambda: edge.decode(packet(edge, edge.Nest.ID, b"\x39\x30"))),
        ("too_deep", lambda: edge.decode(nest_chain(edge, 33))),
        ("out_of_range", lambda: imc.encode(imc.TrexCommand(command=256))),
        ("out_of_range", lambda: imc.encode(imc.TrexCommand(command=-1))),
        ("out_of_range", lambda: edge.encode(edge.AllInts(i64=1 << 63))),
        ("out_of_range", lambda: imc.encode(imc.Event(src=70000))),
        ("out_of_range", lambda: edge.encode(edge.Floats(f32=1e39))),
        (
            "out_of_range",
            lambda: imc.from_dict({"abbrev": "TrexCommand", "fields": {"command": 300}}),
        ),
        ("too_long", lambda: imc.encode(imc.Event(topic="x" * 65536))),
        ("too_long", lambda: imc.encode(imc.Event(topic="x" * 40000, data="y" * 40000))),
        ("bad_value", lambda: imc.from_dict({"abbrev": "Event", "fields": {"nope": 1}})),
        ("bad_value", lambda: imc.from_dict({"abbrev": "Event", "colour": 1})),
        ("bad_value", lambda: imc.from_dict({"abbrev": "TrexCommand", "fields": {"command": "1"}})),
        ("bad_value", lambda: imc.from_dict({"abbrev": "TrexCommand", "fields": {"command": 1.0}})),
        (
            "bad_value",
            lambda: imc.from_dict({"abbrev": "TrexCommand", "fields": {"command": True}}),
        ),
        ("bad_value", lambda: imc.from_dict([])),
        ("bad_value", lambda: edge.from_dict({"abbrev": "Blobs", "fields": {"data": "abc"}})),
        ("bad_value", lambda: edge.from_dict({"abbrev": "Floats", "fields": {"f32": "nan"}})),
        ("bad_value", lambda: edge.from_dict({"abbrev": "Capitals", "fields": {"camid": 1}})),
        ("bad_value", lambda: imc.encode(imc.Event(topic=b"bytes"))),
        ("bad_value", lambda: imc.encode(imc.TrexCommand(command=1.5))),
        ("bad_value", lambda: imc.decode("54fe")),
        ("unknown_message", lambda: imc.from_dict({"abbrev": "Nope"})),
        (
            "bad_inline",
            lambda: edge.from_dict(
                {"abbrev": "Drawing", "fields": {"main": {"abbrev": "AllInts"}}}
            ),
        ),
        (
            "bad_inline",
            lambda: edge.from_dict(
                {"abbrev": "Drawing", "fields": {"anything": [{"abbrev": "Nope"}]}}
            ),
        ),
    ]
    seen = set()
    for kind, call in cases:
        with pytest.raises((imc.IMCError, edge.IMCError)) as e:
            call()
        assert kind_of(e) == kind, (kind, e.value)
        assert e.value.kind in imc.ERROR_KINDS
        seen.add(kind)
    assert seen == set(imc.ERROR_KINDS)
    # the subclasses are the base class of that kind
    assert issubclass(imc.TooDeep, imc.IMCError) and imc.TooDeep.kind == "too_deep"


def test_decoder_check_order(imc: ModuleType) -> None:
    """sync, length, CRC, id, payload: a bad CRC is reported before a bad id or payload."""
    unknown = bytearray(packet(imc, 9999, b"\xff" * 4))
    unknown[-1] ^= 0xFF
    with pytest.raises(imc.BadCrc):
        imc.decode(bytes(unknown))
    bad_payload = bytearray(packet(imc, imc.Event.ID, b"\x09\x00"))
    bad_payload[-1] ^= 0xFF
    with pytest.raises(imc.BadCrc):
        imc.decode(bytes(bad_payload))
    with pytest.raises(imc.Truncated):
        imc.decode(packet(imc, 9999, b"ab")[:-3])


def test_hostile_input_only_raises_imc_errors(lsts: ModuleType) -> None:
    rng = random.Random(3)
    samples = [lsts.encode(random_message(lsts, cls, rng)) for cls in lsts.MESSAGES[::7]]
    for i in range(3000):
        if i % 3 == 0:
            data = bytes(rng.randrange(256) for _ in range(rng.randint(0, 60)))
        else:
            base = bytearray(rng.choice(samples))
            for _ in range(rng.randint(1, 4)):
                base[rng.randrange(20, len(base))] = rng.randrange(256)
            size = len(base) - 22
            base[4:6] = struct.pack("<H", size)
            base[-2:] = struct.pack("<H", lsts.crc16(bytes(base[:-2])))  # reach the payload checks
            data = bytes(base)
        try:
            msg = lsts.decode(data, strict=rng.random() < 0.5)
        except lsts.IMCError as e:
            assert e.kind in lsts.ERROR_KINDS
            continue
        assert lsts.decode(lsts.encode(msg)).to_dict() == msg.to_dict()


# -- imcpy agreement (IMC 5.4.30) ----------------------------------------------------------------


def test_bytes_agree_with_imcpy(lsts: ModuleType) -> None:
    import imcpy  # a test dependency (pyproject's [test] extra)

    assert lsts.SPEC_MD5 == imcpy.constants.MD5

    es = imcpy.EstimatedState()
    values = {
        "lat": 0.7,
        "lon": -0.15,
        "height": 12.5,
        "x": 1.25,
        "phi": -0.5,
        "depth": 3.0,
        "u": 1.5,
    }
    for k, v in values.items():
        setattr(es, k, v)
    es.src, es.src_ent, es.timestamp = 0x2001, 7, 1700000000.25
    mine_es = lsts.EstimatedState(
        lat=0.7,
        lon=-0.15,
        height=12.5,
        x=1.25,
        phi=-0.5,
        depth=3.0,
        u=1.5,
        src=0x2001,
        src_ent=7,
        timestamp=1700000000.25,
    )

    ev = imcpy.Event()
    ev.topic, ev.data = "topic", "a=1;b=two;"
    mine_ev = lsts.Event(topic="topic", data="a=1;b=two;")

    tp = imcpy.TrexPlan()
    tp.reactor = "r"
    mine_tp = lsts.TrexPlan(reactor="r")
    for i in range(3):
        tok = imcpy.TrexToken()
        tok.timeline, tok.predicate = f"tl{i}", "pred"
        mine_tok = lsts.TrexToken(timeline=f"tl{i}", predicate="pred")
        for k in range(2):
            a = imcpy.TrexAttribute()
            a.name, a.attr_type, a.min, a.max = f"n{k}", 2, "1", "9"
            tok.attributes.append(a)
            mine_tok.attributes.append(
                lsts.TrexAttribute(name=f"n{k}", attr_type=2, min="1", max="9")
            )
        tp.tokens.append(tok)
        mine_tp.tokens.append(mine_tok)

    ps = imcpy.PlanSpecification()
    ps.plan_id, ps.start_man_id = "plan", "m1"
    pm = imcpy.PlanManeuver()
    goto = imcpy.Goto()
    goto.lat, goto.lon, goto.z, goto.speed, goto.z_units = 0.1, 0.2, 2.0, 1.5, 1
    pm.maneuver_id, pm.data = "m1", goto
    ps.maneuvers.append(pm)
    mine_ps = lsts.PlanSpecification(
        plan_id="plan",
        start_man_id="m1",
        maneuvers=[
            lsts.PlanManeuver(
                maneuver_id="m1", data=lsts.Goto(lat=0.1, lon=0.2, z=2.0, speed=1.5, z_units=1)
            )
        ],
    )

    fp = imcpy.FormCtrlParam()  # capitalised field abbrevs, lower-cased by imcpy and here
    fp.action, fp.longain, fp.bondthick = 1, 0.5, 2
    mine_fp = lsts.FormCtrlParam(action=1, longain=0.5, bondthick=2)

    for theirs, mine in ((es, mine_es), (ev, mine_ev), (tp, mine_tp), (ps, mine_ps), (fp, mine_fp)):
        ref = bytes(imcpy.Packet.serialize(theirs))
        assert lsts.encode(mine) == ref, mine.ABBREV
        assert lsts.decode(ref) == mine
        assert lsts.encode(lsts.from_dict(lsts.decode(ref).to_dict())) == ref


# -- the generated code --------------------------------------------------------------------------


def test_files_banner_and_layout(built: dict[str, Path]) -> None:
    root = built["project"] / "imc"
    files = sorted(
        str(p.relative_to(root))
        for p in root.rglob("*")
        if p.is_file() and "__pycache__" not in p.parts
    )
    assert files == [
        "__init__.py",
        "_native.pyi",
        "_pure/__init__.py",
        "_pure/_spec.py",
        "_pure/framer.py",
        "_pure/messages.py",
        "_pure/runtime.py",
        "lsf/__init__.py",
        "lsf/base.py",
        "lsf/crc.py",
        "lsf/decompress.py",
        "lsf/headers.py",
        "lsf/reader.py",
        "lsf/scan.py",
        "lsf/spec.py",
        "lsf/tables.py",
        "lsf/writer.py",
        "net/__init__.py",
        "net/base.py",
        "net/node.py",
        "net/peers.py",
        "net/tcp.py",
        "net/udp.py",
        "py.typed",
    ]
    for rel in files:
        assert (root / rel).read_text().startswith("# " + GENERATED_MARK), rel
    runtime = (root / "_pure" / "runtime.py").read_text()
    assert "Copied from runtime/python/runtime.py by imcgen: do not edit here" in runtime
    assert runtime.endswith((ROOT / "runtime" / "python" / "runtime.py").read_text())


@pytest.mark.parametrize("which", ["project", "edge", "lsts31"])
def test_generated_passes_ruff(which: str, built: dict[str, Path]) -> None:
    folder = built[which]
    check = subprocess.run(
        [*RUFF, "check", *backend.RUFF_ARGS, str(folder)],
        capture_output=True,
        check=False,
        text=True,
    )
    assert check.returncode == 0, check.stdout + check.stderr
    fmt = subprocess.run(
        [*RUFF, "format", "--check", *backend.RUFF_ARGS, str(folder)],
        capture_output=True,
        check=False,
        text=True,
    )
    assert fmt.returncode == 0, fmt.stdout + fmt.stderr


API_PROGRAM = """
import imc

def roundtrip(raw: bytes) -> bytes:
    msg: imc.Message = imc.decode(raw, strict=True)
    if isinstance(msg, imc.TrexOperation) and msg.token is not None:
        names: list[str] = [a.name for a in msg.token.attributes if a is not None]
        print(names, msg.op == imc.TrexOperation.Operation.POST_GOAL)
    data: dict[str, object] = msg.to_dict()
    again: imc.TrexToken = imc.TrexToken.from_dict(data)
    text: str = again.to_json()
    assert imc.TrexToken.from_json(text) == again and imc.from_json(text.encode()) == again
    return imc.encode(again, byte_order="big")

try:
    roundtrip(imc.encode(imc.TrexToken(timeline="t", attributes=[imc.TrexAttribute(attr_type=1)])))
except imc.IMCError as e:
    print(e.kind)
"""


@pytest.mark.parametrize("which", ["project", "edge", "lsts31"])
def test_generated_passes_mypy_strict(which: str, built: dict[str, Path], tmp_path: Path) -> None:
    folder = built[which]
    args = [
        sys.executable,
        "-m",
        "mypy",
        "--strict",
        "--no-incremental",
        "--cache-dir",
        str(tmp_path / "cache"),
    ]
    files = ["imc"]
    if which == "project":
        (folder / "api_program.py").write_text(API_PROGRAM)
        files += [str(folder / "api_program.py")]
    started = time.monotonic()
    proc = subprocess.run([*args, *files], cwd=folder, capture_output=True, check=False, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert time.monotonic() - started < 120


def test_render_matches_committed_output() -> None:
    from imcgen.spec import load

    files = backend.render(Layout(load(PROJECT_SPEC)))
    for rel, text in files.items():
        committed = ROOT / "generated" / "python" / rel
        assert committed.read_text() == text, rel


def test_testee_protocol(tmp_path: Path) -> None:
    requests = [
        {"op": "info"},
        "not json",
        {"op": "decode", "hex": "zz"},
        {"op": "decode", "hex": "54fe"},
        {"op": "encode", "message": {"abbrev": "Event", "fields": {"topic": "t"}}},
        {
            "op": "encode",
            "message": {"abbrev": "Event", "fields": {"topic": "t"}},
            "byte_order": "big",
        },
        {"op": "nope"},
        "[" * 100000,
    ]
    lines = "".join((r if isinstance(r, str) else json.dumps(r)) + "\n" for r in requests)
    env = {**__import__("os").environ, "IMCGEN_CACHE": str(tmp_path / "cache")}
    proc = subprocess.run(
        [
            str(ROOT / "conformance" / "testee"),
            "--backend",
            "python-pure",
            "--spec",
            str(PROJECT_SPEC),
        ],
        input=lines,
        capture_output=True,
        check=False,
        text=True,
        env=env,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    replies = [json.loads(x) for x in proc.stdout.splitlines()]
    assert len(replies) == len(requests)
    assert (
        replies[0]["ok"] and replies[0]["backend"] == "python-pure" and replies[0]["messages"] == 7
    )
    assert [r.get("error") for r in replies[1:4]] == ["bad_value", "bad_value", "truncated"]
    event_hex = replies[4]["hex"]
    assert event_hex.startswith("54fe9402") and replies[5]["hex"].startswith("fe540294")
    assert [r.get("error") for r in replies[6:]] == ["bad_value", "bad_value"]


KEYWORDS_SPEC = """
  <message id="900" name="Keywords" abbrev="Keywords" category="Autonomy">
    <field name="Class" abbrev="class" type="uint8_t"/>
    <field name="List" abbrev="list" type="plaintext"/>
    <field name="Time stamp" abbrev="timestamp" type="fp64_t"/>
    <field name="Extra" abbrev="extra" type="rawdata"/>
    <field name="Value" abbrev="Value" type="int8_t"/>
    <field name="ID" abbrev="kind" type="uint8_t" unit="Enumerated" prefix="K">
      <value id="0" name="Three D" abbrev="3DTRACK"/>
      <value id="1" name="Nothing" abbrev="None"/>
    </field>
    <field name="Self" abbrev="self" type="message" message-type="Keywords"/>
  </message>
</messages>
"""


def test_identifiers_are_escaped(tmp_path: Path) -> None:
    """Field abbrevs that are keywords, builtins, header names or `self`, a capitalised
    one, an enumeration named like a class constant, values that are no identifiers:
    the package still imports, round-trips and passes ruff and mypy --strict."""
    project = PROJECT_SPEC.read_text()
    spec_file = tmp_path / "keywords.xml"
    spec_file.write_text(project[: project.index("  <message id=")] + KEYWORDS_SPEC)
    generate(spec_file, tmp_path / "out", ["python"])
    folder = tmp_path / "out" / "python"
    mod = _load(folder, "imc_keywords")
    kw = mod.Keywords
    assert [f.attr for f in kw._FIELDS] == [
        "class_", "list_", "timestamp_", "extra_", "value", "kind", "self_"
    ]  # fmt: skip
    # the enumeration named like the class constant ID takes the one name policy's "_"
    assert kw.ID_._3DTRACK == 0 and kw.ID_.None_ == 1 and len(kw.ID_) == 2
    msg = kw(class_=1, list_="l", timestamp_=2.5, extra_=b"x", value=-3, kind=1, timestamp=9.0)
    msg.self_ = kw(value=4)
    back = mod.decode(mod.encode(msg))
    assert back == msg and back.timestamp == 9.0 and back.timestamp_ == 2.5
    fields = msg.to_dict()["fields"]
    assert list(fields) == ["class", "list", "timestamp", "extra", "Value", "kind", "self"]
    assert mod.from_dict(msg.to_dict()) == msg
    for cmd in (
        [*RUFF, "check", *backend.RUFF_ARGS, str(folder)],
        [*RUFF, "format", "--check", *backend.RUFF_ARGS, str(folder)],
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", "--cache-dir",
         str(tmp_path / "cache"), str(folder / "imc")],
    ):  # fmt: skip
        proc = subprocess.run(cmd, capture_output=True, text=True, check=False, cwd=folder)
        assert proc.returncode == 0, proc.stdout + proc.stderr
