"""conformance/testee plug-in for cpp: the generated C++ library imc::imc.

prepare() generates the CMake project for the spec into build_dir/imc/cpp,
then configures and builds the testee (conformance/testees/cpp, which pulls
the library in with add_subdirectory) with CMake and Ninja into
build_dir/build. Every step regenerates and rebuilds incrementally (files
whose bytes do not change are not rewritten, so Ninja rebuilds only what
changed). All build output goes to stderr.

Environment:
- IMCGEN_CPP_SANITIZE=1: build with AddressSanitizer and UndefinedBehaviorSanitizer
  (into build_dir/build-asan; any report aborts the testee);
- IMCGEN_CPP_SIZE=1: build the library with IMC_OPTIMIZE_FOR_SIZE (its table-driven
  codecs; into build_dir/build-size-...), which must give the same bytes and errors.
  An environment variable rather than a second plug-in, which the runner would run
  in every full test run: tests/test_cpp_size.py runs the corpus of one spec in it;
- IMCGEN_CPP_OPT: the optimisation flag of the plain and size builds (default -O0:
  the checks are of behaviour, which unoptimised code shows as optimised code does, and
  the library compiles in about 0.6x the CPU time of -O1; -O2 for a long differential
  or stream run); another value gets its own build folder. The sanitizers' build, which
  looks for undefined behaviour, is at -O1;
- CXX: the compiler (CMake's usual variable); the build folder is per compiler.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TESTEE = ROOT / "conformance" / "testees" / "cpp"
WARNINGS = "-Wall -Wextra -Wpedantic"
SANITIZERS = "-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"


def prepare(spec_path: Path, build_dir: Path, log: Callable[[str], None]) -> list[str]:
    for tool in ("cmake", "ninja"):
        if shutil.which(tool) is None:
            raise RuntimeError(f"{tool} is not installed")
    sys.path.insert(0, str(ROOT / "generator"))
    from imcgen.codegen.generate import generate

    generate(spec_path, build_dir / "imc", ["cpp"])
    describe_dir = build_dir / "describe"
    write_describe_table(build_dir / "imc" / "cpp", describe_dir)
    sanitize = os.environ.get("IMCGEN_CPP_SANITIZE", "") not in ("", "0")
    size = os.environ.get("IMCGEN_CPP_SIZE", "") not in ("", "0")
    cxx = os.environ.get("CXX", "c++")
    opt = "-O1" if sanitize else os.environ.get("IMCGEN_CPP_OPT", "-O0")
    flavour = (
        ("asan-" if sanitize else "")
        + ("size-" if size else "")
        + ("" if sanitize or opt == "-O0" else re.sub(r"[^A-Za-z0-9]", "", opt) + "-")
        + re.sub(r"[^A-Za-z0-9_.+-]", "_", Path(cxx).name)
    )
    build = build_dir / f"build-{flavour}"
    flags = f"{opt} {WARNINGS}" + (f" -g {SANITIZERS}" if sanitize else "")
    if not (build / "build.ninja").is_file():
        log(f"configuring the cpp testee for {spec_path.name} in {build}")
        _run(
            [
                "cmake",
                "-G",
                "Ninja",
                "-S",
                str(TESTEE),
                "-B",
                str(build),
                f"-DIMC_DIR={build_dir / 'imc' / 'cpp'}",
                f"-DIMC_TESTEE_DESCRIBE_DIR={describe_dir}",
                "-DCMAKE_BUILD_TYPE=",
                f"-DCMAKE_CXX_COMPILER={cxx}",
                f"-DCMAKE_CXX_FLAGS={flags}",
                f"-DCMAKE_EXE_LINKER_FLAGS={SANITIZERS if sanitize else ''}",
                f"-DIMC_OPTIMIZE_FOR_SIZE={'ON' if size else 'OFF'}",
            ],
            "cmake configure",
        )
    log(f"building the cpp testee ({flavour}) for {spec_path.name}")
    _run(["ninja", "-C", str(build), "imc-testee"], "ninja")
    return [str(build / "imc-testee")]


def write_describe_table(project: Path, out_dir: Path) -> None:
    """imc_describe_table.hpp: IMC_TESTEE_MESSAGE_TYPES(X), X(T) for every message
    struct the generated headers declare (the testee's describe request reads
    each one's constants). Rewritten only when it changes."""
    names = []
    for header in sorted((project / "include" / "imc" / "messages").glob("*.hpp")):
        names += re.findall(r"^struct (\w+) final : Message \{", header.read_text(), re.MULTILINE)
    text = (
        "// Written by conformance/backends/cpp.py from the generated headers.\n"
        "#pragma once\n#define IMC_TESTEE_MESSAGE_TYPES(X)"
        + "".join(f" X({n})" for n in names)
        + "\n"
    )
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "imc_describe_table.hpp"
    if not path.is_file() or path.read_text() != text:
        path.write_text(text)


def _run(cmd: list[str], what: str) -> None:
    done = subprocess.run(
        cmd, stdout=sys.stderr, stderr=sys.stderr, stdin=subprocess.DEVNULL, check=False
    )
    if done.returncode != 0:
        raise RuntimeError(f"{what} failed (exit {done.returncode})")
