<?xml version="1.0"?>
<!-- active_yoke: what FlightGear sends the bench (fgfs generic protocol, ASCII, one UDP datagram per frame).
     Install: copy into $FG_ROOT/Protocol/ (Debian: /usr/share/games/flightgear/Protocol/) and start fgfs with
     the generic option socket,out,30,127.0.0.1,5701,udp,active_yoke-out (docs/flightgear.md).
     The bridge reads this same file: which property is which quantity is config/flightgear/<aircraft>.yaml.
     The autopilot lock properties below are the c172p's KAP140; another aircraft needs its own file. -->
<PropertyList>
  <generic>
    <output>
      <binary_mode>false</binary_mode>
      <var_separator>,</var_separator>
      <line_separator>newline</line_separator>
      <chunk><name>indicated airspeed [kt]</name><node>/velocities/airspeed-kt</node><type>float</type><format>%.3f</format></chunk>
      <chunk><name>dynamic pressure [psf]</name><node>/fdm/jsbsim/aero/qbar-psf</node><type>float</type><format>%.4f</format></chunk>
      <chunk><name>stall warning [0-1]</name><node>/sim/alarms/stall-warning</node><type>float</type><format>%.3f</format></chunk>
      <chunk><name>autopilot pitch axis</name><node>/autopilot/KAP140/locks/pitch-axis</node><type>bool</type><format>%d</format></chunk>
      <chunk><name>autopilot roll axis</name><node>/autopilot/KAP140/locks/roll-axis</node><type>bool</type><format>%d</format></chunk>
      <chunk><name>elevator [-1,1]</name><node>/controls/flight/elevator</node><type>float</type><format>%.4f</format></chunk>
      <chunk><name>aileron [-1,1]</name><node>/controls/flight/aileron</node><type>float</type><format>%.4f</format></chunk>
      <chunk><name>elevator trim [-1,1]</name><node>/controls/flight/elevator-trim</node><type>float</type><format>%.4f</format></chunk>
      <chunk><name>weight on wheels</name><node>/gear/gear[0]/wow</node><type>bool</type><format>%d</format></chunk>
      <chunk><name>paused</name><node>/sim/freeze/master</node><type>bool</type><format>%d</format></chunk>
      <chunk><name>pitch [deg]</name><node>/orientation/pitch-deg</node><type>float</type><format>%.3f</format></chunk>
      <chunk><name>roll [deg]</name><node>/orientation/roll-deg</node><type>float</type><format>%.3f</format></chunk>
    </output>
  </generic>
</PropertyList>
