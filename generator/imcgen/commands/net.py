"""`imcgen net`: talk to IMC systems on the network from a console.

A thin shell over ``imc.net`` (the generated package's module): ``listen`` prints
or records what arrives, ``peers`` shows who is out there, ``send`` sends messages
from JSON. Each runs a node that announces itself and sends Heartbeat as DUNE
expects, so vehicles send it their messages.
"""

from __future__ import annotations

import argparse
import asyncio
import importlib
import json
import logging
import os
import re
import socket
import sys
import time
import zlib
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

from imcgen import report
from imcgen.tools.netpkg import chosen, net_module
from imcgen.tools.packages import PackageError

#: the CCU range of IMC system ids; a node's default id is in it
CCU_IDS = range(0x4000, 0x8000)


def default_id() -> int:
    """0x4000 plus a number from the host name and process id (0x4000..0x7FFF)."""
    key = f"{socket.gethostname()}-{os.getpid()}".encode()
    return CCU_IDS.start + zlib.crc32(key) % len(CCU_IDS)


def default_name() -> str:
    host = re.sub(r"[^0-9A-Za-z-]", "-", socket.gethostname().split(".")[0]) or "host"
    return f"imcgen-{host}-{os.getpid()}"


def _int(text: str) -> int:
    return int(text, 0)


def _ports(text: str) -> list[int]:
    """'30100-30104' or '30100,30102' -> the ports."""
    out: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        out += range(int(lo), int(hi or lo) + 1)
    return out


