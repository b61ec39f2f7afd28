import unittest

from cb3a_client import encoding as e


class EncodingTest(unittest.TestCase):
    def test_fixed_record_aligns_each_field_and_adds_nothing_after_the_last(self):
        # The layout of the Rust codec's documented example (fom/src/codec/mod.rs).
        rec = e.FixedRecord("Sample", [("a", e.HLAoctet), ("b", e.HLAinteger32BE), ("c", e.HLAfloat64BE)])
        data = rec.encode({"a": 1, "b": 2, "c": 1.0})
        self.assertEqual(data, bytes([1, 0, 0, 0, 0, 0, 0, 2, 0x3F, 0xF0, 0, 0, 0, 0, 0, 0]))
        self.assertEqual(rec.decode(data), ({"a": 1, "b": 2, "c": 1.0}, 16))
        self.assertEqual(rec.octet_boundary, 8)

    def test_basic_types_are_big_or_little_endian_as_named(self):
        self.assertEqual(e.HLAinteger16BE.encode(-2), b"\xff\xfe")
        self.assertEqual(e.HLAinteger32LE.encode(1), b"\x01\x00\x00\x00")
        self.assertEqual(e.HLAfloat64BE.encode(45.0), bytes.fromhex("4046800000000000"))
        self.assertEqual(e.HLAinteger64BE.decode(b"\x00" * 7 + b"\x05"), (5, 8))

    def test_strings_and_booleans(self):
        self.assertEqual(e.HLAASCIIstring.encode("ok"), b"\x00\x00\x00\x02ok")
        self.assertEqual(e.HLAunicodeString.encode("h\u00e9"), bytes.fromhex("00000002006800e9"))
        self.assertEqual(e.HLAunicodeString.decode(e.HLAunicodeString.encode("h\u00e9")), ("h\u00e9", 8))
        self.assertEqual(e.HLAboolean.encode(True), b"\x00\x00\x00\x01")
        with self.assertRaises(ValueError):
            e.HLAboolean.decode(b"\x00\x00\x00\x02")
        with self.assertRaises(ValueError):
            e.HLAASCIIstring.decode(b"\x00\x00\x00\x09ab")


if __name__ == "__main__":
    unittest.main()
