"""imc.net and `imcgen net`: discovery, UDP, TCP, bad input, the command line.

No datagram of these tests leaves the machine. Tests that announce with DUNE's
defaults (multicast 224.0.75.69 and broadcast 255.255.255.255 on ports 30100 to
30104) run inside a private network namespace each makes itself (`unshare -n`,
`unshare -rn` when not root), with only `lo` up and routes for multicast and the
broadcast address on it; the namespace goes with its last process. The tests in
this process run on 127.0.0.1 with multicast TTL 0 out of the 127.0.0.1 interface,
broadcast off and discovery ports of their own.

The nodes of the namespace tests are separate processes: this file run as a
program (``python3 tests/test_net.py node CONFIG``). UDP flow control for the
10,000-message runs: a sender keeps at most ``window`` messages unacknowledged,
and the receiver acknowledges (SessionStatus carrying its count) every 50
messages and every 0.1 s; each node also asks for a 4 MiB receive buffer.

The packages are pure Python, generated for LSTS's IMC 5.4.31 (spec/IMC.xml has
no Announce or Heartbeat: a node of it is the clear error tested here).
"""

from __future__ import annotations

import asyncio
import collections
import compileall
import importlib
import importlib.util
import json
import os
import random
import signal
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path
from types import ModuleType
from typing import Any

HERE = Path(__file__).resolve()
ROOT = HERE.parents[1]
SHARED = ROOT.parent / "shared"
SPEC_31 = SHARED / "imc" / "IMC-5.4.31.xml"
PROJECT_SPEC = ROOT / "spec" / "IMC.xml"

#: run inside the namespace before the command: lo up, multicast and broadcast on lo
NS_SETUP = (
    "ip link set lo up"
    " && ip route add 224.0.0.0/4 dev lo src 127.0.0.1"
    " && ip route add broadcast 255.255.255.255 dev lo src 127.0.0.1 table local"
)


# -- the child program (a node in its own process) -------------------------------------


def _packet(imc: ModuleType, ident: int, payload: bytes, src: int = 0x5555) -> bytes:
    """A packet built by hand (little-endian), with a right CRC."""
    header = struct.pack("<HHHdHBHB", 0xFE54, ident, len(payload), 1.0, src, 0, 0xFFFF, 0xFF)
    body = header + payload
    return body + struct.pack("<H", imc.crc16(body))


def garbage_datagrams(imc: ModuleType, rng: random.Random, good: bytes) -> list[bytes]:
    """One datagram of each kind of bad input, derived from a good packet."""
    sync = (0x54, 0xFE)
    noise = bytes(rng.choice([b for b in range(256) if b not in sync]) for _ in range(40))
    flipped = bytearray(good)
    flipped[rng.randrange(6, len(good))] ^= 0x5A
    return [
        noise[: rng.randrange(2, 40)],  # no sync number
        good[: rng.randrange(2, len(good) - 1)],  # cut short
        bytes(flipped),  # a byte changed: bad CRC (or a size too large)
        b"",  # empty
        _packet(imc, 65000, b"\x01\x02"),  # unknown message id, right CRC
        _packet(imc, imc.SessionKeepAlive.ID, b"\x01"),  # payload too short, right CRC
    ]


