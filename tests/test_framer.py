"""The framers: packets out of any byte stream, in every backend.

- The stream vectors (conformance/streams/) are what their cases build, and the
  reference framer (conformance/lib/refframer.py) gives hand-checked events.
- Python, both implementations (python-pure and the compiled python-native): the
  stream vectors in chunks of every size, through ``Framer``, ``frames()`` over a
  file and over an iterable; a property test (packets of real messages with
  garbage spliced in at random places, random chunk sizes: none lost, each decodes,
  the chunking changes nothing); hostile input (a log of zeros, random garbage, a
  run of sync numbers, one 65535-byte packet a byte at a time) with the buffer
  bounded; the API's values, errors and options.
- C++: tests/framer/framer_property.cpp (the same property, hostile input and the
  StreamReader over std::istream) built against the generated project and run;
  and imc-fuzz-framer (conformance/testees/cpp/fuzz_framer.cpp), the libFuzzer
  target, run for 20,000 inputs.
- Rust: the crate's own tests of src/framer.rs (property included) run in
  tests/test_rust.py's ``cargo test``; the cargo-fuzz target ``frame`` is built
  with cargo-fuzz's instrumentation and run for 10,000 inputs.
The stream column of the conformance run covers every testee.
"""

from __future__ import annotations

import io
import json
import random
import shutil
import subprocess
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
import test_python_api as api
from conftest import EDGE_SPEC, PROJECT_SPEC, ROOT
from imcgen.codegen.generate import generate

sys.path.insert(0, str(ROOT / "conformance" / "lib"))

import refframer
import streams
from fuzzing import RUST_FUZZ_FLAGS, RUST_FUZZ_TRIPLE

STREAM_VECTORS = sorted((ROOT / "conformance" / "streams").glob("*/*.json"))


# -- the vectors and the reference framer ------------------------------------------------


def test_stream_vectors_are_what_their_cases_build() -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "conformance" / "build_streams"), "--check"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert len(STREAM_VECTORS) >= 15


def _ev(kind: str, offset: int, length: int, reason: str = "") -> dict[str, Any]:
    e: dict[str, Any] = {"offset": offset, "length": length, "kind": kind}
    if reason:
        e["reason"] = reason
    return e


def _packet(payload: bytes, little: bool = True, sync: int = 0xFE54) -> bytes:
    from refcodec import crc16

    order = "little" if little else "big"
    head = sync.to_bytes(2, order) + (7).to_bytes(2, order) + len(payload).to_bytes(2, order)
    body = head + bytes(14) + payload
    return body + crc16(body).to_bytes(2, order)


def test_reference_framer_by_hand() -> None:
    p, q = _packet(b"abc"), _packet(b"xy", little=False)
    frame = refframer.frame
    assert frame(b"", 0xFE54) == []
    assert frame(p + q, 0xFE54) == [_ev("packet", 0, 25), _ev("packet", 25, 24)]
    assert frame(b"\x01\x02" + p, 0xFE54) == [_ev("skipped", 0, 2, "garbage"), _ev("packet", 2, 25)]
    bad = p[:-1] + bytes([p[-1] ^ 1])
    assert frame(bad + q, 0xFE54) == [_ev("skipped", 0, 25, "bad_crc"), _ev("packet", 25, 24)]
    # cut short: its announced end lies in the next packet, which is found
    assert frame(p[:10] + q, 0xFE54) == [_ev("skipped", 0, 10, "bad_crc"), _ev("packet", 10, 24)]
    assert frame(q + p[:10], 0xFE54) == [_ev("packet", 0, 24), _ev("skipped", 24, 10, "truncated")]
    assert frame(q + b"\x54", 0xFE54) == [_ev("packet", 0, 24), _ev("skipped", 24, 1, "truncated")]
    assert frame(q + b"\x55", 0xFE54) == [_ev("packet", 0, 24), _ev("skipped", 24, 1, "garbage")]
    # a size over 65535 bytes is no candidate; another sync number is no sync
    assert frame(b"\x54\xfe\x00\x00\xff\xff" + p, 0xFE54)[0] == _ev("skipped", 0, 6, "garbage")
    assert frame(_packet(b"abc", sync=0xFE55), 0xFE54) == [_ev("skipped", 0, 25, "garbage")]
    assert frame(_packet(b"abc", sync=0xFE55), 0xFE55) == [_ev("packet", 0, 25)]


