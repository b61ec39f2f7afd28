<?xml version="1.0" encoding="UTF-8"?>
<!-- The IEEE 1516-2010 standard Management Initiation Module as built into cb3a-fom.
     Written for this project from the standard's published content (class, attribute,
     parameter and datatype names); semantics text is our own short summary. -->
<objectModel xmlns="http://standards.ieee.org/IEEE1516-2010">
  <modelIdentification>
    <name>HLAstandardMIM</name>
    <type>FOM</type>
    <version>1.0</version>
    <modificationDate>2010-08-18</modificationDate>
    <securityClassification>Unclassified</securityClassification>
    <description>Standard MOM and initialization module (built in)</description>
  </modelIdentification>
  <objects>
  <objectClass>
    <name>HLAobjectRoot</name>
    <sharing>Neither</sharing>
    <semantics>Root of all object classes</semantics>
    <attribute>
      <name>HLAprivilegeToDeleteObject</name>
      <dataType>HLAtoken</dataType>
      <updateType>Static</updateType>
      <updateCondition>NA</updateCondition>
      <ownership>DivestAcquire</ownership>
      <sharing>PublishSubscribe</sharing>
      <transportation>HLAreliable</transportation>
      <order>TimeStamp</order>
      <semantics>Token whose owner may delete the object instance</semantics>
    </attribute>
    <objectClass>
      <name>HLAmanager</name>
      <sharing>Neither</sharing>
      <semantics>Root of the MOM object classes</semantics>
      <objectClass>
        <name>HLAfederate</name>
        <sharing>Publish</sharing>
        <semantics>One instance per joined federate</semantics>
        <attribute>
          <name>HLAfederateHandle</name>
          <dataType>HLAhandle</dataType>
          <updateType>Static</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Handle of the joined federate</semantics>
        </attribute>
        <attribute>
          <name>HLAfederateName</name>
          <dataType>HLAunicodeString</dataType>
          <updateType>Static</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Name of the joined federate</semantics>
        </attribute>
        <attribute>
          <name>HLAfederateType</name>
          <dataType>HLAunicodeString</dataType>
          <updateType>Static</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Type of the joined federate</semantics>
        </attribute>
        <attribute>
          <name>HLAfederateHost</name>
          <dataType>HLAunicodeString</dataType>
          <updateType>Static</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Host computer the federate runs on</semantics>
        </attribute>
        <attribute>
          <name>HLARTIversion</name>
          <dataType>HLAunicodeString</dataType>
          <updateType>Static</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Version of the RTI the federate is joined through</semantics>
        </attribute>
        <attribute>
          <name>HLAFOMmoduleDesignatorList</name>
          <dataType>HLAmoduleDesignatorList</dataType>
          <updateType>Static</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>FOM modules the federate supplied when joining</semantics>
        </attribute>
        <attribute>
          <name>HLAtimeConstrained</name>
          <dataType>HLAboolean</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Whether the federate is time constrained</semantics>
        </attribute>
        <attribute>
          <name>HLAtimeRegulating</name>
          <dataType>HLAboolean</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Whether the federate is time regulating</semantics>
        </attribute>
        <attribute>
          <name>HLAasynchronousDelivery</name>
          <dataType>HLAboolean</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Whether receive-order messages are delivered while not advancing</semantics>
        </attribute>
        <attribute>
          <name>HLAfederateState</name>
          <dataType>HLAfederateState</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Running, saving or restoring</semantics>
        </attribute>
        <attribute>
          <name>HLAtimeManagerState</name>
          <dataType>HLAtimeState</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Granted or advancing</semantics>
        </attribute>
        <attribute>
          <name>HLAlogicalTime</name>
          <dataType>HLAlogicalTime</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Current logical time of the federate</semantics>
        </attribute>
        <attribute>
          <name>HLAlookahead</name>
          <dataType>HLAtimeInterval</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Current lookahead of the federate</semantics>
        </attribute>
        <attribute>
          <name>HLAGALT</name>
          <dataType>HLAlogicalTime</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Greatest assured logical time</semantics>
        </attribute>
        <attribute>
          <name>HLALITS</name>
          <dataType>HLAlogicalTime</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Least incoming time stamp</semantics>
        </attribute>
        <attribute>
          <name>HLAROlength</name>
          <dataType>HLAcount</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Receive-order messages queued for the federate</semantics>
        </attribute>
        <attribute>
          <name>HLATSOlength</name>
          <dataType>HLAcount</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Time-stamp-order messages queued for the federate</semantics>
        </attribute>
        <attribute>
          <name>HLAreflectionsReceived</name>
          <dataType>HLAcount</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Reflections received</semantics>
        </attribute>
        <attribute>
          <name>HLAupdatesSent</name>
          <dataType>HLAcount</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Updates sent</semantics>
        </attribute>
        <attribute>
          <name>HLAinteractionsReceived</name>
          <dataType>HLAcount</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Interactions received</semantics>
        </attribute>
        <attribute>
          <name>HLAinteractionsSent</name>
          <dataType>HLAcount</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Interactions sent</semantics>
        </attribute>
        <attribute>
          <name>HLAobjectInstancesThatCanBeDeleted</name>
          <dataType>HLAcount</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Object instances the federate may delete</semantics>
        </attribute>
        <attribute>
          <name>HLAobjectInstancesUpdated</name>
          <dataType>HLAcount</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Object instances updated</semantics>
        </attribute>
        <attribute>
          <name>HLAobjectInstancesReflected</name>
          <dataType>HLAcount</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Object instances reflected</semantics>
        </attribute>
        <attribute>
          <name>HLAobjectInstancesDeleted</name>
          <dataType>HLAcount</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Object instances deleted</semantics>
        </attribute>
        <attribute>
          <name>HLAobjectInstancesRemoved</name>
          <dataType>HLAcount</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Object instances removed</semantics>
        </attribute>
        <attribute>
          <name>HLAobjectInstancesRegistered</name>
          <dataType>HLAcount</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Object instances registered</semantics>
        </attribute>
        <attribute>
          <name>HLAobjectInstancesDiscovered</name>
          <dataType>HLAcount</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Object instances discovered</semantics>
        </attribute>
        <attribute>
          <name>HLAtimeGrantedTime</name>
          <dataType>HLAmsec</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Wall-clock time spent granted</semantics>
        </attribute>
        <attribute>
          <name>HLAtimeAdvancingTime</name>
          <dataType>HLAmsec</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>HLAsetTiming.HLAreportPeriod</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Wall-clock time spent advancing</semantics>
        </attribute>
        <attribute>
          <name>HLAconveyRegionDesignatorSets</name>
          <dataType>HLAswitch</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Whether region designators are conveyed</semantics>
        </attribute>
        <attribute>
          <name>HLAconveyProducingFederate</name>
          <dataType>HLAswitch</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <dimensions>
            <dimension>HLAfederate</dimension>
          </dimensions>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Whether the producing federate is conveyed</semantics>
        </attribute>
      </objectClass>
      <objectClass>
        <name>HLAfederation</name>
        <sharing>Publish</sharing>
        <semantics>One instance for the federation execution</semantics>
        <attribute>
          <name>HLAfederationName</name>
          <dataType>HLAunicodeString</dataType>
          <updateType>Static</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Name of the federation execution</semantics>
        </attribute>
        <attribute>
          <name>HLAfederatesInFederation</name>
          <dataType>HLAhandleList</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Handles of the joined federates</semantics>
        </attribute>
        <attribute>
          <name>HLARTIversion</name>
          <dataType>HLAunicodeString</dataType>
          <updateType>Static</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Version of the RTI</semantics>
        </attribute>
        <attribute>
          <name>HLAMIMdesignator</name>
          <dataType>HLAunicodeString</dataType>
          <updateType>Static</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Designator of the MIM in use</semantics>
        </attribute>
        <attribute>
          <name>HLAFOMmoduleDesignatorList</name>
          <dataType>HLAmoduleDesignatorList</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>FOM modules in use</semantics>
        </attribute>
        <attribute>
          <name>HLAcurrentFDD</name>
          <dataType>HLAunicodeString</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>The current FOM document data</semantics>
        </attribute>
        <attribute>
          <name>HLAtimeImplementationName</name>
          <dataType>HLAunicodeString</dataType>
          <updateType>Static</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Name of the logical time implementation</semantics>
        </attribute>
        <attribute>
          <name>HLAlastSaveName</name>
          <dataType>HLAunicodeString</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Label of the last save</semantics>
        </attribute>
        <attribute>
          <name>HLAlastSaveTime</name>
          <dataType>HLAlogicalTime</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Logical time of the last save</semantics>
        </attribute>
        <attribute>
          <name>HLAnextSaveName</name>
          <dataType>HLAunicodeString</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Label of the next scheduled save</semantics>
        </attribute>
        <attribute>
          <name>HLAnextSaveTime</name>
          <dataType>HLAlogicalTime</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Logical time of the next scheduled save</semantics>
        </attribute>
        <attribute>
          <name>HLAautoProvide</name>
          <dataType>HLAswitch</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>NA</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Whether attribute values are provided automatically</semantics>
        </attribute>
      </objectClass>
    </objectClass>
  </objectClass>
  </objects>
  <interactions>
    <interactionClass>
      <name>HLAinteractionRoot</name>
      <sharing>PublishSubscribe</sharing>
      <transportation>HLAreliable</transportation>
      <order>Receive</order>
      <semantics>Root of all interaction classes</semantics>
      <interactionClass>
        <name>HLAmanager</name>
        <sharing>Publish</sharing>
        <transportation>HLAreliable</transportation>
        <order>Receive</order>
        <semantics>MOM interaction HLAmanager</semantics>
        <interactionClass>
          <name>HLAfederate</name>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>MOM interaction HLAfederate</semantics>
          <parameter>
            <name>HLAfederate</name>
            <dataType>HLAhandle</dataType>
            <semantics>MOM parameter</semantics>
          </parameter>
          <interactionClass>
            <name>HLAadjust</name>
            <sharing>Publish</sharing>
            <transportation>HLAreliable</transportation>
            <order>Receive</order>
            <semantics>MOM interaction HLAadjust</semantics>
            <interactionClass>
              <name>HLAsetTiming</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAsetTiming</semantics>
              <parameter>
                <name>HLAreportPeriod</name>
                <dataType>HLAseconds</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAmodifyAttributeState</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAmodifyAttributeState</semantics>
              <parameter>
                <name>HLAobjectInstance</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAattribute</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAattributeState</name>
                <dataType>HLAownership</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAsetServiceReporting</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAsetServiceReporting</semantics>
              <parameter>
                <name>HLAreportingState</name>
                <dataType>HLAboolean</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAsetExceptionReporting</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAsetExceptionReporting</semantics>
              <parameter>
                <name>HLAreportingState</name>
                <dataType>HLAboolean</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAsetSwitches</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAsetSwitches</semantics>
              <parameter>
                <name>HLAconveyRegionDesignatorSets</name>
                <dataType>HLAswitch</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAconveyProducingFederate</name>
                <dataType>HLAswitch</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAserviceReporting</name>
                <dataType>HLAswitch</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAexceptionReporting</name>
                <dataType>HLAswitch</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
          </interactionClass>
          <interactionClass>
            <name>HLArequest</name>
            <sharing>Publish</sharing>
            <transportation>HLAreliable</transportation>
            <order>Receive</order>
            <semantics>MOM interaction HLArequest</semantics>
            <interactionClass>
              <name>HLArequestPublications</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestPublications</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLArequestSubscriptions</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestSubscriptions</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLArequestObjectInstancesThatCanBeDeleted</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestObjectInstancesThatCanBeDeleted</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLArequestObjectInstancesUpdated</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestObjectInstancesUpdated</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLArequestObjectInstancesReflected</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestObjectInstancesReflected</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLArequestUpdatesSent</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestUpdatesSent</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLArequestInteractionsSent</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestInteractionsSent</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLArequestReflectionsReceived</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestReflectionsReceived</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLArequestInteractionsReceived</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestInteractionsReceived</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLArequestObjectInstanceInformation</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestObjectInstanceInformation</semantics>
              <parameter>
                <name>HLAobjectInstance</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLArequestFOMmoduleData</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestFOMmoduleData</semantics>
              <parameter>
                <name>HLAFOMmoduleIndicator</name>
                <dataType>HLAindex</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
          </interactionClass>
          <interactionClass>
            <name>HLAreport</name>
            <sharing>Subscribe</sharing>
            <transportation>HLAreliable</transportation>
            <order>Receive</order>
            <semantics>MOM interaction HLAreport</semantics>
            <interactionClass>
              <name>HLAreportObjectClassPublication</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportObjectClassPublication</semantics>
              <parameter>
                <name>HLAnumberOfClasses</name>
                <dataType>HLAcount</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAobjectClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAattributeList</name>
                <dataType>HLAhandleList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportInteractionPublication</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportInteractionPublication</semantics>
              <parameter>
                <name>HLAinteractionClassList</name>
                <dataType>HLAhandleList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportObjectClassSubscription</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportObjectClassSubscription</semantics>
              <parameter>
                <name>HLAnumberOfClasses</name>
                <dataType>HLAcount</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAobjectClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAactive</name>
                <dataType>HLAboolean</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAmaxUpdateRate</name>
                <dataType>HLAupdateRateName</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAattributeList</name>
                <dataType>HLAhandleList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportInteractionSubscription</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportInteractionSubscription</semantics>
              <parameter>
                <name>HLAinteractionClassList</name>
                <dataType>HLAinteractionSubList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportObjectInstancesThatCanBeDeleted</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportObjectInstancesThatCanBeDeleted</semantics>
              <parameter>
                <name>HLAobjectInstanceCounts</name>
                <dataType>HLAobjectClassBasedCounts</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportObjectInstancesUpdated</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportObjectInstancesUpdated</semantics>
              <parameter>
                <name>HLAobjectInstanceCounts</name>
                <dataType>HLAobjectClassBasedCounts</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportObjectInstancesReflected</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportObjectInstancesReflected</semantics>
              <parameter>
                <name>HLAobjectInstanceCounts</name>
                <dataType>HLAobjectClassBasedCounts</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportUpdatesSent</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportUpdatesSent</semantics>
              <parameter>
                <name>HLAtransportation</name>
                <dataType>HLAtransportationName</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAupdateCounts</name>
                <dataType>HLAobjectClassBasedCounts</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportReflectionsReceived</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportReflectionsReceived</semantics>
              <parameter>
                <name>HLAtransportation</name>
                <dataType>HLAtransportationName</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAreflectCounts</name>
                <dataType>HLAobjectClassBasedCounts</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportInteractionsSent</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportInteractionsSent</semantics>
              <parameter>
                <name>HLAtransportation</name>
                <dataType>HLAtransportationName</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAinteractionCounts</name>
                <dataType>HLAinteractionCounts</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportInteractionsReceived</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportInteractionsReceived</semantics>
              <parameter>
                <name>HLAtransportation</name>
                <dataType>HLAtransportationName</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAinteractionCounts</name>
                <dataType>HLAinteractionCounts</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportObjectInstanceInformation</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportObjectInstanceInformation</semantics>
              <parameter>
                <name>HLAobjectInstance</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAownedInstanceAttributeList</name>
                <dataType>HLAhandleList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAregisteredClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAknownClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportException</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportException</semantics>
              <parameter>
                <name>HLAservice</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAexception</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportServiceInvocation</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportServiceInvocation</semantics>
              <parameter>
                <name>HLAservice</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAsuccessIndicator</name>
                <dataType>HLAboolean</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAsuppliedArguments</name>
                <dataType>HLAargumentList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAreturnedArguments</name>
                <dataType>HLAargumentList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAexception</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAserialNumber</name>
                <dataType>HLAcount</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportMOMexception</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportMOMexception</semantics>
              <parameter>
                <name>HLAservice</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAexception</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAparameterError</name>
                <dataType>HLAboolean</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportFederateLost</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportFederateLost</semantics>
              <parameter>
                <name>HLAfederateName</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAtimeStamp</name>
                <dataType>HLAlogicalTime</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAfaultDescription</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportFOMmoduleData</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportFOMmoduleData</semantics>
              <parameter>
                <name>HLAFOMmoduleIndicator</name>
                <dataType>HLAindex</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAFOMmoduleData</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
          </interactionClass>
          <interactionClass>
            <name>HLAservice</name>
            <sharing>Publish</sharing>
            <transportation>HLAreliable</transportation>
            <order>Receive</order>
            <semantics>MOM interaction HLAservice</semantics>
            <interactionClass>
              <name>HLAresignFederationExecution</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAresignFederationExecution</semantics>
              <parameter>
                <name>HLAresignAction</name>
                <dataType>HLAresignAction</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAsynchronizationPointAchieved</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAsynchronizationPointAchieved</semantics>
              <parameter>
                <name>HLAlabel</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAfederateSaveBegun</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAfederateSaveBegun</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLAfederateSaveComplete</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAfederateSaveComplete</semantics>
              <parameter>
                <name>HLAsuccessIndicator</name>
                <dataType>HLAboolean</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAfederateRestoreComplete</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAfederateRestoreComplete</semantics>
              <parameter>
                <name>HLAsuccessIndicator</name>
                <dataType>HLAboolean</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLApublishObjectClassAttributes</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLApublishObjectClassAttributes</semantics>
              <parameter>
                <name>HLAobjectClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAattributeList</name>
                <dataType>HLAhandleList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAunpublishObjectClassAttributes</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAunpublishObjectClassAttributes</semantics>
              <parameter>
                <name>HLAobjectClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAattributeList</name>
                <dataType>HLAhandleList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLApublishInteractionClass</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLApublishInteractionClass</semantics>
              <parameter>
                <name>HLAinteractionClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAunpublishInteractionClass</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAunpublishInteractionClass</semantics>
              <parameter>
                <name>HLAinteractionClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAsubscribeObjectClassAttributes</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAsubscribeObjectClassAttributes</semantics>
              <parameter>
                <name>HLAobjectClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAattributeList</name>
                <dataType>HLAhandleList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAactive</name>
                <dataType>HLAboolean</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAunsubscribeObjectClassAttributes</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAunsubscribeObjectClassAttributes</semantics>
              <parameter>
                <name>HLAobjectClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAattributeList</name>
                <dataType>HLAhandleList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAsubscribeInteractionClass</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAsubscribeInteractionClass</semantics>
              <parameter>
                <name>HLAinteractionClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAactive</name>
                <dataType>HLAboolean</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAunsubscribeInteractionClass</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAunsubscribeInteractionClass</semantics>
              <parameter>
                <name>HLAinteractionClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAdeleteObjectInstance</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAdeleteObjectInstance</semantics>
              <parameter>
                <name>HLAobjectInstance</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAtag</name>
                <dataType>HLAopaqueData</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAtimeStamp</name>
                <dataType>HLAlogicalTime</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAlocalDeleteObjectInstance</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAlocalDeleteObjectInstance</semantics>
              <parameter>
                <name>HLAobjectInstance</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLArequestAttributeTransportationTypeChange</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestAttributeTransportationTypeChange</semantics>
              <parameter>
                <name>HLAobjectInstance</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAattributeList</name>
                <dataType>HLAhandleList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAtransportation</name>
                <dataType>HLAtransportationName</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLArequestInteractionTransportationTypeChange</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestInteractionTransportationTypeChange</semantics>
              <parameter>
                <name>HLAinteractionClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAtransportation</name>
                <dataType>HLAtransportationName</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAunconditionalAttributeOwnershipDivestiture</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAunconditionalAttributeOwnershipDivestiture</semantics>
              <parameter>
                <name>HLAobjectInstance</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAattributeList</name>
                <dataType>HLAhandleList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAenableTimeRegulation</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAenableTimeRegulation</semantics>
              <parameter>
                <name>HLAlookahead</name>
                <dataType>HLAtimeInterval</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAdisableTimeRegulation</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAdisableTimeRegulation</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLAenableTimeConstrained</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAenableTimeConstrained</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLAdisableTimeConstrained</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAdisableTimeConstrained</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLAtimeAdvanceRequest</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAtimeAdvanceRequest</semantics>
              <parameter>
                <name>HLAtimeStamp</name>
                <dataType>HLAlogicalTime</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAtimeAdvanceRequestAvailable</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAtimeAdvanceRequestAvailable</semantics>
              <parameter>
                <name>HLAtimeStamp</name>
                <dataType>HLAlogicalTime</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAnextMessageRequest</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAnextMessageRequest</semantics>
              <parameter>
                <name>HLAtimeStamp</name>
                <dataType>HLAlogicalTime</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAnextMessageRequestAvailable</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAnextMessageRequestAvailable</semantics>
              <parameter>
                <name>HLAtimeStamp</name>
                <dataType>HLAlogicalTime</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAflushQueueRequest</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAflushQueueRequest</semantics>
              <parameter>
                <name>HLAtimeStamp</name>
                <dataType>HLAlogicalTime</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAenableAsynchronousDelivery</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAenableAsynchronousDelivery</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLAdisableAsynchronousDelivery</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAdisableAsynchronousDelivery</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLAmodifyLookahead</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAmodifyLookahead</semantics>
              <parameter>
                <name>HLAlookahead</name>
                <dataType>HLAtimeInterval</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAchangeAttributeOrderType</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAchangeAttributeOrderType</semantics>
              <parameter>
                <name>HLAobjectInstance</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAattributeList</name>
                <dataType>HLAhandleList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAsendOrder</name>
                <dataType>HLAorderType</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAchangeInteractionOrderType</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAchangeInteractionOrderType</semantics>
              <parameter>
                <name>HLAinteractionClass</name>
                <dataType>HLAhandle</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAsendOrder</name>
                <dataType>HLAorderType</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
          </interactionClass>
        </interactionClass>
        <interactionClass>
          <name>HLAfederation</name>
          <sharing>Publish</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>MOM interaction HLAfederation</semantics>
          <interactionClass>
            <name>HLAadjust</name>
            <sharing>Publish</sharing>
            <transportation>HLAreliable</transportation>
            <order>Receive</order>
            <semantics>MOM interaction HLAadjust</semantics>
            <interactionClass>
              <name>HLAsetSwitches</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAsetSwitches</semantics>
              <parameter>
                <name>HLAautoProvide</name>
                <dataType>HLAswitch</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
          </interactionClass>
          <interactionClass>
            <name>HLArequest</name>
            <sharing>Publish</sharing>
            <transportation>HLAreliable</transportation>
            <order>Receive</order>
            <semantics>MOM interaction HLArequest</semantics>
            <interactionClass>
              <name>HLArequestSynchronizationPoints</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestSynchronizationPoints</semantics>
            </interactionClass>
            <interactionClass>
              <name>HLArequestSynchronizationPointStatus</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestSynchronizationPointStatus</semantics>
              <parameter>
                <name>HLAsyncPointName</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLArequestFOMmoduleData</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestFOMmoduleData</semantics>
              <parameter>
                <name>HLAFOMmoduleIndicator</name>
                <dataType>HLAindex</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLArequestMIMdata</name>
              <sharing>Publish</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLArequestMIMdata</semantics>
            </interactionClass>
          </interactionClass>
          <interactionClass>
            <name>HLAreport</name>
            <sharing>Subscribe</sharing>
            <transportation>HLAreliable</transportation>
            <order>Receive</order>
            <semantics>MOM interaction HLAreport</semantics>
            <interactionClass>
              <name>HLAreportSynchronizationPoints</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportSynchronizationPoints</semantics>
              <parameter>
                <name>HLAsyncPoints</name>
                <dataType>HLAsynchPointList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportSynchronizationPointStatus</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportSynchronizationPointStatus</semantics>
              <parameter>
                <name>HLAsyncPointName</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAsyncPointFederates</name>
                <dataType>HLAsynchPointFederateList</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportFOMmoduleData</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportFOMmoduleData</semantics>
              <parameter>
                <name>HLAFOMmoduleIndicator</name>
                <dataType>HLAindex</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
              <parameter>
                <name>HLAFOMmoduleData</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
            <interactionClass>
              <name>HLAreportMIMdata</name>
              <sharing>Subscribe</sharing>
              <transportation>HLAreliable</transportation>
              <order>Receive</order>
              <semantics>MOM interaction HLAreportMIMdata</semantics>
              <parameter>
                <name>HLAMIMdata</name>
                <dataType>HLAunicodeString</dataType>
                <semantics>MOM parameter</semantics>
              </parameter>
            </interactionClass>
          </interactionClass>
        </interactionClass>
      </interactionClass>
    </interactionClass>
  </interactions>
  <dimensions>
    <dimension>
      <name>HLAfederate</name>
      <dataType>HLAnormalizedFederateHandle</dataType>
      <normalization>Normalize Federate Handle service</normalization>
      <value>Excluded</value>
    </dimension>
    <dimension>
      <name>HLAserviceGroup</name>
      <dataType>HLAnormalizedServiceGroup</dataType>
      <upperBound>7</upperBound>
      <normalization>Normalize Service Group service</normalization>
      <value>Excluded</value>
    </dimension>
  </dimensions>
  <transportations>
    <transportation>
      <name>HLAreliable</name>
      <reliable>Yes</reliable>
      <semantics>Delivered once, in order sent, over a reliable channel</semantics>
    </transportation>
    <transportation>
      <name>HLAbestEffort</name>
      <reliable>No</reliable>
      <semantics>May be lost, duplicated or reordered</semantics>
    </transportation>
  </transportations>
  <dataTypes>
    <basicDataRepresentations>
      <basicData>
        <name>HLAinteger16BE</name>
        <size>16</size>
        <interpretation>Integer in the range [-2^15, 2^15 - 1]</interpretation>
        <endian>Big</endian>
        <encoding>16-bit two's complement signed integer. The most significant bit contains the sign.</encoding>
      </basicData>
      <basicData>
        <name>HLAinteger32BE</name>
        <size>32</size>
        <interpretation>Integer in the range [-2^31, 2^31 - 1]</interpretation>
        <endian>Big</endian>
        <encoding>32-bit two's complement signed integer. The most significant bit contains the sign.</encoding>
      </basicData>
      <basicData>
        <name>HLAinteger64BE</name>
        <size>64</size>
        <interpretation>Integer in the range [-2^63, 2^63 - 1]</interpretation>
        <endian>Big</endian>
        <encoding>64-bit two's complement signed integer. The first bit contains the sign.</encoding>
      </basicData>
      <basicData>
        <name>HLAfloat32BE</name>
        <size>32</size>
        <interpretation>Single-precision floating point number</interpretation>
        <endian>Big</endian>
        <encoding>32-bit IEEE normalized single-precision format. See IEEE Std 754-1985.</encoding>
      </basicData>
      <basicData>
        <name>HLAfloat64BE</name>
        <size>64</size>
        <interpretation>Double-precision floating point number</interpretation>
        <endian>Big</endian>
        <encoding>64-bit IEEE normalized double-precision format. See IEEE Std 754-1985.</encoding>
      </basicData>
      <basicData>
        <name>HLAoctetPairBE</name>
        <size>16</size>
        <interpretation>16-bit value</interpretation>
        <endian>Big</endian>
        <encoding>Assumed to be portable among devices.</encoding>
      </basicData>
      <basicData>
        <name>HLAinteger16LE</name>
        <size>16</size>
        <interpretation>Integer in the range [-2^15, 2^15 - 1]</interpretation>
        <endian>Little</endian>
        <encoding>16-bit two's complement signed integer. The most significant bit contains the sign.</encoding>
      </basicData>
      <basicData>
        <name>HLAinteger32LE</name>
        <size>32</size>
        <interpretation>Integer in the range [-2^31, 2^31 - 1]</interpretation>
        <endian>Little</endian>
        <encoding>32-bit two's complement signed integer. The most significant bit contains the sign.</encoding>
      </basicData>
      <basicData>
        <name>HLAinteger64LE</name>
        <size>64</size>
        <interpretation>Integer in the range [-2^63, 2^63 - 1]</interpretation>
        <endian>Little</endian>
        <encoding>64-bit two's complement signed integer. The first bit contains the sign.</encoding>
      </basicData>
      <basicData>
        <name>HLAfloat32LE</name>
        <size>32</size>
        <interpretation>Single-precision floating point number</interpretation>
        <endian>Little</endian>
        <encoding>32-bit IEEE normalized single-precision format. See IEEE Std 754-1985.</encoding>
      </basicData>
      <basicData>
        <name>HLAfloat64LE</name>
        <size>64</size>
        <interpretation>Double-precision floating point number</interpretation>
        <endian>Little</endian>
        <encoding>64-bit IEEE normalized double-precision format. See IEEE Std 754-1985.</encoding>
      </basicData>
      <basicData>
        <name>HLAoctetPairLE</name>
        <size>16</size>
        <interpretation>16-bit value</interpretation>
        <endian>Little</endian>
        <encoding>Assumed to be portable among devices.</encoding>
      </basicData>
      <basicData>
        <name>HLAoctet</name>
        <size>8</size>
        <interpretation>8-bit value</interpretation>
        <endian>Big</endian>
        <encoding>Assumed to be portable among devices.</encoding>
      </basicData>
    </basicDataRepresentations>
    <simpleDataTypes>
      <simpleData>
        <name>HLAASCIIchar</name>
        <representation>HLAoctet</representation>
        <units>NA</units>
        <resolution>NA</resolution>
        <accuracy>NA</accuracy>
        <semantics>Standard ASCII character (ANSI X3.4-1986)</semantics>
      </simpleData>
      <simpleData>
        <name>HLAunicodeChar</name>
        <representation>HLAoctetPairBE</representation>
        <units>NA</units>
        <resolution>NA</resolution>
        <accuracy>NA</accuracy>
        <semantics>Unicode UTF-16 character (ISO/IEC 10646)</semantics>
      </simpleData>
      <simpleData>
        <name>HLAbyte</name>
        <representation>HLAoctet</representation>
        <units>NA</units>
        <resolution>NA</resolution>
        <accuracy>NA</accuracy>
        <semantics>Uninterpreted 8-bit byte</semantics>
      </simpleData>
      <simpleData>
        <name>HLAcount</name>
        <representation>HLAinteger32BE</representation>
        <units>NA</units>
        <resolution>1</resolution>
        <accuracy>perfect</accuracy>
        <semantics>A count of things</semantics>
      </simpleData>
      <simpleData>
        <name>HLAseconds</name>
        <representation>HLAinteger32BE</representation>
        <units>s</units>
        <resolution>1</resolution>
        <accuracy>perfect</accuracy>
        <semantics>A duration in seconds</semantics>
      </simpleData>
      <simpleData>
        <name>HLAmsec</name>
        <representation>HLAinteger32BE</representation>
        <units>ms</units>
        <resolution>1</resolution>
        <accuracy>perfect</accuracy>
        <semantics>A duration in milliseconds</semantics>
      </simpleData>
      <simpleData>
        <name>HLAindex</name>
        <representation>HLAinteger32BE</representation>
        <units>NA</units>
        <resolution>1</resolution>
        <accuracy>perfect</accuracy>
        <semantics>A zero-based index</semantics>
      </simpleData>
      <simpleData>
        <name>HLAinteger64Time</name>
        <representation>HLAinteger64BE</representation>
        <units>NA</units>
        <resolution>1</resolution>
        <accuracy>NA</accuracy>
        <semantics>Standard 64-bit integer logical time</semantics>
      </simpleData>
      <simpleData>
        <name>HLAfloat64Time</name>
        <representation>HLAfloat64BE</representation>
        <units>NA</units>
        <resolution>4.9E-308</resolution>
        <accuracy>NA</accuracy>
        <semantics>Standard 64-bit floating point logical time</semantics>
      </simpleData>
      <simpleData>
        <name>HLAnormalizedFederateHandle</name>
        <representation>HLAinteger32BE</representation>
        <units>NA</units>
        <resolution>1</resolution>
        <accuracy>NA</accuracy>
        <semantics>A federate handle normalized for use as a region bound</semantics>
      </simpleData>
    </simpleDataTypes>
    <enumeratedDataTypes>
      <enumeratedData>
        <name>HLAboolean</name>
        <representation>HLAinteger32BE</representation>
        <semantics>Standard boolean type</semantics>
        <enumerator>
          <name>HLAfalse</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>HLAtrue</name>
          <value>1</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>HLAfederateState</name>
        <representation>HLAinteger32BE</representation>
        <semantics>State of a federate</semantics>
        <enumerator>
          <name>ActiveFederate</name>
          <value>1</value>
        </enumerator>
        <enumerator>
          <name>FederateSaveInProgress</name>
          <value>3</value>
        </enumerator>
        <enumerator>
          <name>FederateRestoreInProgress</name>
          <value>5</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>HLAtimeState</name>
        <representation>HLAinteger32BE</representation>
        <semantics>State of time advancement</semantics>
        <enumerator>
          <name>TimeGranted</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>TimeAdvancing</name>
          <value>1</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>HLAownership</name>
        <representation>HLAinteger32BE</representation>
        <semantics>Ownership state of an attribute</semantics>
        <enumerator>
          <name>Unowned</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>Owned</name>
          <value>1</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>HLAresignAction</name>
        <representation>HLAinteger32BE</representation>
        <semantics>Action taken when resigning</semantics>
        <enumerator>
          <name>DivestOwnership</name>
          <value>1</value>
        </enumerator>
        <enumerator>
          <name>DeleteObjectInstances</name>
          <value>2</value>
        </enumerator>
        <enumerator>
          <name>CancelPendingAcquisitions</name>
          <value>3</value>
        </enumerator>
        <enumerator>
          <name>DeleteObjectInstancesThenDivestOwnership</name>
          <value>4</value>
        </enumerator>
        <enumerator>
          <name>CancelPendingAcquisitionsThenDeleteObjectInstancesThenDivestOwnership</name>
          <value>5</value>
        </enumerator>
        <enumerator>
          <name>NoAction</name>
          <value>6</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>HLAorderType</name>
        <representation>HLAinteger32BE</representation>
        <semantics>Order of delivery</semantics>
        <enumerator>
          <name>Receive</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>TimeStamp</name>
          <value>1</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>HLAswitch</name>
        <representation>HLAinteger32BE</representation>
        <semantics>RTI switch setting</semantics>
        <enumerator>
          <name>Enabled</name>
          <value>1</value>
        </enumerator>
        <enumerator>
          <name>Disabled</name>
          <value>0</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>HLAsynchPointStatus</name>
        <representation>HLAinteger32BE</representation>
        <semantics>Synchronization point status of a federate</semantics>
        <enumerator>
          <name>NoActivity</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>AttemptingToRegisterSynchPoint</name>
          <value>1</value>
        </enumerator>
        <enumerator>
          <name>MovingToSynchPoint</name>
          <value>2</value>
        </enumerator>
        <enumerator>
          <name>WaitingForRestOfFederation</name>
          <value>3</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>HLAnormalizedServiceGroup</name>
        <representation>HLAinteger32BE</representation>
        <semantics>Service group of an HLA service</semantics>
        <enumerator>
          <name>FederationManagement</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>DeclarationManagement</name>
          <value>1</value>
        </enumerator>
        <enumerator>
          <name>ObjectManagement</name>
          <value>2</value>
        </enumerator>
        <enumerator>
          <name>OwnershipManagement</name>
          <value>3</value>
        </enumerator>
        <enumerator>
          <name>TimeManagement</name>
          <value>4</value>
        </enumerator>
        <enumerator>
          <name>DataDistributionManagement</name>
          <value>5</value>
        </enumerator>
        <enumerator>
          <name>SupportServices</name>
          <value>6</value>
        </enumerator>
      </enumeratedData>
    </enumeratedDataTypes>
    <arrayDataTypes>
      <arrayData>
        <name>HLAASCIIstring</name>
        <dataType>HLAASCIIchar</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>ASCII string</semantics>
      </arrayData>
      <arrayData>
        <name>HLAunicodeString</name>
        <dataType>HLAunicodeChar</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>Unicode string</semantics>
      </arrayData>
      <arrayData>
        <name>HLAopaqueData</name>
        <dataType>HLAbyte</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>Uninterpreted sequence of bytes</semantics>
      </arrayData>
      <arrayData>
        <name>HLAtoken</name>
        <dataType>HLAbyte</dataType>
        <cardinality>0</cardinality>
        <encoding>HLAfixedArray</encoding>
        <semantics>Zero-length token</semantics>
      </arrayData>
      <arrayData>
        <name>HLAhandle</name>
        <dataType>HLAbyte</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>Encoded RTI handle</semantics>
      </arrayData>
      <arrayData>
        <name>HLAtransportationName</name>
        <dataType>HLAunicodeChar</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>Name of a transportation type</semantics>
      </arrayData>
      <arrayData>
        <name>HLAupdateRateName</name>
        <dataType>HLAunicodeChar</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>Name of an update rate</semantics>
      </arrayData>
      <arrayData>
        <name>HLAlogicalTime</name>
        <dataType>HLAbyte</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>Encoded logical time</semantics>
      </arrayData>
      <arrayData>
        <name>HLAtimeInterval</name>
        <dataType>HLAbyte</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>Encoded logical time interval</semantics>
      </arrayData>
      <arrayData>
        <name>HLAhandleList</name>
        <dataType>HLAhandle</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>List of encoded handles</semantics>
      </arrayData>
      <arrayData>
        <name>HLAinteractionSubList</name>
        <dataType>HLAinteractionSubscription</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>List of interaction subscriptions</semantics>
      </arrayData>
      <arrayData>
        <name>HLAargumentList</name>
        <dataType>HLAunicodeString</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>List of service arguments</semantics>
      </arrayData>
      <arrayData>
        <name>HLAobjectClassBasedCounts</name>
        <dataType>HLAobjectClassBasedCount</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>Counts per object class</semantics>
      </arrayData>
      <arrayData>
        <name>HLAinteractionCounts</name>
        <dataType>HLAinteractionCount</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>Counts per interaction class</semantics>
      </arrayData>
      <arrayData>
        <name>HLAsynchPointList</name>
        <dataType>HLAunicodeString</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>List of synchronization point labels</semantics>
      </arrayData>
      <arrayData>
        <name>HLAsynchPointFederateList</name>
        <dataType>HLAsynchPointFederate</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>Federates and their synchronization status</semantics>
      </arrayData>
      <arrayData>
        <name>HLAmoduleDesignatorList</name>
        <dataType>HLAunicodeString</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>List of FOM module designators</semantics>
      </arrayData>
    </arrayDataTypes>
    <fixedRecordDataTypes>
      <fixedRecordData>
        <name>HLAinteractionSubscription</name>
        <encoding>HLAfixedRecord</encoding>
        <semantics>Interaction class subscription</semantics>
        <field>
          <name>HLAinteractionClass</name>
          <dataType>HLAhandle</dataType>
          <semantics>NA</semantics>
        </field>
        <field>
          <name>HLAactive</name>
          <dataType>HLAboolean</dataType>
          <semantics>NA</semantics>
        </field>
      </fixedRecordData>
      <fixedRecordData>
        <name>HLAobjectClassBasedCount</name>
        <encoding>HLAfixedRecord</encoding>
        <semantics>Count for one object class</semantics>
        <field>
          <name>HLAobjectClass</name>
          <dataType>HLAhandle</dataType>
          <semantics>NA</semantics>
        </field>
        <field>
          <name>HLAcount</name>
          <dataType>HLAcount</dataType>
          <semantics>NA</semantics>
        </field>
      </fixedRecordData>
      <fixedRecordData>
        <name>HLAinteractionCount</name>
        <encoding>HLAfixedRecord</encoding>
        <semantics>Count for one interaction class</semantics>
        <field>
          <name>HLAinteractionClass</name>
          <dataType>HLAhandle</dataType>
          <semantics>NA</semantics>
        </field>
        <field>
          <name>HLAinteractionCount</name>
          <dataType>HLAcount</dataType>
          <semantics>NA</semantics>
        </field>
      </fixedRecordData>
      <fixedRecordData>
        <name>HLAsynchPointFederate</name>
        <encoding>HLAfixedRecord</encoding>
        <semantics>A federate and its synchronization status</semantics>
        <field>
          <name>HLAfederate</name>
          <dataType>HLAhandle</dataType>
          <semantics>NA</semantics>
        </field>
        <field>
          <name>HLAfederateSynchStatus</name>
          <dataType>HLAsynchPointStatus</dataType>
          <semantics>NA</semantics>
        </field>
      </fixedRecordData>
    </fixedRecordDataTypes>
    <variantRecordDataTypes/>
  </dataTypes>
</objectModel>
