<?xml version="1.0"?>
<!-- scripts/loop_benchmark's naive baseline: a plain roscpp ping/echo of a stamped header at 1 kHz (tcpNoDelay,
     queue 1, default scheduling), either as two processes or as two nodelets in one manager. The ping side writes
     its figures as JSON to `report` at shutdown. -->
<launch>
  <arg name="use_nodelets" default="false" doc="true: both in one nodelet manager; false: two processes"/>
  <arg name="report" default="/tmp/active_yoke_baseline.json" doc="JSON written by the ping side at shutdown"/>
  <group ns="baseline">
    <node if="$(arg use_nodelets)" pkg="nodelet" type="nodelet" name="manager" args="manager" required="true"/>
    <node name="ping" required="true" output="log"
          pkg="$(eval 'nodelet' if use_nodelets else 'active_yoke')"
          type="$(eval 'nodelet' if use_nodelets else 'baseline_ping')"
          args="$(eval 'load active_yoke/BaselinePing manager' if use_nodelets else '')">
      <param name="report" value="$(arg report)"/>
    </node>
    <node name="echo" required="true" output="log"
          pkg="$(eval 'nodelet' if use_nodelets else 'active_yoke')"
          type="$(eval 'nodelet' if use_nodelets else 'baseline_echo')"
          args="$(eval 'load active_yoke/BaselineEcho manager' if use_nodelets else '')"/>
  </group>
</launch>
