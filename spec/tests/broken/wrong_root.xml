<?xml version="1.0" encoding="UTF-8"?>
<!-- the root element must be <messages> -->
<message id="660" name="Event" abbrev="Event"/>
