"""`imcgen generate` in several processes: the same bytes as in one, each backend
written by the process that rendered it, and a failure in any process reported."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import PROJECT_SPEC
from imcgen import backends
from imcgen import generate as gen


def tree(root: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()
    }


def test_parallel_output_is_the_serial_output(tmp_path: Path) -> None:
    one = gen.generate(PROJECT_SPEC, tmp_path / "one", jobs=1)
    many = gen.generate(PROJECT_SPEC, tmp_path / "many", jobs=4)
    assert one == many  # the same paths changed, in the same order
    assert tree(tmp_path / "one") == tree(tmp_path / "many")
    assert set(tree(tmp_path / "many")) == set(one)
    assert gen.generate(PROJECT_SPEC, tmp_path / "many", jobs=4) == []


def test_shares_cover_every_backend_once() -> None:
    names = backends.names()
    for count in range(1, 6):
        shares = gen._shares(gen._batches(names), count)
        assert sorted(n for s in shares for n in s) == sorted(names)
        assert len(shares) <= count
        for together in gen.TOGETHER:  # a shared context stays in one process
            assert sum(1 for s in shares if set(together) & set(s)) <= 1


@pytest.mark.parametrize("failing", ["cpp", "docs"])
def test_a_failing_backend_fails_the_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, failing: str
) -> None:
    """docs is rendered in this process, cpp in a forked one (the heavier first)."""
    shares = gen._shares(gen._batches(["cpp", "docs"]), 2)
    assert shares == [["docs"], ["cpp"]]

    def boom(_spec: object) -> dict[str, str | bytes]:
        raise RuntimeError(f"{failing} exploded")

    monkeypatch.setattr(backends.get(failing), "render", boom)
    with pytest.raises(RuntimeError, match=f"{failing} exploded"):
        gen.generate(PROJECT_SPEC, tmp_path / "out", ["cpp", "docs"], jobs=2)
