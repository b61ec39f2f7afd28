"""Python federates for the cb3a RTI.

``Federate.connect("127.0.0.1:8989")`` opens a connection (protocol of docs/protocol.md);
its methods are the RTI ambassador services, and ``encoding`` holds the IEEE 1516.2
encodings of the basic data types and fixed records that attribute values use.
"""

from . import cb3a_rti_pb2 as pb
from . import encoding
from .federate import Callback, Federate, RtiError

__all__ = ["Federate", "Callback", "RtiError", "encoding", "pb"]
