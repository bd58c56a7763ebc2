"""The borrowing views (C++ imc/views.hpp, Rust `imc::view`) read every packet as the
owning decoder does: for every corpus vector of the project's spec, edge.xml and IMC
5.4.31, and for each valid vector cut short inside its payload (size and CRC made to
fit, so that the payload's own lengths run past its end), each testee's `view` request
(the packet checked and read in place, then `to_owned()`) gives the same reply as its
`decode`: the same message, or the same error kind. The testee itself checks, for
each packet the view takes, that the fields read in place equal the owning message's,
field by field, and that `to_owned()` equals the decoded message and re-encodes to the
packet's own bytes; any difference is a bad_value reply, which no decode gives here.
The generated views.hpp compiles warning-free with the strict flags of the library's
own build, with g++ and clang++, every view instantiated; the Rust crate with its
feature `view` is clippy-clean (-D warnings) with std and without (no_std).

C++ `imc::view::walk`, the one-pass checked walk (tests/views/walk_check.cpp): for every
corpus vector of the three specs and its cuts, and for mutations of each valid packet that
nests messages (every truncation length, size and CRC made to fit; every payload byte
flipped, the CRC fixed; max_depth from 1 to 4), walk fails iff imc::decode fails, with the
same error kind; on success its events equal the ones built from the owning message decode
gives (its fields recursed, floats by their bits), and its header, id, extra bytes and byte
order equal decode's. Built with ASan and UBSan for the project's spec and edge.xml."""

from __future__ import annotations

import json
import os
import shutil
import struct
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from conftest import EDGE_SPEC, IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen.codegen.generate import generate

sys.path.insert(0, str(ROOT / "conformance" / "lib"))

from refcodec import crc16
from testee import NoReply, Testee

CORPUS = ROOT / "conformance" / "corpus"
SPECS = {"imc": PROJECT_SPEC, "edge": EDGE_SPEC, "IMC-5.4.31": IMC_5_4_31}
BACKENDS = ["cpp", "rust"]


def _cut(packet: bytes, keep: int) -> bytes:
    """The packet with only the first `keep` bytes of its payload, its size and CRC
    made to fit (in the packet's byte order)."""
    big = packet[:2] == b"\xfe\x54"
    order = ">" if big else "<"
    head = bytearray(packet[:20])
    struct.pack_into(order + "H", head, 4, keep)
    body = bytes(head) + packet[20 : 20 + keep]
    return body + struct.pack(order + "H", crc16(body))