def _address(text: str) -> tuple[str, int] | None:
    """HOST:PORT, or None if the text is not one."""
    host, sep, port = text.rpartition(":")
    if sep and host and port.isdigit():
        return host, int(port)
    return None


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.description = (
        "Talk to IMC systems (DUNE vehicles, Neptus consoles) over UDP and TCP. Each action "
        "runs a node that announces itself (Announce every 10 s to multicast 224.0.75.69 and "
        "to broadcast 255.255.255.255, ports 30100-30104), sends Heartbeat once a second "
        "to every system it heard within 30 s (DUNE sends its messages only to those), and "
        "keeps a table of the systems it hears."
    )
    p.epilog = (
        "The spec: --spec, else IMC 5.4.31, the LSTS spec shipped with imcgen. Its package: "
        "the installed imc when it lays out every message of the spec the same way (wire "
        "fingerprints) and has imc.net, else a pure-Python package generated once into a "
        "cache folder keyed by the spec's MD5 ($IMCGEN_CACHE_DIR/packages, else "
        "~/.cache/imcgen/packages). The spec must define Announce and "
        "Heartbeat (LSTS's IMC 5.4.x does; spec/IMC.xml, the autonomy messages, does not). "
        "Exit status: 0 done, 1 an error (one line on stderr), 2 bad arguments, "
        "130 interrupted."
    )
    common = argparse.ArgumentParser(add_help=False)
    g = common.add_argument_group("node")
    g.add_argument(
        "--spec",
        type=Path,
        help="the IMC.xml (or IMC.xml.gz) to speak (default: IMC 5.4.31, shipped with imcgen)",
    )
    g.add_argument(
        "-q",
        "--quiet",
        action="store_true",
        help="no notes on stderr (the node's ports, the spec), only warnings and errors "
        "(default: off)",
    )
    g.add_argument(
        "--id",
        type=_int,
        help="this node's IMC system id, e.g. 0x4001 (default: 0x4000 plus a number from "
        "the host name and process id)",
    )
    g.add_argument("--name", help="this node's system name (default: imcgen-HOST-PID)")
    g.add_argument(
        "--port",
        type=int,
        default=6001,
        help="UDP port to listen on, or the first free one of the ten from it; 0: any free "
        "port (default: 6001, as Neptus; DUNE listens on 6002)",
    )
    g.add_argument("--host", default="0.0.0.0", help="address to bind (default: all)")
    g.add_argument(
        "--tcp-port",
        type=int,
        help="also serve TCP on this port (0: any free port) and announce it as imc+tcp "
        "(default: no TCP server)",
    )
    g.add_argument(
        "--byte-order",
        choices=("little", "big"),
        default="little",
        help="byte order of what this node sends, little or big (either is read; default: little)",
    )
    g.add_argument(
        "--announce-period",
        type=float,
        default=10.0,
        help="seconds between Announces (default: 10; 0: none, the node still hears others')",
    )
    g.add_argument(
        "--heartbeat-period",
        type=float,
        default=1.0,
        help="seconds between Heartbeats (default: 1; 0: none)",
    )
    g.add_argument(
        "--multicast-group",
        default="224.0.75.69",
        help="multicast group Announces go to and are heard on ('': none; default 224.0.75.69)",
    )
    g.add_argument(
        "--broadcast",
        action="append",
        metavar="ADDRESS",
        help="broadcast address of Announces, repeatable (default 255.255.255.255)",
    )
    g.add_argument(
        "--no-broadcast",
        action="store_true",
        help="send no Announce to broadcast (default: off)",
    )
    g.add_argument(
        "--discovery-ports",
        type=_ports,
        default=[30100, 30101, 30102, 30103, 30104],
        help="ports of Announces, e.g. 30100-30104 (the default); the node listens on the "
        "first free one",
    )
    g.add_argument("--multicast-ttl", type=int, default=1, help="multicast TTL (default 1)")
    g.add_argument(
        "--multicast-interface",
        help="address of the interface for multicast (default: the system's choice)",
    )
    g.add_argument(
        "--destination",
        action="append",
        type=lambda t: _address(t) or _bad_address(t),
        default=[],
        metavar="HOST:PORT",
        help="a static destination that gets Heartbeats even unannounced, repeatable "
        "(default: none)",
    )
    g.add_argument(
        "-v", "--verbose", action="count", default=0, help="log more (-vv: debug; default: off)"
    )

    sub = p.add_subparsers(dest="net_command", metavar="ACTION", required=True)

    listen = sub.add_parser(
        "listen",
        parents=[common],
        help="print every message received as a canonical JSON line, or record them",
        description="Print each message received (over UDP, and TCP with --tcp or "
        "--tcp-port) as one canonical JSON line on stdout, or with --record write them to "
        "an LSF log. Filters: --message, --system.",
    )
    listen.add_argument(
        "--message",
        action="append",
        default=[],
        metavar="ABBREV",
        help="only messages of this type, repeatable or comma separated (default: all)",
    )
    listen.add_argument(
        "--system",
        action="append",
        default=[],
        metavar="NAME|ID",
        help="only messages from this system (name as announced, or id), repeatable (default: all)",
    )
    listen.add_argument(
        "--record",
        type=Path,
        metavar="FOLDER",
        help="write the packets received, as received, to an LSF log in FOLDER "
        "(Data.lsf.gz and the spec's IMC.xml.gz) instead of printing them (default: print)",
    )
    listen.add_argument(
        "--count", type=int, help="stop after this many messages (default: no limit)"
    )
    listen.add_argument(
        "--duration", type=float, help="stop after this many seconds (default: no limit)"
    )
    listen.add_argument(
        "--tcp",
        action="append",
        default=[],
        metavar="HOST:PORT",
        type=lambda t: _address(t) or _bad_address(t),
        help="also connect to a TCP server (DUNE's is on port 7001) and listen there, "
        "repeatable (default: none)",
    )
    listen.set_defaults(_net=_listen)

    from imcgen.commands import fxbridge as fxbridge_cmd

    fxbridge_cmd.add_arguments(sub, common, fxbridge_cmd.run)

    peers = sub.add_parser(
        "peers",
        parents=[common],
        help="show the systems heard, refreshed live",
        description="Show the systems this node hears (from their Announces and messages): "
        "id, name, type, seconds since last heard, address and services. The table is "
        "redrawn every second until interrupted, or printed once with --once.",
    )
    peers.add_argument(
        "--once",
        action="store_true",
        help="listen --wait seconds, print the table and exit (default: redraw until ^C)",
    )
    peers.add_argument(
        "--wait",
        type=float,
        help="seconds to listen before --once prints (default: one announce period and 1 s)",
    )
    peers.add_argument(
        "--all", action="store_true", help="also systems not heard for 30 s (default: off)"
    )
    peers.set_defaults(_net=_peers)

    send = sub.add_parser(
        "send",
        parents=[common],
        help="send messages given as canonical JSON to a system",
        description="Send messages given in canonical JSON (one object, or one per line) "
        "to a system, by name or id once it has announced itself, or to HOST:PORT. "
        "Header values left out take this node's (timestamp now, src its id, dst the "
        "system's). Each message sent is printed as a canonical JSON line.",
    )
    send.add_argument(
        "message",
        metavar="JSON",
        help='the message, e.g. \'{"abbrev":"Abort"}\'; @FILE reads a file, - stdin',
    )
    send.add_argument("--to", required=True, metavar="NAME|ID|HOST:PORT", help="where to send it")
    send.add_argument(
        "--tcp",
        action="store_true",
        help="send over TCP (to the system's imc+tcp service, or to HOST:PORT; default: UDP)",
    )
    send.add_argument(
        "--wait",
        type=float,
        default=15.0,
        help="seconds to wait for the system to announce itself (default 15)",
    )
    send.set_defaults(_net=_send)


