"""Starts `cb3a rti` (the binary named by CB3A_BIN) for a test and stops it afterwards."""

import os
import subprocess
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", "..", ".."))


def cb3a_bin():
    path = os.environ.get("CB3A_BIN")
    if not path:
        if os.environ.get("CI") == "true":
            raise RuntimeError("CB3A_BIN is not set: the cb3a binary is needed under CI")
        raise unittest.SkipTest("CB3A_BIN not set (tests/python_client.rs sets it)")
    return path


class Rti:
    """`cb3a rti --listen 127.0.0.1:0` with extra flags; ``address`` is HOST:PORT."""

    def __init__(self, *flags):
        self.proc = subprocess.Popen([cb3a_bin(), "rti", "--listen", "127.0.0.1:0", *flags],
                                     stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        line = self.proc.stdout.readline()
        if "tcp://" not in line:
            self.stop()
            raise RuntimeError("cb3a rti printed %r" % line)
        self.address = line.strip().rsplit("tcp://", 1)[1]

    def stop(self):
        self.proc.kill()
        self.proc.wait(timeout=10)
        self.proc.stdout.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()
