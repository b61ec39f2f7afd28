"""Frames on a TCP connection: a varint length, then one protobuf message."""

import socket
import time

from . import cb3a_rti_pb2 as pb

PROTOCOL_VERSION = 1


class ConnectionLost(Exception):
    """The server closed the connection, or refused it (the reason is the message)."""


def encode_varint(n):
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        out.append(b | (0x80 if n else 0))
        if not n:
            return bytes(out)


class Link:
    """One connection: buffered writes, reads with a deadline, whole frames only."""

    def __init__(self, address, timeout=10.0):
        host, _, port = address.rpartition(":")
        host = host.removeprefix("tcp://")
        self.sock = socket.create_connection((host, int(port)), timeout=timeout)
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.inbox = bytearray()
        self.outbox = bytearray()

    def write(self, msg):
        body = msg.SerializeToString()
        self.outbox += encode_varint(len(body)) + body

    def flush(self):
        if self.outbox:
            self.sock.sendall(bytes(self.outbox))
            self.outbox.clear()

    def _frame(self):
        """A complete ServerFrame from the buffer, or None."""
        n = shift = 0
        for i, b in enumerate(self.inbox):
            n |= (b & 0x7F) << shift
            shift += 7
            if not b & 0x80:
                start = i + 1
                if len(self.inbox) < start + n:
                    return None
                frame = pb.ServerFrame()
                frame.ParseFromString(bytes(self.inbox[start:start + n]))
                del self.inbox[:start + n]
                return frame
            if shift > 63:
                raise ConnectionLost("bad frame length from the server")
        return None

    def read(self, timeout):
        """The next ServerFrame, waiting at most ``timeout`` seconds (None if none came)."""
        deadline = time.monotonic() + max(timeout, 0.0)
        while True:
            frame = self._frame()
            if frame is not None:
                return frame
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            self.sock.settimeout(left)
            try:
                chunk = self.sock.recv(256 * 1024)
            except socket.timeout:
                return None
            if not chunk:
                raise ConnectionLost("closed by the RTI")
            self.inbox += chunk

    def close(self):
        try:
            self.flush()
        finally:
            self.sock.close()


def handshake(link, name, secret=""):
    hello = pb.ClientFrame(hello=pb.Hello(protocol_version=PROTOCOL_VERSION, client_name=name, secret=secret))
    link.write(hello)
    link.flush()
    frame = link.read(10.0)
    if frame is None:
        raise ConnectionLost("no Welcome within 10 s")
    kind = frame.WhichOneof("body")
    if kind == "refused":
        raise ConnectionLost("refused: " + frame.refused.reason)
    if kind != "welcome" or frame.welcome.protocol_version != PROTOCOL_VERSION:
        raise ConnectionLost("unexpected first frame from the RTI: %s" % kind)
    return frame.welcome.server_name
