<?xml version="1.0" encoding="UTF-8"?>
<!--
  imcgen's own IMC specification: the autonomy messages of IMC
  (TREX Observation 651, TREX Command 652, TREX Operation 655,
  TREX Attribute 656, TREX Token 657, TREX Plan 658 and Event 660),
  written in IMC.xml's format so that one loader reads it and LSTS's specs.
-->
<messages xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
          xsi:noNamespaceSchemaLocation="IMC.xsd"
          name="IMC"
          long-name="Inter Module Communication"
          version="5.4.31">

  <description>
    The autonomy messages of the Inter Module Communication protocol:
    the messages exchanged with the TREX executive and the generic
    Event message. Every packet is a 20-byte header, the message
    payload laid out by the message's fields, and a CRC-16 footer.
  </description>

  <types>
    <description>
      The field types of IMC. Integers and floating point numbers
      have a fixed size; the other types have a variable length.
    </description>
    <type name="int8_t" size="1">
      <description>8 bit signed integer.</description>
    </type>
    <type name="uint8_t" size="1">
      <description>8 bit unsigned integer.</description>
    </type>
    <type name="int16_t" size="2">
      <description>16 bit signed integer.</description>
    </type>
    <type name="uint16_t" size="2">
      <description>16 bit unsigned integer.</description>
    </type>
    <type name="int32_t" size="4">
      <description>32 bit signed integer.</description>
    </type>
    <type name="uint32_t" size="4">
      <description>32 bit unsigned integer.</description>
    </type>
    <type name="int64_t" size="8">
      <description>64 bit signed integer.</description>
    </type>
    <type name="fp32_t" size="4">
      <description>32 bit single precision IEEE 754 floating point number.</description>
    </type>
    <type name="fp64_t" size="8">
      <description>64 bit double precision IEEE 754 floating point number.</description>
    </type>
    <type name="rawdata">
      <description>A sequence of bytes of variable length.</description>
    </type>
    <type name="plaintext">
      <description>A sequence of characters of variable length.</description>
    </type>
    <type name="message">
      <description>A message inlined in another message.</description>
    </type>
    <type name="message-list">
      <description>A list of inlined messages.</description>
    </type>
  </types>

  <serialization>
    <description>
      Types whose bytes on the wire are more than their value as is.
    </description>
    <type name="rawdata">
      <description>
        A uint16_t with the number of bytes, then the bytes.
      </description>
    </type>
    <type name="plaintext">
      <description>
        A uint16_t with the number of characters, then the characters,
        one byte each.
      </description>
    </type>
    <type name="message">
      <description>
        A uint16_t with the identification number of the inlined
        message, then that message's fields (no header, no footer).
        The number 65535 stands for no message and is followed by
        nothing.
      </description>
    </type>
    <type name="message-list">
      <description>
        A uint16_t with the number of messages in the list, then each
        message as a field of type message.
      </description>
    </type>
  </serialization>

  <units>
    <description>
      The units used by the fields of this specification.
    </description>
    <unit abbrev="byte" name="Byte"/>
    <unit abbrev="s" name="Second"/>
    <unit abbrev="Enumerated" name="Enumeration of integer values"/>
    <unit abbrev="TupleList" name="List of key/value tuples">
      <description>
        A plaintext of label=value tuples separated by semicolons, as in
        "label1=12;label2=test_2". The equal sign and the semicolon are
        not used elsewhere, and there is no leading or trailing semicolon.
      </description>
    </unit>
  </units>

  <flags>
    <flag abbrev="periodic" name="Periodic"/>
    <flag abbrev="deprecated" name="Deprecated"/>
  </flags>

  <header>
    <description>
      The header that starts every packet.
    </description>
    <field name="Synchronization Number" abbrev="sync" type="uint16_t" value="0xFE54" fixed="true">
      <description>
        Marks the start of a packet and tells the byte order of its
        writer: read as 0x54FE, every multi-byte value of the packet
        is in the other byte order.
      </description>
    </field>
    <field name="Message Identification Number" abbrev="mgid" type="uint16_t">
      <description>The identification number of the message in the packet.</description>
    </field>
    <field name="Message size" abbrev="size" type="uint16_t" unit="byte">
      <description>The number of payload bytes.</description>
    </field>
    <field name="Time stamp" abbrev="timestamp" type="fp64_t" unit="s">
      <description>When the packet was sent, in seconds since 1970-01-01 00:00 UTC.</description>
    </field>
    <field name="Source Address" abbrev="src" type="uint16_t">
      <description>The IMC address of the sending system.</description>
    </field>
    <field name="Source Entity" abbrev="src_ent" type="uint8_t">
      <description>The entity of the sending system that made the message.</description>
    </field>
    <field name="Destination Address" abbrev="dst" type="uint16_t">
      <description>The IMC address of the receiving system.</description>
    </field>
    <field name="Destination Entity" abbrev="dst_ent" type="uint8_t">
      <description>The entity of the receiving system the message is for.</description>
    </field>
  </header>

  <footer>
    <description>
      The footer that ends every packet.
    </description>
    <field name="Check Sum (CRC-16-IBM)" abbrev="crc16" type="uint16_t">
      <description>
        CRC-16 with polynomial 0x8005 (x^16 + x^15 + x^2 + 1), reflected,
        initial value 0, over the header and the payload.
      </description>
    </field>
  </footer>

  <categories>
    <category name="Autonomy"/>
  </categories>

  <message id="651" name="TREX Observation" abbrev="TrexObservation" source="vehicle,ccu" flags="deprecated" category="Autonomy">
    <description>
      This message is sent to TREX to post timeline observations
    </description>
    <field name="Timeline" abbrev="timeline" type="plaintext"/>
    <field name="Predicate" abbrev="predicate" type="plaintext"/>
    <field name="Attributes" abbrev="attributes" type="plaintext" unit="TupleList"/>
  </message>

  <message id="652" name="TREX Command" abbrev="TrexCommand" source="vehicle,ccu" flags="deprecated" category="Autonomy">
    <description>
      This message is used to control TREX execution
    </description>
    <field name="Command" abbrev="command" type="uint8_t" unit="Enumerated" prefix="OP">
      <value id="0" name="Disable TREX" abbrev="DISABLE"/>
      <value id="1" name="Enable TREX" abbrev="ENABLE"/>
      <value id="2" name="Post Goal" abbrev="POST_GOAL"/>
      <value id="3" name="Recall Goal" abbrev="RECALL_GOAL"/>
      <value id="4" name="Request current plan" abbrev="REQUEST_PLAN"/>
      <value id="5" name="Report current plan" abbrev="REPORT_PLAN"/>
    </field>
    <field name="Goal Id" abbrev="goal_id" type="plaintext">
      <description>The id of the goal, if applicable (OP == POST_GOAL || OP == RECALL_GOAL)</description>
    </field>
    <field name="Goal XML" abbrev="goal_xml" type="plaintext">
      <description>The goal encoded as XML, if applicable (OP == POST_GOAL)</description>
    </field>
  </message>

  <message id="655" name="TREX Operation" abbrev="TrexOperation" source="vehicle,ccu" category="Autonomy">
    <description>
      This message is used to control TREX execution
    </description>
    <field name="Operation" abbrev="op" type="uint8_t" unit="Enumerated" prefix="OP">
      <value id="1" name="Post Token" abbrev="POST_TOKEN"/>
      <value id="2" name="Post Goal" abbrev="POST_GOAL"/>
      <value id="3" name="Recall Goal" abbrev="RECALL_GOAL"/>
      <value id="4" name="Request current plan" abbrev="REQUEST_PLAN"/>
      <value id="5" name="Report current plan" abbrev="REPORT_PLAN"/>
    </field>
    <field name="Goal Id" abbrev="goal_id" type="plaintext">
      <description>The id of the goal, if applicable (OP == POST_GOAL || OP == RECALL_GOAL)</description>
    </field>
    <field name="Token" abbrev="token" type="message" message-type="TrexToken">
      <description>Goal / observation to post, if applicable (OP == POST_GOAL || OP == POST_TOKEN)</description>
    </field>
  </message>

  <message id="656" name="TREX Attribute" abbrev="TrexAttribute" source="vehicle,ccu" category="Autonomy">
    <field name="Attribute Name" abbrev="name" type="plaintext">
      <description>Name of this attribute.</description>
    </field>
    <field name="Attribute type" abbrev="attr_type" type="uint8_t" unit="Enumerated" prefix="TYPE">
      <value id="1" name="Boolean Domain" abbrev="BOOL"/>
      <value id="2" name="Integer Domain" abbrev="INT"/>
      <value id="3" name="Float Domain" abbrev="FLOAT"/>
      <value id="4" name="String Domain" abbrev="STRING"/>
      <value id="5" name="Enumerated Domain" abbrev="ENUM"/>
    </field>
    <field name="Minimum" abbrev="min" type="plaintext">
      <description>Lower bound of this interval. Empty text means no bound.</description>
    </field>
    <field name="Maximum" abbrev="max" type="plaintext">
      <description>Upper bound of this interval. Empty text means no bound.</description>
    </field>
  </message>

  <message id="657" name="TREX Token" abbrev="TrexToken" source="vehicle,ccu" category="Autonomy">
    <field name="Timeline" abbrev="timeline" type="plaintext"/>
    <field name="Predicate" abbrev="predicate" type="plaintext"/>
    <field name="Attributes" abbrev="attributes" type="message-list" message-type="TrexAttribute"/>
  </message>

  <message id="658" name="TREX Plan" abbrev="TrexPlan" source="vehicle,ccu" category="Autonomy">
    <field name="Reactor name" abbrev="reactor" type="plaintext"/>
    <field name="Tokens" abbrev="tokens" type="message-list" message-type="TrexToken"/>
  </message>

  <message id="660" name="Event" abbrev="Event" source="vehicle,ccu" category="Autonomy">
    <description>
      This message is used for signaling asynchronous events between different (sub) systems.
    </description>
    <field name="Topic" abbrev="topic" type="plaintext">
      <description>The name or type of this event</description>
    </field>
    <field name="Data" abbrev="data" type="plaintext" unit="TupleList">
      <description>A map with additional event information.</description>
    </field>
  </message>
</messages>