async def child_node(cfg: dict[str, Any]) -> dict[str, Any]:
    """A node that discovers its peer and exchanges numbered messages with it."""
    import imc
    from imc import net

    n_out = int(cfg.get("send", 0))
    n_in = int(cfg.get("expect", 0))
    window = int(cfg.get("window", 200))
    flood = bool(cfg.get("flood", False))
    use_tcp = bool(cfg.get("tcp", False))
    node = net.Node(
        cfg["id"],
        cfg["name"],
        port=0,
        byte_order=cfg.get("order", "little"),
        announce_period=cfg.get("period", 2.0),
        heartbeat_period=0.5,
        tcp_port=0 if cfg.get("server") else None,
        multicast_group=cfg.get("group", net.MULTICAST_GROUP),
        broadcast=cfg.get("broadcast", (net.BROADCAST_ADDRESS,)),
    )
    seqs: list[int] = []
    orders: collections.Counter[str] = collections.Counter()
    transports: collections.Counter[str] = collections.Counter()
    state = {"acked": 0, "acks_sent": 0}
    progress = asyncio.Event()
    result: dict[str, Any] = {"name": cfg["name"], "implementation": imc.IMPLEMENTATION}
    links: list[Any] = []

    def ack() -> None:
        peer = node.peer(cfg["peer"])
        if peer is None or not seqs:
            return
        msg = imc.SessionStatus(sessid=len(seqs))
        if use_tcp:  # over the link the peer's messages came in on
            asyncio.ensure_future(node.send_tcp(msg, peer))
        else:
            node.send(msg, peer)
        state["acks_sent"] = len(seqs)

    def on_data(msg: Any, rec: Any) -> None:
        seqs.append(msg.sessid)
        orders[rec.data[:2].hex()] += 1
        transports[rec.transport] += 1
        if len(seqs) % 50 == 0 or len(seqs) == n_in:
            ack()
        progress.set()

    def on_ack(msg: Any, rec: Any) -> None:
        state["acked"] = max(state["acked"], msg.sessid)
        progress.set()

    node.subscribe("SessionKeepAlive", callback=on_data)
    node.subscribe("SessionStatus", callback=on_ack)

    async def acker() -> None:
        while True:
            await asyncio.sleep(0.1)
            if len(seqs) != state["acks_sent"]:
                ack()

    async def wait_for(cond: Any, what: str, limit: float) -> bool:
        deadline = time.monotonic() + limit
        while not cond():
            left = deadline - time.monotonic()
            if left <= 0:
                result.setdefault("timeouts", []).append(what)
                return False
            progress.clear()
            try:
                await asyncio.wait_for(progress.wait(), min(left, 0.5))
            except TimeoutError:
                pass
        return True

    await node.start()
    result["started"] = time.time()
    result["rcvbuf"] = node.receive_buffer_granted
    result["discovery_port"] = node.discovery_port
    acking = asyncio.ensure_future(acker())
    try:
        peer = await node.wait_peer(cfg["peer"], timeout=float(cfg.get("discover_within", 20)))
        result["discovered"] = time.time()
        result["peer"] = {"id": peer.id, "name": peer.name, "services": peer.services}
        rng = random.Random(cfg.get("seed", 1))
        garbage = collections.Counter[str]()
        garbage_bytes = 0
        if use_tcp and n_out:
            link = await node.connect_tcp(*peer.tcp[0])
            links.append(link)
            stream = bytearray()
            for i in range(n_out):
                good = imc.encode(
                    imc.SessionKeepAlive(sessid=i, src=node.system_id, dst=peer.id, timestamp=1.0),
                    byte_order=node.byte_order,
                )
                junk = _stream_junk(imc, rng, good) if i % 3 == 0 else b""
                garbage_bytes += len(junk)
                stream += junk + good
            tail = bytes(66000)  # completes any candidate the junk started
            stream += tail
            garbage_bytes += len(tail)
            pos = 0
            while pos < len(stream):
                step = rng.randrange(1, 4000)
                link.write(bytes(stream[pos : pos + step]))
                pos += step
                if rng.random() < 0.2:
                    await link.drain()
            await link.drain()
            result["garbage_bytes"] = garbage_bytes
        elif n_out:
            plain = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            sent = 0
            while sent < n_out:
                while sent < n_out and sent - state["acked"] < window:
                    data = node.send(imc.SessionKeepAlive(sessid=sent), peer)
                    sent += 1
                    if flood:
                        for j, g in enumerate(garbage_datagrams(imc, rng, data)):
                            if g:
                                node.send_bytes(g, peer.udp[0])
                            else:  # asyncio's sendto drops an empty datagram: a socket
                                plain.sendto(g, peer.udp[0])
                            garbage[str(j)] += 1
                        if sent % 500 == 0:
                            node.send_bytes(rng.randbytes(60000), peer.udp[0])
                            garbage["big"] += 1
                    result.setdefault("sent_order", data[:2].hex())
                if not await wait_for(lambda s=sent: state["acked"] > s - window, "window", 20):
                    break
            result["sent"] = sent
            result["garbage"] = dict(garbage)
        await wait_for(lambda: len(seqs) >= n_in, "receive", float(cfg.get("receive_within", 60)))
        if n_out:
            await wait_for(lambda: state["acked"] >= n_out, "acked", 20)
        if cfg.get("wait_eof"):
            await wait_for(lambda: not node.links, "eof", 20)
        await asyncio.sleep(float(cfg.get("linger", 1.0)))
        for link in links:
            await link.close()
    finally:
        acking.cancel()
        result["received"] = len(seqs)
        result["distinct"] = len(set(seqs))
        result["in_range"] = all(0 <= s < n_in for s in seqs)
        result["in_order"] = seqs == sorted(seqs)
        result["orders"] = dict(orders)
        result["transports"] = dict(transports)
        result["acked"] = state["acked"]
        result["bad"] = dict(node.stats.bad)
        result["skipped_bytes"] = node.stats.skipped_bytes
        result["dropped"] = node.stats.dropped
        await node.close()
    return result


