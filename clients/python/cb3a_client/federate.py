"""A federate: the RTI ambassador services over one connection, with callbacks queued
until the federate asks for them (the HLA "evoked" model)."""

import collections
import os
import time

from . import cb3a_rti_pb2 as pb
from .wire import ConnectionLost, Link, handshake

SECRET_ENV = "CB3A_RTI_SECRET"


class RtiError(Exception):
    """An error the RTI answered with: ``name`` is the HLA exception name."""

    def __init__(self, name, message):
        super().__init__("%s: %s" % (name, message))
        self.name = name


class Callback:
    """One callback: ``kind`` is the protocol's field name (``reflect_attribute_values``,
    ``time_advance_grant``, ...); the other attributes are its fields, with values and
    parameters as ``{handle: bytes}`` and ``time`` None when absent."""

    def __init__(self, kind, **fields):
        self.kind = kind
        self.__dict__.update(fields)

    def __repr__(self):
        fields = ", ".join("%s=%r" % kv for kv in sorted(self.__dict__.items()) if kv[0] != "kind")
        return "Callback(%s, %s)" % (self.kind, fields)


def _time(msg):
    return msg.time if msg.HasField("time") else None


def _values(items):
    return {hv.handle: bytes(hv.value) for hv in items}


def _callback(cb):
    kind = cb.WhichOneof("body")
    body = getattr(cb, kind)
    if kind == "reflect_attribute_values":
        return Callback(kind, object=body.object, values=_values(body.values), tag=bytes(body.tag),
                        order=pb.OrderType.Name(body.order), time=_time(body), producer=body.producer)
    if kind == "receive_interaction":
        # `class` is a Python keyword: read it with getattr.
        return Callback(kind, interaction_class=getattr(body, "class"), parameters=_values(body.parameters),
                        tag=bytes(body.tag), order=pb.OrderType.Name(body.order), time=_time(body),
                        producer=body.producer)
    if kind == "discover_object_instance":
        return Callback(kind, object=body.object, object_class=getattr(body, "class"), name=body.name,
                        producer=body.producer)
    if kind == "remove_object_instance":
        return Callback(kind, object=body.object, tag=bytes(body.tag), time=_time(body))
    if kind == "provide_attribute_value_update":
        return Callback(kind, object=body.object, attributes=list(body.attributes))
    if kind in ("synchronization_point_registration_succeeded", "synchronization_point_registration_failed"):
        return Callback(kind, label=body.label, reason=body.reason)
    if kind == "announce_synchronization_point":
        return Callback(kind, label=body.label, tag=bytes(body.tag))
    if kind == "federation_synchronized":
        return Callback(kind, label=body.label, failed=list(body.failed))
    if kind in ("object_instance_name_reservation_succeeded", "object_instance_name_reservation_failed"):
        return Callback(kind, name=body)
    # time_regulation_enabled, time_constrained_enabled, time_advance_grant: a time.
    return Callback(kind, time=body)


def _set(frame, field, value):
    """Sets the ClientFrame oneof member ``field``: a message, a scalar, or None (Empty)."""
    if value is None:
        getattr(frame, field).SetInParent()
    elif hasattr(value, "SerializeToString"):
        getattr(frame, field).CopyFrom(value)
    else:
        setattr(frame, field, value)


