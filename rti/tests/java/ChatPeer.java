// The reference Chat sample's pattern as a test federate: create, join, publish and
// subscribe the Communication interaction and the Participant object, exchange
// messages with a Rust federate, resign, destroy, disconnect.
// Usage: ChatPeer HOST:PORT FOM_FILE NAME COUNT
// Prints one line per event for the Rust test to check: "RECEIVED <sender>: <text>",
// "DISCOVERED <participant name>", "DONE".

import hla.rti1516e.*;
import hla.rti1516e.encoding.*;
import hla.rti1516e.exceptions.*;

import java.io.File;
import java.net.URL;
import java.util.HashMap;
import java.util.Map;

public class ChatPeer extends NullFederateAmbassador {
   private static final String FEDERATION = "ChatRoom";
   private RTIambassador rti;
   private EncoderFactory encoders;
   private InteractionClassHandle communication;
   private ParameterHandle text;
   private ParameterHandle sender;
   private AttributeHandle nameAttr;
   private final Map<ObjectInstanceHandle, String> participants = new HashMap<>();
   private volatile boolean reserved;
   private volatile boolean reservationDone;
   private int received;

   public static void main(String[] args) throws Exception {
      new ChatPeer().run(args[0], args[1], args[2], Integer.parseInt(args[3]));
   }

   private synchronized void println(String s) {
      System.out.println(s);
      System.out.flush();
   }

   private void run(String address, String fom, String me, int count) throws Exception {
      RtiFactory factory = RtiFactoryFactory.getRtiFactory("Federate Protocol");
      rti = factory.getRtiAmbassador();
      encoders = factory.getEncoderFactory();
      rti.connect(this, CallbackModel.HLA_IMMEDIATE, "crcAddress=" + address);
      try {
         rti.destroyFederationExecution(FEDERATION);
      } catch (FederatesCurrentlyJoined | FederationExecutionDoesNotExist ignored) {
      }
      URL[] modules = {new File(fom).toURI().toURL()};
      try {
         rti.createFederationExecution(FEDERATION, modules, "HLAfloat64Time");
      } catch (FederationExecutionAlreadyExists ignored) {
      }
      rti.joinFederationExecution(me, "Chat", FEDERATION, modules);

      communication = rti.getInteractionClassHandle("Communication");
      text = rti.getParameterHandle(communication, "Message");
      sender = rti.getParameterHandle(communication, "Sender");
      rti.subscribeInteractionClass(communication);
      rti.publishInteractionClass(communication);

      ObjectClassHandle participant = rti.getObjectClassHandle("Participant");
      nameAttr = rti.getAttributeHandle(participant, "Name");
      AttributeHandleSet attrs = rti.getAttributeHandleSetFactory().create();
      attrs.add(nameAttr);
      rti.subscribeObjectClassAttributes(participant, attrs);
      rti.publishObjectClassAttributes(participant, attrs);

      rti.reserveObjectInstanceName(me);
      waitFor(() -> reservationDone, "the name reservation");
      if (!reserved) {
         throw new IllegalStateException("name " + me + " not reserved");
      }
      ObjectInstanceHandle self = rti.registerObjectInstance(participant, me);
      AttributeHandleValueMap values = rti.getAttributeHandleValueMapFactory().create(1);
      byte[] myName = encoders.createHLAunicodeString(me).toByteArray();
      values.put(nameAttr, myName);
      rti.updateAttributeValues(self, values, null);

      // The Rust side registers its participant once it listens for messages.
      waitFor(() -> participantCount() > 0, "a participant of the Rust federate");
      for (int i = 0; i < count; i++) {
         ParameterHandleValueMap p = rti.getParameterHandleValueMapFactory().create(2);
         p.put(text, encoders.createHLAunicodeString("hello " + i + " from Java, ünïcode").toByteArray());
         p.put(sender, myName);
         rti.sendInteraction(communication, p, null);
      }
      waitFor(() -> receivedCount() >= count, count + " messages from the Rust federate");

      rti.resignFederationExecution(ResignAction.DELETE_OBJECTS_THEN_DIVEST);
      try {
         rti.destroyFederationExecution(FEDERATION);
      } catch (FederatesCurrentlyJoined ignored) {
         println("DESTROY refused: FederatesCurrentlyJoined");
      }
      rti.disconnect();
      println("DONE");
      System.exit(0);
   }

   private synchronized int participantCount() {
      return participants.size();
   }

   private synchronized int receivedCount() {
      return received;
   }

   interface Condition {
      boolean holds();
   }

   private void waitFor(Condition c, String what) throws InterruptedException {
      long deadline = System.currentTimeMillis() + 30_000;
      while (!c.holds()) {
         if (System.currentTimeMillis() > deadline) {
            System.err.println("timed out waiting for " + what);
            System.exit(2);
         }
         Thread.sleep(10);
      }
   }

   private String decode(byte[] bytes) {
      try {
         HLAunicodeString s = encoders.createHLAunicodeString();
         s.decode(bytes);
         return s.getValue();
      } catch (DecoderException e) {
         return "<undecodable: " + e.getMessage() + ">";
      }
   }

   @Override
   public void objectInstanceNameReservationSucceeded(String name) {
      reserved = true;
      reservationDone = true;
   }

   @Override
   public void objectInstanceNameReservationFailed(String name) {
      reserved = false;
      reservationDone = true;
   }

   @Override
   public void discoverObjectInstance(ObjectInstanceHandle object, ObjectClassHandle cls, String name) {
      synchronized (this) {
         participants.put(object, name);
      }
      println("DISCOVERED " + name);
   }

   @Override
   public void discoverObjectInstance(ObjectInstanceHandle object, ObjectClassHandle cls, String name,
         FederateHandle producer) {
      discoverObjectInstance(object, cls, name);
   }

   @Override
   public void reflectAttributeValues(ObjectInstanceHandle object, AttributeHandleValueMap values, byte[] tag,
         OrderType sentOrder, TransportationTypeHandle transport, SupplementalReflectInfo info) {
      if (values.containsKey(nameAttr)) {
         println("REFLECTED " + decode(values.get(nameAttr)));
      }
   }

   @Override
   public void receiveInteraction(InteractionClassHandle cls, ParameterHandleValueMap params, byte[] tag,
         OrderType sentOrder, TransportationTypeHandle transport, SupplementalReceiveInfo info) {
      if (!cls.equals(communication) || !params.containsKey(text) || !params.containsKey(sender)) {
         println("BAD interaction " + cls);
         return;
      }
      println("RECEIVED " + decode(params.get(sender)) + ": " + decode(params.get(text)));
      synchronized (this) {
         received++;
      }
   }
}