def _stream_junk(imc: ModuleType, rng: random.Random, good: bytes) -> bytes:
    """Bytes that are no packet, put before a good packet in a TCP stream."""
    sync = (0x54, 0xFE)
    kind = rng.randrange(4)
    if kind == 0:
        return bytes(rng.choice([b for b in range(256) if b not in sync]) for _ in range(30))
    if kind == 1:
        return good[: rng.randrange(2, len(good) - 1)]  # a packet cut short
    if kind == 2:
        bad = bytearray(good)
        bad[-1] ^= 0xFF  # its CRC wrong
        return bytes(bad)
    return b"\x54\xfe\x00\x00\xff\xff"  # a sync whose size is too large for a packet


def child_main(argv: list[str]) -> int:
    cfg = json.loads(argv[1])
    if argv[0] == "node":
        result = asyncio.run(asyncio.wait_for(child_node(cfg), float(cfg.get("limit", 150))))
    elif argv[0] == "sender":
        result = asyncio.run(asyncio.wait_for(child_sender(cfg), float(cfg.get("limit", 60))))
    else:
        raise SystemExit(f"unknown role {argv[0]}")
    print(json.dumps(result), flush=True)
    return 0


async def child_sender(cfg: dict[str, Any]) -> dict[str, Any]:
    """Sends numbered messages to each of the systems named, paced; returns the
    packets sent (hex) per system."""
    import imc
    from imc import net

    out: dict[str, Any] = {}
    async with net.Node(cfg["id"], cfg["name"], port=0, announce_period=1.0) as node:
        for name in cfg["to"]:
            peer = await node.wait_peer(name, timeout=60)
            sent = []
            for i in range(int(cfg["n"])):
                sent.append(node.send(imc.SessionKeepAlive(sessid=i), peer).hex())
                if i % 50 == 49:
                    await asyncio.sleep(0.02)
            out[name] = sent
        await asyncio.sleep(0.2)
    return out


if __name__ == "__main__":
    sys.exit(child_main(sys.argv[1:]))


# -- the tests ------------------------------------------------------------------------

import pytest
from imcgen.codegen.generate import generate
from imcgen.tools.packages import load as _load


@pytest.fixture(scope="session")
def pkg_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The pure-Python package of IMC 5.4.31: the folder holding imc/."""
    base = tmp_path_factory.mktemp("net31")
    generate(SPEC_31, base, ["python"])
    # compiled once here, not by each node process at once on a loaded machine
    compileall.compile_dir(base / "python", quiet=1)
    return base / "python"


@pytest.fixture(scope="session")
def imc31(pkg_dir: Path) -> ModuleType:
    return _load(pkg_dir, "imc_net31")


@pytest.fixture(scope="session")
def net31(imc31: ModuleType) -> ModuleType:
    return importlib.import_module("imc_net31.net")


def _env(pkg_dir: Path, cache: Path | None = None) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(pkg_dir), str(ROOT / "generator")])
    env["IMC_PURE"] = "1"
    if cache is not None:
        env["IMCGEN_CACHE_DIR"] = str(cache)
    return env


def _unshare() -> list[str]:
    return ["unshare", "-n"] if os.geteuid() == 0 else ["unshare", "-rn"]


@pytest.fixture(scope="session")
def netns() -> None:
    """Skips (saying why) where a private network namespace cannot be made."""
    try:
        proc = subprocess.run(
            [*_unshare(), "sh", "-c", NS_SETUP],
            check=False,
            capture_output=True,
            text=True,
            timeout=30,
        )
    except (OSError, subprocess.TimeoutExpired) as e:
        pytest.skip(f"cannot make a private network namespace: {e}")
    if proc.returncode != 0:
        pytest.skip(f"cannot make a private network namespace: {proc.stderr.strip()}")


def in_netns(script: str, env: dict[str, str], timeout: float, cwd: Path) -> str:
    """Runs a shell script inside a new network namespace; returns its stdout.
    Every process it starts is killed when it is over (they share a session)."""
    proc = subprocess.Popen(
        [*_unshare(), "sh", "-c", f"{NS_SETUP} || exit 97\n{script}"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        cwd=cwd,
        start_new_session=True,
    )
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        raise AssertionError(f"timed out after {timeout} s\n{out}\n{err}{_logs(cwd)}") from None
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    assert proc.returncode == 0, f"exit {proc.returncode}\n{out}\n{err}{_logs(cwd)}"
    return out


def _logs(folder: Path) -> str:
    """The stderr files the processes of a script left in its folder."""
    return "".join(
        f"\n--- {p.name}:\n{p.read_text()[-3000:]}" for p in sorted(folder.glob("*.err"))
    )


def _node_cmd(cfg: dict[str, Any], out: Path) -> str:
    """The shell command of a node process; ``cfg["package"]`` (a folder holding imc/)
    and ``cfg["pure"]`` choose its package and implementation."""
    arg = json.dumps(cfg).replace("'", "'\\''")
    env = ""
    if "package" in cfg:
        path = os.pathsep.join([cfg["package"], str(ROOT / "generator")])
        env = f"PYTHONPATH='{path}' IMC_PURE={'1' if cfg.get('pure', True) else '0'} "
    return f"{env}'{sys.executable}' '{HERE}' node '{arg}' > '{out}' 2> '{out}.err'"


def _pair(
    a: dict[str, Any], b: dict[str, Any], pkg_dir: Path, tmp: Path, timeout: float = 240
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Runs two nodes in one new namespace; returns their results."""
    fa, fb = tmp / "a.json", tmp / "b.json"
    script = (
        f"{_node_cmd(a, fa)} & A=$!\n{_node_cmd(b, fb)} & B=$!\n"
        "wait $A; RA=$?; wait $B; RB=$?; exit $((RA | RB))"
    )
    in_netns(script, _env(pkg_dir), timeout, tmp)
    return json.loads(fa.read_text()), json.loads(fb.read_text())


