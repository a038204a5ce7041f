<?xml version="1.0"?>
<!-- active_yoke: the autopilot's pitch lock, sent (false) only for a moment after the pilot overrode the
     autopilot on the yoke, on a link of its own: a generic input writes its properties on every datagram, so a
     lock in active_yoke-in.xml would keep the autopilot from ever engaging.
     The generic option socket,in,30,,5703,udp,active_yoke-in-ap (docs/flightgear.md); the c172p KAP140 property. -->
<PropertyList>
  <generic>
    <input>
      <binary_mode>false</binary_mode>
      <var_separator>,</var_separator>
      <line_separator>newline</line_separator>
      <chunk><name>autopilot pitch axis</name><node>/autopilot/KAP140/locks/pitch-axis</node><type>bool</type><format>%d</format></chunk>
    </input>
  </generic>
</PropertyList>
