<?xml version="1.0"?>
<!-- The fault campaign's stack for the coupling's rows (issue 18, docs/safety.md section 4): two yokes, pilot and
     copilot, spring-coupled (Kc 5 N.m/rad, Dc 1 N.m.s/rad), their hands pushing against each other (+2 and -2 N.m,
     test/ros/scenarios/campaign_hold_push*.yaml), so the coupling adds a steady torque to each yoke's admittance.
     shared:=true: both yokes' nodelets and the coupling nodelet in /yokes_manager (one_process); false: a manager
     per yoke and the coupling node a process of its own (per_yoke). backend:=can: a hub and a virtual bench per
     yoke (sim_can.launch's form). Lockstep; the clock does not gate the coupling torques (gate_coupling false): the
     controllers wait for them (wait_for_coupling) up to ~coupling_timeout (50 ms wall) and then answer with the
     held, fading torque, so a dead coupling costs 50 ms a cycle, not the clock's timeout as well. Written out
     instead of sim.launch: there every node is required, and the campaign unloads, kills and stops the coupling. -->
<launch>
  <arg name="backend" doc="sim | can"/>
  <arg name="shared" doc="true: /yokes_manager (one_process); false: a manager per yoke, the coupling a node (per_yoke)"/>
  <arg name="bus" default="unix:/tmp/active_yoke_campaign_coupling_$(arg shared)" doc="backend:=can: the hubs' socket prefix (+ _pilot.can, _copilot.can)"/>
  <arg name="_can" value="$(eval backend == 'can')"/>
  <arg name="_bench" value="$(find active_yoke)/config/bench.yaml"/>

  <param name="/use_sim_time" value="true"/>
  <param name="/active_yoke/lockstep" value="true"/>
  <rosparam command="load" file="$(find active_yoke)/config/yoke.yaml" ns="yoke_config"/>
  <node pkg="active_yoke" type="lockstep_clock" name="lockstep_clock" required="true">
    <rosparam param="yokes">[pilot, copilot, rostest_gate]</rosparam>
    <param name="timeout" value="0.1"/>
  </node>
  <node if="$(arg shared)" pkg="active_yoke" type="yoke_manager" name="yokes_manager" required="true">
    <param name="num_worker_threads" value="8"/>
  </node>

  <include file="$(find active_yoke)/test/ros/campaign_stack_coupling_yoke.launch">
    <arg name="yoke" value="pilot"/>
    <arg name="backend" value="$(arg backend)"/>
    <arg name="shared" value="$(arg shared)"/>
    <arg name="bus" value="$(arg bus)_pilot.can"/>
    <arg name="scenario" value="$(find active_yoke)/test/ros/scenarios/campaign_hold_push.yaml"/>
  </include>
  <include file="$(find active_yoke)/test/ros/campaign_stack_coupling_yoke.launch">
    <arg name="yoke" value="copilot"/>
    <arg name="backend" value="$(arg backend)"/>
    <arg name="shared" value="$(arg shared)"/>
    <arg name="bus" value="$(arg bus)_copilot.can"/>
    <arg name="scenario" value="$(find active_yoke)/test/ros/scenarios/campaign_hold_push_oppose.yaml"/>
  </include>

  <!-- Not required: the campaign unloads, kills and stops it; it starts it again under the same name. -->
  <node name="coupling" required="false"
        pkg="$(eval 'nodelet' if shared else 'active_yoke')" type="$(eval 'nodelet' if shared else 'coupling')"
        args="$(eval 'load active_yoke/Coupling /yokes_manager' if shared else '')">
    <param name="mode" value="spring"/>
    <param name="Kc" value="5.0"/>
    <param name="Dc" value="1.0"/>
    <!-- lockstep_timeout: the default 0.5 s (wall). It waits only for the yokes' states, which always come: a shorter
         one loses the link under load (one yoke's state later than it) and re-engages over 0.5 s. -->
  </node>
</launch>