N = 10_000
LITTLE, BIG = "54fe", "fe54"


@pytest.mark.parametrize("order_a,order_b", [("little", "big"), ("big", "little")])
def test_discover_and_exchange_10000_both_ways(
    netns: None, pkg_dir: Path, tmp_path: Path, order_a: str, order_b: str
) -> None:
    """Two processes find each other through Announce (DUNE's multicast group,
    broadcast and ports) within one announce period, then each sends the other
    10,000 messages in its own byte order: none lost, none twice."""
    period = 3.0
    common = {"period": period, "send": N, "expect": N, "window": 200}
    a, b = _pair(
        {**common, "id": 0x4A01, "name": "node-a", "peer": "node-b", "order": order_a},
        {**common, "id": 0x4A02, "name": "node-b", "peer": "node-a", "order": order_b},
        pkg_dir,
        tmp_path,
    )
    last_start = max(a["started"], b["started"])
    for me, other, order in ((a, b, order_b), (b, a, order_a)):
        assert "timeouts" not in me, me
        # the later node is heard at once, the earlier one at its next Announce (0.5 s
        # is for a loaded machine's late timers)
        assert me["discovered"] - last_start <= period + 0.5, (me, other)
        assert me["peer"]["name"] == other["name"]
        assert me["peer"]["services"].startswith("imc+udp://127.0.0.1:")
        assert me["discovery_port"] in range(30100, 30105)
        assert me["received"] == N and me["distinct"] == N and me["in_range"], me
        assert me["orders"] == {LITTLE if order == "little" else BIG: N}
        assert me["bad"] == {} and me["dropped"] == 0
        assert other["acked"] == N
    assert {a["discovery_port"], b["discovery_port"]} == {30100, 30101}


def test_exchange_between_implementations(netns: None, native_dir: Path, tmp_path: Path) -> None:
    """A python-native node and a python-pure one (IMC 5.4.30) find each other and
    exchange 10,000 messages each way, in both byte orders."""
    common = {"period": 3.0, "send": N, "expect": N, "package": str(native_dir)}
    a, b = _pair(
        {**common, "id": 0x4E11, "name": "native", "peer": "pure", "pure": False, "order": "big"},
        {**common, "id": 0x4E12, "name": "pure", "peer": "native", "pure": True},
        native_dir,
        tmp_path,
    )
    assert (a["implementation"], b["implementation"]) == ("native", "pure")
    for me, order in ((a, LITTLE), (b, BIG)):
        assert "timeouts" not in me, me
        assert me["received"] == N and me["distinct"] == N and me["in_range"], me
        assert me["orders"] == {order: N} and me["bad"] == {}


def test_discovery_through_broadcast_alone(netns: None, pkg_dir: Path, tmp_path: Path) -> None:
    """With multicast off, the broadcast Announce is enough."""
    common = {"period": 2.0, "group": None, "send": 10, "expect": 10, "linger": 0.5}
    a, b = _pair(
        {**common, "id": 0x4B01, "name": "bc-a", "peer": "bc-b"},
        {**common, "id": 0x4B02, "name": "bc-b", "peer": "bc-a"},
        pkg_dir,
        tmp_path,
        timeout=60,
    )
    for me in (a, b):
        assert "timeouts" not in me, me
        assert me["received"] == 10


