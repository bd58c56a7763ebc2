<?xml version="1.0" encoding="UTF-8"?>
<!--
++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++
+ Copyright (C) 2007-2020 Laboratório de Sistemas e Tecnologia Subaquática   +
+ Departamento de Engenharia Electrotécnica e de Computadores                +
+ Rua Dr. Roberto Frias, 4200-465 Porto, Portugal                            +
++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++
+ Copyright 2025 OceanScan - Marine Systems & Technology, Lda.               +
++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++++
-->
<!-- imcgen test data: an excerpt of OceanScan's IMC.xml 5.5.10 (github.com/oceanscan/imc,
     IMC.xml at commit 0156ff7b24c0a6bf941b724461b9095f5ec6ec0e): its header, footer, units,
     enumerations, one message group and twelve of its messages, each element and attribute
     as OceanScan wrote it, the <description> elements left out. See README.md. -->
<messages xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
          xsi:noNamespaceSchemaLocation="IMC.xsd"
          name="IMC"
          long-name="Inter Module Communication"
          version="5.5.10">

  <units>
    <unit abbrev="A" name="Ampere"/>
    <unit abbrev="bit" name="Bit"/>
    <unit abbrev="bps" name="Bits per second"/>
    <unit abbrev="byte" name="Byte"/>
    <unit abbrev="g" name="Gravity acceleration"/>
    <unit abbrev="cm" name="Centimeter"/>
    <unit abbrev="cm/s" name="Centimeter per second"/>
    <unit abbrev="dm" name="Decimeter"/>
    <unit abbrev="dB" name="Decibel"/>
    <unit abbrev="dB/m" name="Decibel per meter"/>
    <unit abbrev="dBHz" name="Decibel hertz"/>
    <unit abbrev="dBm" name="Decibel milliwatts."/>
    <unit abbrev="°" name="Degree"/>
    <unit abbrev="°C" name="Degree Celsius"/>
    <unit abbrev="G" name="Gauss"/>
    <unit abbrev="hPa" name="Hectopascal"/>
    <unit abbrev="Hz" name="Hertz"/>
    <unit abbrev="kg/m/m/m" name="Kilogram per cubic metre"/>
    <unit abbrev="MiB" name="Mebibyte"/>
    <unit abbrev="KiB" name="Kiloibyte"/>
    <unit abbrev="mAh" name="Milliampere hour"/>
    <unit abbrev="m" name="Meter"/>
    <unit abbrev="m/s" name="Meter per second"/>
    <unit abbrev="m/s/s" name="Meter per square second"/>
    <unit abbrev="Mbps" name="Megabits per second"/>
    <unit abbrev="ms" name="Millisecond"/>
    <unit abbrev="µs" name="Microsecond"/>
    <unit abbrev="min" name="Minute"/>
    <unit abbrev="ns" name="Nanosecond"/>
    <unit abbrev="S/m" name="Siemens per meter"/>
    <unit abbrev="kg" name="Kilogram"/>
    <unit abbrev="kn" name="Knots"/>
    <unit abbrev="Nm" name="Newton meter"/>
    <unit abbrev="NTU" name="Nephelometric Turbidity Unit"/>
    <unit abbrev="N" name="Newton"/>
    <unit abbrev="Pa" name="Pascal"/>
    <unit abbrev="%" name="Percent"/>
    <unit abbrev="PPM" name="Parts per million"/>
    <unit abbrev="PPB" name="Parts per billion"/>
    <unit abbrev="PSU" name="Pratical Salinity Unit"/>
    <unit abbrev="1/m" name="Inverse Meter"/>
    <unit abbrev="px" name="Pixel"/>
    <unit abbrev="mg/L" name="Milligram per liter"/>
    <unit abbrev="µg/L" name="Microgram per liter"/>
    <unit abbrev="µM" name="Micromolar"/>
    <unit abbrev="rad" name="Radian"/>
    <unit abbrev="rad/s" name="Radian per second"/>
    <unit abbrev="rpm" name="Revolutions per minute"/>
    <unit abbrev="rpm/s" name="Revolutions per minute per second"/>
    <unit abbrev="s" name="Second"/>
    <unit abbrev="V" name="Volt"/>
    <unit abbrev="mV" name="Millivolt"/>
    <unit abbrev="Enumerated" name="Enumeration of integer values"/>
    <unit abbrev="List" name="Comma separated list of values"/>
    <unit abbrev="Bitfield" name="Bit field"/>
    <unit abbrev="TupleList" name="List of key/value tuples"/>
  </units>

  <enumerations>
    <def name="Boolean Value" abbrev="Boolean" prefix="BOOL">
      <value id="0" name="False" abbrev="FALSE"/>
      <value id="1" name="True" abbrev="TRUE"/>
    </def>

    <def name="Controlled Mode" abbrev="ControlledMode" prefix="CTLMD">
      <value id="0" name="Relinquish / Handoff Control" abbrev="RELINQUISH_HANDOFF_CTL"/>
      <value id="1" name="Request Control" abbrev="REQUEST_CTL"/>
      <value id="2" name="Override Control" abbrev="OVERRIDE_CTL"/>
    </def>

    <def name="Speed Units" abbrev="SpeedUnits" prefix="SUNITS">
      <value id="0" name="Meters per second" abbrev="METERS_PS"/>
      <value id="1" name="RPM" abbrev="RPM"/>
      <value id="2" name="Percentage" abbrev="PERCENTAGE"/>
    </def>

    <def name="System Type" abbrev="SystemType" prefix="SYSTEMTYPE">
      <value id="0" name="CCU" abbrev="CCU"/>
      <value id="1" name="Human-portable Sensor" abbrev="HUMANSENSOR"/>
      <value id="2" name="UUV" abbrev="UUV"/>
      <value id="3" name="USV" abbrev="USV"/>
      <value id="4" name="UAV" abbrev="UAV"/>
      <value id="5" name="UGV" abbrev="UGV"/>
      <value id="6" name="Static sensor" abbrev="STATICSENSOR"/>
      <value id="7" name="Mobile sensor" abbrev="MOBILESENSOR"/>
      <value id="8" name="Wireless Sensor Network" abbrev="WSN"/>
    </def>

    <def name="Z Units" abbrev="ZUnits" prefix="Z" >
      <value id="0" name="None" abbrev="NONE"/>
      <value id="1" name="Depth" abbrev="DEPTH"/>
      <value id="2" name="Altitude" abbrev="ALTITUDE"/>
      <value id="3" name="Height" abbrev="HEIGHT"/>
    </def>

    <def name="RSSI Units" abbrev="RSSIUnits" prefix="RSSIUNITS">
      <value id="0" name="Decibel" abbrev="dB"/>
      <value id="1" name="Percentage" abbrev="PERCENTAGE"/>
    </def>

    <def name="UAV Type" abbrev="UAVType" prefix="UAVTYPE">
      <value id="0" name="Fixed-Wing" abbrev="FIXEDWING"/>
      <value id="1" name="Copter" abbrev="COPTER"/>
      <value id="2" name="Vtol" abbrev="VTOL"/>
    </def>
  </enumerations>

  <message-groups>
    <message-group name="TypedEntityParametersOptions" abbrev="TypedEntityParametersOptions">
      <message-type abbrev="TypedEntityParameter"/>
      <message-type abbrev="TypedEntityParameterEditor"/>
    </message-group>

  </message-groups>

  <flags>
    <flag abbrev="periodic" name="Periodic" />
    <flag abbrev="deprecated" name="Deprecated" />
  </flags> 

  <header>
    <field name="Synchronization Number" abbrev="sync" type="uint16_t" value="0xFE55" fixed="true">
    </field>
    <field name="Message Identification Number" abbrev="mgid" type="uint16_t">
    </field>
    <field name="Message size" abbrev="size" type="uint16_t" unit="byte">
    </field>
    <field name="Time stamp" abbrev="timestamp" type="fp64_t" unit="s">
    </field>
    <field name="Source Address" abbrev="src" type="uint16_t">
    </field>
    <field name="Source Entity" abbrev="src_ent" type="uint8_t">
    </field>
    <field name="Destination Address" abbrev="dst" type="uint16_t">
    </field>
    <field name="Destination Entity" abbrev="dst_ent" type="uint8_t">
    </field>
  </header>

  <footer>
    <field name="Check Sum (CRC-16-IBM)" abbrev="crc16" type="uint16_t">
    </field>
  </footer>


  <!-- Core -->
  <message id="1" name="Entity State" abbrev="EntityState" source="vehicle" category="Core">
    <field name="State" abbrev="state" type="uint8_t" unit="Enumerated" prefix="ESTA">
      <value id="0" name="Bootstrapping" abbrev="BOOT"/>
      <value id="1" name="Normal Operation" abbrev="NORMAL"/>
      <value id="2" name="Fault" abbrev="FAULT"/>
      <value id="3" name="Error" abbrev="ERROR"/>
      <value id="4" name="Failure" abbrev="FAILURE"/>
    </field>
    <field name="Flags" abbrev="flags" type="uint8_t" unit="Bitfield" prefix="EFLA">
      <value id="0x01" abbrev="HUMAN_INTERVENTION" name="Human Intervention Required"/>
    </field>
    <field name="Complementary description" type="plaintext" abbrev="description">
    </field>
  </message>

  <!--  Networking Messages -->
  <message id="150" name="Heartbeat" abbrev="Heartbeat" source="vehicle,ccu" flags="periodic" category="Networking">
  </message>

  <message id="151" name="Announce" abbrev="Announce" source="vehicle,ccu" category="Networking">
    <field name="System Name" abbrev="sys_name" type="plaintext">
    </field>
    <field name="System Type" abbrev="sys_type" type="uint8_t" unit="Enumerated" enum-def="SystemType">
    </field>
    <field name="Control Owner" abbrev="owner" type="uint16_t">
    </field>
    <field name="Latitude WGS-84" abbrev="lat" type="fp64_t" unit="rad" min="-1.5707963267948966" max="1.5707963267948966">
    </field>
    <field name="Longitude WGS-84" abbrev="lon" type="fp64_t" unit="rad" min="-3.141592653589793" max="3.141592653589793">
    </field>
    <field name="Height WGS-84" abbrev="height" type="fp32_t" unit="m">
    </field>
    <field name="Services" abbrev="services" type="plaintext">
    </field>
  </message>

  <message id="216" name="Acoustic Transmission Status" abbrev="AcousticStatus" category="Acoustic Communication">
    <field name="Request Identifier" abbrev="req_id" type="uint16_t">
    </field>
    <field name="Type" abbrev="type" type="uint8_t" unit="Enumerated" prefix="TYPE">
      <value id="0" abbrev="ABORT" name="Abort"/>
      <value id="1" abbrev="RANGE" name="Range"/>
      <value id="2" abbrev="REVERSE_RANGE" name="Reverse Range"/>
      <value id="3" abbrev="MSG" name="Message"/>
      <value id="4" abbrev="RAW" name="Raw"/>
    </field>
    <field name="Status" abbrev="status" type="uint8_t" unit="Enumerated" prefix="STATUS">
      <value id="0" abbrev="QUEUED" name="Queued"/>
      <value id="1" abbrev="IN_PROGRESS" name="In Progress"/>
      <value id="2" abbrev="SENT" name="Sent"/>
      <value id="3" abbrev="RANGE_RECEIVED" name="Range Received"/>
      <value id="4" abbrev="DELIVERED" name="Delivered"/>
      <value id="100" abbrev="BUSY" name="Busy"/>
      <value id="101" abbrev="INPUT_FAILURE" name="Input Error"/>
      <value id="102" abbrev="ERROR" name="Error trying to send acoustic text"/>
      <value id="103" abbrev="INV_ADDR" name="Invalid address"/>
      <value id="255" abbrev="UNSUPPORTED" name="Message Type is not defined or is unsupported"/>
    </field>
    <field name="Information" abbrev="info" type="plaintext">
    </field>
    <field name="Range" abbrev="range" type="fp32_t" unit="m">
    </field>
  </message>

  <!-- Sensors -->
  <message id="276" name="Sonar Data" abbrev="SonarData" source="vehicle" flags="periodic" category="Sensors">
    <field name="Type" abbrev="type" type="uint8_t" unit="Enumerated" prefix="ST">
      <value id="0" name="Sidescan" abbrev="SIDESCAN"/>
      <value id="1" name="Echo Sounder" abbrev="ECHOSOUNDER"/>
      <value id="2" name="Multibeam" abbrev="MULTIBEAM"/>
      <value id="3" name="Pencil Beam" abbrev="PENCILBEAM"/>
    </field>
    <field name="Frequency" abbrev="frequency" type="uint32_t" unit="Hz">
    </field>
    <field name="Minimum Range" abbrev="min_range" type="uint16_t" unit="m">
    </field>
    <field name="Maximum Range" abbrev="max_range" type="uint16_t" unit="m">
    </field>
    <field name="Bits Per Data Point" abbrev="bits_per_point" type="uint8_t" unit="bit">
    </field>
    <field name="Scaling Factor" abbrev="scale_factor" type="fp32_t">
    </field>
    <field name="Beam Configuration" abbrev="beam_config" type="message-list" message-type="BeamConfig">
    </field>
    <field name="Data" abbrev="data" type="rawdata">
    </field>
  </message>

  <message id="282" name="Device State" abbrev="DeviceState" source="vehicle" category="Sensors">
    <field name="Device Position - X" abbrev="x" type="fp32_t" unit="m">
    </field>
    <field name="Device Position - Y" abbrev="y" type="fp32_t" unit="m">
    </field>
    <field name="Device Position - Z" abbrev="z" type="fp32_t" unit="m">
    </field>
    <field name="Device Rotation - X" abbrev="phi" type="fp32_t" unit="rad">
    </field>
    <field name="Device Rotation - Y" abbrev="theta" type="fp32_t" unit="rad">
    </field>
    <field name="Device Rotation - Z" abbrev="psi" type="fp32_t" unit="rad">
    </field>
  </message>

  <message id="283" name="Beam Configuration" abbrev="BeamConfig" source="vehicle" category="Sensors">
    <field name="Beam Width" abbrev="beam_width" type="fp32_t" unit="rad" min="0" max="3.141592653589793">
    </field>
    <field name="Beam Height" abbrev="beam_height" type="fp32_t" unit="rad" min="0" max="3.141592653589793">
    </field>
  </message>

    <message id="2016" name="Query Typed Entity Parameters" abbrev="QueryTypedEntityParameters" source="vehicle" category="CCU">
    <field name="Operation" abbrev="op" type="uint8_t" unit="Enumerated" prefix="OP">
      <value id="0" name="Request" abbrev="REQUEST" />
      <value id="1" name="Reply" abbrev="REPLY" />
    </field>
    <field name="Request identitier" abbrev="request_id" type="uint32_t">
    </field>
    <field name="Entity Name" abbrev="entity_name" type="plaintext">
    </field>
    <field name="Parameters" abbrev="parameters" type="message-list" message-type="TypedEntityParametersOptions">
    </field>
  </message>

  <message id="2017" name="Typed Entity Parameter" abbrev="TypedEntityParameter" source="vehicle" category="CCU">
    <field name="Parameter Name" abbrev="name" type="plaintext">
    </field>
    <field name="Type" abbrev="type" type="uint8_t" unit="Enumerated" prefix="TYPE">
      <value id="1" name="Boolean Domain" abbrev="BOOL" />
      <value id="2" name="Integer Domain" abbrev="INT" />
      <value id="3" name="Float Domain" abbrev="FLOAT" />
      <value id="4" name="String Domain" abbrev="STRING" />
      <value id="5" name="List of Booleans" abbrev="LIST_BOOL" />
      <value id="6" name="List of Integers" abbrev="LIST_INT" />
      <value id="7" name="List of Floats" abbrev="LIST_FLOAT" />
      <value id="8" name="List of Strings" abbrev="LIST_STRING" />
    </field>
    <field name="Default Value" abbrev="default_value" type="plaintext">
    </field>
    <field name="Units" abbrev="units" type="plaintext">
    </field>
    <field name="Description" abbrev="description" type="plaintext">
    </field>
    <field name="Values List" abbrev="values_list" type="plaintext">
    </field>
    <field name="Min Value" abbrev="min_value" type="fp32_t">
    </field>
    <field name="Max Value" abbrev="max_value" type="fp32_t">
    </field>
    <field name="List Min Size" abbrev="list_min_size" type="uint8_t">
    </field>
    <field name="List Max Size" abbrev="list_max_size" type="uint8_t">
    </field>
    <field name="Values If List" abbrev="values_if_list" type="message-list" message-type="ValuesIf">
    </field>
    <field name="Visibility" abbrev="visibility" type="uint8_t" unit="Enumerated" prefix="VISIBILITY">
      <value id="0" name="User" abbrev="USER" />
      <value id="1" name="Developer" abbrev="DEVELOPER" />
    </field>
    <field name="Scope" abbrev="scope" type="uint8_t" unit="Enumerated" prefix="SCOPE">
      <value id="0" name="Global" abbrev="GLOBAL" />
      <value id="1" name="Idle" abbrev="IDLE" />
      <value id="2" name="Plan" abbrev="PLAN" />
      <value id="3" name="Maneuver" abbrev="MANEUVER" />
    </field>
  </message>

  <message id="2018" name="Values If" abbrev="ValuesIf" source="ccu,vehicle" category="Networking">
    <field name="Param" abbrev="param" type="plaintext">
    </field>
    <field name="Value" abbrev="value" type="plaintext">
    </field>
    <field name="Values List" abbrev="values_list" type="plaintext">
    </field>
  </message>
  
  <message id="2019" name="Directional Sonar Data" abbrev="DirSonarData" source="vehicle" flags="periodic" category="Sensors">
    <field name="Relative Pose" abbrev="pose" type="message" message-type="DeviceState">
    </field>
    <field name="Measurement" abbrev="measurement" type="message" message-type="SonarData">
    </field>
  </message>

  <message id="2036" name="Typed Entity Parameter Editor" abbrev="TypedEntityParameterEditor" source="ccu,vehicle" category="CCU">
    <field name="Value" abbrev="value" type="plaintext">
    </field>
  </message>
</messages>
