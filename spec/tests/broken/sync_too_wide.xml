<?xml version="1.0" encoding="UTF-8"?>
<!-- a sync number wider than the uint16_t it is -->
<messages name="IMC" long-name="Inter Module Communication" version="5.4.31">
  <types>
    <type name="uint8_t" size="1"/>
    <type name="uint16_t" size="2"/>
    <type name="uint32_t" size="4"/>
    <type name="fp32_t" size="4"/>
    <type name="fp64_t" size="8"/>
    <type name="plaintext"/>
    <type name="message"/>
    <type name="message-list"/>
  </types>
  <units>
    <unit abbrev="s" name="Second"/>
    <unit abbrev="Enumerated" name="Enumeration"/>
    <unit abbrev="Bitfield" name="Bitfield"/>
  </units>
  <flags>
    <flag abbrev="periodic" name="Periodic"/>
    <flag abbrev="deprecated" name="Deprecated"/>
  </flags>
  <categories>
    <category name="Autonomy"/>
  </categories>
  <header>
    <field name="Synchronization Number" abbrev="sync" type="uint16_t" value="0x1FE54" fixed="true"/>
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
  <message id="657" name="TREX Token" abbrev="TrexToken" category="Autonomy">
    <field name="Timeline" abbrev="timeline" type="plaintext"/>
    <field name="Predicate" abbrev="predicate" type="plaintext"/>
  </message>
  <message id="1" name="Event" abbrev="Event" category="Autonomy">
    <field name="Topic" abbrev="topic" type="plaintext"/>
  </message>
</messages>
