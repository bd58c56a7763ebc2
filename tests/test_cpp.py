"""The C++ backend: the generated CMake project builds warning-free (-Wall -Wextra
-Wpedantic -Werror, and -Wshadow, -Wconversion, -Wsign-conversion and
-Wold-style-cast) with g++ and clang++, is consumed by a fresh CMake project
through add_subdirectory, find_package after install, and imc_generate(); the inline handles refuse disallowed types at compile time; the
depth limits hold in both byte orders; the message cache holds across threads;
the conformance corpus runs clean through the testee built with ASan and UBSan;
and the libFuzzer target runs clean for 20,000 inputs.

Builds are cached under .cache/cpp-tests/ (Ninja rebuilds only what changed);
IMC-5.4.31 is built once per session, with g++ only.
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import EDGE_SPEC, IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen.codegen.backends import cpp
from imcgen.codegen.generate import generate
from imcgen.codegen.layout import Layout
from imcgen.spec import load

CACHE = ROOT / ".cache" / "cpp-tests"
# The flags, and the stricter ones a user's build may turn on for
# everything it compiles, the generated headers included: a field named like a
# parameter (EstimatedState's v and w) once tripped -Wshadow.
STRICT = "-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wold-style-cast -Werror"
COMPILERS = [c for c in ("g++", "clang++") if shutil.which(c)]

pytestmark = pytest.mark.skipif(
    shutil.which("cmake") is None or shutil.which("ninja") is None,
    reason="cmake and ninja are needed",
)


def run(
    cmd: list[str], cwd: Path | None = None, env: dict[str, str] | None = None, timeout: int = 900
) -> str:
    done = subprocess.run(
        cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout, check=False
    )
    assert done.returncode == 0, (
        f"{' '.join(cmd)} failed:\n{done.stdout[-4000:]}\n{done.stderr[-6000:]}"
    )
    return done.stdout


def cmake_build(
    src: Path, build: Path, *defs: str, cxx: str = "g++", flags: str = f"-O1 {STRICT}"
) -> None:
    if not (build / "build.ninja").is_file():
        run(
            [
                "cmake",
                "-G",
                "Ninja",
                "-S",
                str(src),
                "-B",
                str(build),
                f"-DCMAKE_CXX_COMPILER={cxx}",
                f"-DCMAKE_CXX_FLAGS={flags}",
                "-DCMAKE_BUILD_TYPE=",
                *defs,
            ]
        )
    run(["ninja", "-C", str(build)])


# A consumer program: builds a message of the project spec, encodes it in both
# byte orders, decodes it, compares, and prints its canonical JSON.
CONSUMER_MAIN = r"""
#include <cstdio>
#include <imc/imc.hpp>
#include <imc/json.hpp>

