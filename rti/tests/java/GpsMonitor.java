// A monitor that joins a running GeoSurv II mission through the Federate Protocol: it
// waits for a federation named UAVSim_*, joins it (neither regulating nor constrained, so
// it holds no one back), subscribes to every GPSENSOR attribute and prints each
// reflection as "GPS" and, per attribute in FOM order, the attribute name, the decoded
// HLAfloat64BE value's raw bits in hex, and the value.
// Usage: GpsMonitor HOST:PORT

import hla.rti1516e.*;
import hla.rti1516e.encoding.*;
import hla.rti1516e.exceptions.*;

import java.util.Set;
import java.util.concurrent.atomic.AtomicReference;

public class GpsMonitor extends NullFederateAmbassador {
   private static final String[] ATTRIBUTES = {"Longitude", "Latitude", "Altitude", "Heading", "GroundSpeed", "Track"};
   private final AttributeHandle[] handles = new AttributeHandle[ATTRIBUTES.length];
   private final AtomicReference<String> federation = new AtomicReference<>();
   private EncoderFactory encoders;

   public static void main(String[] args) throws Exception {
      new GpsMonitor().run(args[0]);
   }

   private void run(String address) throws Exception {
      RtiFactory factory = RtiFactoryFactory.getRtiFactory("Federate Protocol");
      RTIambassador rti = factory.getRtiAmbassador();
      encoders = factory.getEncoderFactory();
      rti.connect(this, CallbackModel.HLA_IMMEDIATE, "crcAddress=" + address);
      long deadline = System.currentTimeMillis() + 60_000;
      while (federation.get() == null) {
         if (System.currentTimeMillis() > deadline) {
            System.err.println("no UAVSim federation appeared");
            System.exit(2);
         }
         rti.listFederationExecutions();
         Thread.sleep(50);
      }
      rti.joinFederationExecution("java-gps-monitor", "monitor", federation.get());
      ObjectClassHandle gps = rti.getObjectClassHandle("GPSENSOR");
      AttributeHandleSet set = rti.getAttributeHandleSetFactory().create();
      for (int i = 0; i < ATTRIBUTES.length; i++) {
         handles[i] = rti.getAttributeHandle(gps, ATTRIBUTES[i]);
         set.add(handles[i]);
      }
      rti.subscribeObjectClassAttributes(gps, set);
      System.out.println("JOINED " + federation.get());
      System.out.flush();
      Thread.sleep(600_000);
   }

   @Override
   public void reportFederationExecutions(FederationExecutionInformationSet report) {
      for (FederationExecutionInformation info : report) {
         if (info.federationExecutionName.startsWith("UAVSim_")) {
            federation.compareAndSet(null, info.federationExecutionName);
         }
      }
   }

   @Override
   public void reflectAttributeValues(ObjectInstanceHandle object, AttributeHandleValueMap values, byte[] tag,
         OrderType sentOrder, TransportationTypeHandle transport, SupplementalReflectInfo info) {
      StringBuilder line = new StringBuilder("GPS");
      for (int i = 0; i < ATTRIBUTES.length; i++) {
         byte[] raw = values.get(handles[i]);
         if (raw == null) {
            line.append(' ').append(ATTRIBUTES[i]).append("=absent");
            continue;
         }
         try {
            HLAfloat64BE v = encoders.createHLAfloat64BE();
            v.decode(raw);
            line.append(' ').append(ATTRIBUTES[i]).append('=')
                  .append(Long.toHexString(Double.doubleToRawLongBits(v.getValue())))
                  .append(':').append(v.getValue());
         } catch (DecoderException e) {
            line.append(' ').append(ATTRIBUTES[i]).append("=undecodable");
         }
      }
      synchronized (this) {
         System.out.println(line);
         System.out.flush();
      }
   }

   @Override
   public void reflectAttributeValues(ObjectInstanceHandle object, AttributeHandleValueMap values, byte[] tag,
         OrderType sentOrder, TransportationTypeHandle transport, LogicalTime time, OrderType receivedOrder,
         SupplementalReflectInfo info) {
      reflectAttributeValues(object, values, tag, sentOrder, transport, info);
   }

   @Override
   public void reflectAttributeValues(ObjectInstanceHandle object, AttributeHandleValueMap values, byte[] tag,
         OrderType sentOrder, TransportationTypeHandle transport, LogicalTime time, OrderType receivedOrder,
         MessageRetractionHandle retraction, SupplementalReflectInfo info) {
      reflectAttributeValues(object, values, tag, sentOrder, transport, info);
   }
}
