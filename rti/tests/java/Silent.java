// A federate that joins, becomes time regulating, registers a probe and then goes silent
// with its connection open (no calls, no heartbeats): the server must resign it after its
// session timeout so the federation goes on.
// Usage: Silent HOST:PORT FOM_FILE. Prints "READY" once registered.

import hla.rti1516e.*;
import hla.rti1516e.time.HLAinteger64TimeFactory;

import java.io.File;
import java.net.URL;

public class Silent extends NullFederateAmbassador {
   private volatile boolean regulating;

   public static void main(String[] args) throws Exception {
      new Silent().run(args[0], args[1]);
   }

   private void run(String address, String fom) throws Exception {
      RTIambassador rti = RtiFactoryFactory.getRtiFactory("Federate Protocol").getRtiAmbassador();
      rti.connect(this, CallbackModel.HLA_EVOKED, "crcAddress=" + address);
      URL[] modules = {new File(fom).toURI().toURL()};
      rti.joinFederationExecution("silent", "java", "Silent", modules);
      ObjectClassHandle probe = rti.getObjectClassHandle("Probe");
      AttributeHandleSet attrs = rti.getAttributeHandleSetFactory().create();
      attrs.add(rti.getAttributeHandle(probe, "Seq"));
      rti.publishObjectClassAttributes(probe, attrs);
      rti.enableTimeRegulation(((HLAinteger64TimeFactory) rti.getTimeFactory()).makeInterval(1));
      while (!regulating) rti.evokeCallback(1.0);
      rti.registerObjectInstance(probe);
      System.out.println("READY");
      System.out.flush();
      Thread.sleep(600_000);
   }

   @Override
   public void timeRegulationEnabled(LogicalTime t) {
      regulating = true;
   }
}