def test_survives_a_flood_of_garbage(netns: None, pkg_dir: Path, tmp_path: Path) -> None:
    """A peer that sends garbage, cut, corrupted and unknown datagrams between its
    good ones: every good one arrives, every bad one is counted, none is fatal."""
    n = 3000
    a, b = _pair(
        {"id": 0x4C01, "name": "victim", "peer": "flooder", "expect": n, "period": 2.0},
        {
            "id": 0x4C02,
            "name": "flooder",
            "peer": "victim",
            "send": n,
            "flood": True,
            "window": 100,
            "period": 2.0,
        },
        pkg_dir,
        tmp_path,
    )
    assert "timeouts" not in a and "timeouts" not in b, (a, b)
    assert a["received"] == n and a["distinct"] == n
    sent_bad = sum(b["garbage"].values())
    assert sent_bad == 6 * n + n // 500
    assert sum(a["bad"].values()) == sent_bad, a["bad"]
    for kind in ("truncated", "bad_crc", "unknown_message", "bad_payload"):
        assert a["bad"].get(kind, 0) >= n // 2, a["bad"]


def test_tcp_stream_with_garbage_between_packets(
    netns: None, pkg_dir: Path, tmp_path: Path
) -> None:
    """A client finds the server's imc+tcp service in its Announce and streams packets
    with garbage, cut and corrupted packets between them, in chunks of any size: the
    server gets every packet in order and skips exactly the garbage; its replies
    come back over the same connection."""
    n = 2000
    a, b = _pair(
        {
            "id": 0x4D01,
            "name": "server",
            "peer": "client",
            "server": True,
            "tcp": True,
            "expect": n,
            "wait_eof": True,
            "period": 2.0,
        },
        {
            "id": 0x4D02,
            "name": "client",
            "peer": "server",
            "tcp": True,
            "send": n,
            "period": 2.0,
            "order": "big",
        },
        pkg_dir,
        tmp_path,
    )
    assert "timeouts" not in a and "timeouts" not in b, (a, b)
    assert "imc+tcp://127.0.0.1:" in b["peer"]["services"]
    assert a["received"] == n and a["in_order"] and a["distinct"] == n
    assert a["transports"] == {"tcp": n} and a["orders"] == {BIG: n}
    assert a["skipped_bytes"] == b["garbage_bytes"]
    assert set(a["bad"]) <= {"garbage", "bad_crc", "truncated"} and a["bad"]
    assert b["acked"] == n  # the server's acknowledgements came back over TCP


def _imcgen_net(*args: str) -> str:
    return " ".join([f"'{sys.executable}'", "-m", "imcgen", "net", *args])


def test_cli_listen_record_peers_send(
    netns: None, pkg_dir: Path, imc31: ModuleType, tmp_path: Path
) -> None:
    """`imcgen net` in a namespace: `listen --record` writes an LSF log that reads
    back (imc.lsf) as exactly the packets sent, `listen` prints them as canonical JSON
    lines filtered by message and system, `peers --once` lists the nodes announcing,
    and `send` delivers a message from JSON to a system by name, over UDP and TCP."""
    from imcgen.tools import netpkg

    cache = tmp_path / "cache"
    # once, before the processes that use it
    os.environ["IMCGEN_CACHE_DIR"] = str(cache)  # as the processes below have it
    try:
        compileall.compile_dir(netpkg.generated(SPEC_31), quiet=1)
    finally:
        del os.environ["IMCGEN_CACHE_DIR"]
    n = 300
    spec = f"--spec '{SPEC_31}' --port 0 --announce-period 1"
    sender = json.dumps({"id": 0x4E03, "name": "sender", "to": ["rec", "printer"], "n": n})
    script = "\n".join(
        [
            _imcgen_net(
                "listen",
                spec,
                "--name rec --id 0x4e01 --message SessionKeepAlive",
                f"--count {n + 1} --duration 100 --record '{tmp_path / 'log'}' > rec.out 2> rec.err & R=$!",
            ),
            _imcgen_net(
                "listen",
                spec,
                "--name printer --id 0x4e02 --tcp-port 0",
                "--message Temperature,SessionKeepAlive --system sender --system 0x4e04",
                f"--count {n + 1} --duration 100 > print.out 2> print.err & P=$!",
            ),
            # the listeners say when their node is up; the watcher then hears both
            (
                "until grep -q 'node rec' rec.err && grep -q 'node printer' print.err;"
                " do sleep 0.1; done"
            ),
            _imcgen_net("peers", spec, "--once --wait 2.5 --name watcher > peers.out 2> peers.err"),
            f"'{sys.executable}' '{HERE}' sender '{sender}' > sender.json 2> sender.err",
            _imcgen_net(
                "send",
                spec,
                "--name cli --id 0x4e04 --to rec",
                """'{"abbrev":"SessionKeepAlive","fields":{"sessid":4242}}' > send.out 2> send.err""",
            ),
            _imcgen_net(
                "send",
                spec,
                "--name cli --id 0x4e04 --to printer --tcp",
                """'{"abbrev":"SessionKeepAlive","fields":{"sessid":4343}}' > tcp.out 2> tcp.err""",
            ),
            "wait $R && wait $P",
        ]
    )
    in_netns(script, _env(pkg_dir, cache), 180, tmp_path)
    sent = json.loads((tmp_path / "sender.json").read_text())
    lsf = importlib.import_module("imc_net31.lsf")
    with lsf.open(tmp_path / "log") as log:
        recorded = [p.data for p in log.packets()]
        assert log.stats.skipped == []
    assert log.spec_path is not None and log.spec_path.name == "IMC.xml.gz"
    assert [p.hex() for p in recorded[:n]] == sent["rec"]
    (cli_sent,) = (tmp_path / "send.out").read_text().splitlines()
    assert len(recorded) == n + 1
    assert json.loads(cli_sent) == imc31.decode(recorded[n]).to_dict()
    assert json.loads(cli_sent)["fields"] == {"sessid": 4242}
    printed = (tmp_path / "print.out").read_text().splitlines()
    (tcp_sent,) = (tmp_path / "tcp.out").read_text().splitlines()
    assert json.loads(printed.pop()) == json.loads(tcp_sent)  # over TCP, as sent
    assert json.loads(tcp_sent)["fields"] == {"sessid": 4343}
    assert printed == [imc31.decode(bytes.fromhex(h)).to_json() for h in sent["printer"]]
    peers = (tmp_path / "peers.out").read_text()
    assert peers.splitlines()[0].split() == ["ID", "NAME", "TYPE", "HEARD", "ADDRESS", "SERVICES"]
    rows = {line.split()[1]: line.split() for line in peers.splitlines()[1:]}
    assert rows["rec"][0] == "0x4e01" and rows["rec"][2] == "CCU"
    assert rows["printer"][0] == "0x4e02"
    assert rows["rec"][-1].startswith("imc+udp://127.0.0.1:")


