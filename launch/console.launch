<?xml version="1.0"?>
<!-- The bench in a browser (docs/console.md): the Foxglove WebSocket bridge, a process of its own at normal
     priority (not required: its death stops nothing), serving the console page on the same port.
     Open the printed URL; Lichtblick / Foxglove: "Foxglove WebSocket", ws://HOST:PORT.
     Bound to 127.0.0.1 by default; console_address:=0.0.0.0 needs a token (console_token:=..., or one is generated
     and printed), without which a client only watches. -->
<launch>
  <arg name="address" default="127.0.0.1" doc="address the bridge listens on (a non-loopback one needs the token for controls)"/>
  <arg name="port" default="8765" doc="TCP port of the bridge and the console page; 0 = any free port (written to /bridge/bound_port)"/>
  <arg name="token" default="" doc="token a client gives as ?token=... to use the controls when bound to a non-loopback address; empty = generated and printed"/>
  <arg name="default_rate_hz" default="60" doc="[Hz] most messages per second per subscription unless the client asks for more (maxRateHz)"/>
  <arg name="output" default="screen" doc="roslaunch output: screen | log"/>
  <node pkg="active_yoke" type="bridge" name="bridge" output="$(arg output)" required="false">
    <param name="address" value="$(arg address)"/>
    <param name="port" value="$(arg port)"/>
    <param name="token" value="$(arg token)"/>
    <param name="default_rate_hz" value="$(arg default_rate_hz)"/>
    <param name="web_root" value="$(find active_yoke)/web"/>
  </node>
</launch>
