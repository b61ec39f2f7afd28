#!/bin/sh
# Regenerates cb3a_client/cb3a_rti_pb2.py from the project's own schema,
# rti/proto/cb3a_rti.proto, with grpcio-tools' protoc (pip install grpcio-tools).
# tests/test_generated.py fails when the committed file is out of date.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
python3 -m grpc_tools.protoc -I "$here/../../rti/proto" --python_out="$here/cb3a_client" "$here/../../rti/proto/cb3a_rti.proto"