int main() {
  imc::TrexOperation op;
  op.header.src = 0x1234;
  op.op = imc::TrexOperation::Op::POST_GOAL;
  op.goal_id = "goal";
  auto& token = op.token.emplace();
  token.timeline = "estate";
  imc::TrexAttribute attr;
  attr.name = "depth";
  attr.attr_type = imc::TrexAttribute::AttrType::FLOAT;
  token.attributes.emplace_back(attr);
  for (auto order : {imc::ByteOrder::little, imc::ByteOrder::big}) {
    auto bytes = imc::encode(op, order);
    if (!bytes || bytes->size() != imc::packet_size(op)) return 1;
    auto back = imc::decode(*bytes);
    if (!back || !(**back == op)) return 2;
  }
  auto again = imc::json::from_json(imc::json::to_json(op));
  if (!again || !(**again == op)) return 3;
  std::printf("%s\n", imc::json::to_json(op).c_str());
  return 0;
}
"""

CONSUMER_CMAKE = """cmake_minimum_required(VERSION 3.16)
project(consumer LANGUAGES CXX)
{how}
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE imc::imc)
"""


def build_consumer(tmp: Path, how: str, source: str, *defs: str) -> Path:
    """Builds `source` as main.cpp of a CMake project that gets imc::imc by
    `how` (add_subdirectory, find_package, ...); returns the program."""
    (tmp / "src").mkdir(parents=True)
    (tmp / "src" / "CMakeLists.txt").write_text(CONSUMER_CMAKE.format(how=how))
    (tmp / "src" / "main.cpp").write_text(source)
    cmake_build(tmp / "src", tmp / "build", *defs)
    return tmp / "build" / "consumer"


def consumer(tmp: Path, how: str, *defs: str) -> dict[str, object]:
    return json.loads(run([str(build_consumer(tmp, how, CONSUMER_MAIN, *defs))]))


def check_consumer_output(msg: dict[str, object]) -> None:
    assert msg["abbrev"] == "TrexOperation"
    assert msg["src"] == 0x1234 and msg["dst"] == 0xFFFF and msg["timestamp"] == -1.0
    fields = msg["fields"]
    assert isinstance(fields, dict)
    assert fields["op"] == 2 and fields["goal_id"] == "goal"
    assert fields["token"]["fields"]["attributes"][0]["fields"]["name"] == "depth"


# --- generator --------------------------------------------------------------------


def test_generated_cpp_is_fresh() -> None:
    """generated/cpp is exactly what the backend makes of spec/IMC.xml."""
    files = cpp.render(Layout(load(PROJECT_SPEC)))
    out = ROOT / "generated" / "cpp"
    on_disk = {str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()}
    assert on_disk == set(files)
    for rel, text in files.items():
        assert (out / rel).read_text() == text, rel


def test_every_file_has_the_banner() -> None:
    # (that every C++ file is clang-format clean is tests/test_format_cpp.py)
    files = cpp.render(Layout(load(EDGE_SPEC)))
    for rel, text in files.items():
        assert isinstance(text, str)
        # a comment's first lines (a Markdown README's comment opens on a line of its own)
        lines = text.splitlines()[1:] if text.startswith("<!--\n") else text.splitlines()
        assert "Generated by imcgen" in lines[0], rel
        assert "Do not edit" in lines[1], rel


def test_message_sources_are_split_evenly_by_compile_cost() -> None:
    """IMC 5.4.31's messages go to consecutive sources of about the same cost:
    every message once, in id order, no source further from the mean than
    its costliest message."""
    spec = load(IMC_5_4_31)
    ordered = sorted(spec.messages, key=lambda m: m.id)
    costs = {m.id: cpp.compile_cost(spec, m) for m in ordered}
    chunks = [chunk for _, chunk in cpp.context(Layout(spec))["chunks"]]  # type: ignore[union-attr]
    assert len(chunks) == round(sum(costs.values()) / cpp.COST_PER_SOURCE) >= 8
    assert [m.layout.id for chunk in chunks for m in chunk] == [m.id for m in ordered]
    mean = sum(costs.values()) / len(chunks)
    for chunk in chunks:
        total = sum(costs[m.layout.id] for m in chunk)
        assert abs(total - mean) <= max(costs[m.layout.id] for m in chunk)
    # A list costs more than a plaintext, which costs more than a number.
    by_abbrev = {m.abbrev: costs[m.id] for m in ordered}
    assert by_abbrev["TrexToken"] > by_abbrev["TrexAttribute"] > by_abbrev["Heartbeat"]
    # A small spec is one source.
    assert len(cpp.context(Layout(load(PROJECT_SPEC)))["chunks"]) == 1  # type: ignore[arg-type]


def test_edge_names_and_types() -> None:
    files = cpp.render(Layout(load(EDGE_SPEC)))
    drawing = files["include/imc/messages/Drawing.hpp"]
    assert isinstance(drawing, str)
    assert "InlineOf<groups::Shape> main;" in drawing
    assert "std::vector<InlineOf<groups::Shape>> shapes;" in drawing
    assert "Inline<AllInts> ints;" in drawing
    assert "std::vector<InlineAny> anything;" in drawing
    flagged = files["include/imc/messages/Flagged.hpp"]
    assert isinstance(flagged, str)
    assert "imc::Mode mode" in flagged and "imc::HealthFlags health" in flagged
    assert "enum class Level : std::int8_t" in flagged
    assert "struct is_bitfield<Flagged::B8> : std::true_type" in flagged
    capitals = files["include/imc/messages/Capitals.hpp"]
    assert isinstance(capitals, str) and "std::uint8_t camId = 0;" in capitals


# --- builds -----------------------------------------------------------------------


@pytest.fixture(scope="session")
def generated() -> dict[str, Path]:
    """The generated project of each spec, under .cache/cpp-tests/<spec>/cpp."""
    out = {}
    for spec in (PROJECT_SPEC, EDGE_SPEC, IMC_5_4_31):
        generate(spec, CACHE / spec.stem, ["cpp"])
        out[spec.stem] = CACHE / spec.stem / "cpp"
    return out


@pytest.mark.parametrize("cxx", COMPILERS)
@pytest.mark.parametrize("spec", ["IMC", "edge"])
def test_builds_warning_free(generated: dict[str, Path], spec: str, cxx: str) -> None:
    # The edge spec's builds without the precompiled header: each source then
    # compiles with its own includes only.
    defs = ["-DIMC_PRECOMPILE_HEADERS=OFF"] if spec == "edge" else []
    cmake_build(generated[spec], CACHE / f"build-{spec}-{cxx}", *defs, cxx=cxx)


def lsts_library() -> tuple[Path, Path]:
    """IMC-5.4.31's library generated and built (g++, -O1 and the strict flags) under
    .cache/cpp-tests: (the project, its build folder). Built once for this module and
    tests/test_views.py's walk check, which links against it."""
    project, build = CACHE / IMC_5_4_31.stem / "cpp", CACHE / "build-IMC-5.4.31-g++"
    CACHE.mkdir(parents=True, exist_ok=True)
    with open(CACHE / "build-IMC-5.4.31-g++.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        generate(IMC_5_4_31, project.parent, ["cpp"])
        cmake_build(project, build)
    return project, build


def test_lsts_spec_builds_warning_free() -> None:
    """IMC-5.4.31 (349 messages), once, with g++."""
    lsts_library()


@pytest.mark.parametrize(
    "body",
    [
        "imc::TrexOperation op; op.token = imc::TrexAttribute{};",  # Inline<TrexToken>
        "imc::TrexToken t; t.attributes.emplace_back(imc::TrexToken{});",
    ],
)
def test_inline_handles_refuse_other_types_at_compile_time(
    generated: dict[str, Path], tmp_path: Path, body: str
) -> None:
    src = tmp_path / "bad.cpp"
    src.write_text(f"#include <imc/imc.hpp>\nint main() {{ {body} }}\n")
    done = subprocess.run(
        ["g++", "-std=c++17", "-fsyntax-only", f"-I{generated['IMC'] / 'include'}", str(src)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode != 0


def test_group_handle_refuses_non_members_at_compile_time(
    generated: dict[str, Path], tmp_path: Path
) -> None:
    include = f"-I{generated['edge'] / 'include'}"
    good = tmp_path / "good.cpp"
    good.write_text(
        "#include <imc/imc.hpp>\nint main() { imc::Drawing d; d.main = imc::Square{}; "
        "d.shapes.emplace_back(imc::Circle{}); return d.main ? 0 : 1; }\n"
    )
    run(["g++", "-std=c++17", "-fsyntax-only", include, str(good)])
    bad = tmp_path / "bad.cpp"
    bad.write_text(
        "#include <imc/imc.hpp>\nint main() { imc::Drawing d; d.main = imc::AllInts{}; }\n"
    )
    done = subprocess.run(
        ["g++", "-std=c++17", "-fsyntax-only", include, str(bad)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode != 0 and "does not allow that message type" in done.stderr


# --- consumers --------------------------------------------------------------------


def test_consumer_add_subdirectory(tmp_path: Path) -> None:
    msg = consumer(tmp_path, f"add_subdirectory({ROOT / 'generated' / 'cpp'} imc)")
    check_consumer_output(msg)


def test_consumer_find_package_after_install(tmp_path: Path) -> None:
    prefix = tmp_path / "prefix"
    cmake_build(
        ROOT / "generated" / "cpp", tmp_path / "imc-build", f"-DCMAKE_INSTALL_PREFIX={prefix}"
    )
    run(["cmake", "--install", str(tmp_path / "imc-build")])
    assert (prefix / "include" / "imc" / "json.hpp").is_file()
    msg = consumer(
        tmp_path / "app", "find_package(imc CONFIG REQUIRED)", f"-DCMAKE_PREFIX_PATH={prefix}"
    )
    check_consumer_output(msg)


def test_imc_generate_runs_imcgen_for_a_users_spec(tmp_path: Path) -> None:
    """imc_generate(SPEC ...) from the shipped cmake/ImcGenerate.cmake builds the edge spec."""
    src = tmp_path / "src"
    src.mkdir()
    imcgen = Path(sys.executable).with_name("imcgen")
    (src / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.16)\nproject(user LANGUAGES CXX)\n"
        f"include({ROOT / 'generated' / 'cpp' / 'cmake' / 'ImcGenerate.cmake'})\n"
        f"imc_generate(SPEC {EDGE_SPEC} IMCGEN {imcgen if imcgen.exists() else 'imcgen'})\n"
        "add_executable(user main.cpp)\ntarget_link_libraries(user PRIVATE imc::imc)\n"
    )
    (src / "main.cpp").write_text(
        "#include <imc/imc.hpp>\nint main() { imc::Flagged f; f.b8 = imc::Flagged::B8::FIRST | imc::Flagged::B8::LAST;\n"
        "  auto b = imc::encode(f); auto d = imc::decode(*b);\n"
        f"  return d && **d == f && imc::spec::message_count == {len(load(EDGE_SPEC).messages)}"
        " ? 0 : 1; }\n"
    )
    cmake_build(src, tmp_path / "build")
    run([str(tmp_path / "build" / "user")])


# Encoding a chain of messages (Nests, then a Flagged; edge spec) deeper than the limit fails
# with too_deep in both byte orders, at the same place: the other byte order
# has an instantiation of its own (detail::encode_in_order<true>). One as deep as the limit
# encodes in both, to the same message.
DEPTH_MAIN = r"""
#include <cstring>
#include <imc/imc.hpp>

int main() {
  for (unsigned depth : {imc::default_max_depth, imc::default_max_depth + 1}) {
    imc::Nest top;
    imc::Nest* last = &top;
    for (unsigned i = 2; i < depth; ++i) last = &last->child.emplace<imc::Nest>();
    last->child.emplace<imc::Flagged>().mode = imc::Mode::FAILED;  // the depth-th message
    const imc::Nest& chain = top;
    auto little = imc::encode(chain, imc::ByteOrder::little);
    auto big = imc::encode(chain, imc::ByteOrder::big);
    if (depth == imc::default_max_depth + 1) {
      if (little || big) return 1;
      if (little.error().code != imc::Errc::too_deep || big.error().code != imc::Errc::too_deep)
        return 2;
      if (std::strcmp(little.error().detail, big.error().detail) != 0) return 3;
      continue;
    }
    if (!little || !big || little->size() != big->size() || *little == *big) return 4;
    for (const auto* bytes : {&*little, &*big}) {
      auto back = imc::decode(*bytes);
      if (!back || !(**back == top)) return 5;
    }
  }
  return 0;
}
"""


def test_encode_depth_limit_in_both_byte_orders(generated: dict[str, Path], tmp_path: Path) -> None:
    run([str(build_consumer(tmp_path, f"add_subdirectory({generated['edge']} imc)", DEPTH_MAIN))])


# The CRC-16 by every method this CPU runs (the table always; PCLMULQDQ and
# VPCLMULQDQ folding where there) against a bit-at-a-time CRC-16/ARC: the check
# value, every length 0 to 600, then random lengths up to 70,000, each at every
# one of the 16 alignments, from a random starting CRC; and crc16 itself, which
# picks the method by length and CPU. Prints the methods it tested.
CRC_MAIN = r"""
#include <cstdio>
#include <random>
#include <vector>
#include <imc/crc16.hpp>

using imc::detail::Crc16Method;

static std::uint16_t bitwise(const std::uint8_t* p, std::size_t n, std::uint16_t c) {
  for (std::size_t i = 0; i < n; ++i) {
    c = static_cast<std::uint16_t>(c ^ p[i]);
    for (int b = 0; b < 8; ++b)
      c = static_cast<std::uint16_t>((c & 1u) ? (c >> 1) ^ 0xA001u : c >> 1);
  }
  return c;
}

int main() {
  std::mt19937_64 rng(32);
  std::vector<std::uint8_t> data(70000 + 16);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng());
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  if (imc::crc16(check, 9) != 0xBB3D) return 1;
  const Crc16Method methods[] = {Crc16Method::table, Crc16Method::pclmul, Crc16Method::vpclmul};
  int bad = 0;
  for (int t = 0; t < 1200; ++t) {
    const std::size_t n = t <= 600 ? static_cast<std::size_t>(t) : rng() % 70001;
    for (std::size_t align = 0; align < 16; ++align) {
      const std::uint8_t* p = data.data() + align;
      const auto start = static_cast<std::uint16_t>(rng());
      const std::uint16_t want = bitwise(p, n, start);
      bool ok = imc::crc16(p, n, start) == want;
      for (const Crc16Method m : methods)
        ok = ok && (!imc::detail::crc16_supported(m) || imc::detail::crc16_by(m, p, n, start) == want);
      if (!ok && bad++ < 5) std::printf("length %zu, alignment %zu: wrong\n", n, align);
    }
  }
  for (const Crc16Method m : methods)
    if (imc::detail::crc16_supported(m)) std::printf("method %d\n", static_cast<int>(m));
  return bad == 0 ? 0 : 2;
}
"""


def test_crc16_every_method_matches_bitwise(generated: dict[str, Path], tmp_path: Path) -> None:
    """The folding CRC-16 against the bit-at-a-time one over random lengths 0 to
    70,000 at all 16 alignments (on this machine's CPU, every method it runs)."""
    program = build_consumer(tmp_path, f"add_subdirectory({generated['IMC']} imc)", CRC_MAIN)
    out = run([str(program)])
    assert "method 0" in out


def test_crc16_table_alone_where_there_is_no_folding(
    generated: dict[str, Path], tmp_path: Path
) -> None:
    """Built as for a machine without the folding (-DIMC_CRC16_CLMUL=0, what a
    compiler other than GCC and Clang, or a CPU other than x86, gets), warning-free,
    crc16 is the table method alone and still right."""
    (tmp_path / "src").mkdir()
    how = f"add_subdirectory({generated['IMC']} imc)"
    (tmp_path / "src" / "CMakeLists.txt").write_text(CONSUMER_CMAKE.format(how=how))
    (tmp_path / "src" / "main.cpp").write_text(CRC_MAIN)
    cmake_build(tmp_path / "src", tmp_path / "build", flags=f"-O1 {STRICT} -DIMC_CRC16_CLMUL=0")
    out = run([str(tmp_path / "build" / "consumer")])
    assert out.split() == ["method", "0"]


# The decode depth limit where messages are read in line two levels deep (a
# TrexPlan's tokens, each with its list of attributes): a token is at depth 2,
# an attribute at 3. Into a new message (a new token is read by its own
# decoder) and into one that holds the elements already (read in line), in
# both byte orders (the other order is the same decoder built with Swap).
DEPTH2_MAIN = r"""
#include <cstdio>
#include <imc/imc.hpp>

int main() {
  imc::TrexPlan plan;
  plan.tokens.emplace_back().emplace().attributes.emplace_back().emplace().name = "a";
  plan.tokens.emplace_back();  // a null token
  const imc::Errc expected[] = {imc::Errc::too_deep, imc::Errc::too_deep, imc::Errc::ok};
  for (const imc::ByteOrder order : {imc::ByteOrder::little, imc::ByteOrder::big}) {
    const auto packet = *imc::encode(plan, order);
    for (unsigned depth = 1; depth <= 3; ++depth) {
      imc::DecodeOptions options;
      options.max_depth = depth;
      auto fresh = imc::decode(packet, options);
      imc::TrexPlan reused = plan;
      imc::TrexPlan empty;
      const imc::Errc got[] = {fresh.error().code, imc::decode(packet, reused, options).code,
                               imc::decode(packet, empty, options).code};
      for (const imc::Errc code : got) {
        if (code != expected[depth - 1]) {
          std::printf("max_depth %u: %s\n", depth, imc::error_name(code).data());
          return 1;
        }
      }
      if (depth == 3 && !(**fresh == plan && reused == plan && empty == plan)) return 2;
    }
  }
  return 0;
}
"""


def test_decode_depth_limit_two_levels_in_line(generated: dict[str, Path], tmp_path: Path) -> None:
    run([str(build_consumer(tmp_path, f"add_subdirectory({generated['IMC']} imc)", DEPTH2_MAIN))])


# Short strings are written in line as one 16-byte word where the packet has room
# for it (the fields after it overwrite the rest), and read into a string of the
# same length as one 16-byte word and its terminator where the payload has 18
# bytes left. This program encodes 400 random TrexPlans (strings of 0 to 45
# characters: most short, some with a heap block; null elements; strings at the
# packet's end, where the word does not fit) in both byte orders and checks every
# payload byte against one serialised here, field by field; then decodes each
# into one reused message that holds the previous plan, a plan of the same shape
# (every string as long as before, other characters), and checks the fields and
# each string's terminator; and decodes each into a new message, whose strings
# are made in place from 15 bytes and cut to their length where the payload has
# 16 left, and checks the same.
STRINGS_MAIN = r"""
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>
#include <imc/imc.hpp>

static std::mt19937 rng(28);

static std::string text(std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += static_cast<char>('a' + rng() % 26);
  return s;
}
static std::size_t length() { return rng() % 10 < 8 ? rng() % 16 : 16 + rng() % 30; }

struct Out {
  bool big;
  std::vector<std::uint8_t> b;
  void u16(std::size_t v) {
    const auto lo = static_cast<std::uint8_t>(v), hi = static_cast<std::uint8_t>(v >> 8);
    b.push_back(big ? hi : lo);
    b.push_back(big ? lo : hi);
  }
  void str(const std::string& s) {
    u16(s.size());
    b.insert(b.end(), s.begin(), s.end());
  }
};

static std::vector<std::uint8_t> payload(const imc::TrexPlan& p, bool big) {
  Out o{big, {}};
  o.str(p.reactor);
  o.u16(p.tokens.size());
  for (const auto& t : p.tokens) {
    if (!t) { o.u16(0xFFFF); continue; }
    o.u16(imc::TrexToken::ID);
    o.str(t->timeline);
    o.str(t->predicate);
    o.u16(t->attributes.size());
    for (const auto& a : t->attributes) {
      if (!a) { o.u16(0xFFFF); continue; }
      o.u16(imc::TrexAttribute::ID);
      o.str(a->name);
      o.b.push_back(static_cast<std::uint8_t>(a->attr_type));
      o.str(a->min);
      o.str(a->max);
    }
  }
  return o.b;
}

// Every string of p, in wire order.
static std::vector<std::string*> strings(imc::TrexPlan& p) {
  std::vector<std::string*> out{&p.reactor};
  for (auto& t : p.tokens) {
    if (!t) continue;
    out.push_back(&t->timeline);
    out.push_back(&t->predicate);
    for (auto& a : t->attributes) {
      if (!a) continue;
      out.insert(out.end(), {&a->name, &a->min, &a->max});
    }
  }
  return out;
}

static imc::TrexPlan random_plan() {
  imc::TrexPlan p;
  p.reactor = text(length());
  const auto tokens = static_cast<unsigned>(rng() % 5);
  for (unsigned i = 0; i < tokens; ++i) {
    auto& h = p.tokens.emplace_back();
    if (rng() % 8 == 0) continue;  // a null element
    auto& t = h.emplace();
    t.timeline = text(length());
    t.predicate = text(length());
    const auto attributes = static_cast<unsigned>(rng() % 5);
    for (unsigned j = 0; j < attributes; ++j) {
      auto& ah = t.attributes.emplace_back();
      if (rng() % 8 == 0) continue;
      auto& a = ah.emplace();
      a.name = text(length());
      a.attr_type = static_cast<imc::TrexAttribute::AttrType>(rng() % 7);
      a.min = text(length());
      a.max = text(length());
    }
  }
  return p;
}

int main() {
  int bad = 0;
  imc::TrexPlan into;
  for (int i = 0; i < 400 && bad < 5; ++i) {
    imc::TrexPlan p = random_plan();
    for (const bool big : {false, true}) {
      const auto order = big ? imc::ByteOrder::big : imc::ByteOrder::little;
      auto packet = imc::encode(p, order);
      const std::vector<std::uint8_t> want = payload(p, big);
      if (!packet || packet->size() != 22 + want.size() ||
          std::memcmp(packet->data() + 20, want.data(), want.size()) != 0) {
        std::printf("plan %d (%s): payload bytes wrong\n", i, big ? "big" : "little");
        ++bad;
      }
    }
    if (!(*p.clone() == p)) {
      std::printf("plan %d: clone differs\n", i);
      ++bad;
    }
    // The same shape, other characters: every string as long as the one it replaces.
    imc::TrexPlan same = p;
    for (std::string* s : strings(same)) *s = text(s->size());
    for (imc::TrexPlan* next : {&p, &same}) {
      for (const bool big : {false, true}) {
        auto packet = imc::encode(*next, big ? imc::ByteOrder::big : imc::ByteOrder::little);
        const imc::Error e = imc::decode(*packet, into);
        bool ok = !e && into == *next;
        for (std::string* s : strings(into)) ok = ok && std::strlen(s->c_str()) == s->size();
        if (!ok) {
          std::printf("plan %d: decoded into a reused message wrong\n", i);
          ++bad;
        }
        // Into a new message: each string made anew (in line from 15 bytes
        // and cut, where the payload has 16 left).
        auto fresh = imc::decode(*packet);
        auto* plan = fresh.ok() ? dynamic_cast<imc::TrexPlan*>(fresh->get()) : nullptr;
        ok = plan != nullptr && *plan == *next;
        if (plan != nullptr)
          for (std::string* s : strings(*plan)) ok = ok && std::strlen(s->c_str()) == s->size();
        if (!ok) {
          std::printf("plan %d: decoded into a new message wrong\n", i);
          ++bad;
        }
      }
    }
  }
  return bad == 0 ? 0 : 1;
}
"""


def test_strings_written_and_read_in_line(generated: dict[str, Path], tmp_path: Path) -> None:
    run([str(build_consumer(tmp_path, f"add_subdirectory({generated['IMC']} imc)", STRINGS_MAIN))])


# --- the message cache ------------------------------------------------------------

# Messages are allocated through a per-thread cache of freed blocks
# (runtime/cpp/src/message_alloc.cpp). This program checks that freed blocks
# are kept up to the cache's bound and handed out again, and stresses it across
# threads: four threads decode a TrexPlan (60 nested messages) over and over;
# the messages they keep are freed by the main thread, into its own cache, and
# each thread's cache is released when it ends. Built with ThreadSanitizer and
# with LeakSanitizer (neither turns the cache off, as AddressSanitizer does).
CACHE_MAIN = r"""
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>
#include <imc/imc.hpp>

int main(int argc, char** argv) {
  const bool off = argc > 1 && std::string(argv[1]) == "off";  // built without the cache
  {
    // Freed blocks are kept, up to a bound per size, and handed out again.
    std::vector<std::unique_ptr<imc::TrexAttribute>> many(5000);
    for (auto& m : many) m = std::make_unique<imc::TrexAttribute>();
    if (imc::detail::cached_message_bytes() != 0) return 10;
    many.resize(50);
    const std::size_t held = imc::detail::cached_message_bytes();
    if (off ? held != 0 : held < 32 * 1024 || held > 64 * 1024) {  // the bound: 64 KiB a size
      std::printf("the cache holds %zu bytes\n", held);
      return 11;
    }
    auto again = std::make_unique<imc::TrexAttribute>();
    if (!off && imc::detail::cached_message_bytes() >= held) return 12;
  }
  {
    // A message-list's storage (std::vector<imc::Inline<T>>) comes from the cache too.
    const std::size_t before = imc::detail::cached_message_bytes();
    { std::vector<imc::Inline<imc::TrexAttribute>> list(40); }  // 320 bytes, no message in it
    const std::size_t after = imc::detail::cached_message_bytes();
    if (after != (off ? 0 : before + 40 * sizeof(imc::Inline<imc::TrexAttribute>))) {
      std::printf("the cache holds %zu bytes after a list, %zu before\n", after, before);
      return 13;
    }
  }
  imc::TrexPlan plan;
  plan.reactor = "navigator";
  for (int t = 0; t < 10; ++t) {
    auto& token = plan.tokens.emplace_back().emplace();
    token.predicate = "At_" + std::to_string(t);
    for (int a = 0; a < 5; ++a) {
      auto& attr = token.attributes.emplace_back().emplace();
      attr.name = "attribute name longer than a short string " + std::to_string(a);
      attr.max = std::to_string(100 + a);
    }
  }
  const std::vector<std::uint8_t> packet = *imc::encode(plan);
  std::mutex lock;
  std::vector<std::unique_ptr<imc::Message>> kept;
  bool all_equal = true;
  std::vector<std::thread> threads;
  for (int n = 0; n < 4; ++n) {
    threads.emplace_back([&] {
      for (int i = 0; i < 300; ++i) {
        auto m = imc::decode(packet);
        const bool equal = m.ok() && **m == plan;
        std::lock_guard<std::mutex> guard(lock);
        all_equal = all_equal && equal;
        if (m.ok() && i % 3 == 0) kept.push_back(std::move(*m));
      }
    });
  }
  for (auto& t : threads) t.join();
  if (!all_equal || kept.size() != 400) {
    std::puts("a decoded TrexPlan differs");
    return 2;
  }
  kept.clear();  // 400 x 61 messages made by other threads, freed here
  for (int i = 0; i < 100; ++i) {
    auto m = imc::decode(packet);
    if (!m.ok() || !(**m == plan)) return 3;
  }
  std::puts("ok");
  return 0;
}
"""


@pytest.mark.parametrize("sanitizer,cache", [("thread", "ON"), ("leak", "ON"), ("leak", "OFF")])
def test_message_cache_across_threads(sanitizer: str, cache: str) -> None:
    """With the cache (and, once, built without it: -DIMC_MESSAGE_CACHE=OFF)."""
    name = f"cache-{sanitizer}-{cache}"
    src = CACHE / f"{name}-src"
    src.mkdir(parents=True, exist_ok=True)
    (src / "CMakeLists.txt").write_text(
        CONSUMER_CMAKE.format(how=f"add_subdirectory({ROOT / 'generated' / 'cpp'} imc)")
        + "find_package(Threads REQUIRED)\n"
        + "target_link_libraries(consumer PRIVATE Threads::Threads)\n"
    )
    if not (src / "main.cpp").is_file() or (src / "main.cpp").read_text() != CACHE_MAIN:
        (src / "main.cpp").write_text(CACHE_MAIN)
    flags = f"-O1 -g {STRICT} -fsanitize={sanitizer}"
    build = CACHE / f"{name}-build"
    cmake_build(
        src,
        build,
        f"-DCMAKE_EXE_LINKER_FLAGS=-fsanitize={sanitizer}",
        f"-DIMC_MESSAGE_CACHE={cache}",
        flags=flags,
    )
    env = dict(os.environ, TSAN_OPTIONS="halt_on_error=1", LSAN_OPTIONS="exitcode=23")
    args = [] if cache == "ON" else ["off"]
    assert run([str(build / "consumer"), *args], env=env).strip() == "ok"


# --- sanitizers -------------------------------------------------------------------


def sanitized_env() -> dict[str, str]:
    return dict(
        os.environ,
        IMCGEN_CPP_SANITIZE="1",
        ASAN_OPTIONS="abort_on_error=1:detect_leaks=1",
        UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1",
    )


@pytest.mark.parametrize("spec", [PROJECT_SPEC, EDGE_SPEC], ids=["imc", "edge"])
def test_corpus_clean_under_asan_and_ubsan(spec: Path) -> None:
    out = run(
        [
            str(ROOT / "conformance" / "run"),
            "--backend",
            "cpp",
            "--spec",
            str(spec),
            "--random",
            "10",
        ],
        cwd=ROOT,
        env=sanitized_env(),
        timeout=1500,
    )
    assert "OK" in out


def test_hostile_lines_under_asan_and_ubsan() -> None:
    """Malformed and hostile requests get error replies, one per line, without a crash."""
    deep_json = "[" * 100000 + "]" * 100000
    nest = '{"abbrev":"Nest","fields":{"child":' * 40 + "null" + "}}" * 40
    lines = [
        "not json",
        "",
        deep_json,
        '{"op":"decode","hex":"zz"}',
        '{"op":"decode","hex":"54fe"}',
        '{"op":"decode","hex":"' + "54fe" + "ff" * 70000 + '"}',
        '{"op":"encode","message":' + nest + "}",
        '{"op":"encode","message":{"abbrev":"Blobs","fields":{"text":"\\u0100"}}}',
        '{"op":"encode","message":{"abbrev":"Blobs","fields":{"data":"abc"}}}',
        '{"op":"encode","message":{"abbrev":"AllInts","fields":{"u8":256}}}',
        '{"op":"encode","message":{"abbrev":"AllInts","fields":{"i64":-9223372036854775809}}}',
        '{"op":"encode","message":{"abbrev":"AllInts","fields":{"nope":1}}}',
        '{"op":"encode","message":{"abbrev":"Drawing","fields":{"main":{"abbrev":"AllInts","fields":{}}}}}',
        '{"op":"frobnicate"}',
        '{"op":"encode","message":{"abbrev":"Blobs","fields":{"text":"\xff\xfe"}}}',  # not UTF-8
        '{"op":"info"}',
    ]
    data = b"".join(line.encode("latin-1" if "\xff" in line else "utf-8") + b"\n" for line in lines)
    done = subprocess.run(
        [str(ROOT / "conformance" / "testee"), "--backend", "cpp", "--spec", str(EDGE_SPEC)],
        input=data,
        capture_output=True,
        env=sanitized_env(),
        timeout=900,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-4000:]
    replies = [json.loads(x) for x in done.stdout.decode().splitlines()]
    assert len(replies) == len(lines)
    kinds = [r.get("error") for r in replies]
    assert kinds[:4] == ["bad_value"] * 4
    assert kinds[4:6] == ["truncated", "bad_crc"]
    assert kinds[6:] == [
        "too_deep",
        "bad_value",
        "bad_value",
        "out_of_range",
        "out_of_range",
        "bad_value",
        "bad_inline",
        "bad_value",
        "bad_value",
        None,
    ]
    assert replies[-1]["ok"] is True
    assert replies[-1]["messages"] == len(load(EDGE_SPEC).messages)


@pytest.mark.skipif(shutil.which("clang++") is None, reason="libFuzzer needs clang++")
def test_fuzz_target_runs_clean(tmp_path: Path) -> None:
    """The libFuzzer target (conformance/testees/cpp/fuzz.cpp), built for the edge
    spec with ASan and UBSan, runs 20,000 inputs mutated from the spec's corpus
    vectors: no crash, no sanitizer report, no broken round trip (each aborts)."""
    out = CACHE / "fuzz-edge"
    generate(EDGE_SPEC, out / "imc", ["cpp"])
    build = out / "build"
    cmake_build(
        ROOT / "conformance" / "testees" / "cpp",
        build,
        f"-DIMC_DIR={out / 'imc' / 'cpp'}",
        "-DIMC_TESTEE_FUZZ=ON",
        cxx="clang++",
        flags=f"-O1 -g {STRICT}",
    )
    # Seeds: the spec's vectors, as packets and as the message id and payload
    # that the target frames itself (little-endian ones)
    corpus = tmp_path / "corpus"
    corpus.mkdir()
    seeds = sorted((ROOT / "conformance" / "corpus" / "edge").glob("*.bin"))
    assert len(seeds) > 50
    for seed in seeds:
        packet = seed.read_bytes()
        (corpus / seed.name).write_bytes(packet)
        size = int.from_bytes(packet[4:6], "little")
        if packet[:2] == b"\x54\xfe" and 22 + size <= len(packet):
            (corpus / f"payload-{seed.name}").write_bytes(packet[2:4] + packet[20 : 20 + size])
    done = subprocess.run(
        [str(build / "imc-fuzz"), "-runs=20000", "-seed=1", "-max_len=4096", str(corpus)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-6000:]
    assert "Done 20000 runs" in done.stderr
