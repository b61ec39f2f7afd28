"""The committed cb3a_rti_pb2.py describes the project's current rti/proto/cb3a_rti.proto."""

import ast
import os
import subprocess
import sys
import tempfile
import unittest

from cb3a_client import cb3a_rti_pb2

from support import REPO


class GeneratedCodeTest(unittest.TestCase):
    def test_generated_module_matches_the_schema(self):
        try:
            import grpc_tools  # noqa: F401
        except ImportError:
            if os.environ.get("CI") == "true":
                raise
            self.skipTest("grpcio-tools not installed")
        proto_dir = os.path.join(REPO, "rti", "proto")
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([sys.executable, "-m", "grpc_tools.protoc", "-I", proto_dir, "--python_out=" + out,
                            os.path.join(proto_dir, "cb3a_rti.proto")], check=True)
            with open(os.path.join(out, "cb3a_rti_pb2.py"), encoding="utf-8") as f:
                fresh = f.read()
        start = fresh.index("AddSerializedFile(") + len("AddSerializedFile(")
        # Compared as serialized descriptors: the same schema, whatever protoc version wrote it.
        fresh_bytes = ast.literal_eval(fresh[start:fresh.index(")\n", start)])
        self.assertEqual(cb3a_rti_pb2.DESCRIPTOR.serialized_pb, fresh_bytes,
                         "cb3a_client/cb3a_rti_pb2.py is stale: run clients/python/regen.sh")


if __name__ == "__main__":
    unittest.main()
