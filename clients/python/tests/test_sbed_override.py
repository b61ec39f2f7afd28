"""A Python operator aborts the GeoSurv II mission: every CB3A component runs as its own
`cb3a federate` process, this test joins their federation as one more federate, sends
an `OperatorOverride` (Abort) interaction once the aircraft is surveying, and the Rust
SBED takes its abort transition to emergency recovery."""

import os
import subprocess
import tempfile
import time
import unittest

from cb3a_client import Federate, encoding as e

from support import REPO, Rti, cb3a_bin

MISSION = os.path.join(REPO, "federations", "geosurv2", "mission.toml")
COMPONENTS = ["gcs", "sbed", "planner", "autopilot", "recovery", "gps", "detector", "aircraft"]
ABORT = 1  # OverrideCommandEnum.Abort in federations/uavsim/UAVSim.xml (HLAoctet)


def read(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return f.read()


def wait_until(cond, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        got = cond()
        if got:
            return got
        time.sleep(0.05)
    raise AssertionError("timed out after %s s waiting for %s" % (timeout, what))


class SbedOverrideTest(unittest.TestCase):
    def test_an_operator_abort_from_python_sends_the_sbed_to_emergency_recovery(self):
        binary = cb3a_bin()
        rti = Rti()
        self.addCleanup(rti.stop)
        logs = tempfile.TemporaryDirectory()
        self.addCleanup(logs.cleanup)
        procs = []
        for name in COMPONENTS:
            out = open(os.path.join(logs.name, name + ".out"), "w")
            self.addCleanup(out.close)
            procs.append(subprocess.Popen([binary, "federate", name, "--scenario", MISSION, "--rti", rti.address],
                                          stdout=out, stderr=subprocess.STDOUT))
        for p in procs:
            self.addCleanup(p.wait, 10)
            self.addCleanup(p.kill)
        sbed_log = os.path.join(logs.name, "sbed.out")

        op = Federate.connect(rti.address)
        self.addCleanup(op.close)
        federations = wait_until(op.list_federation_executions, 60, "the mission's federation")
        (federation,) = federations
        op.join_federation_execution("python-operator", "operator", federation)
        override = op.interaction_class("OperatorOverride")
        command = op.parameter(override, "Command")
        op.publish_interaction_class(override)

        wait_until(lambda: "FlySurvey" in read(sbed_log), 120,
                   "the SBED to start surveying")
        self.assertNotIn("EmergencyRecovery", read(sbed_log))
        # Not time-regulating: a receive-order interaction, delivered at the SBED's next grant.
        op.send_interaction(override, {command: e.HLAoctet.encode(ABORT)})
        op.flush()
        log = wait_until(lambda: "EmergencyRecovery" in read(sbed_log) and read(sbed_log), 60,
                         "the SBED's abort transition")
        line = next(l for l in log.splitlines() if "EmergencyRecovery" in l)
        self.assertIn("operatorOverride", line)


if __name__ == "__main__":
    unittest.main()
