<?xml version="1.0" encoding="UTF-8"?>
<!-- IMC 5.5 (sync 0xFE55): a few messages of LSTS's IMC.xml, taken from
     ../shared/imc/history/881dc16-after.xml with the sync number of 5.5. -->
<messages xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="IMC.xsd" name="IMC" long-name="Inter Module Communication" version="5.5.0">
  <description>
    A few messages of IMC in the layout of IMC 5.5: the header's synchronisation
    number is 0xFE55 (5.4.x has 0xFE54), and the typed entity parameter messages
    are as LSTS's commit 881dc16 left them (a message group for the parameter list,
    TypedEntityParameterEditor). imcgen's test of a spec with another sync number.
  </description>
  <types>
    <description>
      Messages and packets can be viewed as a finite collection of
      fields. The list of valid field types is presented below.
    </description>
    <type name="int8_t" size="1">
      <description>
        8 bit signed integer.
      </description>
    </type>
    <type name="uint8_t" size="1">
      <description>
        8 bit unsigned integer.
      </description>
    </type>
    <type name="int16_t" size="2">
      <description>
        16 bit signed integer.
      </description>
    </type>
    <type name="uint16_t" size="2">
      <description>
        16 bit unsigned integer.
      </description>
    </type>
    <type name="int32_t" size="4">
      <description>
        32 bit signed integer.
      </description>
    </type>
    <type name="uint32_t" size="4">
      <description>
        32 bit unsigned integer.
      </description>
    </type>
    <type name="int64_t" size="8">
      <description>
        A 64 bit signed integer
      </description>
    </type>
    <type name="fp32_t" size="4">
      <description>
        32 bit single precision floating point number in IEEE 754 format.
      </description>
    </type>
    <type name="fp64_t" size="8">
      <description>
        64 bit double precision floating point number in IEEE 754 format.
      </description>
    </type>
    <type name="rawdata">
      <description>
        Variable length byte stream.
      </description>
    </type>
    <type name="plaintext">
      <description>
        Variable length ASCII character stream.
      </description>
    </type>
    <type name="message">
      <description>
        An inline message. Useful for encapsulating other messages.
      </description>
    </type>
    <type name="message-list">
      <description>
        A list of messages.
      </description>
    </type>
  </types>
  <units>
    <description>
      The following table lists the units used in the subsequent
      chapters.
    </description>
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
    <unit abbrev="m" name="Meter"/>
    <unit abbrev="m/s" name="Meter per second"/>
    <unit abbrev="m/s/s" name="Meter per square second"/>
    <unit abbrev="Mbps" name="Megabits per second"/>
    <unit abbrev="ms" name="Millisecond"/>
    <unit abbrev="µs" name="Microsecond"/>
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
    <unit abbrev="µg/L" name="Microgram per liter"/>
    <unit abbrev="µM" name="Micromolar"/>
    <unit abbrev="rad" name="Radian"/>
    <unit abbrev="rad/s" name="Radian per second"/>
    <unit abbrev="rpm" name="Revolutions per minute"/>
    <unit abbrev="rpm/s" name="Revolutions per minute per second"/>
    <unit abbrev="s" name="Second"/>
    <unit abbrev="V" name="Volt"/>
    <unit abbrev="Enumerated" name="Enumeration of integer values"/>
    <unit abbrev="List" name="Comma separated list of values"/>
    <unit abbrev="Bitfield" name="Bit field"/>
    <unit abbrev="TupleList" name="List of key/value tuples">
      <description>
        This unit is a list of label/value tuples and is only valid in
        plaintext fields. The label and value portions of a tuple are
        separated using the equal sign (=) and tuples are separated
        using the semicolon character (;). These delimiting characters
        must not be used elsewhere. Leading and trailing semicolons
        must be removed.
        Examples: "label1=12;label2=3" or "label1=12" or "label1=test_2".
      </description>
    </unit>
  </units>
  <flags>
    <flag abbrev="periodic" name="Periodic"/>
    <flag abbrev="deprecated" name="Deprecated"/>
  </flags>
  <categories>
    <category name="Core"/>
    <category name="Acoustic Communication"/>
    <category name="Acoustic Networking"/>
    <category name="Actuation"/>
    <category name="Autonomy"/>
    <category name="CCU"/>
    <category name="Development"/>
    <category name="Guidance"/>
    <category name="Maneuvering"/>
    <category name="Navigation"/>
    <category name="Networking"/>
    <category name="Plan Supervision"/>
    <category name="Sensors"/>
    <category name="Simulation"/>
    <category name="Storage"/>
    <category name="Vehicle Supervision"/>
    <category name="Vision"/>
    <category name="Custom"/>
    <category name="External"/>
  </categories>
  <enumerations>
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
  </enumerations>
  <message-groups>
    <message-group name="RemoteData" abbrev="TypedEntityParametersOptions">
      <message-type abbrev="TypedEntityParameter"/>
      <message-type abbrev="TypedEntityParameterEditor"/>
    </message-group>
  </message-groups>
  <header>
    <description>
      The packet header contains handling information in the form of
      supplemental fields, it is always placed at the beginning of a
      packet.
    </description>
    <field name="Synchronization Number" abbrev="sync" type="uint16_t" value="0xFE55" fixed="true">
      <description>
        The synchronization number marks the beginning of a packet.

        It denotes the packet API version and can be used to deduce
        the byte order of the sending host.

        It encodes value 0xFE[major][minor] where [major] equals the
        major version number of the protocol and [minor] equals the
        minor version of the protocol.

        The packet recipient is responsible for the correct
        interpretation of the synchronization number and byte order
        conversions.
      </description>
    </field>
    <field name="Message Identification Number" abbrev="mgid" type="uint16_t">
      <description>
        The identification number of the message contained in the
        packet. This field is used for correct message interpretation
        and deserialization.
      </description>
    </field>
    <field name="Message size" abbrev="size" type="uint16_t" unit="byte">
      <description>
        The size of the message data in the packet.
      </description>
    </field>
    <field name="Time stamp" abbrev="timestamp" type="fp64_t" unit="s">
      <description>
        The time when the packet was sent, as seen by the packet
        dispatcher. The number of seconds is represented in Universal
        Coordinated Time (UCT) in seconds since Jan 1, 1970 using IEEE
        double precision floating point numbers.
      </description>
    </field>
    <field name="Source Address" abbrev="src" type="uint16_t">
      <description>
        The Source IMC system ID.
      </description>
    </field>
    <field name="Source Entity" abbrev="src_ent" type="uint8_t">
      <description>
        The entity generating this message at the source address.
      </description>
    </field>
    <field name="Destination Address" abbrev="dst" type="uint16_t">
      <description>
        The Destination IMC system ID.
      </description>
    </field>
    <field name="Destination Entity" abbrev="dst_ent" type="uint8_t">
      <description>
        The entity that should process this message at the destination
        address.
      </description>
    </field>
  </header>
  <footer>
    <description>
      The packet footer contains validation information in the form of
      supplemental fields, it is always placed at the end of a packet.
    </description>
    <field name="Check Sum (CRC-16-IBM)" abbrev="crc16" type="uint16_t">
      <description>
        The check sum field is computed using the CRC-16-IBM with
        polynomial 0x8005 (x^16 + x^15 + x^2 + 1). The data
        contributing for the CRC includes all preceding header and
        message bytes.
      </description>
    </field>
  </footer>
  <message id="1" name="Entity State" abbrev="EntityState" source="vehicle" category="Core">
    <description>
      State reported by an entity in the vehicle. The source entity is
      identified in the message header.
    </description>
    <field name="State" abbrev="state" type="uint8_t" unit="Enumerated" prefix="ESTA">
      <description>
        State of entity.
      </description>
      <value id="0" name="Bootstrapping" abbrev="BOOT"/>
      <value id="1" name="Normal Operation" abbrev="NORMAL"/>
      <value id="2" name="Fault" abbrev="FAULT"/>
      <value id="3" name="Error" abbrev="ERROR"/>
      <value id="4" name="Failure" abbrev="FAILURE"/>
    </field>
    <field name="Flags" abbrev="flags" type="uint8_t" unit="Bitfield" prefix="EFLA">
      <description>
        Complementary entity state flags.
      </description>
      <value id="0x01" abbrev="HUMAN_INTERVENTION" name="Human Intervention Required"/>
    </field>
    <field name="Complementary description" type="plaintext" abbrev="description">
      <description>
        Complementary human-readable description of entity state.
      </description>
    </field>
  </message>
  <message id="150" name="Heartbeat" abbrev="Heartbeat" source="vehicle,ccu" flags="periodic" category="Networking">
    <description>
      The Heartbeat message is used to inform other modules that the
      sending entity's system is running normally and communications
      are alive.
    </description>
  </message>
  <message id="151" name="Announce" abbrev="Announce" source="vehicle,ccu" category="Networking">
    <description>
      A system description that is to be broadcasted to other systems.
    </description>
    <field name="System Name" abbrev="sys_name" type="plaintext">
      <description>
        System name.
      </description>
    </field>
    <field name="System Type" abbrev="sys_type" type="uint8_t" unit="Enumerated" enum-def="SystemType">
      <description>
        System type.
      </description>
    </field>
    <field name="Control Owner" abbrev="owner" type="uint16_t">
      <description>
        The owner IMC system ID.
      </description>
    </field>
    <field name="Latitude WGS-84" abbrev="lat" type="fp64_t" unit="rad" min="-1.5707963267948966" max="1.5707963267948966">
      <description>
        WGS-84 Latitude. If lat=0 and lon=0 means location value is unknown.
      </description>
    </field>
    <field name="Longitude WGS-84" abbrev="lon" type="fp64_t" unit="rad" min="-3.141592653589793" max="3.141592653589793">
      <description>
        WGS-84 Longitude. If lat=0 and lon=0 means location value is unknown.
      </description>
    </field>
    <field name="Height WGS-84" abbrev="height" type="fp32_t" unit="m">
      <description>
        Height above WGS-84 ellipsoid.
      </description>
    </field>
    <field name="Services" abbrev="services" type="plaintext">
      <description>
        Semicolon separated list of URLs. Examples of such URLs are:

        - *imc+udp://192.168.106.34:6002/*
        - *dune://0.0.0.0/uid/1294925553839635/*
        - *http://192.168.106.34/dune/*.
      </description>
    </field>
  </message>
  <message id="2016" name="Query Typed Entity Parameters" abbrev="QueryTypedEntityParameters" source="vehicle" category="CCU">
    <description>This message can be used to query/report the entities and respective parameters in the system</description>
    <field name="Operation" abbrev="op" type="uint8_t" unit="Enumerated" prefix="OP">
      <description>
        Operation to perform.
      </description>
      <value id="0" name="Request" abbrev="REQUEST"/>
      <value id="1" name="Reply" abbrev="REPLY"/>
    </field>
    <field name="Request identitier" abbrev="request_id" type="uint32_t">
      <description>Echoes the request_id in the request</description>
    </field>
    <field name="Entity Name" abbrev="entity_name" type="plaintext">
      <description>Entity Label of the task that's replying to the request</description>
    </field>
    <field name="Parameters" abbrev="parameters" type="message-list" message-type="TypedEntityParametersOptions">
      <description>
        Contains an optionally defined List of TypedEntityParameter as a response to a TypedEntityParamaters Request.
        Additionally, if the entity has a custom editor, this message will contain the information to load it with a
        single TypedEntityParameterOptions message in the list.
      </description>
    </field>
  </message>
  <message id="2017" name="Typed Entity Parameter" abbrev="TypedEntityParameter" source="vehicle" category="CCU">
    <description>
      Entity parameter with all the data that defines an entity parameter.
    </description>
    <field name="Parameter Name" abbrev="name" type="plaintext">
      <description>
        Name of the parameter.
      </description>
    </field>
    <field name="Type" abbrev="type" type="uint8_t" unit="Enumerated" prefix="TYPE">
      <value id="1" name="Boolean Domain" abbrev="BOOL"/>
      <value id="2" name="Integer Domain" abbrev="INT"/>
      <value id="3" name="Float Domain" abbrev="FLOAT"/>
      <value id="4" name="String Domain" abbrev="STRING"/>
      <value id="5" name="List of Booleans" abbrev="LIST_BOOL"/>
      <value id="6" name="List of Integers" abbrev="LIST_INT"/>
      <value id="7" name="List of Floats" abbrev="LIST_FLOAT"/>
      <value id="8" name="List of Strings" abbrev="LIST_STRING"/>
    </field>
    <field name="Default Value" abbrev="default_value" type="plaintext">
      <description>
        Default value of the parameter.
      </description>
    </field>
    <field name="Units" abbrev="units" type="plaintext">
      <description>
        The units of the field, if applicable
      </description>
    </field>
    <field name="Description" abbrev="description" type="plaintext">
      <description>
        Description of the parameter
      </description>
    </field>
    <field name="Values List" abbrev="values_list" type="plaintext">
      <description>
        Comma-separated list of possible values
      </description>
    </field>
    <field name="Min Value" abbrev="min_value" type="fp32_t">
      <description>
        Optional. Min value of the parameter
      </description>
    </field>
    <field name="Max Value" abbrev="max_value" type="fp32_t">
      <description>
        Optional. Max value of the parameter
      </description>
    </field>
    <field name="List Min Size" abbrev="list_min_size" type="uint8_t">
      <description>
        When the parameter is a list, list_min_size indicates the minimum size of the list
      </description>
    </field>
    <field name="List Max Size" abbrev="list_max_size" type="uint8_t">
      <description>
        When the parameter is a list, list_max_size indicates the maximum size of the list
      </description>
    </field>
    <field name="Values If List" abbrev="values_if_list" type="message-list" message-type="ValuesIf">
      <description>
        A list of ValuesIf messages
      </description>
    </field>
    <field name="Visibility" abbrev="visibility" type="uint8_t" unit="Enumerated" prefix="VISIBILITY">
      <value id="0" name="User" abbrev="USER">
        <description>
          Parameter is visible and editable by the user.
        </description>
      </value>
      <value id="1" name="Developer" abbrev="DEVELOPER">
        <description>
          Parameter is visible and editable by the user bu in developer view.
        </description>
      </value>
      <value id="2" name="User - Not Editable" abbrev="USER_NOT_EDITABLE">
        <description>
          The same as for User, but the parameter is not editable.
        </description>
      </value>
      <value id="3" name="Developer - Not Editable" abbrev="DEVELOPER_NOT_EDITABLE">
        <description>
          The same as for Developer, but the parameter is not editable.
        </description>
      </value>
    </field>
    <field name="Scope" abbrev="scope" type="uint8_t" unit="Enumerated" prefix="SCOPE">
      <value id="0" name="Global" abbrev="GLOBAL"/>
      <value id="1" name="Idle" abbrev="IDLE"/>
      <value id="2" name="Plan" abbrev="PLAN"/>
      <value id="3" name="Maneuver" abbrev="MANEUVER"/>
    </field>
  </message>
  <message id="2018" name="Values If" abbrev="ValuesIf" source="ccu,vehicle" category="CCU">
    <description>This message is used to describe the ValuesIf content of a TypedEntityParameter.</description>
    <field name="Param" abbrev="param" type="plaintext">
      <description>Name of parameter to compare</description>
    </field>
    <field name="Value" abbrev="value" type="plaintext">
      <description>Value to compare</description>
    </field>
    <field name="Values List" abbrev="values_list" type="plaintext">
      <description>List of possible values if param=value</description>
    </field>
  </message>
  <message id="2019" name="Typed Entity Parameter Editor" abbrev="TypedEntityParameterEditor" source="ccu,vehicle" category="CCU">
    <description>This message is used to describe the ValuesIf content of a TypedEntityParameter.</description>
    <field name="Value" abbrev="value" type="plaintext">
      <description>
        String name of the editor to be used for this entity parameters.
        This value is advisory only. The receiving end should try to honor it,
        for the edition respect more complicated logic that Values-If can provide.
      </description>
    </field>
  </message>
</messages>
