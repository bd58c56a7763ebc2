"""`imcgen net foxglove`: a message an imc.net node sends arrives on the Foxglove
WebSocket (subprotocol foxglove.sdk.v1) as the same canonical JSON; a client's message
goes out as IMC only with --allow-send. Loopback only."""

from __future__ import annotations

import asyncio
import importlib
import json
import os
import re
import socket
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

import pytest
from conftest import IMC_5_4_31, ROOT
from imcgen.tools import packages

pytest.importorskip("foxglove")
websockets = pytest.importorskip("websockets")


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def start_bridge(*extra: str) -> tuple[subprocess.Popen[str], int, int]:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "generator"))
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "imcgen",
            "net",
            "foxglove",
            "--spec",
            str(IMC_5_4_31),
            "--host",
            "127.0.0.1",
            "--port",
            "0",
            "--ws-port",
            "0",
            "--multicast-group",
            "",
            "--no-broadcast",
            "--discovery-ports",
            str(free_udp_port()),
            "--announce-period",
            "0",
            "--heartbeat-period",
            "0",
            "--duration",
            "120",
            *extra,
        ],
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    assert proc.stderr is not None
    for line in proc.stderr:
        m = re.search(r"UDP port (\d+); Foxglove on ws://127\.0\.0\.1:(\d+)", line)
        if m:
            # the rest of its stderr is read as it comes (a full pipe would stall it)
            threading.Thread(target=proc.stderr.read, daemon=True).start()
            return proc, int(m.group(1)), int(m.group(2))
    proc.wait()
    raise AssertionError("the bridge did not start")


def sender(imc: Any) -> Any:
    net = importlib.import_module(f"{imc.__name__}.net")
    return net.Node(
        0x4E01,
        "fx-sender",
        host="127.0.0.1",
        port=0,
        multicast_group=None,
        broadcast=None,
        discovery_ports=None,
        announce_period=None,
        heartbeat_period=None,
    )


async def next_text(ws: Any, op: str) -> dict[str, Any]:
    while True:
        frame = await asyncio.wait_for(ws.recv(), 20)
        if isinstance(frame, str):
            data: dict[str, Any] = json.loads(frame)
            if data.get("op") == op:
                return data


async def take(ws: Any, node: Any, msg: Any, udp: int, channel: int, sub_id: int) -> bytes:
    """Subscribe to a channel and take its first message, as the server frames it.
    A channel made while the client was connecting may be advertised to it before the
    server counts it as advertised (foxglove-sdk answers "Unknown channel ID"): the
    subscription is then asked for again."""
    sub = {"op": "subscribe", "subscriptions": [{"id": sub_id, "channelId": channel}]}
    await ws.send(json.dumps(sub))
    deadline = time.monotonic() + 30
    while True:
        assert time.monotonic() < deadline, "no message on the channel"
        node.send(msg, ("127.0.0.1", udp))
        try:
            frame = await asyncio.wait_for(ws.recv(), 1)
        except TimeoutError:
            continue
        if isinstance(frame, bytes) and frame[0] == 1:
            return bytes(frame)
        if isinstance(frame, str) and "Unknown channel" in json.loads(frame).get("message", ""):
            await ws.send(json.dumps(sub))