def _bad_address(text: str) -> tuple[str, int]:
    raise argparse.ArgumentTypeError(f"{text!r} is not HOST:PORT")


class _Context:
    """The package, its ``imc.net`` and the node the arguments ask for."""

    def __init__(self, args: argparse.Namespace) -> None:
        self.args = args
        self.chosen = chosen(args.spec)
        self.pkg: ModuleType = self.chosen.module
        if args.spec is None:
            report.note(f"speaking {self.chosen.spec} (--spec for another)")
        self.net: ModuleType = net_module(self.pkg)
        try:
            self.net.check_spec()
        except self.net.SpecUnsupported as e:
            raise PackageError(str(e)) from None

    def node(self) -> Any:
        a = self.args
        broadcast = [] if a.no_broadcast else (a.broadcast or ["255.255.255.255"])
        return self.net.Node(
            default_id() if a.id is None else a.id,
            a.name or default_name(),
            host=a.host,
            port=a.port,
            tcp_port=a.tcp_port,
            byte_order=a.byte_order,
            announce_period=a.announce_period if a.announce_period > 0 else None,
            heartbeat_period=a.heartbeat_period if a.heartbeat_period > 0 else None,
            multicast_group=a.multicast_group or None,
            broadcast=broadcast,
            discovery_ports=a.discovery_ports,
            multicast_ttl=a.multicast_ttl,
            multicast_interface=a.multicast_interface,
            destinations=a.destination,
        )


def _json_line(msg: Any) -> str:
    text: str = msg.to_json()  # the canonical JSON text
    return text


def _say(node: Any) -> None:
    where = f"UDP port {node.port}" + (f", TCP port {node.tcp_port}" if node.tcp_port else "")
    report.note(
        f"node {node.name} ({node.system_id:#06x}) on {where}; discovery port {node.discovery_port}"
    )


async def _run_for(duration: float | None, done: asyncio.Event) -> None:
    if duration is None:
        await done.wait()
    else:
        try:
            await asyncio.wait_for(done.wait(), duration)
        except TimeoutError:
            pass


# -- listen


class _Recorder:
    """Writes the packets received, as they arrived, to an LSF log folder
    (``Data.lsf.gz``, and ``IMC.xml.gz`` when the spec file is known) with
    ``imc.lsf.LogWriter``."""

    def __init__(self, folder: Path, pkg: ModuleType, xml: bytes) -> None:
        try:
            lsf = importlib.import_module(pkg.__name__ + ".lsf")
        except ModuleNotFoundError:
            raise PackageError(
                "this imc package has no imc.lsf to record with: pass --spec IMC.xml"
            ) from None
        try:
            folder.mkdir(parents=True, exist_ok=True)
            self.writer: Any = lsf.LogWriter(folder, folder=True, spec=xml)
        except OSError as e:
            raise PackageError(f"cannot write the log {folder}: {e.strerror}") from None
        self.count = 0

    def write(self, data: bytes) -> None:
        self.writer.write(data)
        self.count += 1

    def close(self) -> None:
        self.writer.close()


async def _listen(ctx: _Context) -> int:
    a = ctx.args
    types = [t for item in a.message for t in item.split(",") if t]
    systems: list[int | str] = []
    for s in a.system:
        try:
            systems.append(int(s, 0))
        except ValueError:
            systems.append(s)
    for t in types:
        ctx.net.message_class(t)  # an unknown abbrev is an error before anything starts
    recorder = _Recorder(a.record, ctx.pkg, ctx.chosen.xml) if a.record else None
    done = asyncio.Event()
    count = 0

    def on_message(msg: Any, rec: Any) -> None:
        nonlocal count
        if a.count is not None and count >= a.count:
            return
        if recorder is not None:
            recorder.write(rec.data)
        else:
            sys.stdout.write(_json_line(msg) + "\n")
            sys.stdout.flush()
        count += 1
        if a.count is not None and count >= a.count:
            done.set()

    try:
        async with ctx.node() as node:
            _say(node)
            node.subscribe(*types, src=systems or None, callback=on_message)
            for host, port in a.tcp:
                await node.connect_tcp(host, port)
            await _run_for(a.duration, done)
            bad = node.stats.bad_total
            if bad:
                kinds = ", ".join(f"{k} {n}" for k, n in sorted(node.stats.bad.items()))
                report.warn(f"{bad} packet(s) did not decode: {kinds}")
    finally:
        if recorder is not None:
            recorder.close()
    if a.record:
        report.note(f"recorded {count} message(s) in {a.record}")
    return 0


