"""imcgen.forked: work in forked processes (the generator's parts, the .usdz layers and
the export of many logs all run on it)."""

from __future__ import annotations

import os
import signal
from collections.abc import Callable

import pytest
from imcgen.forked import Link, Worker, map_forked, results


def square(x: int) -> tuple[int, int]:
    return x * x, os.getpid()


def test_map_forked_keeps_the_order_and_uses_other_processes() -> None:
    seen: list[int] = []
    out = map_forked(square, [(i,) for i in range(7)], jobs=3, done=seen.append)
    assert [v for v, _ in out] == [i * i for i in range(7)]
    pids = {pid for _, pid in out}
    assert os.getpid() not in pids and len(pids) == 7  # a fresh worker a call
    assert seen == list(range(1, 8))


def boom(x: int) -> int:
    if x == 3:
        raise ValueError(f"no {x}")
    return x


def test_map_forked_raises_the_first_failure() -> None:
    with pytest.raises(ValueError, match="no 3"):
        map_forked(boom, [(i,) for i in range(6)], jobs=2)


def die(x: int) -> int:
    if x == 1:
        os.kill(os.getpid(), signal.SIGKILL)
    return x


def test_a_worker_that_dies_is_reported() -> None:
    with pytest.raises(RuntimeError, match="ended by signal 9"):
        map_forked(die, [(0,), (1,), (2,)], jobs=2)


def test_a_worker_talks_both_ways() -> None:
    """The generator's protocol: the child says it is ready, waits for the word, and
    only then does its work."""

    def child(link: Link) -> str:
        link.send("ready")
        go = link.recv()
        return f"wrote {go}"

    w: Worker[str] = Worker(child)
    assert w.recv() == ("message", "ready")
    w.send("now")
    assert w.recv() == ("result", "wrote now")
    assert w.recv() is None
    assert w.wait() == 0


def test_results_interleaves_workers_and_reports_each_end() -> None:
    def counting(n: int) -> Callable[[Link], int]:
        def run(link: Link) -> int:
            for i in range(n):
                link.send(i)
            return n

        return run

    workers = [Worker(counting(3)), Worker(counting(5))]
    words: dict[int, list[object]] = {0: [], 1: []}
    for w, word in results(workers):
        words[workers.index(w)].append(word)
    assert words[0] == [("message", 0), ("message", 1), ("message", 2), ("result", 3), None]
    assert words[1][-2:] == [("result", 5), None] and len(words[1]) == 7
    assert [w.wait() for w in workers] == [0, 0]


def test_an_exception_that_does_not_pickle_still_arrives() -> None:
    class Local(Exception):  # a local class does not pickle
        pass

    def child(_link: Link) -> None:
        raise Local("local trouble")

    w: Worker[None] = Worker(child)
    kind, value = w.recv() or ("", None)
    assert kind == "error" and isinstance(value, RuntimeError) and "local trouble" in str(value)
    w.wait()