class Federate:
    """One connection to a cb3a RTI. Times and lookaheads are integer microseconds."""

    CALL_TIMEOUT = 60.0

    def __init__(self, link):
        self._link = link
        self._next_id = 1
        self._callbacks = collections.deque()
        self._deferred = []

    @classmethod
    def connect(cls, address, name="cb3a-client (python)", secret=None):
        """Connects to ``HOST:PORT`` (or ``tcp://HOST:PORT``). The shared secret defaults
        to the CB3A_RTI_SECRET environment variable."""
        if secret is None:
            secret = os.environ.get(SECRET_ENV, "")
        link = Link(address)
        try:
            handshake(link, name, secret)
        except Exception:
            link.close()
            raise
        return cls(link)

    def close(self):
        self._link.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # ---- transport ----

    def _file(self, frame):
        kind = frame.WhichOneof("body")
        if kind == "callback":
            self._callbacks.append(_callback(frame.callback))
            return None
        if kind == "response":
            if frame.response.id == 0:
                # A pipelined request failed: reported by the next call.
                err = frame.response.error
                self._deferred.append(RtiError(err.name, err.message))
                return None
            return frame.response
        raise ConnectionLost("unexpected %s frame from the RTI" % kind)

    def _raise_deferred(self):
        if self._deferred:
            raise self._deferred.pop(0)

    def call(self, field, value=None):
        """Sends one request and waits for its response; callbacks arriving first queue."""
        self._raise_deferred()
        rid = self._next_id
        self._next_id += 1
        frame = pb.ClientFrame(id=rid)
        _set(frame, field, value)
        self._link.write(frame)
        self._link.flush()
        deadline = time.monotonic() + self.CALL_TIMEOUT
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise RtiError("RTIinternalError", "no response to %s within %s s" % (field, self.CALL_TIMEOUT))
            got = self._link.read(min(left, 1.0))
            resp = got and self._file(got)
            if resp is not None and resp.id == rid:
                result = resp.WhichOneof("result")
                if result == "error":
                    raise RtiError(resp.error.name, resp.error.message)
                return getattr(resp, result)

    def cast(self, field, value):
        """A pipelined request (id 0): buffered, answered only if it fails."""
        self._raise_deferred()
        frame = pb.ClientFrame(id=0)
        _set(frame, field, value)
        self._link.write(frame)

    def flush(self):
        self._link.flush()

    def callbacks(self, wait=0.0):
        """Every callback received so far, waiting up to ``wait`` seconds for the first."""
        self._link.flush()
        deadline = time.monotonic() + wait
        while True:
            got = self._link.read(0.0)
            while got is not None:
                self._file(got)
                got = self._link.read(0.0)
            left = deadline - time.monotonic()
            if self._callbacks or left <= 0:
                break
            got = self._link.read(left)
            if got is not None:
                self._file(got)
        self._raise_deferred()
        out = list(self._callbacks)
        self._callbacks.clear()
        return out

    def wait_for(self, predicate, timeout=10.0):
        """Evokes callbacks until one matches ``predicate``; returns it and everything that
        came before it (in order). Raises TimeoutError."""
        seen = []
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            batch = self.callbacks(min(0.1, max(deadline - time.monotonic(), 0.0)))
            for i, cb in enumerate(batch):
                seen.append(cb)
                if predicate(cb):
                    # What came after it stays queued for the next evoke, in order.
                    self._callbacks.extendleft(reversed(batch[i + 1:]))
                    return cb, seen
        raise TimeoutError("no matching callback within %s s; got %r" % (timeout, seen))

    # ---- federation management ----

    def create_federation_execution(self, name, fom_files=(), modules=()):
        """Creates ``name`` from FOM files (paths) and/or ``(name, xml text)`` modules."""
        mods = []
        for path in fom_files:
            with open(path, encoding="utf-8") as f:
                mods.append(pb.FomModule(name=os.path.basename(path), content=f.read()))
        mods += [pb.FomModule(name=n, content=c) for n, c in modules]
        self.call("create_federation_execution", pb.CreateFederationExecution(name=name, modules=mods))

    def destroy_federation_execution(self, name):
        self.call("destroy_federation_execution", pb.DestroyFederationExecution(name=name))

    def list_federation_executions(self):
        return {f.name: f.federate_count for f in self.call("list_federation_executions").federations}

    def join_federation_execution(self, federate_name, federate_type, federation):
        """Joins; returns the federate handle."""
        return self.call("join_federation_execution", pb.JoinFederationExecution(
            federate_name=federate_name, federate_type=federate_type, federation=federation))

    def resign_federation_execution(self, action="DELETE_OBJECTS"):
        self.call("resign_federation_execution", pb.ResignFederationExecution(action=action))

    def register_synchronization_point(self, label, tag=b"", federates=()):
        """An empty ``federates`` means every federate joined now."""
        self.call("register_federation_synchronization_point",
                  pb.RegisterSynchronizationPoint(label=label, tag=tag, federates=list(federates)))

    def synchronization_point_achieved(self, label, successfully=True):
        self.call("synchronization_point_achieved", pb.SynchronizationPointAchieved(label=label, successfully=successfully))

    # ---- handles ----

    def object_class(self, name):
        return self.call("get_object_class_handle", name)

    def attribute(self, object_class, name):
        return self.call("get_attribute_handle", pb.NameInClass(**{"class": object_class, "name": name}))

    def interaction_class(self, name):
        return self.call("get_interaction_class_handle", name)

    def parameter(self, interaction_class, name):
        return self.call("get_parameter_handle", pb.NameInClass(**{"class": interaction_class, "name": name}))

    # ---- declarations ----

    def publish_object_class(self, object_class, attributes):
        self.call("publish_object_class_attributes",
                  pb.ClassAttributes(**{"class": object_class, "attributes": list(attributes)}))

    def subscribe_object_class(self, object_class, attributes):
        self.call("subscribe_object_class_attributes",
                  pb.ClassAttributes(**{"class": object_class, "attributes": list(attributes)}))

    def publish_interaction_class(self, interaction_class):
        self.call("publish_interaction_class", interaction_class)

    def subscribe_interaction_class(self, interaction_class):
        self.call("subscribe_interaction_class", interaction_class)

    # ---- objects and interactions ----

    def register_object_instance(self, object_class, name=None):
        """Registers an object; a name is reserved first (the RTI requires it)."""
        if name is not None:
            self.call("reserve_object_instance_name", name)
            cb, _ = self.wait_for(lambda c: c.kind.startswith("object_instance_name_reservation") and c.name == name)
            if cb.kind.endswith("failed"):
                raise RtiError("ObjectInstanceNameInUse", "name %r is taken" % name)
        req = pb.RegisterObjectInstance(**{"class": object_class})
        if name is not None:
            req.name = name
        return self.call("register_object_instance", req)

    def update_attribute_values(self, obj, values, tag=b"", time=None):
        """Pipelined: ``values`` is ``{attribute handle: encoded bytes}``."""
        req = pb.UpdateAttributeValues(object=obj, tag=tag,
                                       values=[pb.HandleValue(handle=h, value=v) for h, v in values.items()])
        if time is not None:
            req.time = time
        self.cast("update_attribute_values", req)

    def send_interaction(self, interaction_class, parameters, tag=b"", time=None):
        """Pipelined: ``parameters`` is ``{parameter handle: encoded bytes}``."""
        req = pb.SendInteraction(**{"class": interaction_class, "tag": tag,
                                    "parameters": [pb.HandleValue(handle=h, value=v) for h, v in parameters.items()]})
        if time is not None:
            req.time = time
        self.cast("send_interaction", req)

    def delete_object_instance(self, obj, tag=b""):
        self.call("delete_object_instance", pb.DeleteObjectInstance(object=obj, tag=tag))

    # ---- time management ----

    def enable_time_regulation(self, lookahead):
        """Returns once the RTI has enabled it (the callback is consumed)."""
        self.call("enable_time_regulation", lookahead)
        self.wait_for(lambda c: c.kind == "time_regulation_enabled")

    def enable_time_constrained(self):
        self.call("enable_time_constrained")
        self.wait_for(lambda c: c.kind == "time_constrained_enabled")

    def time_advance_request(self, t, kind="TAR"):
        """Asks to advance to ``t``; the grant is a ``time_advance_grant`` callback."""
        self.call("time_advance", pb.TimeAdvance(kind=kind, time=t))

    def advance_to(self, t, kind="TAR", timeout=30.0):
        """Requests an advance and waits for the grant; returns ``(granted time, the
        callbacks delivered before it)``."""
        self.time_advance_request(t, kind)
        cb, seen = self.wait_for(lambda c: c.kind == "time_advance_grant", timeout)
        return cb.time, seen[:-1]

    def query_logical_time(self):
        return self.call("query_logical_time")
