"""IEEE 1516.2 encodings of the basic data types and of fixed records.

Each type is an object with ``encode(value) -> bytes``, ``decode(data, offset=0) ->
(value, next offset)`` and ``octet_boundary`` (its alignment). A fixed record puts each
field on its own boundary, counted from the start of the record, with nothing after the
last field, as the RTI's Rust codec does.
"""

import struct


class Basic:
    def __init__(self, name, fmt, boundary):
        self.name, self._fmt, self.octet_boundary = name, struct.Struct(fmt), boundary

    def encode(self, value):
        return self._fmt.pack(value)

    def decode(self, data, offset=0):
        (v,) = self._fmt.unpack_from(data, offset)
        return v, offset + self._fmt.size


HLAoctet = Basic("HLAoctet", ">B", 1)
HLAinteger16BE, HLAinteger16LE = Basic("HLAinteger16BE", ">h", 2), Basic("HLAinteger16LE", "<h", 2)
HLAinteger32BE, HLAinteger32LE = Basic("HLAinteger32BE", ">i", 4), Basic("HLAinteger32LE", "<i", 4)
HLAinteger64BE, HLAinteger64LE = Basic("HLAinteger64BE", ">q", 8), Basic("HLAinteger64LE", "<q", 8)
HLAfloat32BE, HLAfloat32LE = Basic("HLAfloat32BE", ">f", 4), Basic("HLAfloat32LE", "<f", 4)
HLAfloat64BE, HLAfloat64LE = Basic("HLAfloat64BE", ">d", 8), Basic("HLAfloat64LE", "<d", 8)
HLAoctetPairBE, HLAoctetPairLE = Basic("HLAoctetPairBE", ">H", 2), Basic("HLAoctetPairLE", "<H", 2)


class _Boolean:
    """HLAboolean: an HLAinteger32BE enumeration, HLAfalse = 0, HLAtrue = 1."""

    name, octet_boundary = "HLAboolean", 4

    def encode(self, value):
        return HLAinteger32BE.encode(1 if value else 0)

    def decode(self, data, offset=0):
        v, offset = HLAinteger32BE.decode(data, offset)
        if v not in (0, 1):
            raise ValueError("HLAboolean %d at offset %d is neither 0 nor 1" % (v, offset - 4))
        return v == 1, offset


class _Strings:
    """HLAASCIIstring / HLAunicodeString: an HLAinteger32BE element count, then the
    elements (octets, or UTF-16BE code units)."""

    def __init__(self, name, codec, unit):
        self.name, self._codec, self._unit, self.octet_boundary = name, codec, unit, 4

    def encode(self, value):
        data = value.encode(self._codec)
        return HLAinteger32BE.encode(len(data) // self._unit) + data

    def decode(self, data, offset=0):
        n, offset = HLAinteger32BE.decode(data, offset)
        end = offset + n * self._unit
        if n < 0 or end > len(data):
            raise ValueError("%s of %d elements overruns %d bytes" % (self.name, n, len(data)))
        return bytes(data[offset:end]).decode(self._codec), end


HLAboolean = _Boolean()
HLAASCIIstring = _Strings("HLAASCIIstring", "ascii", 1)
HLAunicodeString = _Strings("HLAunicodeString", "utf-16-be", 2)


def _pad(offset, boundary):
    return (-offset) % boundary


class FixedRecord:
    """``FixedRecord("GPSENSOR", [("Latitude", HLAfloat64BE), ...])``; values are dicts."""

    def __init__(self, name, fields):
        self.name, self.fields = name, list(fields)
        self.octet_boundary = max((t.octet_boundary for _, t in self.fields), default=1)

    def encode(self, value):
        out = bytearray()
        for field, typ in self.fields:
            if field not in value:
                raise KeyError("%s.%s missing" % (self.name, field))
            out += bytes(_pad(len(out), typ.octet_boundary))
            out += typ.encode(value[field])
        return bytes(out)

    def decode(self, data, offset=0):
        start, out = offset, {}
        for field, typ in self.fields:
            offset += _pad(offset - start, typ.octet_boundary)
            out[field], offset = typ.decode(data, offset)
        return out, offset
