<?xml version="1.0"?>
<!-- Both yokes on the REAL bench: the same stacks as sim.launch with hardware:=can, pilot on can0 and copilot
     on can1 (config/bench.yaml; bring the interfaces up first, docs/can.md). The drives are configured at start-up
     (a drive that cannot be configured stops the launch with the node ID, the object and the abort text) and
     enabled only by `rosservice call /pilot/hw/enable true`. Real time only (no lockstep on real hardware). -->
<launch>
  <arg name="controller" default="pd" doc="inner position controller: pd | hinf_paper | hinf (config/controllers/CONTROLLER.yaml)"/>
  <arg name="config_file" default="$(find active_yoke)/config/yoke.yaml" doc="yoke configuration of the bench"/>
  <arg name="plant_overlay" default="" doc="an identified plant (plant.yaml of identify.launch or yoke_identify) loaded over config_file's plant by every node of both yokes, which say so in their log and the controller's refusals (docs/identification.md); empty = the configured plant"/>
  <arg name="Ja" default="" doc="start-up apparent inertia [kg.m^2]; empty = config_file value"/>
  <arg name="Da" default="" doc="start-up apparent damping [N.m.s/rad]; empty = config_file value"/>
  <arg name="Ka" default="" doc="start-up apparent stiffness [N.m/rad]; empty = config_file value"/>
  <arg name="profile" default="" doc="force-feel profile of both controllers: a name under config/profiles or a YAML path (docs/force_feel.md); empty = the linear admittance of config_file (the paper's feel, as before)"/>
  <arg name="safe_profile" default="" doc="with profile: the profile a stale simulator link blends to; empty = the profile at its schedule.q_default, cues off"/>
  <arg name="coupling" default="independent" doc="pilot/copilot coupling: independent | rigid | spring | priority"/>
  <arg name="record" default="false" doc="record every suite topic with rosbag (record.launch)"/>
  <arg name="bag" default="/tmp/active_yoke_bench.bag" doc="bag file path for record:=true"/>
  <arg name="use_nodelets" default="true" doc="true: nodelets (see shared_manager); false: plain nodes, each its own process"/>
  <arg name="shared_manager" default="true"
       doc="with use_nodelets: true = one nodelet manager /yokes_manager hosts both yokes' stacks, the coupling nodelet and, in real time, the recorder (no TCP on the 1 kHz path: the fastest layout, docs/performance.md; a crash stops both yokes, whose drives then quick-stop on the lost master heartbeat); false = a manager per yoke, the coupling node and rosbag record each a process of its own"/>
  <arg name="auto_enable" default="false" doc="the drives start enabled; on the real bench enable explicitly with hw/enable"/>
  <arg name="bench_config_file" default="$(find active_yoke)/config/bench.yaml" doc="the CAN side of the bench"/>
  <arg name="realtime_priority" default="50"
       doc="SCHED_FIFO priority of each yoke's hardware loop and controller thread (0 = normal scheduling; without the right to it: a warning and normal priority)"/>
  <arg name="pilot_cpu" default="0"
       doc="with realtime_priority &gt; 0: the CPU the pilot's real-time threads (hardware loop, controller, monitor, their telemetry) are pinned to, so the controller runs on the loop's CPU as soon as it sleeps (docs/performance.md); -1 = any CPU; a CPU the machine lacks: a warning, not pinned"/>
  <arg name="copilot_cpu" default="1" doc="the same for the copilot's threads"/>
  <arg name="console" default="false" doc="true: the browser console and Foxglove WebSocket bridge (launch/console.launch; prints the URL, docs/console.md)"/>
  <arg name="console_address" default="127.0.0.1" doc="console:=true: the address the bridge listens on; a non-loopback one needs console_token for controls"/>
  <arg name="console_port" default="8765" doc="console:=true: TCP port of the console and the bridge (0 = any free port)"/>
  <arg name="console_token" default="" doc="console:=true on a non-loopback address: the token for controls (?token=...); empty = generated and printed"/>
  <arg name="console_in_manager" default="true" doc="console:=true with the one-process layout: the bridge as a nodelet in /yokes_manager (the 1 kHz topics by pointer, docs/performance.md); false = the bridge node, a process of its own"/>

  <arg name="_controller_file" value="$(find active_yoke)/config/controllers/$(arg controller).yaml"/>
  <arg name="_shared" value="$(eval use_nodelets and shared_manager)"/>
  <arg name="_manager" value="$(eval '/yokes_manager' if _shared else '')"/>
  <param name="plant_overlay" value="$(arg plant_overlay)"/>  <!-- for the nodes of both yokes (coupling) -->
  <param name="/use_sim_time" value="false"/>
  <param name="/active_yoke/lockstep" value="false"/>
  <rosparam command="load" file="$(arg config_file)" ns="yoke_config"/>
  <param name="yoke_config_file" value="$(arg config_file)"/>

  <!-- The one-process layout: both yokes, the coupling nodelet and the real-time recorder in one manager. -->
  <node if="$(arg _shared)" pkg="active_yoke" type="yoke_manager" name="yokes_manager" required="true"
        output="screen">
    <param name="num_worker_threads" value="6"/>
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
  </node>

  <include file="$(find active_yoke)/launch/yoke.launch">
    <arg name="yoke" value="pilot"/>
    <arg name="hardware" value="can"/>
    <arg name="bench_config_file" value="$(arg bench_config_file)"/>
    <arg name="config_file" value="$(arg config_file)"/>
    <arg name="plant_overlay" value="$(arg plant_overlay)"/>
    <arg name="controller_file" value="$(arg _controller_file)"/>
    <arg name="Ja" value="$(arg Ja)"/>
    <arg name="Da" value="$(arg Da)"/>
    <arg name="Ka" value="$(arg Ka)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="safe_profile" value="$(arg safe_profile)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="manager" value="$(arg _manager)"/>
    <arg name="auto_enable" value="$(arg auto_enable)"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    <arg name="cpu" value="$(arg pilot_cpu)"/>
  </include>
  <include file="$(find active_yoke)/launch/yoke.launch">
    <arg name="yoke" value="copilot"/>
    <arg name="hardware" value="can"/>
    <arg name="bench_config_file" value="$(arg bench_config_file)"/>
    <arg name="config_file" value="$(arg config_file)"/>
    <arg name="plant_overlay" value="$(arg plant_overlay)"/>
    <arg name="controller_file" value="$(arg _controller_file)"/>
    <arg name="Ja" value="$(arg Ja)"/>
    <arg name="Da" value="$(arg Da)"/>
    <arg name="Ka" value="$(arg Ka)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="safe_profile" value="$(arg safe_profile)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="manager" value="$(arg _manager)"/>
    <arg name="auto_enable" value="$(arg auto_enable)"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    <arg name="cpu" value="$(arg copilot_cpu)"/>
  </include>

  <node name="coupling" required="true" output="screen"
        pkg="$(eval 'nodelet' if _shared else 'active_yoke')" type="$(eval 'nodelet' if _shared else 'coupling')"
        args="$(eval 'load active_yoke/Coupling ' + _manager if _shared else '')">
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
    <param name="mode" value="$(arg coupling)"/>
  </node>

  <param name="robot_description" textfile="$(find active_yoke)/urdf/yokes.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <param name="publish_frequency" value="50.0"/>
  </node>

  <include if="$(arg record)" file="$(find active_yoke)/launch/record.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="manager" value="$(arg _manager)"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
  </include>

  <include if="$(arg console)" file="$(find active_yoke)/launch/console.launch">
    <arg name="address" value="$(arg console_address)"/>
    <arg name="port" value="$(arg console_port)"/>
    <arg name="token" value="$(arg console_token)"/>
    <arg name="manager" value="$(eval _manager if console_in_manager else '')"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
  </include>
</launch>
