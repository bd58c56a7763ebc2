"""`imcgen net foxglove`: a live Foxglove bridge (the thin layer over
``imcgen.tools.fxbridge``): an ``imc.net`` node whose every received message is
published on a Foxglove WebSocket server, with the MCAP export's channels and schemas.

imcgen net foxglove --spec IMC.xml [--ws-host 127.0.0.1] [--ws-port 8765] [--allow-send]
                    [--backlog N] [--duration S] [node options]
"""

from __future__ import annotations

import argparse
import asyncio
import sys
from pathlib import Path
from typing import Any


def add_arguments(sub: Any, common: argparse.ArgumentParser, action: Any) -> None:
    q = sub.add_parser(
        "foxglove",
        parents=[common],
        help="publish every message received on a Foxglove WebSocket server (foxglove-sdk)",
        description="Run a node and a Foxglove WebSocket server: every message the node "
        "receives is published on a channel per message type and source system "
        "(/imc/<src>/<Abbrev>, and per entity where a source sends it from several), "
        "JSON Schema, canonical JSON, with LocationFix, FrameTransform, PoseInFrame and "
        "Log beside them. With --allow-send, a client's messages on "
        "/imc/send/<system> go out as IMC to that system.",
    )
    q.add_argument("--ws-host", default="127.0.0.1", help="address to serve (default: 127.0.0.1)")
    q.add_argument(
        "--ws-port", type=int, default=8765, help="port to serve (default: 8765; 0: any)"
    )
    q.add_argument(
        "--allow-send",
        action="store_true",
        help="let Foxglove clients send messages (on /imc/send/<system>); off by default",
    )
    q.add_argument(
        "--backlog",
        type=int,
        default=1024,
        help="messages queued for each client (foxglove-sdk drops the oldest for a client "
        "that reads too slowly; default: 1024)",
    )
    q.add_argument(
        "--duration", type=float, help="stop after this many seconds (default: serve until Ctrl-C)"
    )
    q.set_defaults(_net=action)


async def run(ctx: Any) -> int:
    from imcgen.codegen.layout import Layout
    from imcgen.spec.loader import load
    from imcgen.tools import fxbridge

    a = ctx.args
    if a.spec is None:
        print("imcgen net: error: foxglove needs --spec (the channels' schemas)", file=sys.stderr)
        return 1
    lay = Layout(load(Path(a.spec)))
    if a.backlog < 1:
        print("imcgen net: error: --backlog must be at least 1", file=sys.stderr)
        return 1
    try:
        bridge = fxbridge.Bridge(
            lay,
            ctx.pkg,
            host=a.ws_host,
            port=a.ws_port,
            allow_send=a.allow_send,
            backlog=a.backlog,
        )
    except fxbridge.BridgeError as e:
        print(f"imcgen net: error: {e}", file=sys.stderr)
        return 1
    try:
        async with ctx.node() as node:
            bridge.attach(node, asyncio.get_running_loop())
            print(
                f"imcgen net: node {node.name} ({node.system_id:#06x}) on UDP port {node.port}; "
                f"Foxglove on ws://{a.ws_host}:{bridge.port}"
                + (" (clients may send)" if a.allow_send else "")
                + f"; {a.backlog} messages queued a client, the oldest dropped past that "
                "(foxglove-sdk does not count them)",
                file=sys.stderr,
                flush=True,
            )
            if a.duration is None:
                await asyncio.Event().wait()
            else:
                await asyncio.sleep(a.duration)
    finally:
        bridge.stop()
        s = bridge.stats
        refused = ", ".join(f"{k} {n}" for k, n in sorted(s.refused.items()))
        print(
            f"imcgen net: published {s.published} message(s), sent {s.sent}"
            + (f", refused {refused}" if refused else ""),
            file=sys.stderr,
        )
    return 0