def _requests(folder: str) -> list[dict[str, Any]]:
    out: list[dict[str, Any]] = []
    for meta in sorted((CORPUS / folder).glob("*.json")):
        case = json.loads(meta.read_text())
        binary = meta.with_suffix(".bin")
        if case.get("op") != "decode" or not binary.is_file():
            continue
        packet = binary.read_bytes()
        request: dict[str, Any] = {"hex": packet.hex()}
        if "strict" in case:
            request["strict"] = case["strict"]
        out.append(request)
        if "message" in case and len(packet) >= 22:
            size = struct.unpack((">" if packet[:2] == b"\xfe\x54" else "<") + "H", packet[4:6])[0]
            for keep in sorted({size // 3, size // 2, size - 1} - {size} if size else set()):
                out.append({"hex": _cut(packet, keep).hex()})
    return out


def _reply(r: dict[str, Any] | NoReply) -> object:
    if isinstance(r, NoReply):
        return ("no reply", r.why)
    if r.get("ok"):
        return ("message", r.get("json"))
    return ("error", r.get("error"), r.get("detail") if r.get("error") == "bad_value" else "")


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("folder", list(SPECS))
def test_views_read_every_corpus_vector_as_the_decoder(backend: str, folder: str) -> None:
    requests = _requests(folder)
    assert len(requests) > 50, folder
    t = Testee(backend, SPECS[folder], reply_timeout=30.0, max_restarts=0)
    info = t.start()
    assert isinstance(info, dict) and info["ok"], (info, t.stderr_tail())
    try:
        decoded = t.request_batch([{"op": "decode", **r} for r in requests], restart=False)
        viewed = t.request_batch([{"op": "view", **r} for r in requests], restart=False)
    finally:
        t.stop()
    wrong = []
    kinds: set[object] = set()
    for r, d, v in zip(requests, decoded, viewed, strict=True):
        want, got = _reply(d), _reply(v)
        kinds.add(want[0] if want[0] == "message" else want[1])
        if want != got or want[0] == "no reply":
            wrong.append(f"{r['hex'][:48]}...: decode {want}, view {got}")
    assert not wrong, f"{len(wrong)} of {len(requests)}: {wrong[:6]}"
    # what the vectors reach: messages and payload errors at least
    assert {"message", "bad_payload"} <= kinds, kinds


#: the library's strict flags (tests/test_cpp.py)
STRICT = "-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wold-style-cast -Werror"
COMPILERS = [c for c in ("g++", "clang++") if shutil.which(c)]

#: every view's accessors and for_each_field instantiated through with_view, and every
#: message's walk_fields (both byte orders) through imc::view::walk
EVERY_VIEW = r"""
#include <cstddef>
#include <string_view>
#include "imc/views.hpp"

struct Count {
  std::size_t n = 0;
  template <class T>
  bool operator()(const char*, const T&) {
    ++n;
    return true;
  }
};

std::size_t fields(imc::ByteView packet) {
  auto v = imc::view::parse(packet);
  if (!v) return 0;
  Count count;
  imc::views::with_view(v->message, [&count](const auto& typed) {
    return typed.for_each_field(count) && typed.to_owned().message_id() != 0;
  });
  std::size_t events = 0;
  auto walked = imc::view::walk(packet, [&events](const char*, const auto&) { ++events; });
  return count.n + v->to_owned()->payload_size() + (walked ? events : 0);
}
"""


@pytest.mark.parametrize("cxx", COMPILERS)
@pytest.mark.parametrize("folder", list(SPECS))
def test_views_header_is_warning_free(cxx: str, folder: str, tmp_path: Path) -> None:
    generate(SPECS[folder], tmp_path, ["cpp"])
    source = tmp_path / "every_view.cpp"
    source.write_text(EVERY_VIEW)
    include = tmp_path / "cpp" / "include"
    cmd = [cxx, "-std=c++17", "-fsyntax-only", *STRICT.split(), f"-I{include}", str(source)]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stderr[-4000:]


@pytest.mark.skipif(shutil.which("cargo") is None, reason="cargo is not installed")
@pytest.mark.parametrize("std", [True, False], ids=["std", "no_std"])
@pytest.mark.parametrize("folder", list(SPECS))
def test_rust_views_are_clippy_clean(folder: str, std: bool) -> None:
    out = ROOT / ".cache" / "rust-tests" / f"views-{Path(SPECS[folder]).stem}"
    generate(SPECS[folder], out, ["rust"])
    features = ["--features", "view"] if std else ["--no-default-features", "--features", "view"]
    env = dict(os.environ, CARGO_TARGET_DIR=str(ROOT / ".cache" / "rust-tests" / "target"))
    done = subprocess.run(
        ["cargo", "clippy", "--quiet", *features, "--", "-D", "warnings"],
        cwd=out / "rust",
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-4000:]


# --- C++: imc::view::walk, the one-pass checked walk ---------------------------------------

CPP_CACHE = ROOT / ".cache" / "cpp-tests"
#: the default max_depth (imc::default_max_depth)
MAX_DEPTH = 32


def _order(packet: bytes) -> str:
    return ">" if packet[:2] == b"\xfe\x54" else "<"


def _nests(fields: object) -> bool:
    """Whether canonical JSON fields hold an inline message or a message-list."""
    if isinstance(fields, dict):
        return "abbrev" in fields or any(_nests(v) for v in fields.values())
    if isinstance(fields, list):
        return any(isinstance(v, dict) for v in fields)
    return False


def _with_crc(body: bytes) -> bytes:
    return body + struct.pack(_order(body) + "H", crc16(body))


#: for IMC 5.4.31, whose corpus holds no nested message: the bench's TrexPlan (a list of
#: lists), and a PlanControl holding a plan (inline messages of any type and of a group)
NESTED_5_4_31 = [
    json.loads((ROOT / "benches" / "cases" / "trex_plan.json").read_text()),
    {
        "abbrev": "PlanControl",
        "fields": {
            "plan_id": "p",
            "arg": {
                "abbrev": "PlanSpecification",
                "fields": {
                    "plan_id": "x",
                    "maneuvers": [
                        {
                            "abbrev": "PlanManeuver",
                            "fields": {
                                "maneuver_id": "m",
                                "data": {"abbrev": "Goto", "fields": {"lat": 0.5}},
                            },
                        },
                        None,
                    ],
                },
            },
        },
    },
]
_ENCODED: dict[str, list[bytes]] = {}


def _encoded(folder: str) -> list[bytes]:
    """NESTED_5_4_31 encoded in both byte orders by the C++ testee (none for the other
    folders, whose corpus has nested messages)."""
    if folder != "IMC-5.4.31":
        return []
    if folder not in _ENCODED:
        t = Testee("cpp", SPECS[folder], reply_timeout=30.0, max_restarts=0)
        info = t.start()
        assert isinstance(info, dict) and info["ok"], (info, t.stderr_tail())
        try:
            requests = [
                {"op": "encode", "message": m, "byte_order": order}
                for m in NESTED_5_4_31
                for order in ("little", "big")
            ]
            replies = t.request_batch(requests, restart=False)
        finally:
            t.stop()
        packets = []
        for r in replies:
            assert isinstance(r, dict) and r.get("ok"), r
            packets.append(bytes.fromhex(r["hex"]))
        _ENCODED[folder] = packets
    return _ENCODED[folder]


def _walk_lines(folder: str, per_folder: int = 30) -> list[str]:
    """The checker's input lines: every corpus request of the folder (and its cuts) at
    the default max_depth; and for up to `per_folder` valid packets that nest messages
    (and the packets of `_encoded`),
    every truncation length, every payload byte flipped (two ways, the CRC fixed),
    max_depth 1 to 4, and the frame's errors (cut short, the CRC or the sync number
    wrong, an id not in the spec)."""
    lines = [
        f"{int(bool(r.get('strict')))} {MAX_DEPTH} {r['hex'] or '-'}" for r in _requests(folder)
    ]
    nested: list[bytes] = []
    for meta in sorted((CORPUS / folder).glob("*.json")):
        case = json.loads(meta.read_text())
        binary = meta.with_suffix(".bin")
        if (
            case.get("op") == "decode"
            and "message" in case
            and binary.is_file()
            and _nests(case["message"].get("fields"))
        ):
            nested.append(binary.read_bytes())
    for packet in nested[:per_folder] + _encoded(folder):
        order = _order(packet)
        size = struct.unpack(order + "H", packet[4:6])[0]
        for keep in range(size):
            lines.append(f"0 {MAX_DEPTH} {_cut(packet, keep).hex()}")
        body = packet[: 20 + size]
        for at in range(20, 20 + size):
            for flip in (0xFF, 0x01):
                mutated = bytearray(body)
                mutated[at] ^= flip
                lines.append(f"0 {MAX_DEPTH} {_with_crc(bytes(mutated)).hex()}")
        for depth in range(1, 5):
            lines.append(f"1 {depth} {packet.hex()}")
        # the frame's own errors, which come before the first visit
        unknown = bytearray(body)
        struct.pack_into(order + "H", unknown, 2, 0xFFFE)
        for framed in (
            packet[:1],
            packet[:10],
            packet[:-1],
            packet[:-1] + bytes([packet[-1] ^ 1]),
            bytes([packet[0] ^ 1]) + packet[1:],
            _with_crc(bytes(unknown)),
        ):
            lines.append(f"0 {MAX_DEPTH} {framed.hex() or '-'}")
    return lines


#: the library built elsewhere, as the checker's imc::imc
IMPORTED = """add_library(imc::imc STATIC IMPORTED)
set_target_properties(imc::imc PROPERTIES
  IMPORTED_LOCATION {library}
  INTERFACE_INCLUDE_DIRECTORIES {include}
  INTERFACE_COMPILE_FEATURES cxx_std_17)"""


def _build_walk_check(folder: str, sanitize: bool) -> Path:
    """The checker (tests/views/walk_check.cpp, -O1 -g and the library's strict flags).
    IMC 5.4.31's links against the library tests/test_cpp.py builds (g++, -O1 and the
    same flags without -g, which changes no code: the walk's behaviour is what is checked)
    instead of building the 349 messages' sources a second time; the other specs' and
    the sanitizers' builds compile the library in with add_subdirectory."""
    import test_cpp

    name = f"walk-{folder}" + ("-asan" if sanitize else "")
    out = CPP_CACHE / name
    if folder == "IMC-5.4.31" and not sanitize:
        project, library = test_cpp.lsts_library()
        how = IMPORTED.format(library=library / "libimc.a", include=project / "include")
    else:
        generate(SPECS[folder], out / "imc", ["cpp"])
        how = f"add_subdirectory({out / 'imc' / 'cpp'} imc)"
    src = out / "src"
    src.mkdir(parents=True, exist_ok=True)
    cmake = test_cpp.CONSUMER_CMAKE.format(how=how)
    for file, text in (
        ("CMakeLists.txt", cmake),
        ("main.cpp", (ROOT / "tests" / "views" / "walk_check.cpp").read_text()),
    ):
        if not (src / file).is_file() or (src / file).read_text() != text:
            (src / file).write_text(text)
    san = "-fsanitize=address,undefined -fno-sanitize-recover=all"
    flags = f"-O1 -g {test_cpp.STRICT}" + (f" {san}" if sanitize else "")
    defs = [f"-DCMAKE_EXE_LINKER_FLAGS={san}"] if sanitize else []
    test_cpp.cmake_build(src, out / "build", *defs, flags=flags)
    return out / "build" / "consumer"


def _walk_check(folder: str, sanitize: bool) -> None:
    program = _build_walk_check(folder, sanitize)
    lines = _walk_lines(folder)
    env = dict(os.environ, ASAN_OPTIONS="abort_on_error=1:detect_leaks=1")
    done = subprocess.run(
        [str(program)],
        input="\n".join(lines) + "\n",
        capture_output=True,
        text=True,
        timeout=900,
        env=env,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-4000:]
    replies = done.stdout.splitlines()
    assert len(replies) == len(lines), (len(replies), len(lines), done.stderr[-2000:])
    wrong = [
        f"{line[:60]}...: {reply[:600]}"
        for line, reply in zip(lines, replies, strict=True)
        if reply.startswith("MISMATCH")
    ]
    assert not wrong, f"{len(wrong)} of {len(lines)}: {wrong[:4]}"
    kinds = set(replies)
    # what the inputs reach: walked packets and each kind of error a walk can stop at
    assert {"ok", "bad_payload", "too_deep", "truncated", "bad_crc", "bad_sync"} <= kinds, kinds
    assert "unknown_message" in kinds, kinds
    if folder == "edge":
        assert "bad_inline" in kinds, kinds


@pytest.mark.parametrize("folder", list(SPECS))
def test_cpp_walk_agrees_with_decode(folder: str) -> None:
    _walk_check(folder, sanitize=False)


@pytest.mark.parametrize("folder", ["imc", "edge"])
def test_cpp_walk_clean_under_asan_and_ubsan(folder: str) -> None:
    _walk_check(folder, sanitize=True)
