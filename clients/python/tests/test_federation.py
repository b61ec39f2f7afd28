"""Two Python federates through `cb3a rti`: declarations, objects, interactions, time
management and the shared secret."""

import os
import unittest

from cb3a_client import Federate, RtiError, encoding as e

from support import HERE, Rti

FOM = os.path.join(HERE, "fixtures", "demo.xml")
POSITION = e.FixedRecord("Position", [("Valid", e.HLAoctet), ("Altitude", e.HLAinteger32BE),
                                      ("Latitude", e.HLAfloat64BE)])


class FederationTest(unittest.TestCase):
    def setUp(self):
        self.rti = Rti()
        self.addCleanup(self.rti.stop)
        self.a = Federate.connect(self.rti.address)
        self.addCleanup(self.a.close)
        self.a.create_federation_execution("py", fom_files=[FOM])
        self.a.join_federation_execution("a", "test", "py")
        self.b = Federate.connect(self.rti.address)
        self.addCleanup(self.b.close)
        self.b.join_federation_execution("b", "test", "py")

    def handles(self, fed):
        vehicle = fed.object_class("Vehicle")
        ping = fed.interaction_class("Ping")
        return (vehicle, fed.attribute(vehicle, "Position"), fed.attribute(vehicle, "Callsign"), ping,
                fed.parameter(ping, "Text"))

    def test_objects_and_interactions_flow_with_their_encodings(self):
        vehicle, position, callsign, ping, text = self.handles(self.a)
        self.a.publish_object_class(vehicle, [position, callsign])
        self.a.publish_interaction_class(ping)
        self.b.subscribe_object_class(vehicle, [position, callsign])
        self.b.subscribe_interaction_class(ping)
        obj = self.a.register_object_instance(vehicle, name="UAV-1")
        found, _ = self.b.wait_for(lambda c: c.kind == "discover_object_instance")
        self.assertEqual((found.object, found.name, found.object_class), (obj, "UAV-1", vehicle))
        pos = {"Valid": 1, "Altitude": 120, "Latitude": 45.3876}
        self.a.update_attribute_values(obj, {position: POSITION.encode(pos),
                                             callsign: e.HLAunicodeString.encode("Geo")})
        self.a.send_interaction(ping, {text: e.HLAASCIIstring.encode("hello")})
        self.a.flush()
        reflect, _ = self.b.wait_for(lambda c: c.kind == "reflect_attribute_values")
        self.assertEqual(POSITION.decode(reflect.values[position])[0], pos)
        self.assertEqual(e.HLAunicodeString.decode(reflect.values[callsign])[0], "Geo")
        self.assertEqual(reflect.order, "RECEIVE")
        got, _ = self.b.wait_for(lambda c: c.kind == "receive_interaction")
        self.assertEqual((got.interaction_class, e.HLAASCIIstring.decode(got.parameters[text])[0]),
                         (ping, "hello"))

    def test_a_registered_name_cannot_be_taken_twice(self):
        vehicle, position, _, _, _ = self.handles(self.a)
        self.a.publish_object_class(vehicle, [position])
        self.b.publish_object_class(vehicle, [position])
        self.a.register_object_instance(vehicle, name="only-one")
        with self.assertRaises(RtiError):
            self.b.register_object_instance(vehicle, name="only-one")

    def test_time_stamped_updates_arrive_in_order_before_the_grant(self):
        vehicle, position, _, _, _ = self.handles(self.a)
        self.a.publish_object_class(vehicle, [position])
        self.b.subscribe_object_class(vehicle, [position])
        obj = self.a.register_object_instance(vehicle)
        self.a.enable_time_regulation(1000)
        self.b.enable_time_constrained()
        for t, alt in [(3000, 3), (2000, 2)]:
            self.a.update_attribute_values(obj, {position: POSITION.encode({"Valid": 1, "Altitude": alt,
                                                                            "Latitude": 0.0})}, time=t)
        self.a.flush()
        # b cannot pass a's time + lookahead until a advances.
        self.b.time_advance_request(5000)
        self.a.time_advance_request(10_000)
        granted, before = self.b.wait_for(lambda c: c.kind == "time_advance_grant")
        self.assertEqual(granted.time, 5000)
        reflects = [c for c in before if c.kind == "reflect_attribute_values"]
        self.assertEqual([(c.time, c.order) for c in reflects], [(2000, "TIMESTAMP"), (3000, "TIMESTAMP")])
        self.assertEqual([POSITION.decode(c.values[position])[0]["Altitude"] for c in reflects], [2, 3])

    def test_errors_carry_the_hla_exception_name(self):
        with self.assertRaises(RtiError) as err:
            self.a.object_class("NoSuchClass")
        self.assertEqual(err.exception.name, "NameNotFound")


class SecretTest(unittest.TestCase):
    def test_the_secret_admits_and_its_absence_refuses(self):
        with Rti("--secret", "py-secret") as rti:
            with self.assertRaises(Exception) as err:
                Federate.connect(rti.address, secret="")
            self.assertIn("requires a shared secret", str(err.exception))
            with Federate.connect(rti.address, secret="py-secret") as fed:
                self.assertEqual(fed.list_federation_executions(), {})


if __name__ == "__main__":
    unittest.main()
