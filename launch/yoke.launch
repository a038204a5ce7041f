<?xml version="1.0"?>
<!-- One yoke's stack inside <group ns="$(arg yoke)">: hardware (mock or CAN), controller, monitor.
     use_nodelets:=true (default): one nodelet manager `manager` hosting the three nodelets (zero-copy, one
     process); use_nodelets:=false: plain nodes `hardware`, `controller`, `monitor` running the same code.
     Every process is required: a bad parameter (fatal at start-up) or a crash stops the whole launch.
     The full topic/service/parameter contract: docs/interfaces.md. -->
<launch>
  <arg name="yoke" doc="yoke namespace and joint prefix: pilot | copilot"/>
  <arg name="config_file" default="$(find active_yoke)/config/yoke.yaml"
       doc="yoke configuration (plant, rate, safety limits, start-up impedance), loaded by active_yoke::loadYokeConfig"/>
  <arg name="controller_file" default="$(find active_yoke)/config/controllers/pd.yaml"
       doc="inner position controller YAML (config/controllers/*.yaml)"/>
  <arg name="Ja" default="" doc="start-up apparent inertia [kg.m^2]; empty = admittance.Ja of config_file"/>
  <arg name="Da" default="" doc="start-up apparent damping [N.m.s/rad]; empty = admittance.Da of config_file"/>
  <arg name="Ka" default="" doc="start-up apparent stiffness [N.m/rad]; empty = admittance.Ka of config_file"/>
  <arg name="scenario_file" default=""
       doc="scenario YAML whose pilot model (and sensor noise) drives the mock yoke; empty = free yoke, no pilot"/>
  <arg name="lockstep" default="false"
       doc="true: the mock advances on /clock ticks of /lockstep_clock (deterministic); false: own real-time loop"/>
  <arg name="wait_for_coupling" default="false"
       doc="controller waits (event-driven) for the coupling torque of the previous cycle; set when lockstep and coupling != independent"/>
  <arg name="safe_impedance" default="true"
       doc="check every start-up and live (Ja, Da, Ka) against the pilot envelope of config_file (an unsafe start-up is fatal); false: unchecked, only the monitor guards (e.g. Fig. 7 on purpose)"/>
  <arg name="use_nodelets" default="true" doc="true: nodelets in manager `manager`; false: plain nodes"/>
  <arg name="hardware" default="mock" doc="mock: simulated yoke (MockHardware); can: the real CAN drive (NOT IMPLEMENTED YET: fails loudly)"/>
  <arg name="authorized_publisher" default="$(eval ('/' + yoke + '/manager') if use_nodelets else ('/' + yoke + '/controller'))"
       doc="the only node whose hw/command the hardware accepts: the manager (nodelets) or the controller node"/>
  <arg name="auto_enable" default="true" doc="the drive starts enabled (otherwise call hw/enable true)"/>
  <arg name="faults_file" default=""
       doc="optional YAML with fault-injection groups (current_spike, sensor_dropout, stuck_sensor, stale_publishing), loaded into hardware/faults"/>
  <arg name="wait_for_subscriber" default=""
       doc="node name (e.g. /record) that must subscribe hw/state before the real-time mock takes sample 0, so a recording holds the whole session; empty = start at once"/>
  <arg name="manager_threads" default="4" doc="worker threads of the nodelet manager"/>
  <arg name="realtime_priority" default="0"
       doc="SCHED_FIFO priority of the hardware loop and controller threads (1-99; 0 = normal scheduling; refused without the right: warning, normal priority)"/>
  <arg name="output" default="screen" doc="roslaunch output of the nodes: screen | log"/>

  <group ns="$(arg yoke)">
    <node if="$(arg use_nodelets)" pkg="nodelet" type="nodelet" name="manager" args="manager"
          required="true" output="$(arg output)">
      <param name="num_worker_threads" value="$(arg manager_threads)"/>
    </node>

    <!-- hardware -->
    <group if="$(eval hardware == 'mock')">
      <node name="hardware" required="true" output="$(arg output)"
            pkg="$(eval 'nodelet' if use_nodelets else 'active_yoke')"
            type="$(eval 'nodelet' if use_nodelets else 'mock_hardware')"
            args="$(eval 'load active_yoke/MockHardware manager' if use_nodelets else '')">
        <param name="config_file" value="$(arg config_file)"/>
        <param name="scenario_file" value="$(arg scenario_file)"/>
        <param name="lockstep" value="$(arg lockstep)"/>
        <param name="authorized_publisher" value="$(arg authorized_publisher)"/>
        <param name="auto_enable" value="$(arg auto_enable)"/>
        <param name="yoke" value="$(arg yoke)"/>
        <param name="wait_for_subscriber" value="$(arg wait_for_subscriber)"/>
        <param name="realtime_priority" value="$(arg realtime_priority)"/>
        <rosparam if="$(eval faults_file != '')" command="load" file="$(arg faults_file)" ns="faults"/>
      </node>
    </group>
    <group if="$(eval hardware == 'can')">
      <!-- The CAN hardware interface node (can_hardware) does not exist yet: refuse to pretend. The prefix
           prints the reason and exits non-zero before the placeholder executable would start, and the node is
           required, so roslaunch stops everything. -->
      <node name="hardware" pkg="active_yoke" type="mock_hardware" required="true" output="screen"
            launch-prefix="bash -c 'echo &quot;active_yoke: the CAN hardware interface is not implemented yet (see README)&quot; 1&gt;&amp;2; exit 1'"/>
    </group>

    <group if="$(eval hardware not in ('mock', 'can'))">
      <node name="hardware" pkg="active_yoke" type="mock_hardware" required="true" output="screen"
            launch-prefix="bash -c 'echo &quot;active_yoke: hardware:=$(arg hardware) is unknown (allowed: mock, can)&quot; 1&gt;&amp;2; exit 1'"/>
    </group>

    <!-- controller -->
    <node name="controller" required="true" output="$(arg output)"
          pkg="$(eval 'nodelet' if use_nodelets else 'active_yoke')"
          type="$(eval 'nodelet' if use_nodelets else 'controller')"
          args="$(eval 'load active_yoke/Controller manager' if use_nodelets else '')">
      <param name="config_file" value="$(arg config_file)"/>
      <param name="controller_file" value="$(arg controller_file)"/>
      <param if="$(eval Ja != '')" name="Ja" value="$(arg Ja)"/>
      <param if="$(eval Da != '')" name="Da" value="$(arg Da)"/>
      <param if="$(eval Ka != '')" name="Ka" value="$(arg Ka)"/>
      <param name="wait_for_coupling" value="$(arg wait_for_coupling)"/>
      <param name="safe_impedance_check" value="$(arg safe_impedance)"/>
      <param name="realtime_priority" value="$(arg realtime_priority)"/>
    </node>

    <!-- monitor -->
    <node name="monitor" required="true" output="$(arg output)"
          pkg="$(eval 'nodelet' if use_nodelets else 'active_yoke')"
          type="$(eval 'nodelet' if use_nodelets else 'monitor')"
          args="$(eval 'load active_yoke/Monitor manager' if use_nodelets else '')">
      <param name="config_file" value="$(arg config_file)"/>
      <!-- while the hardware waits for the recorder, a never-seen hardware is not yet stale -->
      <param if="$(eval wait_for_subscriber != '')" name="startup_grace" value="60.0"/>
    </node>
  </group>
</launch>