def test_a_sent_message_arrives_as_the_same_json() -> None:
    imc = packages.package(IMC_5_4_31.read_bytes(), path=IMC_5_4_31)
    proc, udp, ws_port = start_bridge()

    async def main() -> tuple[dict[str, Any], dict[str, Any], int, dict[str, Any]]:
        async with sender(imc) as node:
            msg = imc.from_dict(
                {"abbrev": "EstimatedState", "fields": {"lat": 0.7, "lon": -0.15, "depth": 2.5}}
            )
            url = f"ws://127.0.0.1:{ws_port}"
            async with websockets.connect(url, subprotocols=["foxglove.sdk.v1"]) as ws:
                assert ws.subprotocol == "foxglove.sdk.v1"
                await next_text(ws, "serverInfo")
                # garbage first: the bridge keeps serving
                node.send_bytes(b"\x00garbage\xff" * 3, ("127.0.0.1", udp))
                channel = None
                deadline = time.monotonic() + 40
                while channel is None:
                    assert time.monotonic() < deadline, "no channel advertised"
                    node.send(msg, ("127.0.0.1", udp))
                    try:
                        adv = await asyncio.wait_for(next_text(ws, "advertise"), 1)
                    except TimeoutError:
                        continue
                    for c in adv["channels"]:
                        if c["topic"] == "/imc/4e01/EstimatedState":
                            channel = c
                assert channel["encoding"] == "json"
                assert channel["schemaEncoding"] == "jsonschema"
                schema = json.loads(channel["schema"])
                frame = await take(ws, node, msg, udp, channel["id"], 7)
                (sub_id,) = struct.unpack_from("<I", frame, 1)
                return json.loads(frame[13:]), schema, sub_id, msg.to_dict()

    try:
        got, schema, sub_id, want = asyncio.run(main())
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    assert sub_id == 7
    assert got["abbrev"] == "EstimatedState" and got["src"] == 0x4E01
    assert got["fields"] == want["fields"]
    assert got["fields"]["depth"] == 2.5 and got["fields"]["lat"] == 0.7
    jsonschema = pytest.importorskip("jsonschema")
    jsonschema.Draft202012Validator(schema).validate(got)


async def one_message(node: Any, msg: Any, udp: int, ws_port: int, drop: bool) -> dict[str, Any]:
    """Subscribe to the sender's EstimatedState channel and take one message; with
    `drop`, the connection is then cut without a close handshake, mid-stream."""
    url = f"ws://127.0.0.1:{ws_port}"
    ws = await websockets.connect(url, subprotocols=["foxglove.sdk.v1"])
    deadline = time.monotonic() + 40
    channel = None
    while channel is None:
        assert time.monotonic() < deadline, "no channel advertised"
        node.send(msg, ("127.0.0.1", udp))
        try:
            adv = await asyncio.wait_for(next_text(ws, "advertise"), 1)
        except TimeoutError:
            continue
        channel = next((c for c in adv["channels"] if c["topic"].endswith("/EstimatedState")), None)
    for _ in range(50):  # a stream the client is in the middle of when cut
        node.send(msg, ("127.0.0.1", udp))
    got: dict[str, Any] = json.loads((await take(ws, node, msg, udp, channel["id"], 1))[13:])
    if drop:
        ws.transport.abort()
    else:
        await ws.close()
    return got


def test_a_client_cut_mid_stream_leaves_the_bridge_serving() -> None:
    imc = packages.package(IMC_5_4_31.read_bytes(), path=IMC_5_4_31)
    proc, udp, ws_port = start_bridge()

    async def main() -> list[dict[str, Any]]:
        async with sender(imc) as node:
            msg = imc.from_dict({"abbrev": "EstimatedState", "fields": {"depth": 1.0}})
            first = await one_message(node, msg, udp, ws_port, drop=True)
            for _ in range(200):  # published to no one now
                node.send(msg, ("127.0.0.1", udp))
            await asyncio.sleep(0.2)
            second = await one_message(node, msg, udp, ws_port, drop=False)
            return [first, second]

    try:
        got = asyncio.run(main())
        assert proc.poll() is None, "the bridge stopped"
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    assert [g["fields"]["depth"] for g in got] == [1.0, 1.0]


