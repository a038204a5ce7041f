<?xml version="1.0"?>
<!-- One yoke's stack inside <group ns="$(arg yoke)">: hardware (mock or CAN), controller, monitor.
     use_nodelets:=true (default): one nodelet manager `manager` hosting the three nodelets (zero-copy, one
     process); use_nodelets:=false: plain nodes `hardware`, `controller`, `monitor` running the same code.
     Every process is required: a bad parameter (fatal at start-up) or a crash stops the whole launch.
     The full topic/service/parameter contract: docs/interfaces.md. -->
<launch>
  <arg name="yoke" doc="yoke namespace and joint prefix: pilot | copilot"/>
  <arg name="config_file" default="$(find active_yoke)/config/yoke.yaml"
       doc="yoke configuration (plant, rate, safety limits, start-up impedance), loaded onto the parameter server as /YOKE/yoke_config and validated there by every node"/>
  <arg name="controller_file" default="$(find active_yoke)/config/controllers/pd.yaml"
       doc="inner position controller YAML (config/controllers/*.yaml)"/>
  <arg name="Ja" default="" doc="start-up apparent inertia [kg.m^2]; empty = admittance.Ja of config_file"/>
  <arg name="Da" default="" doc="start-up apparent damping [N.m.s/rad]; empty = admittance.Da of config_file"/>
  <arg name="Ka" default="" doc="start-up apparent stiffness [N.m/rad]; empty = admittance.Ka of config_file"/>
  <arg name="compensate_yoke" default=""
       doc="overrides admittance.compensate_yoke of config_file: true = every Ja is the felt inertia (yoke inertia and friction compensated), false = Ja is the admittance model's (the paper's setting, e.g. Fig. 7); empty = config_file value"/>
  <arg name="profile" default=""
       doc="force-feel profile of the controller: a name under config/profiles (paper_linear, light_aircraft_pitch, transport_pitch) or a YAML path (docs/force_feel.md); empty = the linear admittance of config_file (the paper's feel, as before)"/>
  <arg name="safe_profile" default=""
       doc="with profile: the profile a stale simulator link (feel/flight_state) blends to; empty = stay on the profile at its schedule.q_default with every cue off"/>
  <arg name="scenario_file" default=""
       doc="scenario YAML whose pilot model (and sensor noise) drives the mock yoke; empty = free yoke, no pilot"/>
  <arg name="lockstep" default="false"
       doc="sets /active_yoke/lockstep, the suite's one clock-mode switch: true = every node follows /clock from /lockstep_clock (deterministic); false = real time"/>
  <arg name="wait_for_coupling" default="false"
       doc="controller waits (event-driven) for the coupling torque of the previous cycle; set when lockstep and coupling != independent"/>
  <arg name="safe_impedance" default="true"
       doc="check every start-up and live (Ja, Da, Ka) against the pilot envelope of config_file (an unsafe start-up is fatal); false: unchecked, only the monitor guards (e.g. Fig. 7 on purpose)"/>
  <arg name="use_nodelets" default="true" doc="true: nodelets in manager `manager`; false: plain nodes"/>
  <arg name="manager" default=""
       doc="use_nodelets: an existing nodelet manager to load this yoke's nodelets into (e.g. /yokes_manager, which sim.launch starts for both yokes and the coupling nodelet); empty = this yoke's own manager `manager`"/>
  <arg name="_manager" value="$(eval manager if manager != '' else 'manager')"/>
  <arg name="hardware" default="mock" doc="backend of the hardware node: mock (= sim, the simulated yoke) | can (the CiA 402 drive and CiA 401 sensor module on CAN, docs/can.md)"/>
  <arg name="bench_config_file" default="$(find active_yoke)/config/bench.yaml"
       doc="hardware:=can: the CAN side (bus, node IDs, PDO mapping, start-up SDO writes), loaded as hardware/bench_config"/>
  <arg name="eds_file" default="" doc="hardware:=can: the drive's EDS to check the configuration against at start-up (overrides bench.yaml's drive.eds_file); empty = bench.yaml's"/>
  <arg name="can_interface" default="" doc="hardware:=can: overrides bench.yaml's can_interface (can0, or unix:PATH of a can_hub); empty = bench.yaml's"/>
  <arg name="authorized_publisher" default="controller"
       doc="the only controller whose hw/command the hardware (and the monitor's deadline check) accept: its nodelet or node name, relative to the yoke's namespace; another nodelet in the same manager is refused too (docs/safety.md)"/>
  <arg name="handover_publisher" default="identify"
       doc="the one node that may take the drive's commands from the controller through hw/command_source while the drive is disabled (issue 19: identify.launch suite:=running), relative to the yoke's namespace; the monitor judges its commands while it holds them; empty = no node may"/>
  <arg name="monitor_publisher" default="monitor"
       doc="the only monitor whose safety/verdict the hardware and the controller accept: its nodelet or node name, relative to the yoke's namespace (so it holds inside an outer group ns too)"/>
  <arg name="coupling_publisher" default="coupling"
       doc="the only node whose coupling/torque the controller accepts: the coupling node; a relative name is resolved in the namespace holding the yoke's group (/coupling, or /PAIR/coupling inside an outer group); empty = any publisher"/>
  <arg name="auto_enable" default="$(eval arg('hardware') != 'can')" doc="the drive starts enabled (otherwise call hw/enable true); default true on the simulated yoke, false with hardware:=can (a real drive is enabled explicitly); never while the yoke is held (enable_torque_max)"/>
  <arg name="faults_file" default=""
       doc="optional YAML with fault-injection groups (current_spike, sensor_dropout, stuck_sensor, stale_publishing), loaded into hardware/faults"/>
  <arg name="wait_for_subscriber" default=""
       doc="node name (e.g. /record) that must subscribe hw/state before the real-time mock takes sample 0, so a recording holds the whole session; empty = start at once"/>
  <arg name="manager_threads" default="4" doc="worker threads of the nodelet manager"/>
  <arg name="realtime_priority" default="0"
       doc="SCHED_FIFO priority of the hardware loop, its command thread and the controller thread, with locked memory; the monitor runs one below (1-99; 0 = normal scheduling; refused without the right: warning, normal priority)"/>
  <arg name="cpu" default="-1"
       doc="with realtime_priority &gt; 0: the CPU this yoke's real-time threads (hardware loop, controller, monitor, their telemetry) are pinned to; -1 = any"/>
  <arg name="output" default="screen" doc="roslaunch output of the nodes: screen | log"/>
  <arg name="latency_report" default=""
       doc="real time: the hardware writes its loop figures (command latency percentiles, late commands, wake-up lateness) as JSON to this file at shutdown (scripts/loop_benchmark); empty = none"/>
  <arg name="plant_overlay" default=""
       doc="an identified plant (plant.yaml of identify.launch or yoke_identify) loaded over config_file's plant by every node of this yoke (controller, monitor, hardware), which say so in their log and the controller's refusals (docs/identification.md); empty = the configured plant"/>
  <arg name="true_plant_file" default=""
       doc="sim backend only: a YAML with a plant: section (any subset of k, f, Jm, Jy, coulomb_friction, torque_offset, motor_kt) that the simulated yoke IS, without changing the plant the nodes are configured with (issue 19); empty = the configured plant"/>
  <arg name="run_controller" default="true"
       doc="false: no controller node (identify.launch puts its identify node in the controller's place, authorized_publisher:=identify)"/>

  <param name="/active_yoke/lockstep" value="$(arg lockstep)"/>

  <group ns="$(arg yoke)">
    <!-- What is in force, where `rosparam get` shows it; every node of this yoke validates it at start-up. -->
    <rosparam command="load" file="$(arg config_file)" ns="yoke_config"/>
    <!-- the file it came from: each node parses it (duplicate / unknown keys) and refuses keys of the tree it lacks -->
    <param name="yoke_config_file" value="$(arg config_file)"/>
    <param if="$(eval compensate_yoke != '')" name="yoke_config/admittance/compensate_yoke" type="bool"
           value="$(arg compensate_yoke)"/>
    <param name="plant_overlay" value="$(arg plant_overlay)"/>
    <!-- The nodelet package's manager, with ~realtime_priority for its own threads (nodelet_as_node.h) -->
    <node if="$(eval use_nodelets and manager == '')" pkg="active_yoke" type="yoke_manager" name="manager"
          required="true" output="$(arg output)">
      <param name="num_worker_threads" value="$(arg manager_threads)"/>
      <param name="realtime_priority" value="$(arg realtime_priority)"/>
      <param name="cpu" value="$(arg cpu)"/>
    </node>

    <!-- hardware: one node over a backend (sim: the simulated plant; can: the CAN drive) -->
    <node name="hardware" required="true" output="$(arg output)"
          pkg="$(eval 'nodelet' if use_nodelets else 'active_yoke')"
          type="$(eval 'nodelet' if use_nodelets else 'hardware')"
          args="$(eval 'load active_yoke/Hardware ' + _manager if use_nodelets else '')">
      <param name="backend" value="$(eval {'mock': 'sim'}.get(hardware, hardware))"/>
      <param name="scenario_file" value="$(arg scenario_file)"/>
      <param name="authorized_publisher" value="$(arg authorized_publisher)"/>
      <param name="monitor_publisher" value="$(arg monitor_publisher)"/>
      <param name="handover_publisher" value="$(arg handover_publisher)"/>
      <param name="auto_enable" value="$(arg auto_enable)"/>
      <param name="yoke" value="$(arg yoke)"/>
      <param name="wait_for_subscriber" value="$(arg wait_for_subscriber)"/>
      <param name="realtime_priority" value="$(arg realtime_priority)"/>
      <param name="cpu" value="$(arg cpu)"/>
      <param name="latency_report" value="$(arg latency_report)"/>
      <param name="true_plant_file" value="$(arg true_plant_file)"/>
      <rosparam if="$(eval faults_file != '')" command="load" file="$(arg faults_file)" ns="faults"/>
      <param if="$(eval hardware == 'can')" name="bench_config_file" value="$(arg bench_config_file)"/>
      <param if="$(eval can_interface != '')" name="can_interface" value="$(arg can_interface)"/>
      <param if="$(eval eds_file != '')" name="eds_file" value="$(arg eds_file)"/>
    </node>

    <!-- controller -->
    <node if="$(arg run_controller)" name="controller" required="true" output="$(arg output)"
          pkg="$(eval 'nodelet' if use_nodelets else 'active_yoke')"
          type="$(eval 'nodelet' if use_nodelets else 'controller')"
          args="$(eval 'load active_yoke/Controller ' + _manager if use_nodelets else '')">
      <param name="controller_file" value="$(arg controller_file)"/>
      <param if="$(eval Ja != '')" name="Ja" value="$(arg Ja)"/>
      <param if="$(eval Da != '')" name="Da" value="$(arg Da)"/>
      <param if="$(eval Ka != '')" name="Ka" value="$(arg Ka)"/>
      <param name="wait_for_coupling" value="$(arg wait_for_coupling)"/>
      <param name="monitor_publisher" value="$(arg monitor_publisher)"/>
      <param name="coupling_publisher" value="$(arg coupling_publisher)"/>
      <param name="safe_impedance_check" value="$(arg safe_impedance)"/>
      <param name="realtime_priority" value="$(arg realtime_priority)"/>
      <param name="cpu" value="$(arg cpu)"/>
      <param name="profile" value="$(arg profile)"/>
      <param name="safe_profile" value="$(arg safe_profile)"/>
    </node>

    <!-- monitor -->
    <node name="monitor" required="true" output="$(arg output)"
          pkg="$(eval 'nodelet' if use_nodelets else 'active_yoke')"
          type="$(eval 'nodelet' if use_nodelets else 'monitor')"
          args="$(eval 'load active_yoke/Monitor ' + _manager if use_nodelets else '')">
      <param name="controller_publisher" value="$(arg authorized_publisher)"/>
      <param name="handover_publisher" value="$(arg handover_publisher)"/>
      <param name="realtime_priority" value="$(arg realtime_priority)"/>
      <param name="cpu" value="$(arg cpu)"/>
      <!-- while the hardware waits for the recorder, a never-seen hardware is not yet stale -->
      <param if="$(eval wait_for_subscriber != '')" name="startup_grace" value="60.0"/>
    </node>
  </group>
</launch>
