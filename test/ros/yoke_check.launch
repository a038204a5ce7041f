<?xml version="1.0"?>
<!-- Only for roslaunch_add_file_check: yoke.launch has the required arg `yoke` (no default) that its evals use,
     which roslaunch-check cannot supply (IGNORE_UNSET_ARGS does not help an $(eval) that reads it), so it is
     checked through this wrapper in both forms: nodelets and plain nodes. -->
<launch>
  <include file="$(find active_yoke)/launch/yoke.launch">
    <arg name="yoke" value="pilot"/>
    <arg name="use_nodelets" value="true"/>
  </include>
  <include file="$(find active_yoke)/launch/yoke.launch">
    <arg name="yoke" value="copilot"/>
    <arg name="use_nodelets" value="false"/>
    <arg name="faults_file" value="$(find active_yoke)/test/ros/scenarios/faults_spike.yaml"/>
  </include>
</launch>