def test_cli_spec_without_announce_is_a_clear_error(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "imcgen", "net", "listen", "--spec", str(PROJECT_SPEC)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
        env=_env(tmp_path, tmp_path / "cache"),
    )
    assert proc.returncode == 1
    assert "error: imc.net needs the messages Announce and Heartbeat" in proc.stderr
    assert "does not define Announce and Heartbeat" in proc.stderr
    assert "Traceback" not in proc.stderr


@pytest.mark.parametrize(
    "args,expected",
    [
        (["send", "{}", "--to", "x", "--spec", str(SPEC_31)], "not a message of IMC"),
        (["send", "not json", "--to", "x", "--spec", str(SPEC_31)], "not JSON"),
        (["listen", "--spec", "/nonexistent/IMC.xml"], "/nonexistent/IMC.xml: no such spec file"),
        (["listen", "--message", "NoSuchThing", "--spec", str(SPEC_31)], "no message 'NoSuch"),
    ],
)
def test_cli_bad_input_is_a_clear_error(
    args: list[str], expected: str, pkg_dir: Path, tmp_path: Path
) -> None:
    """Errors found before any socket is opened."""
    proc = subprocess.run(
        [sys.executable, "-m", "imcgen", "net", *args],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
        env=_env(pkg_dir, tmp_path / "cache"),
    )
    assert proc.returncode == 1, proc.stderr
    assert expected in proc.stderr and "Traceback" not in proc.stderr, proc.stderr


def test_spec_without_announce_is_a_clear_error(tmp_path: Path) -> None:
    generate(PROJECT_SPEC, tmp_path, ["python"])
    _load(tmp_path / "python", "imc_net_project")
    net = importlib.import_module("imc_net_project.net")
    with pytest.raises(net.SpecUnsupported, match="does not define Announce and Heartbeat"):
        net.check_spec()
    with pytest.raises(net.SpecUnsupported):
        net.Node(0x4001, "x")


def test_parse_services(net31: ModuleType) -> None:
    services = (
        "imc+udp://10.0.0.5:6002/;dune://0.0.0.0/uid/1294925553839635/;"
        "imc+tcp://10.0.0.5:7001/;http://10.0.0.5/dune/;imc+udp://127.0.0.1:6002/;imc+udp://bad"
    )
    assert net31.parse_services(services) == [
        ("imc+udp", "10.0.0.5", 6002),
        ("imc+tcp", "10.0.0.5", 7001),
        ("imc+udp", "127.0.0.1", 6002),
    ]
    peer = net31.Peer(1, services=services, address=("127.0.0.1", 40000))
    assert peer.udp == [("127.0.0.1", 6002), ("10.0.0.5", 6002)]
    assert peer.tcp == [("10.0.0.5", 7001)]


