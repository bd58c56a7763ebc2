"""C++ message-lists that hold their elements by value: a message-list of one known
type T that cannot hold itself is a `std::vector<imc::InlineValue<T>>` (T in the
list's own block, no heap block per element), its header including T's; a list of a
type that can hold itself, and every inline field, stay `imc::Inline<T>`.

The spec is the edge spec and four messages of this test's own (a plan of items
that hold leaves: two levels of lists by value; and a node whose list of nodes holds
itself, beside a list of leaves by value). A program built against it checks the
member types at compile time (static_assert) and round-trips lists with null and
non-null elements through encode and decode (both byte orders, into a new message
and into a reused one of other contents), JSON, copy and move; the library is built
with the compiled codecs under ASan and UBSan, and with the table-driven ones
(IMC_OPTIMIZE_FOR_SIZE)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest
from conftest import EDGE_SPEC, ROOT
from imcgen.codegen.generate import generate
from imcgen.codegen.layout import Layout
from imcgen.spec.loader import parse_bytes

CACHE = ROOT / ".cache" / "cpp-tests"
STRICT = "-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wold-style-cast -Werror"

pytestmark = pytest.mark.skipif(
    shutil.which("cmake") is None or shutil.which("ninja") is None or shutil.which("g++") is None,
    reason="cmake, ninja and g++ are needed",
)

MESSAGES = """
  <message id="1100" name="Leaf" abbrev="Leaf" category="Edge">
    <description>A list element that holds no message.</description>
    <field name="Key" abbrev="key" type="plaintext"/>
    <field name="Value" abbrev="value" type="fp64_t"/>
  </message>
  <message id="1101" name="Item" abbrev="Item" category="Edge">
    <description>A list element that holds a list by value and an inline message.</description>
    <field name="Name" abbrev="name" type="plaintext"/>
    <field name="Leaves" abbrev="leaves" type="message-list" message-type="Leaf"/>
    <field name="Note" abbrev="note" type="message" message-type="Leaf"/>
  </message>
  <message id="1102" name="Plan" abbrev="Plan" category="Edge">
    <description>Two levels of lists by value.</description>
    <field name="Id" abbrev="id" type="uint16_t"/>
    <field name="Items" abbrev="items" type="message-list" message-type="Item"/>
  </message>
  <message id="1103" name="Node" abbrev="Node" category="Edge">
    <description>A list of its own type (behind a pointer) and one of leaves (by value).</description>
    <field name="Children" abbrev="children" type="message-list" message-type="Node"/>
    <field name="Leaves" abbrev="leaves" type="message-list" message-type="Leaf"/>
  </message>
"""


def spec_text() -> str:
    text = EDGE_SPEC.read_text(encoding="utf-8")
    end = text.rindex("</messages>")
    return text[:end] + MESSAGES + text[end:]


def generate_project(out: Path) -> Path:
    """The C++ project of the test's spec, in out/cpp (rewritten only when it changed)."""
    out.mkdir(parents=True, exist_ok=True)
    xml = out / "spec.xml"
    text = spec_text()
    if not xml.is_file() or xml.read_text(encoding="utf-8") != text:
        xml.write_text(text, encoding="utf-8")
    generate(xml, out, ["cpp"], jobs=1)
    return out / "cpp"


def test_layout_holds_list_elements_by_value_unless_they_hold_themselves() -> None:
    spec, _ = parse_bytes(spec_text().encode(), "spec.xml")
    assert spec is not None
    lay = Layout(spec)
    by = {(m.abbrev, f.abbrev): lay.holds_by_value(f) for m in lay.messages for f in m.fields}
    assert by[("Plan", "items")] and by[("Item", "leaves")] and by[("Node", "leaves")]
    assert by[("Shelf", "boxes")] and by[("Shelf", "squares")]
    assert not by[("Node", "children")]  # Node holds itself
    assert not by[("Item", "note")] and not by[("Shelf", "box")]  # inline fields
    assert not by[("Drawing", "shapes")] and not by[("Drawing", "anything")]  # group, any


