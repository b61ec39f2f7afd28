#!/usr/bin/env python3
"""A GPS-sensor federate for the cb3a RTI, written from docs/protocol.md alone.

Standard library only: the few protobuf messages it needs are encoded and decoded by
hand (varints and length-delimited fields), to show that the wire protocol is small
enough to implement without generated bindings.

Usage: gps_federate.py ADDR FEDERATION FOM_XML COUNT
  ADDR        tcp://HOST:PORT or HOST:PORT of `cb3a rti`
  FEDERATION  federation execution to create (if missing) and join
  FOM_XML     path of the UAVSim FOM module (federations/uavsim/UAVSim.xml)
  COUNT       how many GPSENSOR updates to send

Update i carries Latitude = 45.0 + i*0.001, Longitude = -75.0 - i*0.002 and
Altitude = 100.0 + i, each HLAfloat64BE. Exits 0 after resigning; on any error reply,
protocol surprise or timeout it prints what happened to stderr and exits 1.
"""

import socket
import struct
import sys

PROTOCOL_VERSION = 1
# Every wait on the socket ends after this many seconds: a stuck RTI fails the run
# instead of hanging it.
TIMEOUT_S = 10.0

# Wire types of the protobuf encoding.
VARINT = 0
I64 = 1
LEN = 2
I32 = 5

# Field numbers of ClientFrame.body (rti/proto/cb3a_rti.proto).
CF_ID = 1
CF_HELLO = 2
CF_CREATE = 10
CF_JOIN = 13
CF_RESIGN = 14
CF_PUBLISH_OBJECT = 20
CF_REGISTER_OBJECT = 31
CF_UPDATE = 32
CF_GET_OBJECT_CLASS_HANDLE = 40
CF_GET_ATTRIBUTE_HANDLE = 42

# ServerFrame.body and Response.result.
SF_WELCOME, SF_REFUSED, SF_RESPONSE, SF_CALLBACK = 1, 2, 3, 4
R_ID, R_ERROR, R_DONE = 1, 2, 3
R_FEDERATE, R_OBJECT, R_OBJECT_CLASS, R_ATTRIBUTE = 5, 6, 7, 8

RESIGN_DELETE_OBJECTS = 1


class FederateError(Exception):
    """Anything that ends the run with a non-zero exit."""


class HlaError(FederateError):
    """An `Error` the RTI answered with."""

    def __init__(self, service, fields):
        self.service = service
        self.name = text(fields, 1)
        self.message = text(fields, 2)
        # `message` is complete and already names the exception.
        super().__init__(f"{service}: {self.message or self.name}")


# ---------- encoding ----------


def varint(n):
    if n < 0:
        raise FederateError(f"varint of negative {n}: use zig-zag (sint64) or 10-byte two's complement")
    out = bytearray()
    while True:
        low = n & 0x7F
        n >>= 7
        if n:
            out.append(low | 0x80)
        else:
            out.append(low)
            return bytes(out)


def key(field, wire_type):
    return varint((field << 3) | wire_type)


def uint_field(field, n):
    """A scalar field. proto3 omits zero scalars, except inside a oneof, whose member is
    present whenever it is set: use `oneof_uint` there."""
    return key(field, VARINT) + varint(n) if n else b""


def oneof_uint(field, n):
    return key(field, VARINT) + varint(n)


def len_field(field, data):
    if isinstance(data, str):
        data = data.encode("utf-8")
    return key(field, LEN) + varint(len(data)) + data


def packed_uints(field, values):
    """proto3 packs repeated scalars: one length-delimited field of concatenated varints."""
    if not values:
        return b""
    return len_field(field, b"".join(varint(v) for v in values))


def client_frame(request_id, body):
    """ClientFrame bytes with its varint length prefix; `body` is the encoded oneof member."""
    msg = uint_field(CF_ID, request_id) + body
    return varint(len(msg)) + msg


# ---------- decoding ----------


def read_varint(buf, pos, where):
    n = shift = 0
    for _ in range(10):
        if pos >= len(buf):
            raise FederateError(f"truncated varint in {where}")
        b = buf[pos]
        pos += 1
        n |= (b & 0x7F) << shift
        shift += 7
        if not b & 0x80:
            return n, pos
    raise FederateError(f"varint longer than 10 bytes in {where}")


