"""The package's build backend (PEP 517, in-tree): a build that fits the machine.

- The pure-Python package (imc and imc._pure, no compiled module) when the pyo3
  crate is not beside this folder (``imcgen generate --backend python`` alone) or
  when IMC_PURE=1: the wheel is written here, with nothing to fetch and no compiler.
- Otherwise the compiled module imc._native too, built by maturin (fetched from PyPI
  as this build's requirement) with the cargo on PATH. Without cargo the build stops
  with one line saying how to get the pure package: maturin would download a Rust
  toolchain, which this backend never lets it do. cargo's target folder goes to
  $CARGO_TARGET_DIR, else to a folder of the system's temporary directory, never
  into the generated tree.
"""

from __future__ import annotations

import base64
import hashlib
import importlib
import os
import re
import shutil
import sys
import tempfile
import tomllib
import zipfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent.parent
CRATE = HERE.parent / "pyo3" / "Cargo.toml"
MATURIN = "maturin>=1.16,<2"


def _project() -> dict[str, Any]:
    with open(HERE / "pyproject.toml", "rb") as f:
        project: dict[str, Any] = tomllib.load(f)["project"]
    return project


def _native() -> bool:
    """Whether this build makes the compiled module (else the pure package)."""
    if os.environ.get("IMC_PURE", "") not in ("", "0"):
        return False
    if not CRATE.is_file():
        return False
    if shutil.which("cargo") is None:
        sys.exit(
            "imc: cargo is not on PATH, so the compiled module cannot be built: install Rust "
            "(https://rustup.rs), or install the pure-Python package with "
            f"IMC_PURE=1 pip install {HERE}"
        )
    key = hashlib.sha256(bytes(CRATE)).hexdigest()[:12]
    os.environ.setdefault("CARGO_TARGET_DIR", str(Path(tempfile.gettempdir()) / f"imc-cargo-{key}"))
    return True


def _maturin() -> Any:
    """maturin's PEP 517 hooks (installed as this build's requirement)."""
    return importlib.import_module("maturin")


def get_requires_for_build_wheel(config_settings: dict[str, Any] | None = None) -> list[str]:
    return [MATURIN] if _native() else []


def get_requires_for_build_sdist(config_settings: dict[str, Any] | None = None) -> list[str]:
    return []


def prepare_metadata_for_build_wheel(
    metadata_directory: str, config_settings: dict[str, Any] | None = None
) -> str:
    if _native():
        name: str = _maturin().prepare_metadata_for_build_wheel(metadata_directory, config_settings)
        return name
    info = Path(metadata_directory) / _dist_info()
    info.mkdir(parents=True, exist_ok=True)
    for rel, data in _metadata_files():
        (info / rel).write_bytes(data)
    return info.name


def build_wheel(
    wheel_directory: str,
    config_settings: dict[str, Any] | None = None,
    metadata_directory: str | None = None,
) -> str:
    if _native():
        name: str = _maturin().build_wheel(wheel_directory, config_settings, metadata_directory)
        return name
    return _pure_wheel(Path(wheel_directory))


def build_sdist(sdist_directory: str, config_settings: dict[str, Any] | None = None) -> str:
    raise RuntimeError("imc: no sdist; install from the generated folder (pip install ./python)")


# -- the pure wheel --------------------------------------------------------------------------

_TAG = "py3-none-any"


def _stem() -> str:
    p = _project()
    name = re.sub(r"[-_.]+", "_", str(p["name"])).lower()
    return f"{name}-{p['version']}"


def _dist_info() -> str:
    return f"{_stem()}.dist-info"


def _metadata_files() -> list[tuple[str, bytes]]:
    p = _project()
    meta = [
        "Metadata-Version: 2.1",
        f"Name: {p['name']}",
        f"Version: {p['version']}",
        f"Summary: {p.get('description', '')}",
        f"Requires-Python: {p.get('requires-python', '>=3.11')}",
    ]
    wheel = ["Wheel-Version: 1.0", "Generator: imc build_backend", "Root-Is-Purelib: true"]
    wheel.append(f"Tag: {_TAG}")
    return [
        ("METADATA", ("\n".join(meta) + "\n").encode()),
        ("WHEEL", ("\n".join(wheel) + "\n").encode()),
    ]


def _package_files() -> Iterator[tuple[str, Path]]:
    """The package's files: imc/ without the compiled module's stub and caches."""
    for path in sorted((HERE / "imc").rglob("*")):
        rel = path.relative_to(HERE).as_posix()
        if path.is_file() and "__pycache__" not in rel and rel != "imc/_native.pyi":
            yield rel, path


def _record_line(rel: str, data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{rel},sha256={digest},{len(data)}"


def _pure_wheel(folder: Path) -> str:
    name = f"{_stem()}-{_TAG}.whl"
    info = _dist_info()
    record: list[str] = []
    folder.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(folder / name, "w", zipfile.ZIP_DEFLATED) as whl:
        entries = [(rel, path.read_bytes()) for rel, path in _package_files()]
        entries += [(f"{info}/{rel}", data) for rel, data in _metadata_files()]
        for rel, data in entries:
            whl.writestr(_entry(rel), data)
            record.append(_record_line(rel, data))
        record.append(f"{info}/RECORD,,")
        whl.writestr(_entry(f"{info}/RECORD"), "\n".join(record) + "\n")
    return name


def _entry(rel: str) -> zipfile.ZipInfo:
    """A wheel member: a fixed date (the same wheel from the same files), rw-r--r--."""
    entry = zipfile.ZipInfo(rel, (1980, 1, 1, 0, 0, 0))
    entry.external_attr = 0o644 << 16
    entry.compress_type = zipfile.ZIP_DEFLATED
    return entry