# -- peers


def _type_name(pkg: ModuleType, value: int | None) -> str:
    if value is None:
        return "?"
    enum = getattr(pkg, "SystemType", None)
    try:
        return str(enum(value).name) if enum is not None else str(value)
    except ValueError:
        return str(value)


def peers_table(pkg: ModuleType, peers: list[Any], now: float | None = None) -> str:
    """The table ``imcgen net peers`` prints."""
    now = time.monotonic() if now is None else now
    rows = [("ID", "NAME", "TYPE", "HEARD", "ADDRESS", "SERVICES")]
    for p in peers:
        address = f"{p.address[0]}:{p.address[1]}" if p.address else "-"
        rows.append(
            (
                f"{p.id:#06x}",
                p.name or "?",
                _type_name(pkg, p.type),
                f"{p.age(now):.1f}s",
                address,
                p.services or "-",
            )
        )
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]) - 1)]
    lines = [
        "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=False)) + "  " + r[-1] for r in rows
    ]
    return "\n".join(line.rstrip() for line in lines) + "\n"


async def _peers(ctx: _Context) -> int:
    a = ctx.args
    async with ctx.node() as node:
        _say(node)
        if a.once:
            wait = a.wait if a.wait is not None else a.announce_period + 1.0
            await asyncio.sleep(wait)
            sys.stdout.write(peers_table(ctx.pkg, node.peers(include_stale=a.all)))
            return 0
        tty = sys.stdout.isatty()
        last = ""
        while True:
            table = peers_table(ctx.pkg, node.peers(include_stale=a.all))
            if tty:
                sys.stdout.write("\x1b[H\x1b[J" + table)
            elif table.splitlines()[1:] and _names(table) != _names(last):
                sys.stdout.write(table + "\n")
            sys.stdout.flush()
            last = table
            await asyncio.sleep(1.0)


def _names(table: str) -> list[str]:
    return [line.split()[:2][-1] for line in table.splitlines()[1:] if line.strip()]


# -- send


def _read_messages(ctx: _Context, text: str) -> list[Any]:
    if text == "-":
        text = sys.stdin.read()
    elif text.startswith("@"):
        try:
            text = Path(text[1:]).read_text(encoding="utf-8")
        except OSError as e:
            raise PackageError(f"cannot read {text[1:]}: {e.strerror}") from None
    items: list[Any] = []
    try:
        items = [json.loads(text)]
    except json.JSONDecodeError:
        try:
            items = [json.loads(line) for line in text.splitlines() if line.strip()]
        except json.JSONDecodeError as e:
            raise PackageError(f"the message is not JSON: {e}") from None
    if not items:
        raise PackageError("no message given")
    out = []
    for item in items:
        try:
            out.append(ctx.pkg.from_dict(item))
        except ctx.pkg.IMCError as e:
            raise PackageError(f"not a message of {ctx.pkg.SPEC_NAME}: {e}") from None
    return out


async def _send(ctx: _Context) -> int:
    a = ctx.args
    messages = _read_messages(ctx, a.message)
    address = _address(a.to)
    key: int | str | None = None
    if address is None:
        try:
            key = int(a.to, 0)
        except ValueError:
            key = a.to
    async with ctx.node() as node:
        _say(node)
        target: Any = address
        if key is not None:
            try:
                target = await node.wait_peer(key, a.wait)
            except TimeoutError:
                raise PackageError(
                    f"no system {a.to!r} announced itself within {a.wait:g} s (systems "
                    "announce every 10 s to multicast and broadcast: is it on this network?)"
                ) from None
        for msg in messages:
            if a.tcp:
                data = await node.send_tcp(msg, target)
            else:
                data = node.send(msg, target)
            sys.stdout.write(_json_line(ctx.pkg.decode(data)) + "\n")
        sys.stdout.flush()
        await asyncio.sleep(0.05)  # let the datagrams leave before the socket closes
    return 0


def run(args: argparse.Namespace) -> int:
    level = logging.WARNING - 10 * min(args.verbose, 2)
    logging.basicConfig(level=level, format="imcgen net: %(message)s")
    action: Callable[[_Context], Any] = args._net
    try:
        ctx = _Context(args)
    except PackageError as e:
        print(f"imcgen net: error: {e}", file=sys.stderr)
        return 1
    try:
        return int(asyncio.run(action(ctx)))
    except (PackageError, ctx.net.NetError, OSError) as e:
        print(f"imcgen net: error: {e}", file=sys.stderr)
        return 1
