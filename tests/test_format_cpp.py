"""The C++ backend writes code already in the style of its .clang-format, and
runs no process to do so: for every spec, clang-format (a test dependency
only) would change no byte of any C++ file it generates, headers, sources and
the runtime's copies alike; and generation works with no program to run."""

from __future__ import annotations

import os
import random
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import EDGE_SPEC, IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen.codegen.backends import cpp
from imcgen.codegen.generate import generate
from imcgen.codegen.linebreak import cpp as linebreak

SPECS = [PROJECT_SPEC, EDGE_SPEC, IMC_5_4_30, IMC_5_4_31]

needs_clang_format = pytest.mark.skipif(
    shutil.which("clang-format") is None, reason="clang-format (Debian package clang-format)"
)


def unformatted(files: list[Path], style: Path) -> str:
    """clang-format's complaints about the files (empty when it would change none)."""
    done = subprocess.run(
        ["clang-format", f"--style=file:{style}", "--dry-run", "-Werror", *map(str, files)],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    return "" if done.returncode == 0 else (done.stderr or done.stdout or "failed")[-6000:]


@needs_clang_format
@pytest.mark.parametrize("spec", SPECS, ids=[p.stem for p in SPECS])
def test_generated_cpp_is_clang_format_clean(spec: Path, tmp_path: Path) -> None:
    generate(spec, tmp_path, ["cpp"])
    out = tmp_path / "cpp"
    files = sorted(p for p in out.rglob("*") if p.suffix in cpp.CPP_SUFFIXES)
    # every message has its header, and the runtime's copies are there too
    assert len(list((out / "include" / "imc" / "messages").glob("*.hpp"))) >= 7
    assert out / "src" / "codec.cpp" in files and out / "include" / "imc" / "wire.hpp" in files
    style = (ROOT / "runtime" / "cpp" / ".clang-format").read_text()
    assert (out / ".clang-format").read_text().endswith(style)
    assert unformatted(files, out / ".clang-format") == ""


@needs_clang_format
def test_hand_written_cpp_is_clang_format_clean() -> None:
    """The runtime (copied verbatim into every output), the testee and the benches."""
    files = [
        *(ROOT / "runtime" / "cpp").rglob("*.[ch]pp"),
        *(ROOT / "conformance" / "testees" / "cpp").glob("*.cpp"),
        *(ROOT / "benches" / "cpp").glob("*.cpp"),
    ]
    assert len(files) >= 11
    assert unformatted(sorted(files), ROOT / "runtime" / "cpp" / ".clang-format") == ""


def test_generation_runs_no_process(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Any way of starting a program raises while the cpp backend generates."""

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError(f"the cpp backend started a process: {args!r}")

    monkeypatch.setattr(subprocess.Popen, "__init__", refuse)
    for name in ("system", "popen", "fork", "forkpty", "posix_spawn", "posix_spawnp"):
        if hasattr(os, name):
            monkeypatch.setattr(os, name, refuse)
    for name in ("execv", "execve", "execvp", "execvpe", "spawnv", "spawnve"):
        if hasattr(os, name):
            monkeypatch.setattr(os, name, refuse)
    changed = generate(IMC_5_4_31, tmp_path, ["cpp"])
    assert "cpp/include/imc/messages/EstimatedState.hpp" in changed
    assert (tmp_path / "cpp" / "src" / "factory.cpp").is_file()


def test_generation_needs_no_program_on_path(tmp_path: Path) -> None:
    """With an empty PATH (no clang-format, nothing at all) the cpp backend
    generates the same files as with the full one."""
    env = dict(os.environ, PATH="")
    done = subprocess.run(
        [sys.executable, "-m", "imcgen", "generate", "--spec", str(EDGE_SPEC)]
        + ["--out", str(tmp_path / "bare"), "--backend", "cpp"],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    generate(EDGE_SPEC, tmp_path / "full", ["cpp"])
    bare = sorted(p.relative_to(tmp_path / "bare") for p in (tmp_path / "bare").rglob("*"))
    full = sorted(p.relative_to(tmp_path / "full") for p in (tmp_path / "full").rglob("*"))
    assert bare == full and len(bare) > 20
    for rel in bare:
        if (tmp_path / "full" / rel).is_file():
            assert (tmp_path / "bare" / rel).read_bytes() == (tmp_path / "full" / rel).read_bytes()


# --- the layout helpers, against clang-format itself -------------------------------


def clang_formatted(code: str) -> str:
    done = subprocess.run(
        ["clang-format", f"--style=file:{ROOT / 'runtime' / 'cpp' / '.clang-format'}"]
        + ["--assume-filename=case.hpp"],
        input=code,
        capture_output=True,
        text=True,
        timeout=600,
        check=True,
    )
    return done.stdout


def word(rng: random.Random, low: int, high: int) -> str:
    return "k" + "".join(rng.choice("abcdefghij_") for _ in range(rng.randint(low, high)))


def layout_cases(rng: random.Random) -> tuple[list[str], list[str]]:
    """C++ written flat (as clang-format's input) and as the helpers lay it out,
    case by case: && chains of calls, enumerators with trailing comments,
    braced lists and comment paragraphs of random lengths."""
    flat: list[str] = []
    mine: list[str] = []
    for _ in range(60):
        calls = []
        for _ in range(rng.randint(1, 6)):
            count, size = rng.choice([(1, 9), (2, 12), (3, 20), (7, 12), (15, 18), (30, 10)])
            args = [f"this->{word(rng, 1, size)}" for _ in range(count)]
            callee = rng.choice(["decoder", "decoder.fixed", "visit"])
            calls.append(linebreak.CppCall(callee, f'"{word(rng, 1, size)}"', *args))
        head = "struct S {\n  template <class D>\n  bool f(D& decoder) {\n"
        flat.append(head + "    return " + " && ".join(map(str, calls)) + ";\n  }\n};\n")
        mine.append(head + linebreak.cpp_chain("return ", calls, indent=4) + "\n  }\n};\n")
    for _ in range(60):
        rows = [
            f"    {word(rng, 1, 28).upper()} = {rng.randint(0, 10 ** rng.randint(1, 9))},"
            f"  ///< {' '.join(word(rng, 0, 9) for _ in range(rng.randint(1, 7)))}"
            for _ in range(rng.randint(1, 8))
        ]
        # (a comment too long for its line goes before it instead: clean, not alike)
        rows = [row for row in rows if len(row) <= linebreak.CPP.width] or ["    A = 1,  ///< a"]
        body = "\n".join(rows) + "\n"
        head = "struct S {\n  enum class E : int {\n"
        flat.append(head + body + "  };\n};\n")
        mine.append(head + linebreak.align_comments(body) + "  };\n};\n")
    for _ in range(40):
        low = rng.randint(1, 18)
        items = [
            f"{{{word(rng, low, low + 12)}::ABBREV, {word(rng, low, low + 12)}::ID}},"
            for _ in range(rng.randint(1, 40))
        ]
        nested = rng.random() < 0.5
        head, tail = ("std::array<E, 9> x = {{\n", "}};\n") if nested else ("E x[] = {\n", "};\n")
        flat.append(head + "".join(f"    {item}\n" for item in items) + tail)
        block = "".join(f"{item}\n" for item in items)
        mine.append(head + linebreak.braced_list(block, 4, nested=nested) + tail)
    for _ in range(60):
        lines = []
        for _ in range(rng.randint(1, 5)):
            lead = rng.choice(["", "", "", "- ", "@param ", "1. ", "(sub) ", "e.g. "])
            text = " ".join(word(rng, 0, 8) for _ in range(rng.randint(1, 22)))
            lines.append("//" if rng.random() < 0.15 else f"// {lead}{text}")
        block = "\n".join(lines)
        flat.append(block + "\nint x;\n")
        mine.append(linebreak.fit_comment(block) + "\nint x;\n")
    return flat, mine


@needs_clang_format
def test_layout_helpers_lay_out_as_clang_format_does() -> None:
    flat, mine = layout_cases(random.Random(20261217))
    separator = "\n// ----\n\n"
    want = clang_formatted(separator.join(flat)).split(separator)
    assert len(want) == len(mine)
    for expected, got in zip(want, mine):
        assert got == expected


@needs_clang_format
def test_long_names_and_texts_stay_clean(tmp_path: Path) -> None:
    """IMC 5.4.31 with a long name and version, and long descriptions, value
    names and field names: trailing comments too long for their line, calls
    broken in their arguments, reflowed paragraphs and banners."""
    rng = random.Random(5)
    words = ["alpha", "beta", "1.", "gamma", "(sub)", "delta", "*0xFFFF*", "epsilon", "-", "eta"]

    def more(low: int, high: int) -> str:
        return " ".join(rng.choice(words) for _ in range(rng.randint(low, high)))

    xml = IMC_5_4_31.read_text(encoding="utf-8")
    xml = re.sub(r'(<messages[^>]*?) name="IMC"', r'\1 name="IMC-Fork-Of-A-Lab"', xml, count=1)
    xml = re.sub(r'(<messages[^>]*?) version="5.4.31"', r'\1 version="5.4.31-rc7"', xml, count=1)
    xml = re.sub(r'(<value id="[^"]*" name="[^"]*)"', lambda m: f'{m.group(1)} {more(0, 20)}"', xml)
    xml = re.sub(
        r"(<description>)(.*?)(</description>)",
        lambda m: f"{m.group(1)}{m.group(2)} {more(0, 50)}{m.group(3)}",
        xml,
        flags=re.DOTALL,
    )
    head, body = xml.split("</footer>", 1)
    body = re.sub(
        r'(<field name="[^"]*" abbrev="[a-z_0-9]+)"',
        lambda m: m.group(1) + ("_" + "x" * rng.randint(1, 25) if rng.random() < 0.5 else "") + '"',
        body,
    )
    spec = tmp_path / "long.xml"
    spec.write_text(head + "</footer>" + body, encoding="utf-8")
    generate(spec, tmp_path / "out", ["cpp"])
    out = tmp_path / "out" / "cpp"
    # the long name in every banner, the version in imc/spec.hpp alone
    assert "the IMC-Fork-Of-A-Lab spec" in (out / "src" / "factory.cpp").read_text()
    assert '"5.4.31-rc7"' in (out / "include" / "imc" / "spec.hpp").read_text()
    files = sorted(p for p in out.rglob("*") if p.suffix in cpp.CPP_SUFFIXES)
    assert unformatted(files, out / ".clang-format") == ""
