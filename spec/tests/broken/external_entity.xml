<?xml version="1.0"?>
<!-- an external entity: never fetched, never expanded -->
<!DOCTYPE messages [ <!ENTITY secret SYSTEM "file:///etc/passwd"> ]>
<messages name="IMC" version="5.4.31">
  <description>&secret;</description>
</messages>