def _free_udp_ports(count: int) -> list[int]:
    import socket as s

    socks = [s.socket(s.AF_INET, s.SOCK_DGRAM) for _ in range(count)]
    for sock in socks:
        sock.bind(("127.0.0.1", 0))
    ports = [sock.getsockname()[1] for sock in socks]
    for sock in socks:
        sock.close()
    return ports


def _local(net: ModuleType, ports: list[int], **kw: Any) -> Any:
    """A node that keeps to this host: bound to 127.0.0.1, multicast TTL 0 out of the
    127.0.0.1 interface, no broadcast, discovery ports of its own."""
    return net.Node(
        host="127.0.0.1",
        port=0,
        multicast_ttl=0,
        multicast_interface="127.0.0.1",
        broadcast=None,
        discovery_ports=ports,
        **kw,
    )


def _native_plugin() -> ModuleType:
    path = ROOT / "conformance" / "backends" / "python_native.py"
    spec = importlib.util.spec_from_file_location("net_python_native_plugin", path)
    assert spec and spec.loader
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="session")
def native_dir() -> Path:
    """The package of IMC 5.4.30 with its compiled module, built as
    tests/test_python_native.py builds it (into the conformance testee's cache)."""
    plugin = _native_plugin()
    spec = SHARED / "imc" / "IMC-5.4.30.xml"
    log = lambda m: print(m, file=sys.stderr)
    # unoptimised unless the optimised build is there (test_python_native.native_build)
    return Path(plugin.build(spec, plugin.cache_dir(spec), log, optimized=False))


@pytest.fixture(params=["pure", "native"])
def impl(request: pytest.FixtureRequest) -> tuple[ModuleType, ModuleType]:
    """(imc, imc.net) of python-pure (IMC 5.4.31) or python-native (IMC 5.4.30)."""
    if request.param == "pure":
        return request.getfixturevalue("imc31"), request.getfixturevalue("net31")
    folder = request.getfixturevalue("native_dir")
    # under the name tests/test_python_native.py gives this build: a compiled module is
    # initialised once per process, so one build has one package name
    imc = _load(folder, "imcn_lsts30")
    assert imc.IMPLEMENTATION == "native"
    return imc, importlib.import_module("imcn_lsts30.net")