def test_headers_include_what_their_lists_hold_by_value(tmp_path: Path) -> None:
    cpp = generate_project(tmp_path)
    headers = cpp / "include" / "imc" / "messages"
    plan = (headers / "Plan.hpp").read_text()
    assert "std::vector<InlineValue<Item>> items;" in plan
    assert '#include "imc/messages/Item.hpp"' in plan and "struct Item;" not in plan
    item = (headers / "Item.hpp").read_text()
    assert "std::vector<InlineValue<Leaf>> leaves;" in item and "Inline<Leaf> note;" in item
    assert '#include "imc/messages/Leaf.hpp"' in item and "struct Leaf;" not in item
    node = (headers / "Node.hpp").read_text()
    assert "std::vector<Inline<Node>> children;" in node
    assert "std::vector<InlineValue<Leaf>> leaves;" in node
    assert '#include "imc/messages/Node.hpp"' not in node


PROGRAM = r"""
#include <cstdio>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>
#include <imc/imc.hpp>
#include <imc/json.hpp>

using imc::Inline;
using imc::InlineValue;
static_assert(std::is_same_v<decltype(imc::Plan::items), std::vector<InlineValue<imc::Item>>>);
static_assert(std::is_same_v<decltype(imc::Item::leaves), std::vector<InlineValue<imc::Leaf>>>);
static_assert(std::is_same_v<decltype(imc::Item::note), Inline<imc::Leaf>>);
static_assert(std::is_same_v<decltype(imc::Node::children), std::vector<Inline<imc::Node>>>);
static_assert(std::is_same_v<decltype(imc::Node::leaves), std::vector<InlineValue<imc::Leaf>>>);
static_assert(std::is_same_v<decltype(imc::Shelf::squares), std::vector<InlineValue<imc::Square>>>);
static_assert(std::is_same_v<decltype(imc::Shelf::box), Inline<imc::Empty>>);
// By value: the element's T is inside the handle, and growing a list moves it.
static_assert(sizeof(InlineValue<imc::Leaf>) > sizeof(imc::Leaf));
static_assert(std::is_nothrow_move_constructible_v<InlineValue<imc::Item>>);

static imc::Leaf leaf(const char* key, double value) {
  imc::Leaf l;
  l.key = key;
  l.value = value;
  return l;
}

static int fail(int code, const char* what) {
  std::printf("failed: %s\n", what);
  return code;
}

// Decoded through every path: a new message (both byte orders), a reused one that
// held other contents (more elements, nulls elsewhere), JSON.
template <class M>
static int round_trip(const M& m, M& reused, int base) {
  for (auto order : {imc::ByteOrder::little, imc::ByteOrder::big}) {
    auto bytes = imc::encode(m, order);
    if (!bytes || bytes->size() != imc::packet_size(m)) return fail(base + 1, "encode");
    auto back = imc::decode(*bytes);
    if (!back || !(**back == m)) return fail(base + 2, "decode into a new message");
    if (imc::decode(*bytes, reused).code != imc::Errc::ok || !(reused == m))
      return fail(base + 3, "decode into a reused message");
    auto again = imc::encode(**back, order);
    if (!again || *again != *bytes) return fail(base + 4, "re-encode");
  }
  auto from = imc::json::from_json(imc::json::to_json(m));
  if (!from || !(**from == m)) return fail(base + 5, "json");
  if (imc::json::to_json(**from) != imc::json::to_json(m)) return fail(base + 6, "json text");
  return 0;
}

int main() {
  imc::Plan plan;
  plan.id = 7;
  imc::Item first;
  first.name = "first item, a name longer than 16";
  first.leaves.emplace_back(leaf("a", 1.5));
  first.leaves.emplace_back(nullptr);
  first.leaves.emplace_back(leaf("b", -2.0));
  first.note = leaf("note", 3.0);
  plan.items.emplace_back(std::move(first));
  plan.items.emplace_back(nullptr);
  imc::Item second;
  second.name = "second";
  second.leaves.emplace_back(nullptr);
  plan.items.emplace_back(second);
  for (int i = 0; i < 40; ++i)  // grows the list: its elements move
    plan.items.emplace_back(i % 3 == 0 ? InlineValue<imc::Item>() : InlineValue<imc::Item>(second));
  if (plan.items[1] || !plan.items[0] || plan.items[0]->leaves[1] || !plan.items[0]->leaves[2])
    return fail(1, "null elements");
  if (plan.items[0]->leaves[2]->key != "b" || plan.items[2]->name != "second")
    return fail(2, "element values");

  imc::Plan reused;
  reused.items.resize(50);
  for (std::size_t i = 0; i < reused.items.size(); i += 2) {
    imc::Item& it = reused.items[i].emplace();
    it.name = "stale";
    it.leaves.resize(3);
    it.leaves[1] = leaf("stale", 9.0);
  }
  if (int e = round_trip(plan, reused, 10)) return e;
  imc::Plan empty_reused;
  if (int e = round_trip(plan, empty_reused, 20)) return e;

  // Copy: a deep copy by value; the copy changed, the original is not.
  imc::Plan copy = plan;
  if (!(copy == plan)) return fail(30, "copy");
  copy.items[0]->leaves[0]->key = "changed";
  copy.items[1] = second;
  if (plan.items[0]->leaves[0]->key != "a" || plan.items[1]) return fail(31, "copy is deep");
  if (copy == plan) return fail(32, "copy differs");
  copy = plan;
  if (!(copy == plan)) return fail(33, "copy assignment");
  imc::Plan moved = std::move(copy);
  if (!(moved == plan)) return fail(34, "move");

  // A list of a type that holds itself (behind a pointer) beside one by value.
  imc::Node node;
  imc::Node child;
  child.leaves.emplace_back(leaf("x", 0.25));
  child.leaves.emplace_back(nullptr);
  node.children.emplace_back(child);
  node.children.emplace_back(nullptr);
  node.children[0]->children.emplace_back(child);
  node.leaves.emplace_back(nullptr);
  node.leaves.emplace_back(leaf("y", 4.0));
  imc::Node reused_node;
  reused_node.leaves.resize(5);
  if (int e = round_trip(node, reused_node, 40)) return e;

  // The edge spec's shelf: an empty message and one of variable size, by value.
  imc::Shelf shelf;
  shelf.boxes.emplace_back(imc::Empty());
  shelf.boxes.emplace_back(nullptr);
  imc::Square square;
  square.side = 2.5;
  square.label = "sq";
  shelf.squares.emplace_back(nullptr);
  shelf.squares.emplace_back(square);
  imc::Shelf reused_shelf;
  if (int e = round_trip(shelf, reused_shelf, 50)) return e;

  std::printf("%s\n", imc::json::to_json(plan).c_str());
  return 0;
}
"""

