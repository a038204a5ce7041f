<?xml version="1.0"?>
<!-- The fault campaign's stack (issue 18, docs/safety.md section 4): one yoke `pilot` in lockstep, its three
     nodelets in the one-process layout's manager /yokes_manager (shared:=true, as sim.launch / sim_can.launch
     with shared_manager:=true) or in the yoke's own /pilot/manager (shared:=false), on the simulated backend or
     on the virtual CAN bench (backend:=can: a can_hub and virtual_can_bench, the hardware node its CAN master,
     as sim_can.launch), and the lockstep recorder the clock waits for. Written out instead of yoke.launch: there
     every node is required, and the campaign unloads and reloads the controller and the monitor (a nodelet's
     loader ends when its nodelet is unloaded), kills the recorder and starts stand-ins under their names.
     A second yoke would add nothing to these faults (the coupling's rows need one: not here). -->
<launch>
  <arg name="backend" doc="sim | can"/>
  <arg name="shared" doc="true: /yokes_manager (one_process); false: /pilot/manager (per_yoke)"/>
  <arg name="bus" default="unix:/tmp/active_yoke_campaign_ros_$(arg shared).can" doc="backend:=can: the hub's socket"/>
  <arg name="_manager" value="$(eval '/yokes_manager' if shared else '/pilot/manager')"/>
  <arg name="_can" value="$(eval backend == 'can')"/>
  <arg name="_bench" value="$(find active_yoke)/config/bench.yaml"/>
  <arg name="_scenario" value="$(find active_yoke)/test/ros/scenarios/campaign_hold_push.yaml"/>

  <param name="/use_sim_time" value="true"/>
  <param name="/active_yoke/lockstep" value="true"/>
  <rosparam command="load" file="$(find active_yoke)/config/yoke.yaml" ns="yoke_config"/>
  <node pkg="active_yoke" type="lockstep_clock" name="lockstep_clock" required="true">
    <rosparam param="yokes">[pilot, rostest_gate]</rosparam>
    <param name="timeout" value="0.1"/>
    <param name="recorder_ack" value="/record/ack"/>
    <param name="recorder_timeout" value="1.0"/>
  </node>
  <node pkg="active_yoke" type="lockstep_recorder" name="record" required="false">
    <param name="bag" value="/tmp/active_yoke_campaign_ros_$(arg backend)_$(arg shared).bag"/>
    <param name="topics" value="/pilot/hw/state /pilot/hw/command /pilot/safety/state /clock"/>
    <rosparam param="yokes">[pilot]</rosparam>
  </node>

  <group if="$(arg _can)">
    <node pkg="active_yoke" type="can_hub" name="can_hub_pilot" args="$(arg bus)" required="true"/>
    <node pkg="active_yoke" type="virtual_can_bench" name="virtual_can_bench_pilot" required="true"
          args="$(arg bus) --yoke pilot --bench-config $(arg _bench) --scenario $(arg _scenario)"/>
  </group>

  <!-- Not required: the campaign stops and kills the yoke's process last (backend:=can: the drive must stop itself). -->
  <node if="$(arg shared)" pkg="active_yoke" type="yoke_manager" name="yokes_manager" required="false">
    <param name="num_worker_threads" value="6"/>
  </node>
  <group ns="pilot">
    <rosparam command="load" file="$(find active_yoke)/config/yoke.yaml" ns="yoke_config"/>
    <node unless="$(arg shared)" pkg="active_yoke" type="yoke_manager" name="manager" required="false">
      <param name="num_worker_threads" value="4"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="hardware" args="load active_yoke/Hardware $(arg _manager)" required="false">
      <param name="backend" value="$(arg backend)"/>
      <param name="yoke" value="pilot"/>
      <param unless="$(arg _can)" name="scenario_file" value="$(arg _scenario)"/>
      <param name="authorized_publisher" value="controller"/>
      <param name="monitor_publisher" value="monitor"/>
      <param name="auto_enable" value="true"/>  <!-- the virtual bench: the hand holds the yoke only from 0.3 s -->
      <param name="lockstep_timeout" value="0.05"/>
      <!-- The campaign's loop_stall row: hw/fault/stall_loop stops the loop 0.5 s (test-only; refused on a real bus). -->
      <param name="fault_injection" value="true"/>
      <param name="loop_stall_duration" value="0.5"/>
      <rosparam if="$(arg _can)" command="load" file="$(arg _bench)" ns="bench_config"/>
      <param if="$(arg _can)" name="can_interface" value="$(arg bus)"/>
      <param if="$(arg _can)" name="eds_file" value="$(find active_yoke)/config/eds/virtual_cia402_drive.eds"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="controller" args="load active_yoke/Controller $(arg _manager)" required="false">
      <rosparam command="load" file="$(find active_yoke)/config/controllers/pd.yaml" ns="position_controller"/>
      <param name="Ja" value="1.0"/>
      <param name="Da" value="4.0"/>
      <param name="Ka" value="10.0"/>
      <param name="monitor_publisher" value="monitor"/>
      <param name="coupling_publisher" value="coupling"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="monitor" args="load active_yoke/Monitor $(arg _manager)" required="false">
      <param name="controller_publisher" value="controller"/>
      <!-- Lockstep allows a command 200 cycles late by default (real time: 2), so a dead controller's deadline trip
           would come 200 cycles after the fact, each of them a clock timeout here. In one process every command
           reaches the monitor before the state it answers for can be followed by the next (intraprocess), so 20
           is safe and the trip comes within the row's window. -->
      <param name="command_slack_cycles" value="20"/>
    </node>
  </group>
</launch>
