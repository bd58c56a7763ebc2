<?xml version="1.0" encoding="UTF-8"?>
<!-- a header and a footer without fields: the errors point at them -->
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
    <description>The header, its fields gone.</description>
  </header>
  <footer/>
  <message id="657" name="TREX Token" abbrev="TrexToken" category="Autonomy">
    <field name="Timeline" abbrev="timeline" type="plaintext"/>
    <field name="Predicate" abbrev="predicate" type="plaintext"/>
  </message>
</messages>