def parse(buf, where):
    """Decodes one message into {field: [values]}: ints for varints, bytes otherwise."""
    fields = {}
    pos = 0
    while pos < len(buf):
        tag, pos = read_varint(buf, pos, where)
        field, wire_type = tag >> 3, tag & 7
        if wire_type == VARINT:
            value, pos = read_varint(buf, pos, where)
        elif wire_type == LEN:
            size, pos = read_varint(buf, pos, where)
            if pos + size > len(buf):
                raise FederateError(f"field {field} of {where} runs past the end")
            value, pos = bytes(buf[pos : pos + size]), pos + size
        elif wire_type in (I64, I32):
            size = 8 if wire_type == I64 else 4
            if pos + size > len(buf):
                raise FederateError(f"field {field} of {where} runs past the end")
            value, pos = bytes(buf[pos : pos + size]), pos + size
        else:
            raise FederateError(f"unsupported wire type {wire_type} (field {field}) in {where}")
        fields.setdefault(field, []).append(value)
    return fields


def text(fields, field):
    """The last occurrence wins, as protobuf specifies for non-repeated fields."""
    values = fields.get(field)
    return values[-1].decode("utf-8", "replace") if values else ""


# ---------- connection ----------


class Rti:
    """One connection: framing, correlation ids and the request/response rule."""

    def __init__(self, address):
        host_port = address[len("tcp://") :] if address.startswith("tcp://") else address
        host, sep, port = host_port.rpartition(":")
        if not sep or not port.isdigit():
            raise FederateError(f"address {address!r}: expected tcp://HOST:PORT")
        self.sock = socket.create_connection((host, int(port)), timeout=TIMEOUT_S)
        # The server sets TCP_NODELAY; the protocol asks clients to do the same.
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.stream = self.sock.makefile("rb")
        self.next_id = 1

    def read_exact(self, n, where):
        data = self.stream.read(n)
        if data is None or len(data) < n:
            raise FederateError(f"connection closed by the RTI while reading {where}")
        return data

    def read_frame(self):
        n = shift = 0
        for _ in range(10):
            b = self.read_exact(1, "a frame length")[0]
            n |= (b & 0x7F) << shift
            shift += 7
            if not b & 0x80:
                return parse(self.read_exact(n, "a frame body"), "ServerFrame")
        raise FederateError("frame length prefix longer than 10 bytes")

    def handshake(self, client_name):
        hello = uint_field(1, PROTOCOL_VERSION) + len_field(2, client_name)
        self.sock.sendall(client_frame(0, len_field(CF_HELLO, hello)))
        frame = self.read_frame()
        if SF_REFUSED in frame:
            raise FederateError(f"refused: {text(parse(frame[SF_REFUSED][-1], 'Refused'), 1)}")
        if SF_WELCOME not in frame:
            raise FederateError(f"expected Welcome, got ServerFrame fields {sorted(frame)}")
        welcome = parse(frame[SF_WELCOME][-1], "Welcome")
        version = welcome.get(1, [0])[-1]
        if version != PROTOCOL_VERSION:
            raise FederateError(f"server speaks protocol version {version}, this client {PROTOCOL_VERSION}")
        return text(welcome, 2)

    def call(self, service, body):
        """Sends one request with a fresh id and returns (result field, value) of its Response.

        Callbacks may arrive before the response (the RTI sends those a request causes
        first); this federate subscribes to nothing, so it skips them. A Response with id 0
        reports a failed pipelined update: it may come before this request's own response,
        which is still read (so the stream stays in step) before the error is raised."""
        request_id = self.next_id
        self.next_id += 1
        self.sock.sendall(client_frame(request_id, body))
        pipelined_error = None
        while True:
            frame = self.read_frame()
            if SF_CALLBACK in frame:
                continue
            if SF_RESPONSE not in frame:
                raise FederateError(f"{service}: expected Response, got ServerFrame fields {sorted(frame)}")
            response = parse(frame[SF_RESPONSE][-1], "Response")
            got_id = response.get(R_ID, [0])[-1]
            if got_id == 0 and R_ERROR in response:
                # Keep reading: this request's own response still follows.
                if pipelined_error is None:
                    error = parse(response[R_ERROR][-1], "Error")
                    pipelined_error = HlaError("an earlier pipelined update", error)
                continue
            if got_id != request_id:
                raise FederateError(f"{service}: response id {got_id}, expected {request_id}")
            if pipelined_error is not None:
                raise pipelined_error
            if R_ERROR in response:
                raise HlaError(service, parse(response[R_ERROR][-1], "Error"))
            results = [f for f in response if f != R_ID]
            if len(results) != 1:
                raise FederateError(f"{service}: response carries result fields {results}")
            return results[0], response[results[0]][-1]

    def call_for(self, service, body, result_field):
        field, value = self.call(service, body)
        if field != result_field:
            raise FederateError(f"{service}: result field {field}, expected {result_field}")
        return value

    def send_pipelined(self, body):
        # id 0: no response on success, so nothing to wait for here.
        self.sock.sendall(client_frame(0, body))

    def close(self):
        self.stream.close()
        self.sock.close()


