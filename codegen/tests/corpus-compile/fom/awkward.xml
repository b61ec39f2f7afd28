<?xml version="1.0" encoding="UTF-8"?>
<!-- A small FOM made of identifier hazards (fom-encoding.md §4.2): a class called Result,
     an attribute called type, enumerators 40km / Unknown / Entity_Type-Kind vs Entity_Type_Kind,
     a datatype named like a class, the same name in the object and interaction trees,
     duplicate leaf class names, a little-endian record and a custom encoding. -->
<objectModel xmlns="http://standards.ieee.org/IEEE1516-2010">
  <modelIdentification>
    <name>Awkward</name>
    <type>FOM</type>
    <version>1.0</version>
    <modificationDate>2026-12-14</modificationDate>
    <securityClassification>Unclassified</securityClassification>
    <description>Names chosen to break naive generators.</description>
  </modelIdentification>
  <objects>
    <objectClass>
      <name>HLAobjectRoot</name>
      <objectClass>
        <name>Result</name>
        <sharing>PublishSubscribe</sharing>
        <semantics>A class named like std's Result. Brackets [x], &lt;html&gt;, `ticks`,
            and an indented line that must not become a doctest:
                fn main() { panic!() }</semantics>
        <attribute>
          <name>type</name>
          <dataType>HLAASCIIstring</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>On change</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>A keyword.</semantics>
        </attribute>
        <attribute>
          <name>Range</name>
          <dataType>RangeEnum</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>On change</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>An open enumeration.</semantics>
        </attribute>
        <attribute>
          <name>Where</name>
          <dataType>Vehicle</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>On change</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAbestEffort</transportation>
          <order>Receive</order>
          <semantics>A record named like a class.</semantics>
        </attribute>
        <objectClass>
          <name>Vehicle</name>
          <sharing>PublishSubscribe</sharing>
          <semantics>Inherits type, Range, Where.</semantics>
          <attribute>
            <name>Value</name>
            <dataType>ValueVariant</dataType>
            <updateType>Conditional</updateType>
            <updateCondition>On change</updateCondition>
            <ownership>NoTransfer</ownership>
            <sharing>PublishSubscribe</sharing>
            <transportation>HLAreliable</transportation>
            <order>Receive</order>
            <semantics>A variant with HLAother.</semantics>
          </attribute>
          <attribute>
            <name>Raw</name>
            <dataType>LengthlessOctets</dataType>
            <updateType>Conditional</updateType>
            <updateCondition>On change</updateCondition>
            <ownership>NoTransfer</ownership>
            <sharing>PublishSubscribe</sharing>
            <transportation>HLAreliable</transportation>
            <order>Receive</order>
            <semantics>A custom encoding: opaque bytes.</semantics>
          </attribute>
        </objectClass>
      </objectClass>
      <objectClass>
        <name>Manager</name>
        <sharing>Neither</sharing>
        <semantics>Two classes share the leaf name Adjust.</semantics>
        <objectClass>
          <name>Adjust</name>
          <sharing>PublishSubscribe</sharing>
          <semantics>Manager.Adjust</semantics>
        </objectClass>
      </objectClass>
      <objectClass>
        <name>Federate</name>
        <sharing>Neither</sharing>
        <semantics>Federate</semantics>
        <objectClass>
          <name>Adjust</name>
          <sharing>PublishSubscribe</sharing>
          <semantics>Federate.Adjust</semantics>
        </objectClass>
      </objectClass>
    </objectClass>
  </objects>
  <interactions>
    <interactionClass>
      <name>HLAinteractionRoot</name>
      <interactionClass>
        <name>Result</name>
        <sharing>PublishSubscribe</sharing>
        <transportation>HLAreliable</transportation>
        <order>Receive</order>
        <semantics>Same name as the object class.</semantics>
        <parameter>
          <name>match</name>
          <dataType>HLAinteger32LE</dataType>
          <semantics>A keyword, little-endian.</semantics>
        </parameter>
        <parameter>
          <name>self</name>
          <dataType>Vehicle</dataType>
          <semantics>Not even a raw identifier.</semantics>
        </parameter>
      </interactionClass>
    </interactionClass>
  </interactions>
  <dataTypes>
    <simpleDataTypes>
      <simpleData>
        <name>MetersLE</name>
        <representation>HLAinteger32LE</representation>
        <units>m</units>
        <resolution>1</resolution>
        <accuracy>1</accuracy>
        <semantics>Little-endian metres.</semantics>
      </simpleData>
    </simpleDataTypes>
    <enumeratedDataTypes>
      <enumeratedData>
        <name>RangeEnum</name>
        <representation>HLAoctet</representation>
        <semantics>Enumerators that are not identifiers.</semantics>
        <enumerator><name>40km</name><value>1</value></enumerator>
        <enumerator><name>80lm</name><value>2</value></enumerator>
        <enumerator><name>Unknown</name><value>3</value></enumerator>
        <enumerator><name>Entity_Type-Kind</name><value>4</value></enumerator>
        <enumerator><name>Entity_Type_Kind</name><value>5</value></enumerator>
      </enumeratedData>
    </enumeratedDataTypes>
    <arrayDataTypes>
      <arrayData>
        <name>LengthlessOctets</name>
        <dataType>HLAoctet</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>RPRlengthlessArray</encoding>
        <semantics>No count on the wire.</semantics>
      </arrayData>
      <arrayData>
        <name>Subtrees</name>
        <dataType>Tree</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>What makes Tree recursive: it may be empty.</semantics>
      </arrayData>
    </arrayDataTypes>
    <fixedRecordDataTypes>
      <fixedRecordData>
        <name>Vehicle</name>
        <encoding>HLAfixedRecord</encoding>
        <semantics>{octet; i32 LE; f64}</semantics>
        <field>
          <name>Kind</name>
          <dataType>HLAoctet</dataType>
          <semantics>One octet.</semantics>
        </field>
        <field>
          <name>Distance</name>
          <dataType>MetersLE</dataType>
          <semantics>Little-endian.</semantics>
        </field>
        <field>
          <name>Speed</name>
          <dataType>HLAfloat64BE</dataType>
          <semantics>Big-endian double.</semantics>
        </field>
      </fixedRecordData>
      <fixedRecordData>
        <name>Tree</name>
        <encoding>HLAfixedRecord</encoding>
        <semantics>A record holding a variable array of itself.</semantics>
        <field>
          <name>Label</name>
          <dataType>HLAinteger32BE</dataType>
          <semantics>Four octets.</semantics>
        </field>
        <field>
          <name>Children</name>
          <dataType>Subtrees</dataType>
          <semantics>Zero or more subtrees.</semantics>
        </field>
      </fixedRecordData>
    </fixedRecordDataTypes>
    <variantRecordDataTypes>
      <variantRecordData>
        <name>ValueVariant</name>
        <discriminant>Which</discriminant>
        <dataType>RangeEnum</dataType>
        <alternative>
          <enumerator>40km</enumerator>
          <name>Near</name>
          <dataType>HLAfloat64BE</dataType>
          <semantics>A double.</semantics>
        </alternative>
        <alternative>
          <enumerator>80lm</enumerator>
          <name>Nothing</name>
          <dataType>NA</dataType>
          <semantics>No value.</semantics>
        </alternative>
        <alternative>
          <enumerator>HLAother</enumerator>
          <name>Anything</name>
          <dataType>HLAoctet</dataType>
          <semantics>Everything else.</semantics>
        </alternative>
        <encoding>HLAvariantRecord</encoding>
        <semantics>A variant.</semantics>
      </variantRecordData>
    </variantRecordDataTypes>
  </dataTypes>
</objectModel>
