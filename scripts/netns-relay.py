#!/usr/bin/env python3
"""A TCP relay that injects link faults, for scripts/netns-mission.sh (this kernel has no
netem). Standard library only.

    netns-relay.py LISTEN_HOST:PORT TARGET_HOST:PORT [--latency MS] [--latency-for S]
                   [--bandwidth BYTES_PER_S] [--partition START_S:LENGTH_S]

--latency delays every chunk by MS in each direction (order kept); with --latency-for, only
the chunks read in the first S seconds after the relay starts (a slow start, then full
speed: the start race without a slow mission); --bandwidth caps each
direction of each connection; --partition holds all traffic (both directions, every
connection) from START_S after the relay starts for LENGTH_S, then lets it through: the
TCP connections stay open, as in a network partition that heals.
"""

import argparse
import asyncio
import time


def hostport(s):
    host, _, port = s.rpartition(":")
    return host, int(port)


async def pump(reader, writer, args, start):
    latency = args.latency / 1000.0
    queue = asyncio.Queue()

    async def deliver():
        while True:
            due, data = await queue.get()
            if data is None:
                break
            now = time.monotonic()
            if due > now:
                await asyncio.sleep(due - now)
            if args.partition:
                p0, plen = args.partition
                held_until = start + p0 + plen
                if start + p0 <= time.monotonic() < held_until:
                    await asyncio.sleep(held_until - time.monotonic())
            if args.bandwidth:
                await asyncio.sleep(len(data) / args.bandwidth)
            writer.write(data)
            await writer.drain()
        writer.close()

    task = asyncio.ensure_future(deliver())
    try:
        while True:
            data = await reader.read(64 * 1024)
            if not data:
                break
            now = time.monotonic()
            slow = not args.latency_for or now - start < args.latency_for
            await queue.put((now + (latency if slow else 0.0), data))
    finally:
        await queue.put((0, None))
        await task


async def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("listen", type=hostport)
    ap.add_argument("target", type=hostport)
    ap.add_argument("--latency", type=float, default=0.0)
    ap.add_argument("--latency-for", type=float, default=0.0)
    ap.add_argument("--bandwidth", type=float, default=0.0)
    ap.add_argument("--partition", type=lambda s: tuple(float(x) for x in s.split(":")), default=None)
    args = ap.parse_args()
    start = time.monotonic()

    async def handle(client_r, client_w):
        try:
            server_r, server_w = await asyncio.open_connection(*args.target)
        except OSError:
            client_w.close()
            return
        for sock in (client_w, server_w):
            s = sock.get_extra_info("socket")
            if s is not None:
                import socket
                s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        await asyncio.gather(pump(client_r, server_w, args, start), pump(server_r, client_w, args, start),
                             return_exceptions=True)

    server = await asyncio.start_server(handle, *args.listen)
    print("relaying", args.listen, "->", args.target, flush=True)
    async with server:
        await server.serve_forever()


if __name__ == "__main__":
    asyncio.run(main())
