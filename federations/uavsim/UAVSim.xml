<?xml version="1.0" encoding="UTF-8"?>
<!-- The UAVSim federation object model: every message the CB3A components exchange.
     Edit this file and rebuild: federates/build.rs regenerates the typed Rust structs. -->
<objectModel xmlns="http://standards.ieee.org/IEEE1516-2010" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:schemaLocation="http://standards.ieee.org/IEEE1516-2010 http://standards.ieee.org/downloads/1516/1516.2-2010/IEEE1516-DIF-2010.xsd">
  <modelIdentification>
    <name>UAVSim</name>
    <type>FOM</type>
    <version>2.0</version>
    <modificationDate>2026-12-14</modificationDate>
    <securityClassification>Unclassified</securityClassification>
    <purpose>Messages of the CB3A component-based three-layer autonomy architecture and its UAVSim testbed (after Bassett, 2008, whose FOM v1.1 held GPSENSOR only).</purpose>
    <description>Object classes carry periodic state; interactions carry events and commands.</description>
    <poc>
      <pocType>Sponsor</pocType>
      <pocName>Bassett</pocName>
    </poc>
  </modelIdentification>
  <objects>
    <objectClass>
      <name>HLAobjectRoot</name>
      <sharing>PublishSubscribe</sharing>
      <semantics>Root of the class tree.</semantics>
      <objectClass>
        <name>GPSENSOR</name>
        <sharing>PublishSubscribe</sharing>
        <semantics>GPS receiver output, as in the thesis FOM (Fig. 5.6), published by the GPS sensor federate at its configured rate.</semantics>
        <attribute>
          <name>Longitude</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>WGS-84 longitude, east positive.</semantics>
        </attribute>
        <attribute>
          <name>Latitude</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>WGS-84 latitude, north positive.</semantics>
        </attribute>
        <attribute>
          <name>Altitude</name>
          <dataType>LengthMeters</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Height above the home point's ellipsoid height (local up).</semantics>
        </attribute>
        <attribute>
          <name>Heading</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Direction the nose points, true north = 0, clockwise.</semantics>
        </attribute>
        <attribute>
          <name>GroundSpeed</name>
          <dataType>SpeedMetersPerSecond</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Speed over the ground.</semantics>
        </attribute>
        <attribute>
          <name>Track</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Direction of travel over the ground, true north = 0, clockwise.</semantics>
        </attribute>
      </objectClass>
      <objectClass>
        <name>AircraftState</name>
        <sharing>PublishSubscribe</sharing>
        <semantics>Truth state of the simulated airframe, published by the aircraft model every step.</semantics>
        <attribute>
          <name>Position</name>
          <dataType>LocalPosition</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Position in the federation's local east-north-up frame.</semantics>
        </attribute>
        <attribute>
          <name>Latitude</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>WGS-84 latitude.</semantics>
        </attribute>
        <attribute>
          <name>Longitude</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>WGS-84 longitude.</semantics>
        </attribute>
        <attribute>
          <name>Heading</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Nose direction, true north = 0, clockwise.</semantics>
        </attribute>
        <attribute>
          <name>Track</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Ground track, true north = 0, clockwise.</semantics>
        </attribute>
        <attribute>
          <name>Airspeed</name>
          <dataType>SpeedMetersPerSecond</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>True airspeed.</semantics>
        </attribute>
        <attribute>
          <name>GroundSpeed</name>
          <dataType>SpeedMetersPerSecond</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Speed over the ground.</semantics>
        </attribute>
        <attribute>
          <name>ClimbRate</name>
          <dataType>SpeedMetersPerSecond</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Vertical speed, up positive.</semantics>
        </attribute>
        <attribute>
          <name>Bank</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Bank angle, right wing down positive.</semantics>
        </attribute>
        <attribute>
          <name>Fuel</name>
          <dataType>MassKilograms</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Fuel remaining.</semantics>
        </attribute>
        <attribute>
          <name>Phase</name>
          <dataType>FlightPhaseEnum</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Phase of flight.</semantics>
        </attribute>
        <attribute>
          <name>EngineOn</name>
          <dataType>HLAboolean</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Whether the engine is running.</semantics>
        </attribute>
      </objectClass>
      <objectClass>
        <name>PositionUpdate</name>
        <sharing>PublishSubscribe</sharing>
        <semantics>Navigation solution published by the autopilot each control step: what SBED and the route planner see as positionUpdate.</semantics>
        <attribute>
          <name>Latitude</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>WGS-84 latitude.</semantics>
        </attribute>
        <attribute>
          <name>Longitude</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>WGS-84 longitude.</semantics>
        </attribute>
        <attribute>
          <name>Altitude</name>
          <dataType>LengthMeters</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Local up, metres above home.</semantics>
        </attribute>
        <attribute>
          <name>Heading</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Nose direction.</semantics>
        </attribute>
        <attribute>
          <name>GroundSpeed</name>
          <dataType>SpeedMetersPerSecond</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Speed over the ground.</semantics>
        </attribute>
        <attribute>
          <name>Track</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Ground track.</semantics>
        </attribute>
        <attribute>
          <name>East</name>
          <dataType>LengthMeters</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Local east coordinate.</semantics>
        </attribute>
        <attribute>
          <name>North</name>
          <dataType>LengthMeters</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Local north coordinate.</semantics>
        </attribute>
      </objectClass>
      <objectClass>
        <name>AutopilotOutput</name>
        <sharing>PublishSubscribe</sharing>
        <semantics>Inner-loop setpoints sent by the autopilot to the airframe's actuators.</semantics>
        <attribute>
          <name>BankCommand</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Commanded bank angle.</semantics>
        </attribute>
        <attribute>
          <name>AirspeedCommand</name>
          <dataType>SpeedMetersPerSecond</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Commanded true airspeed.</semantics>
        </attribute>
        <attribute>
          <name>AltitudeCommand</name>
          <dataType>LengthMeters</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Commanded altitude (local up).</semantics>
        </attribute>
        <attribute>
          <name>ClimbRateLimit</name>
          <dataType>SpeedMetersPerSecond</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Largest climb or sink rate allowed while reaching the altitude.</semantics>
        </attribute>
      </objectClass>
      <objectClass>
        <name>UAVStatus</name>
        <sharing>PublishSubscribe</sharing>
        <semantics>Periodic status to the ground control station: position, velocity, fuel, health and the sequencer state.</semantics>
        <attribute>
          <name>Latitude</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>WGS-84 latitude.</semantics>
        </attribute>
        <attribute>
          <name>Longitude</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>WGS-84 longitude.</semantics>
        </attribute>
        <attribute>
          <name>Altitude</name>
          <dataType>LengthMeters</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Local up.</semantics>
        </attribute>
        <attribute>
          <name>GroundSpeed</name>
          <dataType>SpeedMetersPerSecond</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Speed over the ground.</semantics>
        </attribute>
        <attribute>
          <name>Track</name>
          <dataType>AngleDegrees</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Ground track.</semantics>
        </attribute>
        <attribute>
          <name>Fuel</name>
          <dataType>MassKilograms</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Fuel remaining.</semantics>
        </attribute>
        <attribute>
          <name>Health</name>
          <dataType>HealthEnum</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Overall health.</semantics>
        </attribute>
        <attribute>
          <name>SequencerState</name>
          <dataType>HLAASCIIstring</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Active leaf state of SBED.</semantics>
        </attribute>
        <attribute>
          <name>CurrentWaypoint</name>
          <dataType>WaypointId</dataType>
          <updateType>Periodic</updateType>
          <updateCondition>each simulation step</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Waypoint SBED is flying to.</semantics>
        </attribute>
      </objectClass></objectClass>
  </objects>
  <interactions>
    <interactionClass>
      <name>HLAinteractionRoot</name>
      <sharing>PublishSubscribe</sharing>
      <transportation>HLAreliable</transportation>
      <order>TimeStamp</order>
      <semantics>Root of the class tree.</semantics>
      <interactionClass>
        <name>FlightCommand</name>
        <sharing>PublishSubscribe</sharing>
        <transportation>HLAreliable</transportation>
        <order>TimeStamp</order>
        <semantics>A mode command from SBED to the autopilot. Only SBED sends these: it is the sole decider.</semantics>
        <interactionClass>
          <name>FlyDirect</name>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Fly straight to the waypoint.</semantics>
          <parameter>
            <name>Target</name>
            <dataType>Waypoint</dataType>
            <semantics>Waypoint to fly to.</semantics>
          </parameter>
        </interactionClass>
        <interactionClass>
          <name>FlyLeg</name>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Track the straight line from the waypoint's start point to the waypoint (survey leg).</semantics>
          <parameter>
            <name>Target</name>
            <dataType>Waypoint</dataType>
            <semantics>Leg end; its StartLatitude/StartLongitude give the leg start.</semantics>
          </parameter>
        </interactionClass>
        <interactionClass>
          <name>FlyOrbit</name>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Circle a centre at a given radius, climbing to a target altitude: the obstacle fallback.</semantics>
          <parameter>
            <name>CenterLatitude</name>
            <dataType>AngleDegrees</dataType>
            <semantics>Orbit centre latitude.</semantics>
          </parameter>
          <parameter>
            <name>CenterLongitude</name>
            <dataType>AngleDegrees</dataType>
            <semantics>Orbit centre longitude.</semantics>
          </parameter>
          <parameter>
            <name>Radius</name>
            <dataType>LengthMeters</dataType>
            <semantics>Orbit radius; at least the minimum turn radius.</semantics>
          </parameter>
          <parameter>
            <name>Direction</name>
            <dataType>OrbitDirectionEnum</dataType>
            <semantics>Sense of rotation.</semantics>
          </parameter>
          <parameter>
            <name>ClimbRate</name>
            <dataType>SpeedMetersPerSecond</dataType>
            <semantics>Climb rate while orbiting.</semantics>
          </parameter>
          <parameter>
            <name>TargetAltitude</name>
            <dataType>LengthMeters</dataType>
            <semantics>Altitude to climb to.</semantics>
          </parameter>
        </interactionClass>
        <interactionClass>
          <name>WingsLevel</name>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
          <semantics>Hold the present heading with wings level and climb to the target altitude.</semantics>
          <parameter>
            <name>ClimbRate</name>
            <dataType>SpeedMetersPerSecond</dataType>
            <semantics>Climb rate.</semantics>
          </parameter>
          <parameter>
            <name>TargetAltitude</name>
            <dataType>LengthMeters</dataType>
            <semantics>Altitude to reach.</semantics>
          </parameter>
        </interactionClass></interactionClass>
      <interactionClass>
        <name>Launch</name>
        <sharing>PublishSubscribe</sharing>
        <transportation>HLAreliable</transportation>
        <order>TimeStamp</order>
        <semantics>Start the mission: the catapult fires and SBED enters Launch.</semantics>
        <parameter>
          <name>Heading</name>
          <dataType>AngleDegrees</dataType>
          <semantics>Catapult rail heading.</semantics>
        </parameter>
      </interactionClass>
      <interactionClass>
        <name>WaypointReached</name>
        <sharing>PublishSubscribe</sharing>
        <transportation>HLAreliable</transportation>
        <order>TimeStamp</order>
        <semantics>The autopilot reached the waypoint it was flying to.</semantics>
        <parameter>
          <name>WaypointID</name>
          <dataType>WaypointId</dataType>
          <semantics>Id of the waypoint reached.</semantics>
        </parameter>
      </interactionClass>
      <interactionClass>
        <name>ObstacleDetected</name>
        <sharing>PublishSubscribe</sharing>
        <transportation>HLAreliable</transportation>
        <order>TimeStamp</order>
        <semantics>An obstacle seen by the forward-looking detector.</semantics>
        <parameter>
          <name>Distance</name>
          <dataType>LengthMeters</dataType>
          <semantics>Range to the obstacle's nearest seen point.</semantics>
        </parameter>
        <parameter>
          <name>Direction</name>
          <dataType>AngleDegrees</dataType>
          <semantics>Bearing relative to the heading, right positive, within -90..90.</semantics>
        </parameter>
        <parameter>
          <name>Height</name>
          <dataType>LengthMeters</dataType>
          <semantics>Height of the obstacle's top above the ground.</semantics>
        </parameter>
      </interactionClass>
      <interactionClass>
        <name>UpdateRoute</name>
        <sharing>PublishSubscribe</sharing>
        <transportation>HLAreliable</transportation>
        <order>TimeStamp</order>
        <semantics>New temporary waypoints from the route planner, valid only if CurID is the waypoint SBED is flying to.</semantics>
        <parameter>
          <name>CurID</name>
          <dataType>WaypointId</dataType>
          <semantics>Waypoint the plan was made for.</semantics>
        </parameter>
        <parameter>
          <name>Waypoints</name>
          <dataType>WaypointArray</dataType>
          <semantics>Temporary waypoints to insert before CurID, in flying order.</semantics>
        </parameter>
      </interactionClass>
      <interactionClass>
        <name>EngineCommand</name>
        <sharing>PublishSubscribe</sharing>
        <transportation>HLAreliable</transportation>
        <order>TimeStamp</order>
        <semantics>Engine on or off.</semantics>
        <parameter>
          <name>On</name>
          <dataType>HLAboolean</dataType>
          <semantics>True to run the engine.</semantics>
        </parameter>
      </interactionClass>
      <interactionClass>
        <name>ParachuteCommand</name>
        <sharing>PublishSubscribe</sharing>
        <transportation>HLAreliable</transportation>
        <order>TimeStamp</order>
        <semantics>Deploy the recovery parachute.</semantics>
        <parameter>
          <name>Deploy</name>
          <dataType>HLAboolean</dataType>
          <semantics>True to deploy.</semantics>
        </parameter>
      </interactionClass>
      <interactionClass>
        <name>RecoveryActuation</name>
        <sharing>PublishSubscribe</sharing>
        <transportation>HLAreliable</transportation>
        <order>TimeStamp</order>
        <semantics>What the parachute recovery system does to the airframe: cut the engine, release the canopy.</semantics>
        <parameter>
          <name>EngineCut</name>
          <dataType>HLAboolean</dataType>
          <semantics>True once the engine is cut.</semantics>
        </parameter>
        <parameter>
          <name>ParachuteDeployed</name>
          <dataType>HLAboolean</dataType>
          <semantics>True once the parachute is out.</semantics>
        </parameter>
      </interactionClass>
      <interactionClass>
        <name>SensorCommand</name>
        <sharing>PublishSubscribe</sharing>
        <transportation>HLAreliable</transportation>
        <order>TimeStamp</order>
        <semantics>Switch a sensor group on or off.</semantics>
        <parameter>
          <name>Sensor</name>
          <dataType>SensorEnum</dataType>
          <semantics>Which sensors.</semantics>
        </parameter>
        <parameter>
          <name>On</name>
          <dataType>HLAboolean</dataType>
          <semantics>On or off.</semantics>
        </parameter>
      </interactionClass>
      <interactionClass>
        <name>OperatorOverride</name>
        <sharing>PublishSubscribe</sharing>
        <transportation>HLAreliable</transportation>
        <order>TimeStamp</order>
        <semantics>An operator command from the ground control station.</semantics>
        <parameter>
          <name>Command</name>
          <dataType>OverrideCommandEnum</dataType>
          <semantics>What the operator asks for.</semantics>
        </parameter>
      </interactionClass>
      <interactionClass>
        <name>CriticalFailure</name>
        <sharing>PublishSubscribe</sharing>
        <transportation>HLAreliable</transportation>
        <order>TimeStamp</order>
        <semantics>A failure that requires emergency recovery.</semantics>
        <parameter>
          <name>Reason</name>
          <dataType>HLAASCIIstring</dataType>
          <semantics>What failed.</semantics>
        </parameter>
      </interactionClass>
      <interactionClass>
        <name>MissionEvent</name>
        <sharing>PublishSubscribe</sharing>
        <transportation>HLAreliable</transportation>
        <order>TimeStamp</order>
        <semantics>A notable event for the mission log (landed, crashed, shutdown).</semantics>
        <parameter>
          <name>Kind</name>
          <dataType>MissionEventEnum</dataType>
          <semantics>What happened.</semantics>
        </parameter>
        <parameter>
          <name>Detail</name>
          <dataType>HLAASCIIstring</dataType>
          <semantics>Free text: where, into what.</semantics>
        </parameter>
      </interactionClass></interactionClass>
  </interactions>
  <time>
    <timeStamp>
      <dataType>HLAinteger64BE</dataType>
      <semantics>Microseconds of simulated time since the start of the run.</semantics>
    </timeStamp>
    <lookahead>
      <dataType>HLAinteger64BE</dataType>
      <semantics>Microseconds.</semantics>
    </lookahead>
  </time>
  <dataTypes>
    <simpleDataTypes>
      <simpleData>
        <name>AngleDegrees</name>
        <representation>HLAfloat64BE</representation>
        <units>degree</units>
        <resolution>NA</resolution>
        <accuracy>NA</accuracy>
        <semantics>An angle in degrees.</semantics>
      </simpleData>
      <simpleData>
        <name>LengthMeters</name>
        <representation>HLAfloat64BE</representation>
        <units>m</units>
        <resolution>NA</resolution>
        <accuracy>NA</accuracy>
        <semantics>A length or distance in metres.</semantics>
      </simpleData>
      <simpleData>
        <name>SpeedMetersPerSecond</name>
        <representation>HLAfloat64BE</representation>
        <units>m/s</units>
        <resolution>NA</resolution>
        <accuracy>NA</accuracy>
        <semantics>A speed in metres per second.</semantics>
      </simpleData>
      <simpleData>
        <name>MassKilograms</name>
        <representation>HLAfloat64BE</representation>
        <units>kg</units>
        <resolution>NA</resolution>
        <accuracy>NA</accuracy>
        <semantics>A mass in kilograms.</semantics>
      </simpleData>
      <simpleData>
        <name>WaypointId</name>
        <representation>HLAinteger32BE</representation>
        <units>NA</units>
        <resolution>NA</resolution>
        <accuracy>NA</accuracy>
        <semantics>Identifier of a waypoint in the flight plan; temporary waypoints get ids of their own.</semantics>
      </simpleData>
    </simpleDataTypes>
    <enumeratedDataTypes>
      <enumeratedData>
        <name>WaypointKindEnum</name>
        <representation>HLAoctet</representation>
        <semantics>Permanent waypoints are the plan; temporary ones are inserted by the route planner.</semantics>
        <enumerator>
          <name>Permanent</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>Temporary</name>
          <value>1</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>LegKindEnum</name>
        <representation>HLAoctet</representation>
        <semantics>What flying to a waypoint is for.</semantics>
        <enumerator>
          <name>Route</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>Survey</name>
          <value>1</value>
        </enumerator>
        <enumerator>
          <name>Home</name>
          <value>2</value>
        </enumerator>
        <enumerator>
          <name>Recovery</name>
          <value>3</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>FlightPhaseEnum</name>
        <representation>HLAoctet</representation>
        <semantics>Phase of flight of the airframe.</semantics>
        <enumerator>
          <name>OnCatapult</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>Flying</name>
          <value>1</value>
        </enumerator>
        <enumerator>
          <name>UnderParachute</name>
          <value>2</value>
        </enumerator>
        <enumerator>
          <name>Landed</name>
          <value>3</value>
        </enumerator>
        <enumerator>
          <name>Crashed</name>
          <value>4</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>OrbitDirectionEnum</name>
        <representation>HLAoctet</representation>
        <semantics>Sense of rotation seen from above.</semantics>
        <enumerator>
          <name>Clockwise</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>CounterClockwise</name>
          <value>1</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>HealthEnum</name>
        <representation>HLAoctet</representation>
        <semantics>Overall health.</semantics>
        <enumerator>
          <name>Nominal</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>Degraded</name>
          <value>1</value>
        </enumerator>
        <enumerator>
          <name>Critical</name>
          <value>2</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>SensorEnum</name>
        <representation>HLAoctet</representation>
        <semantics>Sensor groups SBED switches.</semantics>
        <enumerator>
          <name>ObstacleSensors</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>SurveySensors</name>
          <value>1</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>OverrideCommandEnum</name>
        <representation>HLAoctet</representation>
        <semantics>Operator overrides.</semantics>
        <enumerator>
          <name>ReturnHome</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>Abort</name>
          <value>1</value>
        </enumerator>
      </enumeratedData>
      <enumeratedData>
        <name>MissionEventEnum</name>
        <representation>HLAoctet</representation>
        <semantics>Notable mission events.</semantics>
        <enumerator>
          <name>Landed</name>
          <value>0</value>
        </enumerator>
        <enumerator>
          <name>Crashed</name>
          <value>1</value>
        </enumerator>
        <enumerator>
          <name>Shutdown</name>
          <value>2</value>
        </enumerator>
        <enumerator>
          <name>Aborted</name>
          <value>3</value>
        </enumerator>
      </enumeratedData>
    </enumeratedDataTypes>
    <arrayDataTypes>
      <arrayData>
        <name>WaypointArray</name>
        <dataType>Waypoint</dataType>
        <cardinality>Dynamic</cardinality>
        <encoding>HLAvariableArray</encoding>
        <semantics>Waypoints in flying order.</semantics>
      </arrayData>
    </arrayDataTypes>
    <fixedRecordDataTypes>
      <fixedRecordData>
        <name>LocalPosition</name>
        <encoding>HLAfixedRecord</encoding>
        <semantics>A point in the local east-north-up frame.</semantics>
        <field>
          <name>East</name>
          <dataType>LengthMeters</dataType>
          <semantics>East of home.</semantics>
        </field>
        <field>
          <name>North</name>
          <dataType>LengthMeters</dataType>
          <semantics>North of home.</semantics>
        </field>
        <field>
          <name>Up</name>
          <dataType>LengthMeters</dataType>
          <semantics>Above home.</semantics>
        </field>
      </fixedRecordData>
      <fixedRecordData>
        <name>Waypoint</name>
        <encoding>HLAfixedRecord</encoding>
        <semantics>A flight-plan waypoint (thesis ch. 6): survey-leg waypoints also carry the start of their straight track.</semantics>
        <field>
          <name>Id</name>
          <dataType>WaypointId</dataType>
          <semantics>Unique id.</semantics>
        </field>
        <field>
          <name>Kind</name>
          <dataType>WaypointKindEnum</dataType>
          <semantics>Permanent or temporary.</semantics>
        </field>
        <field>
          <name>Leg</name>
          <dataType>LegKindEnum</dataType>
          <semantics>Route, survey, home or recovery.</semantics>
        </field>
        <field>
          <name>Latitude</name>
          <dataType>AngleDegrees</dataType>
          <semantics>Target latitude.</semantics>
        </field>
        <field>
          <name>Longitude</name>
          <dataType>AngleDegrees</dataType>
          <semantics>Target longitude.</semantics>
        </field>
        <field>
          <name>Altitude</name>
          <dataType>LengthMeters</dataType>
          <semantics>Target altitude, local up.</semantics>
        </field>
        <field>
          <name>Speed</name>
          <dataType>SpeedMetersPerSecond</dataType>
          <semantics>Airspeed to fly.</semantics>
        </field>
        <field>
          <name>StartLatitude</name>
          <dataType>AngleDegrees</dataType>
          <semantics>Leg start latitude (survey legs).</semantics>
        </field>
        <field>
          <name>StartLongitude</name>
          <dataType>AngleDegrees</dataType>
          <semantics>Leg start longitude (survey legs).</semantics>
        </field>
      </fixedRecordData>
    </fixedRecordDataTypes>
  </dataTypes>
</objectModel>
