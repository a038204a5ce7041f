<?xml version="1.0"?>
<!-- One yoke of campaign_stack_coupling.launch: its hardware, controller (waiting for the coupling's torque) and
     monitor, in /yokes_manager (shared:=true) or in its own /YOKE/manager; backend:=can: its hub and virtual bench. -->
<launch>
  <arg name="yoke"/>
  <arg name="backend"/>
  <arg name="shared"/>
  <arg name="bus"/>
  <arg name="scenario"/>
  <arg name="_can" value="$(eval backend == 'can')"/>
  <arg name="_bench" value="$(find active_yoke)/config/bench.yaml"/>
  <arg name="_manager" value="$(eval '/yokes_manager' if shared else '/' + yoke + '/manager')"/>

  <group if="$(arg _can)">
    <node pkg="active_yoke" type="can_hub" name="can_hub_$(arg yoke)" args="$(arg bus)" required="true"/>
    <node pkg="active_yoke" type="virtual_can_bench" name="virtual_can_bench_$(arg yoke)" required="true"
          args="$(arg bus) --yoke $(arg yoke) --bench-config $(arg _bench) --scenario $(arg scenario)"/>
  </group>
  <group ns="$(arg yoke)">
    <rosparam command="load" file="$(find active_yoke)/config/yoke.yaml" ns="yoke_config"/>
    <node unless="$(arg shared)" pkg="active_yoke" type="yoke_manager" name="manager" required="true">
      <param name="num_worker_threads" value="4"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="hardware" args="load active_yoke/Hardware $(arg _manager)" required="true">
      <param name="backend" value="$(arg backend)"/>
      <param name="yoke" value="$(arg yoke)"/>
      <param unless="$(arg _can)" name="scenario_file" value="$(arg scenario)"/>
      <param name="authorized_publisher" value="controller"/>
      <param name="monitor_publisher" value="monitor"/>
      <param name="auto_enable" value="true"/>  <!-- the virtual bench: the hand holds the yoke only from 0.3 s -->
      <!-- Longer than the controller's coupling_timeout (50 ms): with the coupling dead the controller answers
           each state 50 ms after it came, and the hardware waits for that answer instead of stepping without it. -->
      <param name="lockstep_timeout" value="0.1"/>
      <rosparam if="$(arg _can)" command="load" file="$(arg _bench)" ns="bench_config"/>
      <param if="$(arg _can)" name="can_interface" value="$(arg bus)"/>
      <param if="$(arg _can)" name="eds_file" value="$(find active_yoke)/config/eds/virtual_cia402_drive.eds"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="controller" args="load active_yoke/Controller $(arg _manager)" required="true">
      <rosparam command="load" file="$(find active_yoke)/config/controllers/pd.yaml" ns="position_controller"/>
      <param name="Ja" value="1.0"/>
      <param name="Da" value="4.0"/>
      <param name="Ka" value="10.0"/>
      <param name="monitor_publisher" value="monitor"/>
      <param name="coupling_publisher" value="coupling"/>
      <param name="wait_for_coupling" value="true"/>
      <param name="coupling_timeout" value="0.05"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="monitor" args="load active_yoke/Monitor $(arg _manager)" required="true">
      <param name="controller_publisher" value="controller"/>
    </node>
  </group>
</launch>