# ---------- the federate ----------


def hla_float64_be(value):
    return struct.pack(">d", value)


def run(address, federation, fom_path, count):
    with open(fom_path, encoding="utf-8") as f:
        fom_text = f.read()
    rti = Rti(address)
    try:
        server = rti.handshake("gps_federate.py")
        print(f"connected to {server}")

        module = len_field(1, "UAVSim.xml") + len_field(2, fom_text)
        create = len_field(1, federation) + len_field(2, module)
        try:
            rti.call_for("create_federation_execution", len_field(CF_CREATE, create), R_DONE)
        except HlaError as err:
            if err.name != "FederationExecutionAlreadyExists":
                raise
        join = len_field(1, "pygps") + len_field(2, "GpsSensor") + len_field(3, federation)
        federate = rti.call_for("join_federation_execution", len_field(CF_JOIN, join), R_FEDERATE)
        print(f"joined {federation} as federate {federate}")

        cls = rti.call_for(
            "get_object_class_handle",
            len_field(CF_GET_OBJECT_CLASS_HANDLE, "HLAobjectRoot.GPSENSOR"),
            R_OBJECT_CLASS,
        )
        names = ["Latitude", "Longitude", "Altitude"]
        handles = {}
        for name in names:
            lookup = uint_field(1, cls) + len_field(2, name)
            handles[name] = rti.call_for(
                "get_attribute_handle", len_field(CF_GET_ATTRIBUTE_HANDLE, lookup), R_ATTRIBUTE
            )
        print(f"GPSENSOR = {cls}, attributes {handles}")

        declare = uint_field(1, cls) + packed_uints(2, [handles[n] for n in names])
        rti.call_for("publish_object_class_attributes", len_field(CF_PUBLISH_OBJECT, declare), R_DONE)
        register = uint_field(1, cls)
        obj = rti.call_for("register_object_instance", len_field(CF_REGISTER_OBJECT, register), R_OBJECT)
        print(f"registered object {obj}")

        for i in range(count):
            values = {
                "Latitude": 45.0 + i * 0.001,
                "Longitude": -75.0 - i * 0.002,
                "Altitude": 100.0 + i,
            }
            update = uint_field(1, obj)
            for name in names:
                pair = uint_field(1, handles[name]) + len_field(2, hla_float64_be(values[name]))
                update += len_field(2, pair)
            update += len_field(3, f"gps {i}")
            rti.send_pipelined(len_field(CF_UPDATE, update))
        print(f"sent {count} updates")

        # Requests are applied in order, so a failed update is reported before this answer.
        resign = uint_field(1, RESIGN_DELETE_OBJECTS)
        rti.call_for("resign_federation_execution", len_field(CF_RESIGN, resign), R_DONE)
        print("resigned")
    finally:
        rti.close()


def main(argv):
    if len(argv) != 5:
        print("usage: gps_federate.py ADDR FEDERATION FOM_XML COUNT", file=sys.stderr)
        return 2
    address, federation, fom_path, count_text = argv[1:]
    if not count_text.isdigit():
        print(f"COUNT {count_text!r}: expected a non-negative integer", file=sys.stderr)
        return 2
    try:
        run(address, federation, fom_path, int(count_text))
    except (FederateError, OSError) as err:
        print(f"gps_federate: {err}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
