<?xml version="1.0"?>
<!-- Fly FlightGear with the bench as its control loading (docs/flightgear.md):
       roslaunch active_yoke flight.launch                      # the simulated bench + the bridge
       roslaunch active_yoke flight.launch suite:=bench         # the CAN bench (bench.launch) + the bridge
       roslaunch active_yoke flight.launch suite:=none          # only the bridge, beside a suite already running
     then start fgfs with the command line of docs/flightgear.md (the three generic links of flightgear/Protocol).
     The bridge is a plain node of its own, off the yokes' process: its death or a stalled FlightGear only makes
     the force-feel inputs stale (the feel fades to its safe profile); it never enables a drive. -->
<launch>
  <arg name="aircraft" default="c172p" doc="config/flightgear/AIRCRAFT.yaml: the property set of the aircraft (its autopilot's locks)"/>
  <arg name="fg_config" default="$(find active_yoke)/config/flightgear/$(arg aircraft).yaml"
       doc="the bridge's configuration (protocol files, properties, ports, link and axis settings)"/>
  <arg name="suite" default="sim" doc="sim: sim.launch (simulated bench, real time) | bench: bench.launch (CAN) | none: the bridge only"/>
  <arg name="elevator_yoke" default="pilot" doc="the yoke whose angle is sent as FlightGear's elevator"/>
  <arg name="controller" default="pd" doc="inner position controller of both yokes (config/controllers/CONTROLLER.yaml)"/>
  <arg name="coupling" default="independent" doc="pilot/copilot coupling: independent | rigid | spring | priority (rigid: both yokes one column, as in an aircraft; the coupled-pair check refuses it at the light felt inertias of the flight scenarios, Ja 0.3 and below, with the shipped coupling gains)"/>
  <arg name="profile" default="light_aircraft_pitch" doc="force-feel profile of both yokes (config/profiles/NAME.yaml or a path): what the pilot feels, scheduled by FlightGear's flight state, back-driven by its autopilot"/>
  <arg name="scenario" default="" doc="sim only: pilot scenario (config/scenarios/...), e.g. a pilot model flying a pitch doublet; empty = free yoke"/>
  <arg name="record" default="false" doc="record the flight to a bag: both yokes' hw/state, safety/state and feel inputs, /flightgear/attitude, /diagnostics (rosbag record beside the suite)"/>
  <arg name="bag" default="/tmp/active_yoke_flight.bag" doc="bag file path for record:=true"/>
  <arg name="duration" default="0" doc="sim only: run time [s], 0 = until interrupted"/>
  <arg name="output" default="screen" doc="roslaunch output: screen | log"/>

  <include if="$(eval suite == 'sim')" file="$(find active_yoke)/launch/sim.launch">
    <arg name="controller" value="$(arg controller)"/>
    <arg name="coupling" value="$(arg coupling)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <include if="$(eval suite == 'bench')" file="$(find active_yoke)/launch/bench.launch">
    <arg name="controller" value="$(arg controller)"/>
    <arg name="coupling" value="$(arg coupling)"/>
    <arg name="profile" value="$(arg profile)"/>
  </include>

  <node if="$(arg record)" pkg="rosbag" type="record" name="flight_record" output="$(arg output)"
        args="--tcpnodelay -b 512 -O $(arg bag) /pilot/hw/state /copilot/hw/state /pilot/safety/state /copilot/safety/state
              /pilot/feel/flight_state /pilot/feel/autopilot /pilot/feel/trim /pilot/controller/feel_state /copilot/controller/feel_state
              /flightgear/attitude /diagnostics /rosout"/>

  <node pkg="active_yoke" type="flightgear_bridge" name="flightgear_bridge" output="$(arg output)">
    <param name="config_file" value="$(arg fg_config)"/>
    <rosparam param="yokes">[pilot, copilot]</rosparam>
    <param name="elevator_yoke" value="$(arg elevator_yoke)"/>
  </node>
</launch>