def test_node_in_process(impl: tuple[ModuleType, ModuleType], caplog: Any) -> None:
    """Two nodes on 127.0.0.1: discovery within one announce period, the peer table,
    subscriptions by type and source (async iterator and callback), header values
    filled in without touching the message, both byte orders, TCP both ways, bad
    packets counted and logged, clear errors for unknown peers and messages."""
    imc, net = impl
    ports = _free_udp_ports(2)
    period = 1.0

    async def main() -> None:
        a = _local(net, ports, system_id=0x4F01, name="a", tcp_port=0, announce_period=period)
        b = _local(
            net,
            ports,
            system_id=0x4F02,
            name="b",
            byte_order="big",
            announce_period=period,
            heartbeat_period=0.2,
        )
        async with a, b:
            started = time.monotonic()
            pb = await a.wait_peer("b", timeout=period + 0.5)
            pa = await b.wait_peer(0x4F01, timeout=period + 0.5)
            pa = await b.wait_peer("a", timeout=period + 0.5)
            assert time.monotonic() - started <= period + 0.5
            assert {a.discovery_port, b.discovery_port} == set(ports)
            assert pb.id == 0x4F02 and pb.name == "b" and pb.type == 0
            assert pb.udp == [("127.0.0.1", b.port)] and pb.tcp == []
            assert pa.tcp == [("127.0.0.1", a.tcp_port)]
            assert [p.name for p in a.peers()] == ["b"]
            assert a.peer(0x4F02) is pb and a.peer("b") is pb and a.peer("zz") is None

            from_b = a.subscribe("SessionKeepAlive", src="b")
            from_other = a.subscribe(imc.SessionKeepAlive, src=0x1234)
            everything: list[str] = []
            a.subscribe(callback=lambda m, r: everything.append(m.ABBREV))
            msg = imc.SessionKeepAlive(sessid=7)
            data = b.send(msg, "a")
            assert msg.src == 0xFFFF and msg.timestamp == -1.0  # left as it was
            rec = await from_b.get(timeout=5)
            assert rec.data == data and data[:2] == b"\xfe\x54"  # big-endian, as b writes
            assert rec.transport == "udp" and rec.address == ("127.0.0.1", b.port)
            assert rec.message.src == 0x4F02 and rec.message.dst == 0x4F01
            assert rec.message.sessid == 7 and rec.message.timestamp > 0
            b.send(imc.Temperature(value=1.5), pa)  # another type: not for from_b
            b.send(imc.SessionKeepAlive(sessid=8, src=0x1234), ("127.0.0.1", a.port))
            assert (await from_other.get(timeout=5)).message.sessid == 8
            with pytest.raises(TimeoutError):
                await from_b.get(timeout=0.3)
            assert "Temperature" in everything and "Heartbeat" in everything

            # little-endian out of a, over TCP to b through a's server and back
            got_b = b.subscribe("SessionKeepAlive")
            await b.send_tcp(imc.SessionKeepAlive(sessid=9), "a")
            rec = await from_b.get(timeout=5)
            assert rec.transport == "tcp" and rec.message.sessid == 9
            data = await a.send_tcp(imc.SessionKeepAlive(sessid=10), "b")
            assert data[:2] == b"\x54\xfe"
            rec = await got_b.get(timeout=5)
            assert rec.transport == "tcp" and rec.data == data

            async def first(sub: Any) -> Any:
                async for m in sub:
                    return m
                return None

            task = asyncio.ensure_future(first(from_b))
            b.send(imc.SessionKeepAlive(sessid=11), "a")
            assert (await asyncio.wait_for(task, 5)).sessid == 11
            from_b.close()
            assert await first(from_b) is None  # a closed subscription ends its iteration

            # bad datagrams are counted, never fatal
            before = a.stats.bad_total
            good = a.subscribe("SessionKeepAlive")
            for bad in (b"\x00", data[:-1], data[:-2] + b"\x00\x00", bytes(100)):
                b.send_bytes(bad, ("127.0.0.1", a.port))
            b.send(imc.SessionKeepAlive(sessid=12), "a")
            assert (await good.get(timeout=5)).message.sessid == 12
            await asyncio.sleep(0.2)
            assert a.stats.bad_total == before + 4
            assert a.stats.bad["bad_crc"] >= 1 and a.stats.bad["truncated"] >= 1
            assert any("did not decode" in r.getMessage() for r in caplog.records)

            with pytest.raises(net.NetError, match="no peer 'nobody'"):
                a.send(imc.Heartbeat(), "nobody")
            with pytest.raises(net.NetError, match="has no imc\\+tcp service"):
                await a.send_tcp(imc.Heartbeat(), net.Peer(5, name="x"))
            with pytest.raises(net.NetError, match="no message 'Nope'"):
                a.subscribe("Nope")
            with pytest.raises(net.NetError, match="cannot connect"):
                await a.connect_tcp("127.0.0.1", _free_udp_ports(1)[0])
        assert a._udp is None and not a.links

    asyncio.run(asyncio.wait_for(main(), 60))


def test_announce_message_and_heartbeat_go_to_peers(net31: ModuleType, imc31: ModuleType) -> None:
    node = net31.Node(0x4001, "console", port=0, addresses=["10.1.2.3"], position=(0.7, -0.15, 3))
    msg = node.announce_message()
    assert msg.sys_name == "console" and msg.sys_type == 0 and msg.owner == 0xFFFF
    assert (msg.lat, msg.lon, msg.height) == (0.7, -0.15, 3)
    assert msg.services == "imc+udp://10.1.2.3:0/"
    with pytest.raises(net31.NetError, match="not 'little' or 'big'"):
        net31.Node(1, "x", byte_order="middle")
    with pytest.raises(net31.NetError, match="system id 65535"):
        net31.Node(0xFFFF, "x")


def test_peers_table(net31: ModuleType, imc31: ModuleType) -> None:
    from imcgen.commands.net import default_id, peers_table

    peers = [
        net31.Peer(
            0x4001,
            name="console",
            type=0,
            services="imc+udp://10.0.0.2:6001/",
            address=("10.0.0.2", 6001),
            last_heard=100.0,
        ),
        net31.Peer(0x0C01, type=2, last_heard=90.0),
    ]
    lines = peers_table(imc31, peers, now=102.5).splitlines()
    assert lines[0].split() == ["ID", "NAME", "TYPE", "HEARD", "ADDRESS", "SERVICES"]
    assert lines[1].split() == [
        "0x4001",
        "console",
        "CCU",
        "2.5s",
        "10.0.0.2:6001",
        "imc+udp://10.0.0.2:6001/",
    ]
    assert lines[2].split() == ["0x0c01", "?", "UUV", "12.5s", "-", "-"]
    assert 0x4000 <= default_id() <= 0x7FFF
