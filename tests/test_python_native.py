"""python-native, the compiled `imc._native` (PyO3 over the Rust crate).

python-pure's API tests (tests/test_python_api.py) run here a second time, with
their fixtures swapped for packages whose `import imc` gives the compiled module,
so the two implementations answer to one set of API tests. Then what is
python-native's own: lists of inline messages are Python lists whose changes
encode, values python-pure would keep until encode are kept too, fp32 values read
back as set, the packet codec matches python-pure's bytes, the generated crate is
rustfmt-clean, and the type stubs satisfy mypy --strict on a program using the API.

The packages are built by conformance/backends' python-native plug-in into the
testee's cache, so a conformance run and these tests build each spec once.
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import pytest
import test_python_api as api
from conftest import EDGE_SPEC, IMC_5_4_30, PROJECT_SPEC, ROOT

#: python-pure's tests of its generated files and tooling, not of the API
NOT_API = {
    "test_files_banner_and_layout",
    "test_generated_passes_ruff",
    "test_generated_passes_mypy_strict",
    "test_render_matches_committed_output",
    "test_testee_protocol",
    "test_crc16_fold_schedule_covers_every_length",
}

for _name in dir(api):
    if _name.startswith("test_") and _name not in NOT_API:
        globals()[_name] = getattr(api, _name)


def _plugin() -> ModuleType:
    for name in ("python_native.py", "_python_native.py"):
        path = ROOT / "conformance" / "backends" / name
        if path.is_file():
            spec = importlib.util.spec_from_file_location("python_native_plugin", path)
            assert spec and spec.loader
            mod = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(mod)
            return mod
    raise AssertionError("the python-native plug-in is missing")


PLUGIN = _plugin()
SPECS = {"project": PROJECT_SPEC, "edge": EDGE_SPEC, "lsts30": IMC_5_4_30}


def native_build(spec: Path) -> Path:
    """The folder holding the package of `spec` with its compiled module, built by the
    python-native plug-in into the conformance testee's cache as the testee builds it:
    unoptimised (opt-level 0, release's settings otherwise) unless the optimised build is
    there. The tests check behaviour, which either build shows the same."""
    spec = spec.resolve()
    log = lambda msg: print(msg, file=sys.stderr)
    return Path(PLUGIN.build(spec, PLUGIN.cache_dir(spec), log, optimized=False))


class Builds(dict[str, Path]):
    """Spec name -> folder holding the built package, built on first use."""

    def __missing__(self, name: str) -> Path:
        folder = native_build(SPECS[name])
        self[name] = folder
        return folder


def _load(folder: Path, name: str) -> ModuleType:
    mod = api._load(folder, name)
    assert mod.IMPLEMENTATION == "native", f"{folder} did not give the compiled module"
    return mod


@pytest.fixture(scope="session")
def built() -> Builds:
    return Builds()


@pytest.fixture(scope="session")
def imc(built: Builds) -> ModuleType:
    return _load(built["project"], "imcn_project")


@pytest.fixture(scope="session")
def edge(built: Builds) -> ModuleType:
    return _load(built["edge"], "imcn_edge")


@pytest.fixture(scope="session")
def lsts(built: Builds) -> ModuleType:
    return _load(built["lsts30"], "imcn_lsts30")


# -- python-native's own -------------------------------------------------------------------


def test_classes_are_compiled_and_share_pure_enums_and_errors(imc: ModuleType) -> None:
    native = sys.modules["imcn_project._native"]
    pure = sys.modules["imcn_project._pure.messages"]
    assert imc.TrexToken is native.TrexToken and imc.TrexToken is not pure.TrexToken
    assert imc.decode is native.decode and imc.encode is native.encode
    # the same enumeration classes and error classes as python-pure, not copies
    assert imc.TrexCommand.Command is pure.TrexCommand.Command
    assert imc.TrexOperation.ID == pure.TrexOperation.ID == 655
    assert imc.IMCError is sys.modules["imcn_project._pure.runtime"].IMCError
    assert issubclass(imc.TrexToken, imc.Message)


def test_message_lists_are_python_lists_seen_on_encode(imc: ModuleType) -> None:
    plan = imc.decode(imc.encode(imc.TrexPlan(reactor="r", tokens=[imc.TrexToken(timeline="a")])))
    tokens = plan.tokens
    assert type(tokens) is list and plan.tokens is tokens and len(tokens) == 1
    tokens.append(imc.TrexToken(timeline="b", attributes=[imc.TrexAttribute(name="x")]))
    tokens[0].predicate = "p"
    tokens[1].attributes.insert(0, imc.TrexAttribute(name="w", attr_type=2))
    tokens.append(None)
    again = imc.decode(imc.encode(plan))
    assert [t and t.timeline for t in again.tokens] == ["a", "b", None]
    assert again.tokens[0].predicate == "p"
    assert [a.name for a in again.tokens[1].attributes] == ["w", "x"]
    assert again == plan
    for t in tokens:  # iterate, index, len like any list
        assert t is None or isinstance(t, imc.TrexToken)
    del tokens[1:]
    assert len(imc.decode(imc.encode(plan)).tokens) == 1
    plan.tokens = [imc.TrexAttribute()]  # kept as given, refused when encoding
    with pytest.raises(imc.BadInline):
        imc.encode(plan)


def test_values_kept_until_encode_like_pure(imc: ModuleType) -> None:
    m = imc.TrexAttribute(name="n")
    m.attr_type = 300  # python-pure keeps any value and checks it when encoding
    assert m.attr_type == 300
    with pytest.raises(imc.OutOfRange):
        imc.encode(m)
    m.attr_type = imc.TrexAttribute.AttributeType.INT
    assert m.attr_type is imc.TrexAttribute.AttributeType.INT
    assert imc.decode(imc.encode(m)).attr_type == 2
    m.name = 5
    with pytest.raises(imc.BadValue):
        imc.encode(m)
    m.name = "caf\u00e9 \udcff"  # surrogateescape: the byte 0xff
    assert imc.decode(imc.encode(m)).name == m.name
    m.src = True
    with pytest.raises(imc.BadValue):
        imc.encode(m)


def test_eq_compares_extra_like_pure(imc: ModuleType) -> None:
    raw = api.packet(imc, imc.Event.ID, b"\x00\x00\x00\x00\x01")
    with_extra = imc.decode(raw)
    without = imc.Event(timestamp=1.0, src=1, src_ent=2, dst=3, dst_ent=4)
    assert with_extra.extra == b"\x01" and with_extra != without
    without.extra = b"\x01"
    assert with_extra == without


def test_unpickling_refuses_what_the_spec_lacks(imc: ModuleType) -> None:
    """Pickled state naming a message or an attribute this spec does not have
    (pickled from another spec's package) is a clear IMC error."""
    native = sys.modules["imcn_project._native"]
    restore, (abbrev, state) = imc.TrexToken(timeline="t").__reduce__()
    assert restore is native._restore and abbrev == "TrexToken" and state["timeline"] == "t"
    assert restore(abbrev, state) == imc.TrexToken(timeline="t")
    with pytest.raises(imc.UnknownMessage):
        restore("NoSuchMessage", {})
    with pytest.raises(imc.BadValue):
        restore("TrexToken", {"no_such_field": 1})


def test_fp32_reads_back_as_set(edge: ModuleType) -> None:
    cls = next(c for c in edge.MESSAGES if any(f.wire == "fp32_t" for f in c._FIELDS))
    attr = next(f.attr for f in cls._FIELDS if f.wire == "fp32_t")
    m = cls()
    setattr(m, attr, 0.1)
    assert getattr(m, attr) == 0.1  # as python-pure: rounded only on the wire
    got = getattr(edge.decode(edge.encode(m)), attr)
    assert got != 0.1 and abs(got - 0.1) < 1e-8
    setattr(m, attr, 1e39)
    with pytest.raises(edge.OutOfRange):
        edge.encode(m)


def test_same_bytes_as_pure_for_every_message(lsts: ModuleType) -> None:
    pure = sys.modules["imcn_lsts30._pure.messages"]
    pure_encode: Callable[..., bytes] = sys.modules["imcn_lsts30._pure.runtime"].encode
    for cls in lsts.MESSAGES:
        mine = cls(src=7, dst=9, timestamp=1.5)
        theirs = getattr(pure, cls.__name__)(src=7, dst=9, timestamp=1.5)
        for order in ("little", "big"):
            data = lsts.encode(mine, byte_order=order)
            assert data == pure_encode(theirs, byte_order=order), cls.__name__
            assert pure.decode(data).to_dict() == lsts.decode(data).to_dict()


def test_generated_crate_is_rustfmt_clean(built: Builds) -> None:
    crate = built["project"].parent / "pyo3"
    sources = sorted(str(p) for p in (crate / "src").glob("*.rs"))
    done = subprocess.run(
        ["rustfmt", "--check", "--edition", "2021", *sources],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stdout[-2000:]


@pytest.mark.parametrize("name", ["project", "edge"])
def test_generated_crate_is_clippy_clean(built: Builds, name: str) -> None:
    """clippy -D warnings on the extension's crate, for the project spec and the edge
    spec (every wire type, fp64 fields among them), with its own target folder."""
    import os

    crate = built[name].parent / "pyo3"
    env = dict(
        os.environ,
        CARGO_TARGET_DIR=str(ROOT / ".cache" / "pyo3-clippy"),
        CARGO_TERM_COLOR="never",
        PYO3_BUILD_EXTENSION_MODULE="1",
    )
    done = subprocess.run(
        ["cargo", "clippy", "--quiet", "--locked", "--", "-D", "warnings"],
        cwd=crate,
        env=env,
        capture_output=True,
        text=True,
        timeout=1800,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-4000:]


@pytest.mark.parametrize("spec", [PROJECT_SPEC, IMC_5_4_30], ids=lambda p: p.stem)
def test_generated_cargo_lock_matches_the_manifests(spec: Path, tmp_path: Path) -> None:
    """The generated Cargo.lock pins every crate the extension builds with; --locked
    makes cargo fail instead of rewriting it if a manifest asks for something else."""
    from imcgen.codegen.generate import generate

    generate(spec, tmp_path, ["pyo3", "rust"])
    lock = tmp_path / "pyo3" / "Cargo.lock"
    written = lock.read_bytes()
    done = subprocess.run(
        ["cargo", "metadata", "--locked", "--format-version", "1"],
        cwd=tmp_path / "pyo3",
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    # and cargo, free to write it, leaves it as it is (a build in place in
    # generated/pyo3 must not make generated/ look stale)
    done = subprocess.run(
        ["cargo", "metadata", "--format-version", "1"],
        cwd=tmp_path / "pyo3",
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert lock.read_bytes() == written


def test_the_extension_builds_one_gzip_backend(tmp_path: Path) -> None:
    """The extension decompresses gzip through zlib-rs alone: by cargo tree on its
    lock, neither miniz_oxide (flate2's default backend, which the crate's `lsf`
    feature chooses) nor anything of it is built, nor the crate's own `lsf`."""
    import re

    from imcgen.codegen.generate import generate

    generate(PROJECT_SPEC, tmp_path, ["pyo3", "rust"])
    done = subprocess.run(
        ["cargo", "tree", "--locked", "-e", "normal,features", "--prefix", "none"],
        cwd=tmp_path / "pyo3",
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    crates = set(re.findall(r"^(\S+) v\d", done.stdout, re.MULTILINE))
    assert {"imc", "flate2", "zlib-rs", "bzip2", "libbz2-rs-sys"} <= crates, sorted(crates)
    assert "miniz_oxide" not in crates, sorted(crates)
    features = set(re.findall(r'^imc feature "([\w-]+)"', done.stdout, re.MULTILINE))
    assert {"lsf-zlib-rs", "lsf-bzip2"} <= features, sorted(features)
    assert not {"lsf", "lsf-bz2", "lsf-miniz"} & features, sorted(features)


STUB_PROGRAM = """
from __future__ import annotations

import imc


def summary(buf: bytes) -> str:
    msg = imc.decode(buf, strict=False)
    if isinstance(msg, imc.TrexPlan):
        names: list[str] = [t.timeline for t in msg.tokens if t is not None]
        return msg.reactor + ",".join(names)
    return msg.ABBREV


plan = imc.TrexPlan(reactor="r", tokens=[imc.TrexToken(timeline="t")])
plan.tokens.append(imc.TrexToken(predicate="p"))
plan.src = 4
data: bytes = imc.encode(plan, byte_order="big")
kind: str = imc.IMCError.kind
cmd = imc.TrexCommand(command=imc.TrexCommand.Command.ENABLE)
value: int = cmd.command
member: imc.TrexCommand.Command | int = cmd.command
again = imc.from_json(plan.to_json())
same: imc.Message = imc.from_dict(plan.to_dict())
text: str = same.to_json()
print(summary(data), kind, value, again == plan, imc.IMPLEMENTATION)
"""


def test_stubs_pass_mypy_strict(built: Builds, tmp_path: Path) -> None:
    folder = built["project"]
    assert (folder / "imc" / "_native.pyi").is_file()
    prog = tmp_path / "prog.py"
    prog.write_text(STUB_PROGRAM)
    done = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", str(prog)],
        capture_output=True,
        text=True,
        check=False,
        cwd=tmp_path,
        env={"MYPYPATH": str(folder), "PATH": "/usr/bin:/bin"},
    )
    assert done.returncode == 0, done.stdout + done.stderr
    run = subprocess.run(
        [sys.executable, str(prog)],
        capture_output=True,
        text=True,
        check=False,
        env={"PYTHONPATH": str(folder)},
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.split()[-1] == "native"


def test_pure_forced_by_environment(built: Builds) -> None:
    code = "import imc; print(imc.IMPLEMENTATION)"
    got = {}
    for value in ("1", "0"):
        run = subprocess.run(
            [sys.executable, "-c", code],
            capture_output=True,
            text=True,
            check=False,
            env={"PYTHONPATH": str(built["project"]), "IMC_PURE": value},
        )
        assert run.returncode == 0, run.stderr
        got[value] = run.stdout.strip()
    assert got == {"1": "pure", "0": "native"}


def test_the_testee_uses_the_build_made_here(built: Builds) -> None:
    """conformance/testee's python-native for a spec runs the package these tests built
    (PLUGIN.cache_dir is the testee's build folder): a conformance run and these tests,
    the benches and the log tools' tests build each spec once between them."""
    folder = built["project"]
    done = subprocess.run(
        [str(ROOT / "conformance" / "testee"), "--backend", "python-native"]
        + ["--spec", str(PROJECT_SPEC)],
        input='{"op":"info"}\n',
        capture_output=True,
        text=True,
        timeout=1800,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    assert f"using the cached build {folder}" in done.stderr, done.stderr[-3000:]
    info = json.loads(done.stdout)
    assert info["ok"] and info["backend"] == "python-native" and info["messages"] == 7, info


def test_a_rebuild_after_another_specs_build_links_its_own_library(built: Builds) -> None:
    """Every spec's build shares one cargo target folder, where a cdylib has one
    file for all packages. Rebuilt one after the other with their crates fresh to
    cargo (their sources unchanged since their last build), the edge spec's and
    then the project spec's package each still get their own compiled module."""
    for name in ("project", "edge"):
        built[name]  # built once, cached
    for name in ("edge", "project"):
        spec = SPECS[name].resolve()
        (PLUGIN.cache_dir(spec) / "python-native.done").unlink()
        folder = Path(PLUGIN.build(spec, PLUGIN.cache_dir(spec), lambda m: None, optimized=False))
        done = subprocess.run(
            [
                sys.executable,
                "-c",
                "import imc, imc._native as n; print(n.SPEC_MD5 == imc.SPEC_MD5)",
            ],
            cwd=folder,
            capture_output=True,
            text=True,
            check=False,
        )
        assert done.stdout.strip() == "True", (name, done.stdout, done.stderr[-2000:])
