<?xml version="1.0"?>
<!-- Both yokes on mock hardware, the coupling node, robot_state_publisher, optional bag recording.
     Examples:
       roslaunch active_yoke sim.launch                                   # real-time, PD, independent yokes
       roslaunch active_yoke sim.launch lockstep:=true duration:=10 coupling:=spring record:=true
     Contract: docs/interfaces.md. -->
<launch>
  <arg name="controller" default="pd" doc="inner position controller: pd | hinf_paper | hinf (config/controllers/CONTROLLER.yaml)"/>
  <arg name="config_file" default="$(find active_yoke)/config/yoke.yaml" doc="yoke configuration shared by both yokes"/>
  <arg name="plant_overlay" default="" doc="an identified plant (plant.yaml of identify.launch or yoke_identify) loaded over config_file's plant by every node of both yokes, which say so in their log and the controller's refusals (docs/identification.md); empty = the configured plant"/>
  <arg name="Ja" default="" doc="start-up apparent inertia of both yokes [kg.m^2]; empty = config_file value"/>
  <arg name="Da" default="" doc="start-up apparent damping of both yokes [N.m.s/rad]; empty = config_file value"/>
  <arg name="Ka" default="" doc="start-up apparent stiffness of both yokes [N.m/rad]; empty = config_file value"/>
  <arg name="profile" default="" doc="force-feel profile of both controllers: a name under config/profiles or a YAML path (docs/force_feel.md); empty = the linear admittance of config_file (the paper's feel, as before)"/>
  <arg name="safe_profile" default="" doc="with profile: the profile a stale simulator link blends to; empty = the profile at its schedule.q_default, cues off"/>
  <arg name="compensate_yoke" default="" doc="overrides admittance.compensate_yoke of config_file for both yokes: true = every Ja is the felt inertia, false = the admittance model's (the paper's setting, e.g. Fig. 7); empty = config_file value"/>
  <arg name="safe_impedance" default="true" doc="check start-up and live (Ja, Da, Ka) against the pilot envelope (unsafe start-up fatal); false: only the monitor guards, e.g. a scenario beyond the safe limit on purpose"/>
  <arg name="coupling" default="independent" doc="pilot/copilot coupling: independent | rigid | spring | priority"/>
  <arg name="scenario" default="" doc="pilot scenario for the pilot yoke: file name under config/scenarios (e.g. fig7_clench_pd.yaml) or an absolute path, empty = free yoke"/>
  <arg name="pilot_true_plant" default="" doc="sim backend only: a YAML with a plant: section that the simulated pilot yoke IS, without changing what the nodes are configured with (issue 19, e.g. to identify it with identify.launch suite:=running); empty = the configured plant"/>
  <arg name="copilot_scenario" default="" doc="scenario for the copilot yoke (same form), empty = free yoke"/>
  <arg name="lockstep" default="false" doc="true: deterministic lockstep on /clock from /lockstep_clock (use_sim_time); false: real time"/>
  <arg name="gate_coupling" default="$(eval lockstep and coupling != 'independent')"
       doc="lockstep only: the clock also waits for both coupling torques of each cycle"/>
  <arg name="duration" default="0" doc="run time [s] (sim seconds in lockstep, wall seconds in real time); 0 = until interrupted"/>
  <arg name="record" default="false" doc="record every suite topic to a bag (record.launch; in lockstep a recorder the clock waits for, so no cycle is lost)"/>
  <arg name="bag" default="/tmp/active_yoke_sim.bag" doc="bag file path for record:=true"/>
  <arg name="use_nodelets" default="true" doc="true: nodelets (see shared_manager); false: plain nodes, each its own process"/>
  <arg name="shared_manager" default="true"
       doc="with use_nodelets: true = one nodelet manager /yokes_manager hosts both yokes' stacks, the coupling nodelet and, in real time, the recorder (no TCP on the 1 kHz path: the fastest layout, docs/performance.md); false = a manager per yoke, the coupling node and rosbag record each a process of its own (one yoke's crash leaves the other's loop running)"/>
  <arg name="output" default="screen" doc="roslaunch output of the suite nodes: screen | log"/>
  <arg name="latency_report_dir" default=""
       doc="real time: each yoke's hardware writes its loop figures to DIR/pilot.json and DIR/copilot.json at shutdown (scripts/loop_benchmark); empty = none"/>
  <arg name="rviz" default="false" doc="true: start RViz with config/yokes.rviz (both yokes, their frames, the measured torques)"/>
  <arg name="realtime_priority" default="$(eval 0 if lockstep else 50)"
       doc="SCHED_FIFO priority of each yoke's hardware loop and controller thread in real time (0 = normal scheduling; without the right to it: a warning and normal priority). On a busy 2-core machine normal scheduling delays them by tens of ms, which the monitor trips on"/>
  <arg name="pilot_cpu" default="0"
       doc="with realtime_priority &gt; 0: the CPU the pilot's real-time threads (hardware loop, controller, monitor, their telemetry) are pinned to, so the controller runs on the loop's CPU as soon as it sleeps (docs/performance.md); -1 = any CPU; a CPU the machine lacks: a warning, not pinned"/>
  <arg name="copilot_cpu" default="1" doc="the same for the copilot's threads"/>
  <arg name="console" default="false" doc="true: the browser console and Foxglove WebSocket bridge (launch/console.launch; prints the URL, docs/console.md)"/>
  <arg name="console_address" default="127.0.0.1" doc="console:=true: the address the bridge listens on; a non-loopback one needs console_token for controls"/>
  <arg name="console_port" default="8765" doc="console:=true: TCP port of the console and the bridge (0 = any free port)"/>
  <arg name="console_token" default="" doc="console:=true on a non-loopback address: the token for controls (?token=...); empty = generated and printed"/>
  <arg name="console_in_manager" default="true" doc="console:=true with the one-process layout: the bridge as a nodelet in /yokes_manager (the 1 kHz topics by pointer, docs/performance.md); false = the bridge node, a process of its own"/>

  <arg name="_controller_file" value="$(find active_yoke)/config/controllers/$(arg controller).yaml"/>
  <arg name="_pilot_scenario_file" value="$(eval '' if scenario == '' else scenario if scenario.startswith('/') else find('active_yoke') + '/config/scenarios/' + scenario)"/>
  <arg name="_copilot_scenario_file" value="$(eval '' if copilot_scenario == '' else copilot_scenario if copilot_scenario.startswith('/') else find('active_yoke') + '/config/scenarios/' + copilot_scenario)"/>
  <arg name="_wait_for_coupling" value="$(eval lockstep and coupling != 'independent')"/>
  <arg name="_shared" value="$(eval use_nodelets and shared_manager)"/>
  <arg name="_manager" value="$(eval '/yokes_manager' if _shared else '')"/>
  <param name="plant_overlay" value="$(arg plant_overlay)"/>  <!-- for the nodes of both yokes (coupling) -->

  <param name="/use_sim_time" value="$(arg lockstep)"/>
  <param name="/active_yoke/lockstep" value="$(arg lockstep)"/>
  <!-- For the nodes of both yokes (clock, coupling); each yoke also has its own /YOKE/yoke_config (yoke.launch). -->
  <rosparam command="load" file="$(arg config_file)" ns="yoke_config"/>
  <param name="yoke_config_file" value="$(arg config_file)"/>
  <param if="$(eval compensate_yoke != '')" name="yoke_config/admittance/compensate_yoke" type="bool"
         value="$(arg compensate_yoke)"/>

  <node if="$(arg lockstep)" pkg="active_yoke" type="lockstep_clock" name="lockstep_clock" required="true" output="$(arg output)">
    <rosparam param="yokes">[pilot, copilot]</rosparam>
    <param name="gate_coupling" value="$(arg gate_coupling)"/>
    <param name="duration" value="$(arg duration)"/>
    <param if="$(arg record)" name="wait_for_subscriber" value="/record"/>
    <param if="$(arg record)" name="recorder_ack" value="/record/ack"/>
  </node>
  <!-- Real time with a duration: the same executable as a plain wall-clock timer that ends the launch. -->
  <node if="$(eval not lockstep and float(duration) > 0)" pkg="active_yoke" type="lockstep_clock" name="sim_duration"
        required="true" output="$(arg output)">
    <param name="publish_clock" value="false"/>
    <param if="$(arg record)" name="wait_for_subscriber" value="/record"/>
    <param name="rate_hz" value="1000.0"/>
    <param name="duration" value="$(arg duration)"/>
  </node>

  <!-- The one-process layout: both yokes, the coupling nodelet and the real-time recorder in one manager. -->
  <node if="$(arg _shared)" pkg="active_yoke" type="yoke_manager" name="yokes_manager" required="true"
        output="$(arg output)">
    <param name="num_worker_threads" value="6"/>
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
  </node>

  <include file="$(find active_yoke)/launch/yoke.launch">
    <arg name="yoke" value="pilot"/>
    <arg name="config_file" value="$(arg config_file)"/>
    <arg name="plant_overlay" value="$(arg plant_overlay)"/>
    <arg name="controller_file" value="$(arg _controller_file)"/>
    <arg name="Ja" value="$(arg Ja)"/>
    <arg name="Da" value="$(arg Da)"/>
    <arg name="Ka" value="$(arg Ka)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="safe_profile" value="$(arg safe_profile)"/>
    <arg name="scenario_file" value="$(arg _pilot_scenario_file)"/>
    <arg name="true_plant_file" value="$(arg pilot_true_plant)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="wait_for_coupling" value="$(arg _wait_for_coupling)"/>
    <arg name="safe_impedance" value="$(arg safe_impedance)"/>
    <arg name="compensate_yoke" value="$(arg compensate_yoke)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="manager" value="$(arg _manager)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="wait_for_subscriber" value="$(eval '/record' if record and not lockstep else '')"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    <arg name="cpu" value="$(arg pilot_cpu)"/>
    <arg name="latency_report" value="$(eval '' if latency_report_dir == '' else latency_report_dir + '/pilot.json')"/>
  </include>
  <include file="$(find active_yoke)/launch/yoke.launch">
    <arg name="yoke" value="copilot"/>
    <arg name="config_file" value="$(arg config_file)"/>
    <arg name="plant_overlay" value="$(arg plant_overlay)"/>
    <arg name="controller_file" value="$(arg _controller_file)"/>
    <arg name="Ja" value="$(arg Ja)"/>
    <arg name="Da" value="$(arg Da)"/>
    <arg name="Ka" value="$(arg Ka)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="safe_profile" value="$(arg safe_profile)"/>
    <arg name="scenario_file" value="$(arg _copilot_scenario_file)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="wait_for_coupling" value="$(arg _wait_for_coupling)"/>
    <arg name="safe_impedance" value="$(arg safe_impedance)"/>
    <arg name="compensate_yoke" value="$(arg compensate_yoke)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="manager" value="$(arg _manager)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="wait_for_subscriber" value="$(eval '/record' if record and not lockstep else '')"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    <arg name="cpu" value="$(arg copilot_cpu)"/>
    <arg name="latency_report" value="$(eval '' if latency_report_dir == '' else latency_report_dir + '/copilot.json')"/>
  </include>

  <node name="coupling" required="true" output="$(arg output)"
        pkg="$(eval 'nodelet' if _shared else 'active_yoke')" type="$(eval 'nodelet' if _shared else 'coupling')"
        args="$(eval 'load active_yoke/Coupling ' + _manager if _shared else '')">
    <param name="mode" value="$(arg coupling)"/>
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
  </node>

  <param name="robot_description" textfile="$(find active_yoke)/urdf/yokes.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <param name="publish_frequency" value="50.0"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find active_yoke)/config/yokes.rviz"/>

  <include if="$(arg record)" file="$(find active_yoke)/launch/record.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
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