def test_client_publish_is_off_unless_allowed() -> None:
    proc, _, ws_port = start_bridge()

    async def caps() -> list[str]:
        url = f"ws://127.0.0.1:{ws_port}"
        async with websockets.connect(url, subprotocols=["foxglove.sdk.v1"]) as ws:
            info = await next_text(ws, "serverInfo")
            return list(info.get("capabilities", []))

    try:
        assert "clientPublish" not in asyncio.run(caps())
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    proc, _, ws_port = start_bridge("--allow-send")
    try:
        assert "clientPublish" in asyncio.run(caps())
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def test_a_client_message_goes_out_as_imc_when_allowed() -> None:
    imc = packages.package(IMC_5_4_31.read_bytes(), path=IMC_5_4_31)
    proc, udp, ws_port = start_bridge("--allow-send")

    async def main() -> dict[str, Any]:
        async with sender(imc) as node:
            got: asyncio.Queue[Any] = asyncio.Queue()
            node.subscribe("PlanControl", callback=lambda m, rec: got.put_nowait(m))
            url = f"ws://127.0.0.1:{ws_port}"
            async with websockets.connect(url, subprotocols=["foxglove.sdk.v1"]) as ws:
                await next_text(ws, "serverInfo")
                adv = {
                    "op": "advertise",
                    "channels": [
                        {
                            "id": 3,
                            "topic": "/imc/send/0x4e01",
                            "encoding": "json",
                            "schemaName": "imc.PlanControl",
                        }
                    ],
                }
                await ws.send(json.dumps(adv))
                payload = {"abbrev": "PlanControl", "fields": {"op": 1, "plan_id": "rows"}}
                for _ in range(40):
                    # the bridge learns where 0x4e01 is from its Announce
                    node.send(node.announce_message(), ("127.0.0.1", udp))
                    await ws.send(b"\x01" + struct.pack("<I", 3) + json.dumps(payload).encode())
                    try:
                        m = await asyncio.wait_for(got.get(), 0.5)
                    except TimeoutError:
                        continue
                    out: dict[str, Any] = m.to_dict()
                    return out
        raise AssertionError("no PlanControl came through")

    try:
        out = asyncio.run(main())
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    assert out["fields"]["plan_id"] == "rows" and out["fields"]["op"] == 1
    assert out["dst"] == 0x4E01


def test_the_bridge_needs_a_spec(tmp_path: Path) -> None:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "generator"))
    r = subprocess.run(
        [sys.executable, "-m", "imcgen", "net", "foxglove", "--duration", "0"],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
        check=False,
    )
    assert r.returncode == 1 and "Traceback" not in r.stderr


def rss_kib(pid: int) -> int:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    raise AssertionError("no VmRSS")


