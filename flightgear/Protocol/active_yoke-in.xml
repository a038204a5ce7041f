<?xml version="1.0"?>
<!-- active_yoke: what the bench sends FlightGear: the yoke's pitch as the elevator, -1 (nose up, pull) to 1.
     the generic option socket,in,30,,5702,udp,active_yoke-in (docs/flightgear.md). FlightGear writes the property on
     every datagram it reads, so the bridge sends none while the autopilot owns the pitch axis. -->
<PropertyList>
  <generic>
    <input>
      <binary_mode>false</binary_mode>
      <var_separator>,</var_separator>
      <line_separator>newline</line_separator>
      <chunk><name>elevator [-1,1]</name><node>/controls/flight/elevator</node><type>float</type><format>%.4f</format></chunk>
    </input>
  </generic>
</PropertyList>
