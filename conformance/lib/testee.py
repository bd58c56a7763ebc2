"""Driving a testee (conformance/testee --backend B --spec PATH) over its pipes.

One process per (backend, spec), kept alive; requests go in batches from a writer
thread while replies are read with a timeout each, so a hung testee is a failure,
not a hang. A testee that dies or hangs is restarted for the rest of the batch.
"""

from __future__ import annotations

import hashlib
import importlib.machinery
import json
import os
import queue
import subprocess
import tempfile
import threading
import types
from pathlib import Path
from typing import IO, Any

ROOT = Path(__file__).resolve().parents[2]
TESTEE = ROOT / "conformance" / "testee"

Reply = dict[str, Any]


def build_dir(backend: str, spec: Path) -> Path:
    """The cache folder conformance/testee builds `backend` for the spec in (its
    build_dir_for(): keyed by the spec's MD5 and the source trees), for the users of a
    plug-in's build outside the testee: the tests and benches that reuse it."""
    loader = importlib.machinery.SourceFileLoader("conformance_testee", str(TESTEE))
    script = types.ModuleType(loader.name)
    script.__file__ = loader.path
    loader.exec_module(script)
    folder: Path = script.build_dir_for(backend, hashlib.md5(spec.read_bytes()).hexdigest())
    return folder


class NoReply:
    """A request that got no usable reply (timeout, death, not JSON); `why` says which."""

    def __init__(self, why: str) -> None:
        self.why = why

    def __repr__(self) -> str:
        return f"NoReply({self.why!r})"


class Testee:
    __test__ = False  # not a pytest test class

    def __init__(
        self,
        backend: str,
        spec: Path,
        reply_timeout: float = 10.0,
        start_timeout: float = 1200.0,
        max_restarts: int = 5,
        argv: list[str] | None = None,
        env: dict[str, str] | None = None,
        cwd: Path | None = ROOT,
    ) -> None:
        self.backend = backend
        self.spec = spec
        self.reply_timeout = reply_timeout
        self.start_timeout = start_timeout
        self.max_restarts = max_restarts
        self.argv = argv or [str(TESTEE), "--backend", backend, "--spec", str(spec)]
        self.env = env or {}
        self.cwd = cwd
        self.restarts = 0
        self.proc: subprocess.Popen[bytes] | None = None
        self.lines: queue.Queue[bytes | None] = queue.Queue()
        self.stderr: IO[bytes] | None = None
        self.info: Reply | None = None

    # process ------------------------------------------------------------------

    def start(self) -> Reply | NoReply:
        """Start the testee (building what it needs) and ask for its info."""
        if self.stderr is not None:
            self.stderr.close()
        # kept open across calls (the testee writes to it); closed by stop()
        self.stderr = tempfile.TemporaryFile()  # noqa: SIM115
        try:
            self.proc = subprocess.Popen(
                self.argv,
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=self.stderr,
                cwd=self.cwd,
                env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1", **self.env},
            )
        except OSError as e:
            self.proc = None
            return NoReply(f"cannot start {self.argv[0]}: {e.strerror or e}")
        self.lines = queue.Queue()
        threading.Thread(
            target=self._read, args=(self.proc.stdout, self.lines), daemon=True
        ).start()
        reply = self.request_batch(
            [{"op": "info"}], first_timeout=self.start_timeout, restart=False
        )[0]
        if isinstance(reply, dict):
            self.info = reply
        return reply

    @staticmethod
    def _read(stream: IO[bytes] | None, lines: queue.Queue[bytes | None]) -> None:
        assert stream is not None
        for line in stream:
            lines.put(line)
        lines.put(None)

    def alive(self) -> bool:
        return self.proc is not None and self.proc.poll() is None

    def stderr_tail(self, n: int = 2000) -> str:
        if self.stderr is None:
            return ""
        self.stderr.seek(0, os.SEEK_END)
        size = self.stderr.tell()
        self.stderr.seek(max(0, size - n))
        return self.stderr.read().decode("utf-8", "replace")

    def stop(self) -> None:
        if self.proc is None:
            return
        try:
            if self.proc.stdin:
                self.proc.stdin.close()
        except OSError:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.proc = None
        if self.stderr is not None:
            self.stderr.close()
            self.stderr = None

    def _kill(self) -> None:
        if self.proc is not None:
            self.proc.kill()
            self.proc.wait()
            self.proc = None

    # requests -----------------------------------------------------------------

    def request_batch(
        self,
        requests: list[Any],
        first_timeout: float | None = None,
        restart: bool = True,
        raw: bool = False,
    ) -> list[Reply | NoReply]:
        """Send every request (objects, or lines of bytes when raw) and collect one
        reply each, in order."""
        out: list[Reply | NoReply] = []
        pending = list(requests)
        while pending:
            got = self._send_and_collect(pending, first_timeout if not out else None, raw)
            out.extend(got)
            pending = pending[len(got) :]
            if not pending:
                break
            # the last one failed hard (timeout or death): restart for the rest
            if not restart or self.restarts >= self.max_restarts:
                out.extend(NoReply("testee gone (not restarted)") for _ in pending)
                break
            self.restarts += 1
            self._kill()
            if isinstance(self.start(), NoReply):
                out.extend(NoReply("testee did not restart") for _ in pending)
                break
        return out

    def _send_and_collect(
        self, requests: list[Any], first_timeout: float | None, raw: bool
    ) -> list[Reply | NoReply]:
        proc = self.proc
        if proc is None or proc.stdin is None:
            return [NoReply("testee not running")]
        payload = [
            (r if r.endswith(b"\n") else r + b"\n")
            if raw
            else (json.dumps(r, allow_nan=False) + "\n").encode()
            for r in requests
        ]
        stdin = proc.stdin

        def write() -> None:
            try:
                for chunk in payload:
                    stdin.write(chunk)
                stdin.flush()
            except (BrokenPipeError, OSError, ValueError):
                pass

        writer = threading.Thread(target=write, daemon=True)
        writer.start()
        out: list[Reply | NoReply] = []
        for i in range(len(requests)):
            timeout = first_timeout if (i == 0 and first_timeout) else self.reply_timeout
            try:
                line = self.lines.get(timeout=timeout)
            except queue.Empty:
                out.append(NoReply(f"no reply within {timeout:g} s"))
                return out
            if line is None:
                self.lines.put(None)
                code = proc.poll()
                out.append(NoReply(f"testee exited (status {code})"))
                return out
            try:
                reply = json.loads(line)
            except ValueError:
                out.append(NoReply(f"reply is not JSON: {line[:80]!r}"))
                continue
            if not isinstance(reply, dict) or not isinstance(reply.get("ok"), bool):
                out.append(NoReply(f"reply is not a protocol object: {line[:80]!r}"))
                continue
            out.append(reply)
        writer.join(timeout=self.reply_timeout)
        return out