# -- Python: both implementations ----------------------------------------------------------


@pytest.fixture(scope="module", params=["pure", "native"])
def imc(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    if request.param == "pure":
        base = tmp_path_factory.mktemp("framer-pure")
        generate(PROJECT_SPEC, base, ["python"])
        mod = api._load(base / "python", "imc_framer_pure")
        assert mod.IMPLEMENTATION == "pure"
        return mod
    import test_python_native as native

    # under the name test_python_native gives this build: a compiled module is
    # initialised once per process, so one build has one package name
    folder = native.Builds()["project"]
    mod = native._load(folder, "imcn_project")
    assert mod.Framer is sys.modules["imcn_project._native"].Framer
    return mod


def as_dicts(imc: ModuleType, events: list[Any]) -> list[dict[str, Any]]:
    out = []
    for e in events:
        if isinstance(e, imc.Frame):
            assert e.length == len(e.data)
            out.append(_ev("packet", e.offset, len(e.data)))
        else:
            assert isinstance(e, imc.Skipped)
            out.append(_ev("skipped", e.offset, e.length, e.reason))
    return out


def feed_all(imc: ModuleType, data: bytes, chunk: int, **kw: int) -> tuple[list[Any], int]:
    """The events of data fed chunk bytes at a time, and the most bytes held."""
    framer = imc.Framer(**kw)
    events: list[Any] = []
    held = 0
    for at in range(0, len(data), chunk):
        events += framer.feed(data[at : at + chunk])
        held = max(held, framer.buffered)
    assert framer.offset == len(data)
    events += framer.finish()
    assert framer.buffered == 0
    return events, held


def test_stream_vectors(imc: ModuleType) -> None:
    for path in STREAM_VECTORS:
        vec = json.loads(path.read_text())
        data = path.with_suffix(".bin").read_bytes()
        if int(vec["sync"], 16) != 0xFE54:
            continue  # another spec's sync number: its own package frames it
        want = vec["events"]
        chunks = (1, 2, 7, 1000, len(data) + 1) if len(data) < 10000 else (1, 4097, len(data))
        for chunk in chunks:
            got, held = feed_all(imc, data, chunk)
            assert as_dicts(imc, got) == want, (path.name, chunk)
            assert held <= 65535
            for e in got:
                if isinstance(e, imc.Frame):
                    assert e.data == data[e.offset : e.offset + len(e.data)]
        assert as_dicts(imc, list(imc.frames(io.BytesIO(data), 333))) == want, path.name
        parts = [data[i : i + 5] for i in range(0, len(data), 5)]
        assert as_dicts(imc, list(imc.frames(iter(parts)))) == want, path.name


def test_agrees_with_the_reference_framer(imc: ModuleType) -> None:
    """Seeded random streams of the corpus's packets with garbage, lone syncs, cut
    packets, flipped bits and sync runs between them: the events are the reference
    framer's, in the stream's own chunk size and a byte at a time."""
    from imcgen.spec import load

    for case, data, chunk, want in streams.random_streams(load(PROJECT_SPEC), "imc", 300):
        for size in (chunk, 1):
            assert as_dicts(imc, feed_all(imc, data, size)[0]) == want, (case, size)


def _messages(imc: ModuleType, rng: random.Random) -> list[Any]:
    out = []
    for cls in (imc.Event, imc.TrexToken, imc.TrexCommand, imc.TrexObservation):
        m = cls()
        m.timestamp = rng.random() * 1e9
        m.src = rng.randrange(65536)
        out.append(m)
    out[0].topic = "t" * rng.randrange(50)
    out[0].data = "k=T\udcfe;"  # the bytes 54 fe: a sync number inside the payload
    return out


def test_property_never_loses_a_packet(imc: ModuleType) -> None:
    """Packets of real messages, either byte order, garbage spliced in at random
    places (random bytes, lone and paired sync bytes), random chunk sizes: every
    packet is found at its offset (or a packet found over it took its bytes, which
    only a false candidate with a matching CRC makes), each decodes to its message,
    the events tile the stream and do not depend on the chunking."""
    rng = random.Random(18)
    pieces = [b"\x54", b"\xfe", b"\x54\xfe", b"\xfe\x54", b"\x00"]
    for _ in range(150):
        stream = b""
        placed = []
        for _ in range(rng.randrange(1, 8)):
            for _ in range(rng.randrange(4)):
                stream += (
                    rng.choice(pieces) if rng.random() < 0.5 else rng.randbytes(rng.randrange(30))
                )
            msg = rng.choice(_messages(imc, rng))
            packet = imc.encode(msg, byte_order=rng.choice(["little", "big"]))
            placed.append((len(stream), packet, msg))
            stream += packet
        stream += rng.randbytes(rng.randrange(10))
        chunk = rng.randrange(1, 60)
        events, held = feed_all(imc, stream, chunk)
        assert held <= 65535
        assert as_dicts(imc, events) == as_dicts(imc, feed_all(imc, stream, len(stream))[0])
        at = 0
        for e in events:
            assert e.offset == at
            at += len(e.data) if isinstance(e, imc.Frame) else e.length
        assert at == len(stream)
        frames = {e.offset: e for e in events if isinstance(e, imc.Frame)}
        for offset, packet, msg in placed:
            if offset in frames:
                assert frames[offset].data == packet
                assert imc.decode(frames[offset].data) == msg
            else:
                assert any(
                    o < offset + len(packet) and offset < o + len(f.data) for o, f in frames.items()
                )


def test_hostile_input(imc: ModuleType) -> None:
    # a log of zeros: one garbage range, nothing held
    events, held = feed_all(imc, bytes(1 << 20), 65536)
    assert events == [imc.Skipped(0, 1 << 20, "garbage")]
    assert held == 0
    # random garbage, a run of sync numbers (each claiming 65108 bytes), two packets
    rng = random.Random(5)
    good = imc.encode(imc.TrexToken())
    stream = rng.randbytes(1 << 17) + b"\x54\xfe" * 3000 + good + good
    events, held = feed_all(imc, stream, 65536)
    assert held <= 65535
    found = [e.offset for e in events if isinstance(e, imc.Frame)]
    assert found[-2:] == [len(stream) - 2 * len(good), len(stream) - len(good)]
    # one 65535-byte packet, a byte at a time and whole
    big = imc.Event()
    big.topic = "x" * (65535 - len(imc.encode(imc.Event())))
    packet = imc.encode(big, byte_order="big")
    assert len(packet) == 65535
    for chunk in (1, 65535):
        events, held = feed_all(imc, packet, chunk)
        assert events == [imc.Frame(0, packet)]
        assert held <= 65535
    # the same packet one byte short, then a good one
    events, _ = feed_all(imc, packet[:-1] + good, 4096)
    assert [type(e).__name__ for e in events] == ["Skipped", "Frame"]
    assert events[1] == imc.Frame(65534, good)


def test_api(imc: ModuleType) -> None:
    f, s = imc.Frame(3, b"ab"), imc.Skipped(0, 3, "garbage")
    assert f == imc.Frame(3, b"ab") and f != imc.Frame(3, b"ac") and s != f
    assert s == imc.Skipped(0, 3, "garbage") and s != imc.Skipped(0, 3, "bad_crc")
    assert hash(f) == hash(imc.Frame(3, b"ab")) and hash(s) == hash(imc.Skipped(0, 3, "garbage"))
    assert repr(f) == "Frame(offset=3, data=b'ab')"
    assert repr(s) == "Skipped(offset=0, length=3, reason='garbage')"
    assert (f.offset, f.data, f.length, s.offset, s.length, s.reason) == (
        3,
        b"ab",
        2,
        0,
        3,
        "garbage",
    )
    good = imc.encode(imc.TrexCommand())
    framer = imc.Framer()
    assert framer.feed(bytearray(b"\x01")) == []  # a pending garbage range is not yet complete
    assert framer.feed(memoryview(good)) == [imc.Skipped(0, 1, "garbage"), imc.Frame(1, good)]
    assert framer.offset == 1 + len(good)
    assert framer.feed(good[:5]) == [] and framer.buffered == 5
    assert framer.finish() == [imc.Skipped(1 + len(good), 5, "truncated")]
    assert framer.feed(good) == [imc.Frame(6 + len(good), good)]  # goes on at the same offset
    with pytest.raises(TypeError):
        framer.feed("text")
    with pytest.raises(ValueError):
        imc.Framer(max_packet=21)
    with pytest.raises(ValueError):
        imc.Framer(max_packet=65536)
    # a smaller maximum: a longer packet is garbage
    small = imc.Framer(max_packet=len(good) - 1)
    assert small.feed(good) + small.finish() == [imc.Skipped(0, len(good), "garbage")]
    assert list(imc.frames([])) == []
    assert list(imc.frames(io.BytesIO(good + b"\x54"))) == [
        imc.Frame(0, good),
        imc.Skipped(len(good), 1, "truncated"),
    ]


def test_frames_of_a_stream_that_holds_them_are_collected(imc: ModuleType) -> None:
    """A stream (or an iterable of chunks) that holds its own `frames` iterator is a
    reference cycle: freed by the cycle collector once dropped, as in plain Python."""
    import gc
    import weakref

    good = imc.encode(imc.TrexCommand())

    class Stream(io.BytesIO):
        frames: Any = None

    class Chunks:
        frames: Any = None

        def __iter__(self) -> Any:
            yield good

    for make in (lambda: Stream(good + good), Chunks):
        source = make()
        source.frames = imc.frames(source)
        assert next(source.frames) == imc.Frame(0, good)
        ref = weakref.ref(source)
        gc.collect()
        assert ref() is source
        del source
        gc.collect()
        assert ref() is None, "the stream outlived its last reference"


# -- C++ -------------------------------------------------------------------------------------

CPP_CACHE = ROOT / ".cache" / "cpp-tests"
needs_cmake = pytest.mark.skipif(
    shutil.which("cmake") is None or shutil.which("ninja") is None,
    reason="cmake and ninja are needed",
)


@needs_cmake
def test_cpp_framer_property_and_hostile_input() -> None:
    import test_cpp

    generate(PROJECT_SPEC, CPP_CACHE / "IMC", ["cpp"])
    src = CPP_CACHE / "framer-property" / "src"
    src.mkdir(parents=True, exist_ok=True)
    cmake = test_cpp.CONSUMER_CMAKE.format(how=f"add_subdirectory({CPP_CACHE / 'IMC' / 'cpp'} imc)")
    for name, text in (
        ("CMakeLists.txt", cmake),
        ("main.cpp", (ROOT / "tests" / "framer" / "framer_property.cpp").read_text()),
    ):
        if not (src / name).is_file() or (src / name).read_text() != text:
            (src / name).write_text(text)
    build = CPP_CACHE / "framer-property" / "build"
    test_cpp.cmake_build(src, build, flags=f"-O2 {test_cpp.STRICT}")
    done = subprocess.run(
        [str(build / "consumer")], capture_output=True, text=True, timeout=600, check=False
    )
    assert done.returncode == 0 and done.stdout.strip() == "ok", done.stdout[-4000:]


@needs_cmake
@pytest.mark.skipif(shutil.which("clang++") is None, reason="libFuzzer needs clang++")
def test_cpp_framer_fuzz_target_runs_clean(tmp_path: Path) -> None:
    """imc-fuzz-framer, built with ASan and UBSan, runs 20,000 inputs mutated from
    the stream vectors and the corpus's packets: no crash, no sanitizer report, no
    broken property (each aborts)."""
    import test_cpp

    out = CPP_CACHE / "fuzz-edge"  # test_cpp's fuzz build: one build, both targets
    generate(EDGE_SPEC, out / "imc", ["cpp"])
    build = out / "build"
    test_cpp.cmake_build(
        ROOT / "conformance" / "testees" / "cpp",
        build,
        f"-DIMC_DIR={out / 'imc' / 'cpp'}",
        "-DIMC_TESTEE_FUZZ=ON",
        cxx="clang++",
        flags=f"-O1 -g {test_cpp.STRICT}",
    )
    corpus = tmp_path / "corpus"
    corpus.mkdir()
    seeds = [p.with_suffix(".bin") for p in STREAM_VECTORS]
    seeds += sorted((ROOT / "conformance" / "corpus" / "imc").glob("*.bin"))[:40]
    for k, seed in enumerate(seeds):
        data = seed.read_bytes()[:8192]
        (corpus / f"{k}-{seed.name}").write_bytes(bytes([k % 256]) + data)
    done = subprocess.run(
        [str(build / "imc-fuzz-framer"), "-runs=20000", "-seed=1", "-max_len=8192", str(corpus)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-6000:]
    assert "Done 20000 runs" in done.stderr


# -- Rust ------------------------------------------------------------------------------------


@pytest.mark.skipif(shutil.which("cargo") is None, reason="cargo is not installed")
def test_rust_framer_fuzz_target_runs_clean(tmp_path: Path) -> None:
    """The cargo-fuzz target `frame` (conformance/testees/rust/fuzz/fuzz_targets/
    frame.rs), built with cargo-fuzz's coverage instrumentation, overflow checks and
    debug assertions over generated/rust, runs 10,000 inputs mutated from the stream
    vectors: no panic, no broken property."""
    import os

    fuzz = ROOT / "conformance" / "testees" / "rust" / "fuzz"
    target = ROOT / ".cache" / "rust-fuzz-target"
    triple = RUST_FUZZ_TRIPLE
    env = dict(os.environ, CARGO_TARGET_DIR=str(target), RUSTFLAGS=RUST_FUZZ_FLAGS)
    build = subprocess.run(
        ["cargo", "build", "--quiet", "--release", "--target", triple, "--bin", "frame"],
        cwd=fuzz,
        env=env,
        capture_output=True,
        text=True,
        timeout=1500,
        check=False,
    )
    assert build.returncode == 0, build.stderr[-6000:]
    corpus = tmp_path / "corpus"
    corpus.mkdir()
    for k, p in enumerate(STREAM_VECTORS):
        (corpus / f"{k}").write_bytes(bytes([k]) + p.with_suffix(".bin").read_bytes()[:4096])
    done = subprocess.run(
        [str(target / triple / "release" / "frame"), "-runs=10000", "-seed=1", "-max_len=4096"]
        + [str(corpus)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-6000:]
    assert "Done 10000 runs" in done.stderr


# -- the testees ----------------------------------------------------------------------------

FRAME_LINES = [
    '{"op":"frame","hex":"zz"}',
    '{"op":"frame"}',
    '{"op":"frame","hex":"54fe","chunk":0}',
    '{"op":"frame","hex":"54fe","chunk":"2"}',
    '{"op":"frame","hex":"54fe","chunk":1.5}',
    '{"op":"frame","hex":""}',
    '{"op":"frame","hex":"0054fe","chunk":1}',
]


@pytest.mark.parametrize("backend", ["python-pure", "rust", "cpp"])
def test_testee_frame_requests(backend: str) -> None:
    """Each testee refuses a malformed frame request with bad_value and frames the
    rest (its builds are conformance/testee's, cached)."""
    if backend != "python-pure" and shutil.which("cargo" if backend == "rust" else "cmake") is None:
        pytest.skip(f"{backend} needs its toolchain")
    done = subprocess.run(
        [str(ROOT / "conformance" / "testee"), "--backend", backend, "--spec", str(PROJECT_SPEC)],
        input="\n".join(FRAME_LINES) + "\n",
        capture_output=True,
        text=True,
        timeout=1800,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    replies = [json.loads(x) for x in done.stdout.splitlines()]
    assert [r.get("error") for r in replies] == ["bad_value"] * 5 + [None, None]
    assert replies[5] == {"ok": True, "events": []}
    assert replies[6] == {
        "ok": True,
        "events": [_ev("skipped", 0, 1, "garbage"), _ev("skipped", 1, 2, "truncated")],
    }


# -- the runner's stream column --------------------------------------------------------------


def test_runner_stream_column_catches_a_wrong_event() -> None:
    """events_diff, the stream column's comparison, passes the expected events and
    names the first event that differs (kind, offset, reason, bytes, count)."""
    vec = json.loads((ROOT / "conformance" / "streams" / "imc" / "bad-crc.json").read_text())
    data = (ROOT / "conformance" / "streams" / "imc" / "bad-crc.bin").read_bytes()
    want = vec["events"]

    def reply(events: list[dict[str, Any]]) -> dict[str, Any]:
        out = []
        for e in events:
            e = dict(e)
            if e["kind"] == "packet":
                e["hex"] = data[e["offset"] : e["offset"] + e["length"]].hex()
            out.append(e)
        return {"ok": True, "events": out}

    assert streams.events_diff(reply(want), data, want) == ""
    wrong_reason = [dict(e) for e in want]
    wrong_reason[1]["reason"] = "garbage"
    assert "event 1" in streams.events_diff(reply(wrong_reason), data, want)
    assert "event 2: missing" in streams.events_diff(reply(want[:2]), data, want)
    tampered = reply(want)
    tampered["events"][0]["hex"] = "00" + tampered["events"][0]["hex"][2:]
    assert "bytes" in streams.events_diff(tampered, data, want)
    assert "error bad_value" in streams.events_diff({"ok": False, "error": "bad_value"}, data, want)
