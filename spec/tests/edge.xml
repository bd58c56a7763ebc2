<?xml version="1.0" encoding="UTF-8"?>
<!--
  imcgen's edge-case test spec: every construct the LSTS specs use that
  spec/IMC.xml does not (every integer and float type, rawdata, untyped
  inline messages and message-lists, a message group, global enumerations
  and bitfields, inline bitfields, capitalised field abbrevs, default
  values, min/max, a fixed-size and an empty message).
  The conformance corpus conformance/corpus/edge/ is built against it.
-->
<messages xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
          xsi:noNamespaceSchemaLocation="IMC.xsd"
          name="IMC"
          long-name="Inter Module Communication (edge-case test spec)"
          version="5.4.31">

  <description>
    A small specification for conformance tests. Its messages have ids
    from 1000 up, which no LSTS specification uses.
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
    <unit abbrev="m" name="Meter"/>
    <unit abbrev="Bitfield" name="Bitfield"/>
    <unit abbrev="TupleList" name="List of key/value tuples">
      <description>
        A plaintext of label=value tuples separated by semicolons, as in
        "label1=12;label2=test_2". The equal sign and the semicolon are
        not used elsewhere, and there is no leading or trailing semicolon.
      </description>
    </unit>
  </units>

  <enumerations>
    <def name="Mode" abbrev="Mode" prefix="MODE">
      <value id="0" name="Idle" abbrev="IDLE"/>
      <value id="1" name="Running" abbrev="RUNNING"/>
      <value id="7" name="Failed" abbrev="FAILED"/>
    </def>
  </enumerations>

  <bitfields>
    <def name="Health Flags" abbrev="HealthFlags" prefix="HF">
      <value id="0x0001" name="Power" abbrev="POWER"/>
      <value id="0x0002" name="Link" abbrev="LINK"/>
      <value id="0x8000" name="Fault" abbrev="FAULT"/>
    </def>
  </bitfields>

  <message-groups>
    <message-group name="Shape" abbrev="Shape">
      <message-type abbrev="Circle"/>
      <message-type abbrev="Square"/>
    </message-group>
  </message-groups>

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
    <category name="Edge"/>
  </categories>

  <message id="1000" name="All Integers" abbrev="AllInts" category="Edge">
    <description>Every integer type of IMC, in a fixed-size message.</description>
    <field name="Int 8" abbrev="i8" type="int8_t"/>
    <field name="Unsigned Int 8" abbrev="u8" type="uint8_t"/>
    <field name="Int 16" abbrev="i16" type="int16_t"/>
    <field name="Unsigned Int 16" abbrev="u16" type="uint16_t"/>
    <field name="Int 32" abbrev="i32" type="int32_t"/>
    <field name="Unsigned Int 32" abbrev="u32" type="uint32_t"/>
    <field name="Int 64" abbrev="i64" type="int64_t"/>
  </message>

  <message id="1001" name="Floats" abbrev="Floats" category="Edge">
    <description>Both float types, one with bounds and one with a default value.</description>
    <field name="Single" abbrev="f32" type="fp32_t"/>
    <field name="Double" abbrev="f64" type="fp64_t"/>
    <field name="Bounded" abbrev="bounded" type="fp32_t" unit="m" min="-10.5" max="10.5"/>
    <field name="Step" abbrev="step" type="fp32_t" unit="m" min="0" value="30"/>
    <field name="Percent" abbrev="percent" type="uint8_t" max="100" value="50"/>
  </message>

  <message id="1002" name="Blobs" abbrev="Blobs" category="Edge">
    <description>The byte-string types.</description>
    <field name="Data" abbrev="data" type="rawdata"/>
    <field name="Text" abbrev="text" type="plaintext"/>
  </message>

  <message id="1003" name="Nest" abbrev="Nest" category="Edge">
    <description>An untyped inline message, so nesting can recurse (Nest in Nest).</description>
    <field name="Child" abbrev="child" type="message"/>
  </message>

  <message id="1004" name="Flagged" abbrev="Flagged" category="Edge">
    <description>Global and inline enumerations and bitfields.</description>
    <field name="Mode" abbrev="mode" type="uint8_t" unit="Enumerated" enum-def="Mode"/>
    <field name="Health" abbrev="health" type="uint16_t" unit="Bitfield" bitfield-def="HealthFlags"/>
    <field name="Level" abbrev="level" type="int8_t" unit="Enumerated" prefix="LVL">
      <value id="-1" name="Low" abbrev="LOW"/>
      <value id="0" name="Normal" abbrev="NORMAL"/>
      <value id="1" name="High" abbrev="HIGH"/>
    </field>
    <field name="Bits 8" abbrev="b8" type="uint8_t" unit="Bitfield" prefix="B8">
      <value id="0x01" name="First" abbrev="FIRST"/>
      <value id="0x80" name="Last" abbrev="LAST"/>
    </field>
    <field name="Bits 16" abbrev="b16" type="uint16_t" unit="Bitfield" prefix="B16">
      <value id="0x0001" name="First" abbrev="FIRST"/>
      <value id="0x8000" name="Last" abbrev="LAST"/>
    </field>
    <field name="Bits 32" abbrev="b32" type="uint32_t" unit="Bitfield" prefix="B32">
      <value id="0x00000001" name="First" abbrev="FIRST"/>
      <value id="0x80000000" name="Last" abbrev="LAST"/>
    </field>
    <field name="Other Mode" abbrev="other_mode" type="uint8_t" unit="Enumerated" enum-def="Mode"/>
  </message>

  <message id="1005" name="Capitals" abbrev="Capitals" category="Edge">
    <description>Field abbrevs with capital letters (as SetImageCoords.camId).</description>
    <field name="Camera Id" abbrev="camId" type="uint8_t"/>
    <field name="Full Name" abbrev="fullName" type="plaintext"/>
    <field name="X" abbrev="X" type="int16_t"/>
  </message>

  <message id="1006" name="Empty" abbrev="Empty" category="Edge">
    <description>A message with no fields.</description>
  </message>

  <message id="1007" name="Circle" abbrev="Circle" category="Edge">
    <description>A member of the Shape group.</description>
    <field name="Radius" abbrev="radius" type="fp32_t" unit="m"/>
  </message>

  <message id="1008" name="Square" abbrev="Square" category="Edge">
    <description>A member of the Shape group.</description>
    <field name="Side" abbrev="side" type="fp64_t" unit="m"/>
    <field name="Label" abbrev="label" type="plaintext"/>
  </message>

  <message id="1009" name="Drawing" abbrev="Drawing" category="Edge">
    <description>Fields typed by a message group and by a message, inline and as lists.</description>
    <field name="Main Shape" abbrev="main" type="message" message-type="Shape"/>
    <field name="Shapes" abbrev="shapes" type="message-list" message-type="Shape"/>
    <field name="Ints" abbrev="ints" type="message" message-type="AllInts"/>
    <field name="Anything" abbrev="anything" type="message-list"/>
  </message>

  <message id="1010" name="Shelf" abbrev="Shelf" category="Edge">
    <description>Fields typed by one message that holds no inline message itself, inline and as lists: one with no fields, one of variable size.</description>
    <field name="Box" abbrev="box" type="message" message-type="Empty"/>
    <field name="Boxes" abbrev="boxes" type="message-list" message-type="Empty"/>
    <field name="Squares" abbrev="squares" type="message-list" message-type="Square"/>
  </message>
</messages>
