"""`imcgen net foxglove`: a live Foxglove bridge (the thin layer over
``imcgen.tools.fxbridge``): an ``imc.net`` node whose every received message is
published on a Foxglove WebSocket server, with the MCAP export's channels and schemas.

imcgen net foxglove --spec IMC.xml [--ws-host 127.0.0.1] [--ws-port 8765] [--allow-send]
                    [--duration S] [node options]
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
        "(/imc/<src>/<Abbrev>, JSON Schema, canonical JSON), with LocationFix, "
        "FrameTransform and Log beside them. With --allow-send, a client's messages on "
        "/imc/send/<system> go out as IMC to that system.",
    )
    q.add_argument("--ws-host", default="127.0.0.1", help="address to serve (127.0.0.1)")
    q.add_argument("--ws-port", type=int, default=8765, help="port to serve (8765; 0: any)")
    q.add_argument(
        "--allow-send",
        action="store_true",
        help="let Foxglove clients send messages (on /imc/send/<system>); off by default",
    )
    q.add_argument("--duration", type=float, help="stop after this many seconds")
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
    try:
        bridge = fxbridge.Bridge(
            lay, ctx.pkg, host=a.ws_host, port=a.ws_port, allow_send=a.allow_send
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
                + (" (clients may send)" if a.allow_send else ""),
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
