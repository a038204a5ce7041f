<?xml version="1.0"?>
<!-- The fault campaign's stack in the plain-node layout (issue 18, docs/safety.md section 4; yoke.launch's
     use_nodelets:=false): one yoke `pilot` in lockstep, its hardware, controller and monitor each a process of its
     own, on the simulated backend or on the virtual CAN bench (backend:=can, as campaign_stack.launch). The
     controller and the monitor read hw/state through a relay in the test node (`campaign/hw_state`), which can
     withhold states while the hardware runs on: the stale hw/state row. Not required: the campaign kills and stops
     the controller and the monitor and starts them again (test/ros/campaign_chain_nodes.cpp). -->
<launch>
  <arg name="backend" doc="sim | can"/>
  <arg name="bus" default="unix:/tmp/active_yoke_campaign_ros_nodes.can" doc="backend:=can: the hub's socket"/>
  <arg name="_can" value="$(eval backend == 'can')"/>
  <arg name="_bench" value="$(find active_yoke)/config/bench.yaml"/>
  <arg name="_scenario" value="$(find active_yoke)/test/ros/scenarios/campaign_hold_push.yaml"/>

  <param name="/use_sim_time" value="true"/>
  <param name="/active_yoke/lockstep" value="true"/>
  <rosparam command="load" file="$(find active_yoke)/config/yoke.yaml" ns="yoke_config"/>
  <node pkg="active_yoke" type="lockstep_clock" name="lockstep_clock" required="true">
    <rosparam param="yokes">[pilot, rostest_gate]</rosparam>
    <param name="timeout" value="0.1"/>
  </node>

  <group if="$(arg _can)">
    <node pkg="active_yoke" type="can_hub" name="can_hub_pilot" args="$(arg bus)" required="true"/>
    <node pkg="active_yoke" type="virtual_can_bench" name="virtual_can_bench_pilot" required="true"
          args="$(arg bus) --yoke pilot --bench-config $(arg _bench) --scenario $(arg _scenario)"/>
  </group>

  <group ns="pilot">
    <rosparam command="load" file="$(find active_yoke)/config/yoke.yaml" ns="yoke_config"/>
    <node pkg="active_yoke" type="hardware" name="hardware" required="true">
      <param name="backend" value="$(arg backend)"/>
      <param name="yoke" value="pilot"/>
      <param unless="$(arg _can)" name="scenario_file" value="$(arg _scenario)"/>
      <param name="authorized_publisher" value="controller"/>
      <param name="monitor_publisher" value="monitor"/>
      <param name="auto_enable" value="true"/>  <!-- the virtual bench: the hand holds the yoke only from 0.3 s -->
      <param name="lockstep_timeout" value="0.05"/>
      <rosparam if="$(arg _can)" command="load" file="$(arg _bench)" ns="bench_config"/>
      <param if="$(arg _can)" name="can_interface" value="$(arg bus)"/>
      <param if="$(arg _can)" name="eds_file" value="$(find active_yoke)/config/eds/virtual_cia402_drive.eds"/>
    </node>
    <!-- The test starts these two again under the same names with the same remapping (their parameters stay). -->
    <node pkg="active_yoke" type="controller" name="controller" required="false">
      <remap from="hw/state" to="campaign/hw_state"/>
      <rosparam command="load" file="$(find active_yoke)/config/controllers/pd.yaml" ns="position_controller"/>
      <param name="Ja" value="1.0"/>
      <param name="Da" value="4.0"/>
      <param name="Ka" value="10.0"/>
      <param name="monitor_publisher" value="monitor"/>
      <param name="coupling_publisher" value="coupling"/>
    </node>
    <node pkg="active_yoke" type="monitor" name="monitor" required="false">
      <remap from="hw/state" to="campaign/hw_state"/>
      <param name="controller_publisher" value="controller"/>
      <!-- As campaign_stack.launch: a dead controller's deadline trip 31 cycles after its last command. Over TCP a
           command can reach the monitor a few cycles after the states that follow it, far within 20. -->
      <param name="command_slack_cycles" value="20"/>
    </node>
  </group>
</launch>
