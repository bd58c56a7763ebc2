"""The cache of loaded specs (imcgen.spec.cache): a spec loaded before comes from it, an
edited spec is never served stale, and a broken cache only makes `load` slower."""

from __future__ import annotations

import pickle
from pathlib import Path

import pytest
from conftest import PROJECT_SPEC
from imcgen.spec import cache as speccache
from imcgen.spec import load
from imcgen.spec import loader as spec_mod
from imcgen.spec.diagnostics import SpecError


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv("IMCGEN_CACHE_DIR", str(folder))
    return folder


def entries(cache: Path) -> list[Path]:
    return sorted(cache.rglob("*.pickle"))


def no_parsing(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(*_args: object) -> None:
        raise AssertionError("the spec was parsed again")

    monkeypatch.setattr(spec_mod, "parse_bytes", refuse)


def test_a_loaded_spec_comes_from_the_cache(
    cache: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "IMC.xml"
    path.write_bytes(PROJECT_SPEC.read_bytes())
    first = load(path)
    assert len(entries(cache)) == 1
    no_parsing(monkeypatch)
    second = load(path)
    assert second == first
    assert second.md5 == first.md5 and second.path == str(path)


def test_an_edited_spec_is_loaded_anew(cache: Path, tmp_path: Path) -> None:
    path = tmp_path / "IMC.xml"
    text = PROJECT_SPEC.read_text(encoding="utf-8")
    path.write_text(text, encoding="utf-8")
    before = load(path)
    m = before.messages[0]
    assert f'name="{m.name}"' in text
    path.write_text(text.replace(f'name="{m.name}"', 'name="Renamed Message"', 1), "utf-8")
    after = load(path)
    assert after.md5 != before.md5
    assert after.messages[0].name == "Renamed Message"
    assert before.messages[0].name == m.name
    assert len(entries(cache)) == 2
    # and back: the first model again, the same as before
    path.write_text(text, encoding="utf-8")
    assert load(path) == before


def test_checked_and_unchecked_loads_and_paths_are_apart(cache: Path, tmp_path: Path) -> None:
    a, b = tmp_path / "a.xml", tmp_path / "b.xml"
    for p in (a, b):
        p.write_bytes(PROJECT_SPEC.read_bytes())
    assert load(a).path == str(a)
    assert load(b).path == str(b)
    assert load(a, check=False).path == str(a)
    assert len(entries(cache)) == 3


def test_a_broken_spec_is_never_cached(cache: Path, tmp_path: Path) -> None:
    path = tmp_path / "IMC.xml"
    path.write_text(
        PROJECT_SPEC.read_text(encoding="utf-8").replace("<messages", "<messagez", 1), "utf-8"
    )
    for _ in range(2):
        with pytest.raises(SpecError):
            load(path)
    assert entries(cache) == []


@pytest.mark.parametrize("junk", [b"", b"not a pickle", pickle.dumps({"a": 1}), b"\x80\x05"])
def test_a_corrupt_entry_is_loaded_anew(cache: Path, tmp_path: Path, junk: bytes) -> None:
    path = tmp_path / "IMC.xml"
    path.write_bytes(PROJECT_SPEC.read_bytes())
    good = load(path)
    (entry,) = entries(cache)
    entry.write_bytes(junk)
    assert load(path) == good
    assert pickle.loads(entry.read_bytes()) == (good, [])  # written again


def test_an_entry_of_another_spec_is_not_taken(cache: Path, tmp_path: Path) -> None:
    """An entry whose model says another MD5 (a collision, a file copied by hand) is
    ignored, not served."""
    path = tmp_path / "IMC.xml"
    path.write_bytes(PROJECT_SPEC.read_bytes())
    good = load(path)
    (entry,) = entries(cache)
    from dataclasses import replace

    entry.write_bytes(pickle.dumps((replace(good, md5="0" * 32, name="Other"), [])))
    assert load(path) == good


def test_an_unusable_cache_folder_only_costs_time(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("IMCGEN_CACHE_DIR", str(blocker / "cache"))
    path = tmp_path / "IMC.xml"
    path.write_bytes(PROJECT_SPEC.read_bytes())
    assert load(path) == load(path)
    assert load(path).md5 == spec_mod.parse(path)[0].md5  # type: ignore[union-attr]


def test_the_cache_is_bounded(cache: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(speccache, "MAX_ENTRIES", 3)
    text = PROJECT_SPEC.read_text(encoding="utf-8")
    path = tmp_path / "IMC.xml"
    for n in range(6):
        path.write_text(text + f"<!-- edit {n} -->\n", encoding="utf-8")
        load(path)
    assert len(entries(cache)) == 3
