<?xml version="1.0"?>
<!-- The bench in a browser (docs/console.md): the Foxglove WebSocket bridge, serving the console page on the same
     port. Open the printed URL; Lichtblick / Foxglove: "Foxglove WebSocket", ws://HOST:PORT.
     With ~manager (sim.launch / bench.launch pass /yokes_manager, their one-process layout): the nodelet
     active_yoke/Bridge in that manager, which takes the 1 kHz topics by pointer (nothing serialized or sent over
     TCP for it; docs/performance.md) on threads of its own, none of the manager's. Without: the `bridge` node, a
     process of its own at normal priority (not required: its death stops nothing).
     Bound to 127.0.0.1 by default; console_address:=0.0.0.0 needs a token (console_token:=..., or one is generated
     and printed), without which a client only watches. -->
<launch>
  <arg name="address" default="127.0.0.1" doc="address the bridge listens on (a non-loopback one needs the token for controls)"/>
  <arg name="port" default="8765" doc="TCP port of the bridge and the console page; 0 = any free port (written to /bridge/bound_port)"/>
  <arg name="token" default="" doc="token a client gives as ?token=... to use the controls when bound to a non-loopback address; empty = generated and printed"/>
  <arg name="default_rate_hz" default="60" doc="[Hz] most messages per second per subscription unless the client asks for more (maxRateHz)"/>
  <arg name="output" default="screen" doc="roslaunch output: screen | log"/>
  <arg name="manager" default="" doc="a nodelet manager to load the bridge into (the yokes' /yokes_manager); empty = the bridge node, a process of its own"/>
  <arg name="realtime_priority" default="0" doc="with manager: the suite's SCHED_FIFO priority P; the bridge's data thread runs at P - 2 (0 = normal); its other threads are always normal"/>
  <node pkg="$(eval 'nodelet' if manager else 'active_yoke')" type="$(eval 'nodelet' if manager else 'bridge')"
        args="$(eval 'load active_yoke/Bridge ' + manager if manager else '')"
        name="bridge" output="$(arg output)" required="false" clear_params="true">
    <param name="address" value="$(arg address)"/>
    <param name="port" value="$(arg port)"/>
    <param name="token" value="$(arg token)"/>
    <param name="default_rate_hz" value="$(arg default_rate_hz)"/>
    <param name="realtime_priority" value="$(eval realtime_priority if manager else 0)"/>
    <param name="web_root" value="$(find active_yoke)/web"/>
  </node>
</launch>
