"""Work in forked processes, for the generator and the tools alike.

A ``Worker`` runs one function in a child made by ``os.fork`` (so it shares, copy on
write, everything the parent has loaded: a spec, a layout, numpy arrays) and talks to
its parent over a pair of pipes in both directions: the child's function gets a
``Link`` to send messages (progress, "rendered") and to wait for an answer (the
generator's "write now"); what it returns, or the exception it raises, Ctrl-C too,
is sent last. A child never returns into the caller's code: it ends with ``os._exit``.
A child that dies without a word (a signal, ``os._exit``) is seen as the end of its
pipe, and ``why`` says how it ended.

``map_forked`` runs many calls over a few such workers, one call a worker at a time,
for the commands that do the same work for many inputs (the export of a fleet's logs).
"""

from __future__ import annotations

import os
import pickle
import selectors
import signal
import struct
import sys
from collections.abc import Callable, Iterator, Sequence
from typing import Any, Generic, TypeVar

T = TypeVar("T")

_LENGTH = struct.Struct("<I")


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view) :]


def _read_exactly(fd: int, n: int) -> bytes | None:
    """n bytes, or None at the end of the pipe (before or inside them)."""
    parts = []
    while n:
        chunk = os.read(fd, n)
        if not chunk:
            return None
        parts.append(chunk)
        n -= len(chunk)
    return b"".join(parts)


def _frame(obj: object) -> bytes:
    data = pickle.dumps(obj)
    return _LENGTH.pack(len(data)) + data


def _unframe(fd: int) -> tuple[bool, object]:
    """(True, the object) or (False, None) at the end of the pipe."""
    head = _read_exactly(fd, _LENGTH.size)
    if head is None:
        return False, None
    body = _read_exactly(fd, _LENGTH.unpack(head)[0])
    if body is None:
        return False, None
    return True, pickle.loads(body)


class Link:
    """The child's end: ``send`` a message to the parent, ``recv`` one from it."""

    def __init__(self, up: int, down: int) -> None:
        self._up, self._down = up, down

    def send(self, message: object) -> None:
        _write_all(self._up, _frame(("message", message)))

    def recv(self) -> object:
        """The parent's next message; None when the parent has closed its end."""
        ok, message = _unframe(self._down)
        return message if ok else None


class Worker(Generic[T]):
    """``target(link)`` run in a forked child. The parent reads what it sends with
    ``recv`` (``("message", m)``, then ``("result", value)`` or ``("error", exc)``,
    then None at the end), answers with ``send``, and reaps it with ``wait``."""

    def __init__(self, target: Callable[[Link], T]) -> None:
        up_r, up_w = os.pipe()
        down_r, down_w = os.pipe()
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:  # the child: never returns
            os.close(up_r)
            os.close(down_w)
            os._exit(self._child(target, up_w, down_r))
        os.close(up_w)
        os.close(down_r)
        self.pid = pid
        self._up, self._down = up_r, down_w
        self.status: int | None = None

    @staticmethod
    def _child(target: Callable[[Link], T], up: int, down: int) -> int:
        code = 1
        try:
            signal.signal(signal.SIGTERM, signal.SIG_DFL)  # a parent's handler is not ours
            try:
                value = target(Link(up, down))
                last: tuple[str, object] = ("result", value)
                code = 0
            except BaseException as e:  # noqa: BLE001 - Ctrl-C too: the parent raises it
                last = ("error", e)
            try:
                data = _frame(last)
            except Exception:  # noqa: BLE001 - a value or exception that does not pickle
                data = _frame(("error", RuntimeError(f"{type(last[1]).__name__}: {last[1]}")))
            _write_all(up, data)
        except BaseException:  # noqa: BLE001 - a child never unwinds into the caller
            code = 1
        return code

    def fileno(self) -> int:
        """The pipe to read from (for ``selectors``)."""
        return self._up

    def recv(self) -> tuple[str, Any] | None:
        """The child's next word, or None once it has said all (or died)."""
        ok, item = _unframe(self._up)
        return item if ok else None  # type: ignore[return-value]

    def send(self, message: object) -> None:
        """A message to the child's ``Link.recv`` (nothing if it is gone)."""
        try:
            _write_all(self._down, _frame(message))
        except OSError:
            pass

    def wait(self) -> int:
        """Reap the child: its wait status."""
        if self.status is None:
            for fd in (self._up, self._down):
                try:
                    os.close(fd)
                except OSError:
                    pass
            _, self.status = os.waitpid(self.pid, 0)
        return self.status

    def stop(self) -> None:
        """End the child now (SIGTERM) and reap it."""
        if self.status is None:
            try:
                os.kill(self.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
            self.wait()

    def why(self) -> str:
        """How a child that sent no result ended."""
        status = self.wait()
        if os.WIFSIGNALED(status):
            return f"ended by signal {os.WTERMSIG(status)}"
        return f"ended without a result (exit status {os.waitstatus_to_exitcode(status)})"


def results(workers: Sequence[Worker[T]]) -> Iterator[tuple[Worker[T], tuple[str, Any] | None]]:
    """Every word of every worker as it comes: (worker, word), and (worker, None) once
    a worker has said all; ends when all have."""
    with selectors.DefaultSelector() as sel:
        for w in workers:
            sel.register(w.fileno(), selectors.EVENT_READ, w)
        live = len(workers)
        while live:
            for key, _ in sel.select():
                w = key.data
                word = w.recv()
                if word is None:
                    sel.unregister(key.fd)
                    live -= 1
                yield w, word


def _call(fn: Callable[..., T], args: tuple[Any, ...]) -> Callable[[Link], T]:
    return lambda _link: fn(*args)


def map_forked(
    fn: Callable[..., T],
    calls: Sequence[tuple[Any, ...]],
    jobs: int,
    done: Callable[[int], None] | None = None,
) -> list[T]:
    """``fn(*args)`` for each of ``calls``, at most ``jobs`` at a time, each in a forked
    worker of its own; the results in the order of ``calls``. ``done`` is called with
    the count finished so far. The first failure stops the others and is raised (a
    worker that died: RuntimeError saying how)."""
    out: dict[int, T] = {}
    pending = list(enumerate(calls))[::-1]
    running: dict[Worker[T], int] = {}
    finished = 0
    try:
        while pending or running:
            while pending and len(running) < max(1, jobs):
                i, args = pending.pop()
                running[Worker(_call(fn, args))] = i
            for w, word in results(list(running)):
                if word is None:
                    i = running.pop(w)
                    if i not in out:
                        raise RuntimeError(f"a worker {w.why()}")
                    w.wait()
                    finished += 1
                    if done is not None:
                        done(finished)
                    break  # start the next call before reading on
                kind, value = word
                if kind == "error":
                    raise value
                if kind == "result":
                    out[running[w]] = value
    finally:
        for w in running:
            w.stop()
    return [out[i] for i in range(len(calls))]