CMAKE = """cmake_minimum_required(VERSION 3.16)
project(consumer LANGUAGES CXX)
{options}add_subdirectory({cpp} imc)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE imc::imc)
"""


def run(cmd: list[str], env: dict[str, str] | None = None) -> str:
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=900, check=False, env=env)
    assert done.returncode == 0, f"{' '.join(cmd)}:\n{done.stdout[-4000:]}\n{done.stderr[-6000:]}"
    return done.stdout


@pytest.mark.slow  # builds the library twice (about 40 s from a cold cache)
@pytest.mark.parametrize("mode", ["compiled-sanitized", "size"])
def test_lists_by_value_round_trip(mode: str) -> None:
    base = CACHE / f"list-value-{mode}"
    cpp = generate_project(base / "gen")
    src = base / "src"
    src.mkdir(parents=True, exist_ok=True)
    options = "set(IMC_OPTIMIZE_FOR_SIZE ON)\n" if mode == "size" else ""
    for name, text in (
        ("CMakeLists.txt", CMAKE.format(options=options, cpp=cpp)),
        ("main.cpp", PROGRAM),
    ):
        if not (src / name).is_file() or (src / name).read_text() != text:
            (src / name).write_text(text)
    sanitize = (
        " -g -fsanitize=address,undefined -fno-sanitize-recover=all" if mode != "size" else ""
    )
    build = base / "build"
    if not (build / "build.ninja").is_file():
        run(
            [
                "cmake", "-G", "Ninja", "-S", str(src), "-B", str(build),
                "-DCMAKE_CXX_COMPILER=g++", f"-DCMAKE_CXX_FLAGS=-O1 {STRICT}{sanitize}",
                f"-DCMAKE_EXE_LINKER_FLAGS={sanitize.strip()}", "-DCMAKE_BUILD_TYPE=",
            ]
        )  # fmt: skip
    run(["ninja", "-C", str(build), "-j2"])
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1", UBSAN_OPTIONS="halt_on_error=1")
    out = json.loads(run([str(build / "consumer")], env=env))
    items = out["fields"]["items"]
    assert len(items) == 43 and items[1] is None and items[3] is None
    leaves = items[0]["fields"]["leaves"]
    assert [x and x["fields"]["key"] for x in leaves] == ["a", None, "b"]
    assert items[2]["fields"]["name"] == "second" and items[0]["fields"]["note"]["abbrev"] == "Leaf"
