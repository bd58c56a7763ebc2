<?xml version="1.0" encoding="UTF-8"?>
<!-- base.xml with one edit: the header's sync number 0xFE54 -> 0xFE55 (the IMC 5.5 bump), nothing else. -->
<messages name="IMC" long-name="Inter Module Communication" version="1.0">
  <description>A small spec for diff tests.</description>

  <units>
    <unit abbrev="m" name="Meter"/>
    <unit abbrev="s" name="Second"/>
    <unit abbrev="Enumerated" name="Enumerated"/>
    <unit abbrev="Bitfield" name="Bitfield"/>
  </units>

  <flags>
    <flag abbrev="periodic" name="Periodic"/>
    <flag abbrev="deprecated" name="Deprecated"/>
  </flags>

  <enumerations>
    <def name="Mode" abbrev="Mode" prefix="MODE">
      <description>Operating mode.</description>
      <value id="0" name="Off" abbrev="OFF"/>
      <value id="1" name="On" abbrev="ON"/>
    </def>
  </enumerations>

  <bitfields>
    <def name="Options" abbrev="Opts" prefix="OPT">
      <description>Options.</description>
      <value id="0x01" name="Fast" abbrev="FAST"/>
      <value id="0x02" name="Safe" abbrev="SAFE"/>
    </def>
  </bitfields>

  <message-groups>
    <message-group name="Motion" abbrev="Motion">
      <message-type abbrev="Go"/>
      <message-type abbrev="Stop"/>
    </message-group>
  </message-groups>

  <header>
    <field name="Synchronization Number" abbrev="sync" type="uint16_t" value="0xFE55" fixed="true"/>
    <field name="Message Identification Number" abbrev="mgid" type="uint16_t"/>
    <field name="Message size" abbrev="size" type="uint16_t"/>
    <field name="Time stamp" abbrev="timestamp" type="fp64_t" unit="s"/>
    <field name="Source Address" abbrev="src" type="uint16_t"/>
    <field name="Source Entity" abbrev="src_ent" type="uint8_t"/>
    <field name="Destination Address" abbrev="dst" type="uint16_t"/>
    <field name="Destination Entity" abbrev="dst_ent" type="uint8_t"/>
  </header>

  <footer>
    <field name="Check Sum (CRC-16-IBM)" abbrev="crc16" type="uint16_t"/>
  </footer>

  <categories>
    <category name="Motion"/>
    <category name="Storage"/>
  </categories>

  <message id="1" name="Go" abbrev="Go" source="ccu" category="Motion">
    <description>Move somewhere.</description>
    <field name="Speed" abbrev="speed" type="fp32_t" unit="m" min="0" max="10" value="1">
      <description>How fast.</description>
    </field>
    <field name="Mode" abbrev="mode" type="uint8_t" unit="Enumerated" enum-def="Mode"/>
    <field name="Options" abbrev="opts" type="uint8_t" unit="Bitfield" bitfield-def="Opts"/>
    <field name="Kind" abbrev="kind" type="uint8_t" unit="Enumerated" prefix="KIND">
      <value id="0" name="Alpha" abbrev="A"/>
      <value id="1" name="Beta" abbrev="B"/>
    </field>
    <field name="Flags" abbrev="flags" type="uint8_t" unit="Bitfield" prefix="FLG">
      <value id="0x01" name="Ex" abbrev="X"/>
      <value id="0x02" name="Why" abbrev="Y"/>
    </field>
  </message>

  <message id="2" name="Stop" abbrev="Stop" source="ccu" flags="periodic" category="Motion">
    <description>Stop moving.</description>
    <field name="Reason" abbrev="reason" type="plaintext"/>
  </message>

  <message id="3" name="Plan" abbrev="Plan" source="ccu" category="Motion">
    <description>A plan.</description>
    <field name="Step" abbrev="step" type="message" message-type="Motion"/>
    <field name="Next" abbrev="next" type="message" message-type="Go"/>
    <field name="Items" abbrev="items" type="message-list"/>
  </message>

  <message id="4" name="Data" abbrev="Data" source="vehicle" category="Storage">
    <description>Some data.</description>
    <field name="Blob" abbrev="blob" type="rawdata"/>
    <field name="Count" abbrev="count" type="uint16_t"/>
  </message>
</messages>
