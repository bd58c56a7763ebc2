<?xml version="1.0" encoding="UTF-8"?>
<!-- A spec that checks with warnings only, one of each kind that changes what is
     generated (tests/test_check_levels.py generates and builds it in every backend):
     values that do not fit their field (left out of the constants), a bitfield value
     that is neither a bit nor a combination (generated as written), a numeric value
     wrapped in invisible format characters (stripped), IMC's old <groups>. -->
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
    <unit abbrev="m" name="Meter"/>
    <unit abbrev="Enumerated" name="Enumeration"/>
    <unit abbrev="Bitfield" name="Bitfield"/>
  </units>
  <enumerations>
    <def name="Boolean Value" abbrev="Boolean" prefix="BOOL">
      <value id="0" name="False" abbrev="FALSE"/>
      <value id="1" name="True" abbrev="TRUE"/>
      <value id="300" name="Maybe" abbrev="MAYBE"/>
    </def>
  </enumerations>
  <bitfields>
    <def name="Mask" abbrev="Mask" prefix="MSK">
      <value id="0x00000001" name="A" abbrev="A"/>
      <value id="0x00010000" name="High" abbrev="HIGH"/>
    </def>
  </bitfields>
  <flags>
    <flag abbrev="periodic" name="Periodic"/>
    <flag abbrev="deprecated" name="Deprecated"/>
  </flags>
  <categories>
    <category name="Autonomy"/>
  </categories>
  <groups>
    <group name="Autonomy" abbrev="GroupAutonomy" min="650" max="699"/>
  </groups>
  <header>
    <field name="Synchronization Number" abbrev="sync" type="uint16_t" value="0xFE54" fixed="true"/>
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
  <message id="660" name="Acoustic Status" abbrev="AcousticStatus" category="Autonomy">
    <field name="Status" abbrev="status" type="uint8_t" unit="Enumerated" prefix="STATUS">
      <value id="0" name="Queued" abbrev="QUEUED"/>
      <value id="4" name="Delivered" abbrev="DELIVERED"/>
      <value id="666" name="Unsupported" abbrev="UNSUPPORTED"/>
    </field>
    <field name="Only too wide" abbrev="wide_only" type="uint8_t" unit="Bitfield" prefix="WO">
      <value id="0x100" name="Ninth bit" abbrev="NINTH"/>
    </field>
    <field name="Depth" abbrev="depth" type="uint16_t" unit="m">
      <value id="0x10000" name="Unknown" abbrev="UNKNOWN"/>
    </field>
    <field name="Flag" abbrev="flag" type="uint8_t" unit="Enumerated" enum-def="Boolean"/>
    <field name="Wide" abbrev="wide" type="uint32_t" unit="Bitfield" bitfield-def="Mask"/>
    <field name="Narrow" abbrev="narrow" type="uint8_t" unit="Bitfield" bitfield-def="Mask"/>
  </message>
  <message id="661" name="Janus Packet" abbrev="UamJanusPacket" category="Autonomy">
    <field name="Baseline Flags" abbrev="baseline_flags" type="uint8_t" unit="Bitfield" prefix="BLF">
      <value id="0x01" name="Repeat Interval" abbrev="REPEAT_INTERVAL"/>
      <value id="0x02" name="Reservation" abbrev="RESERVATION"/>
      <value id="0x04" name="Cargo Position" abbrev="CARGO_POSITION"/>
      <value id="0x08" name="Cargo" abbrev="CARGO"/>
      <value id="0x16" name="Forward Capability" abbrev="FORWARD_CAPABILITY"/>
    </field>
    <field name="Angular Aperture" abbrev="angAperture" type="fp32_t" unit="m" value="‪2.094395‬"/>
  </message>
</messages>