async def advertised(
    ws: Any, node: Any, msg: Any, udp: int, topic: str, seen: dict[str, Any] | None = None
) -> dict[str, Any]:
    """The channel of `topic` once advertised (sending `msg` until it is); `seen` keeps
    every channel advertised on `ws` so far, across calls."""
    seen = {} if seen is None else seen
    deadline = time.monotonic() + 40
    while topic not in seen:
        assert time.monotonic() < deadline, f"{topic} not advertised"
        node.send(msg, ("127.0.0.1", udp))
        try:
            adv = await asyncio.wait_for(next_text(ws, "advertise"), 1)
        except TimeoutError:
            continue
        seen.update({c["topic"]: dict(c) for c in adv["channels"]})
    return dict(seen[topic])


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads the RSS from /proc")
def test_a_client_that_stops_reading_neither_stalls_nor_grows_the_bridge() -> None:
    """One client subscribes and never reads while a peer sends 64 MB of messages:
    the bridge's memory stays within its per-client queue (--backlog 32) and the
    sockets' buffers, and a second client still gets every message to the last."""
    imc = packages.package(IMC_5_4_31.read_bytes(), path=IMC_5_4_31)
    proc, udp, ws_port = start_bridge("--backlog", "32")
    topic = "/imc/4e01/LogBookEntry"
    text = "x" * 16_000

    def entry(n: int) -> Any:
        return imc.from_dict({"abbrev": "LogBookEntry", "fields": {"text": f"{n} {text}"}})

    async def main() -> tuple[int, int, int, bool]:
        async with sender(imc) as node:
            url = f"ws://127.0.0.1:{ws_port}"
            # the slow client: a small receive buffer, and it never reads after subscribing
            sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
            sock.connect(("127.0.0.1", ws_port))
            slow = await websockets.connect(
                url, sock=sock, subprotocols=["foxglove.sdk.v1"], max_queue=2
            )
            fast = await websockets.connect(url, subprotocols=["foxglove.sdk.v1"], max_size=None)
            channel = await advertised(fast, node, entry(0), udp, topic)
            await take(fast, node, entry(0), udp, channel["id"], 1)
            await take(slow, node, entry(0), udp, channel["id"], 2)
            before = rss_kib(proc.pid)
            got = 0
            last = False

            async def read() -> None:
                nonlocal got, last
                while True:
                    frame = await fast.recv()
                    if isinstance(frame, bytes) and frame[0] == 1:
                        got += 1
                        if b'"text":"last"' in frame:
                            last = True
                            return

            reading = asyncio.create_task(read())
            for n in range(4000):  # 64 MB
                node.send(entry(n), ("127.0.0.1", udp))
                if n % 20 == 19:
                    await asyncio.sleep(0.005)
            done = imc.from_dict({"abbrev": "LogBookEntry", "fields": {"text": "last"}})
            for _ in range(100):
                if reading.done():
                    break
                node.send(done, ("127.0.0.1", udp))
                await asyncio.sleep(0.1)
            await asyncio.wait_for(reading, 20)
            after = rss_kib(proc.pid)
            served = proc.poll() is None
            slow.transport.abort()
            await fast.close()
            return before, after, got, last and served

    try:
        before, after, got, ok = asyncio.run(main())
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    assert ok, "the second client did not get the last message, or the bridge stopped"
    assert got > 1000  # most of the stream reached the reading client
    # what the slow client was not sent is dropped, not kept: a few dozen KiB here,
    # where an unbounded queue (--backlog 1000000) grows by some 30 MB
    assert after - before < 8 * 1024, f"the bridge grew by {after - before} KiB"


def test_a_channel_per_entity_and_the_pose_in_frame() -> None:
    """A source that sends a type from a second entity gets a channel per entity from
    then on; an EstimatedState gives a foxglove.PoseInFrame valid against its schema."""
    imc = packages.package(IMC_5_4_31.read_bytes(), path=IMC_5_4_31)
    proc, udp, ws_port = start_bridge()

    def state(ent: int) -> Any:
        m = imc.from_dict({"abbrev": "EstimatedState", "fields": {"lat": 0.7, "x": 3.0}})
        m.src_ent = ent
        return m

    async def main() -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
        async with sender(imc) as node:
            url = f"ws://127.0.0.1:{ws_port}"
            async with websockets.connect(url, subprotocols=["foxglove.sdk.v1"]) as ws:
                seen: dict[str, Any] = {}
                plain = await advertised(ws, node, state(1), udp, "/imc/4e01/EstimatedState", seen)
                split = await advertised(
                    ws, node, state(2), udp, "/imc/4e01/EstimatedState/entity2", seen
                )
                pose = await advertised(ws, node, state(2), udp, "/imc/4e01/pose", seen)
                frame = await take(ws, node, state(2), udp, pose["id"], 5)
                assert plain["topic"] != split["topic"]
                return pose, json.loads(frame[13:]), split

    try:
        pose, got, split = asyncio.run(main())
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    assert pose["schemaName"] == "foxglove.PoseInFrame" and got["frame_id"] == "world"
    assert set(got["pose"]) == {"position", "orientation"}
    assert split["schemaName"] == "imc.EstimatedState"
    jsonschema = pytest.importorskip("jsonschema")
    jsonschema.Draft202012Validator(json.loads(pose["schema"])).validate(got)
