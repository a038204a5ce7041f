<?xml version="1.0"?>
<!-- The suite over the virtual CAN bus: per yoke a can_hub (unix:/tmp/active_yoke_YOKE.can) and a
     virtual_can_bench (the CiA 402 drive and CiA 401 sensor module, with the plant simulator behind them), and
     the hardware node on its CAN backend (hardware:=can), byte for byte the frames of the real bench.
     Both yokes, coupling, monitor, optional recording. Watch a bus with `can_dump unix:/tmp/active_yoke_pilot.can`.
     Examples:
       roslaunch active_yoke sim_can.launch                               # real time, 1 kHz SYNC per bus
       roslaunch active_yoke sim_can.launch lockstep:=true duration:=10   # SYNC on each /clock tick
     lockstep:=true: the hardware node sends one SYNC per /clock tick and the virtual drive advances its plant one
     period per SYNC, so the CAN path is independent of the machine's load (the rostests use it).
     Contract: docs/interfaces.md; the CAN side: docs/can.md. -->
<launch>
  <arg name="controller" default="pd" doc="inner position controller: pd | hinf_paper | hinf (config/controllers/CONTROLLER.yaml)"/>
  <arg name="config_file" default="$(find active_yoke)/config/yoke.yaml" doc="yoke configuration shared by both yokes"/>
  <arg name="plant_overlay" default="" doc="an identified plant (plant.yaml of identify.launch or yoke_identify) loaded over config_file's plant by every node of both yokes, which say so in their log and the controller's refusals (docs/identification.md); empty = the configured plant"/>
  <arg name="Ja" default="" doc="start-up apparent inertia of both yokes [kg.m^2]; empty = config_file value"/>
  <arg name="Da" default="" doc="start-up apparent damping of both yokes [N.m.s/rad]; empty = config_file value"/>
  <arg name="Ka" default="" doc="start-up apparent stiffness of both yokes [N.m/rad]; empty = config_file value"/>
  <arg name="profile" default="" doc="force-feel profile of both controllers: a name under config/profiles or a YAML path (docs/force_feel.md); empty = the linear admittance of config_file (the paper's feel, as before)"/>
  <arg name="safe_profile" default="" doc="with profile: the profile a stale simulator link blends to; empty = the profile at its schedule.q_default, cues off"/>
  <arg name="safe_impedance" default="true" doc="check start-up and live (Ja, Da, Ka) against the pilot envelope (unsafe start-up fatal); false: only the monitor guards, e.g. a scenario beyond the safe limit on purpose"/>
  <arg name="coupling" default="independent" doc="pilot/copilot coupling: independent | rigid | spring | priority"/>
  <arg name="scenario" default="" doc="pilot scenario for the pilot yoke: file name under config/scenarios (e.g. fig7_clench_pd.yaml), empty = free yoke"/>
  <arg name="copilot_scenario" default="" doc="scenario for the copilot yoke (same form), empty = free yoke"/>
  <arg name="lockstep" default="false" doc="true: deterministic lockstep on /clock from /lockstep_clock (use_sim_time); false: real time"/>
  <arg name="gate_coupling" default="$(eval lockstep and coupling != 'independent')"
       doc="lockstep only: the clock also waits for both coupling torques of each cycle"/>
  <arg name="duration" default="0" doc="run time [s] (sim seconds in lockstep, wall seconds in real time); 0 = until interrupted"/>
  <arg name="record" default="false" doc="record every suite topic to a bag (record.launch; in lockstep a recorder the clock waits for, so no cycle is lost)"/>
  <arg name="bench_config_file" default="$(find active_yoke)/config/bench.yaml" doc="the CAN side (node IDs, PDO mapping)"/>
  <arg name="pilot_bench_args" default="" doc="extra virtual_can_bench options for the pilot yoke (fault injection, e.g. --emcy-at 2)"/>
  <arg name="copilot_bench_args" default="" doc="extra virtual_can_bench options for the copilot yoke"/>
  <arg name="auto_enable" default="false" doc="the drives start enabled; off by default with hardware:=can, as on the real bench (call hw/enable true); the rostests of the virtual bench set it"/>
  <arg name="bag" default="/tmp/active_yoke_sim_can.bag" doc="bag file path for record:=true"/>
  <arg name="bus_prefix" default="/tmp/active_yoke" doc="the virtual buses are the hubs unix:BUS_PREFIX_pilot.can and unix:BUS_PREFIX_copilot.can (a test picks its own, so two launches on one machine do not share a bus)"/>
  <arg name="use_nodelets" default="true" doc="true: nodelets (see shared_manager); false: plain nodes, each its own process"/>
  <arg name="shared_manager" default="true"
       doc="with use_nodelets: true = one nodelet manager /yokes_manager hosts both yokes' stacks, the coupling nodelet and, in real time, the recorder (no TCP on the 1 kHz path: the fastest layout, docs/performance.md; a crash stops both yokes, whose drives then quick-stop on the lost master heartbeat); false = a manager per yoke, the coupling node and rosbag record each a process of its own"/>
  <arg name="output" default="screen" doc="roslaunch output of the suite nodes: screen | log"/>
  <arg name="rviz" default="false" doc="true: start RViz with config/yokes.rviz (both yokes, their frames, the measured torques)"/>
  <arg name="realtime_priority" default="$(eval 0 if lockstep else 50)"
       doc="SCHED_FIFO priority of each yoke's hardware loop and controller thread in real time (0 = normal scheduling; without the right to it: a warning and normal priority). On a busy 2-core machine normal scheduling delays them by tens of ms, which the monitor trips on"/>
  <arg name="pilot_cpu" default="0"
       doc="with realtime_priority &gt; 0: the CPU the pilot's real-time threads (hardware loop, controller, monitor, their telemetry) are pinned to, so the controller runs on the loop's CPU as soon as it sleeps (docs/performance.md); -1 = any CPU; a CPU the machine lacks: a warning, not pinned"/>
  <arg name="copilot_cpu" default="1" doc="the same for the copilot's threads"/>

  <arg name="_controller_file" value="$(find active_yoke)/config/controllers/$(arg controller).yaml"/>
  <arg name="_shared" value="$(eval use_nodelets and shared_manager)"/>
  <arg name="_manager" value="$(eval '/yokes_manager' if _shared else '')"/>
  <arg name="_pilot_scenario_file" value="$(eval '' if scenario == '' else find('active_yoke') + '/config/scenarios/' + scenario)"/>
  <arg name="_copilot_scenario_file" value="$(eval '' if copilot_scenario == '' else find('active_yoke') + '/config/scenarios/' + copilot_scenario)"/>
  <arg name="_pilot_bench_scenario" value="$(eval '' if scenario == '' else '--scenario ' + _pilot_scenario_file)"/>
  <arg name="_copilot_bench_scenario" value="$(eval '' if copilot_scenario == '' else '--scenario ' + _copilot_scenario_file)"/>
  <arg name="_wait_for_coupling" value="$(eval lockstep and coupling != 'independent')"/>
  <param name="plant_overlay" value="$(arg plant_overlay)"/>  <!-- for the nodes of both yokes (coupling) -->

  <param name="/use_sim_time" value="$(arg lockstep)"/>
  <param name="/active_yoke/lockstep" value="$(arg lockstep)"/>
  <!-- For the nodes of both yokes (clock, coupling); each yoke also has its own /YOKE/yoke_config (yoke.launch). -->
  <rosparam command="load" file="$(arg config_file)" ns="yoke_config"/>
  <param name="yoke_config_file" value="$(arg config_file)"/>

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

  <!-- The virtual buses and benches: one per yoke, as the real bench has can0 and can1. They stand for hardware
       that always answers, so in real time they run at the hardware node's SCHED_FIFO priority: at normal
       priority behind the real-time master, a busy machine stalls them for over 10 cycles and the master
       rightly raises "no TPDO from drive node 1 for 10 cycles" (FAULT_DRIVE, a monitor trip). -->
  <node pkg="active_yoke" type="can_hub" name="can_hub_pilot" args="unix:$(arg bus_prefix)_pilot.can --realtime-priority $(arg realtime_priority)" required="true" output="$(arg output)"/>
  <node pkg="active_yoke" type="can_hub" name="can_hub_copilot" args="unix:$(arg bus_prefix)_copilot.can --realtime-priority $(arg realtime_priority)" required="true" output="$(arg output)"/>
  <node pkg="active_yoke" type="virtual_can_bench" name="virtual_can_bench_pilot" required="true" output="$(arg output)"
        args="unix:$(arg bus_prefix)_pilot.can --realtime-priority $(arg realtime_priority) --yoke pilot --bench-config $(arg bench_config_file) --yoke-config $(arg config_file) $(arg _pilot_bench_scenario) $(arg pilot_bench_args)"/>
  <node pkg="active_yoke" type="virtual_can_bench" name="virtual_can_bench_copilot" required="true" output="$(arg output)"
        args="unix:$(arg bus_prefix)_copilot.can --realtime-priority $(arg realtime_priority) --yoke copilot --bench-config $(arg bench_config_file) --yoke-config $(arg config_file) $(arg _copilot_bench_scenario) $(arg copilot_bench_args)"/>

  <!-- The one-process layout: both yokes, the coupling nodelet and the real-time recorder in one manager. -->
  <node if="$(arg _shared)" pkg="active_yoke" type="yoke_manager" name="yokes_manager" required="true"
        output="$(arg output)">
    <param name="num_worker_threads" value="6"/>
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
  </node>

  <include file="$(find active_yoke)/launch/yoke.launch">
    <arg name="yoke" value="pilot"/>
    <arg name="hardware" value="can"/>
    <arg name="bench_config_file" value="$(arg bench_config_file)"/>
    <arg name="can_interface" value="unix:$(arg bus_prefix)_pilot.can"/>
    <arg name="eds_file" value="$(find active_yoke)/config/eds/virtual_cia402_drive.eds"/>
    <arg name="auto_enable" value="$(arg auto_enable)"/>
    <arg name="config_file" value="$(arg config_file)"/>
    <arg name="plant_overlay" value="$(arg plant_overlay)"/>
    <arg name="controller_file" value="$(arg _controller_file)"/>
    <arg name="Ja" value="$(arg Ja)"/>
    <arg name="Da" value="$(arg Da)"/>
    <arg name="Ka" value="$(arg Ka)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="safe_profile" value="$(arg safe_profile)"/>
    <arg name="scenario_file" value="$(arg _pilot_scenario_file)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="wait_for_coupling" value="$(arg _wait_for_coupling)"/>
    <arg name="safe_impedance" value="$(arg safe_impedance)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="manager" value="$(arg _manager)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="wait_for_subscriber" value="$(eval '/record' if record and not lockstep else '')"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    <arg name="cpu" value="$(arg pilot_cpu)"/>
  </include>
  <include file="$(find active_yoke)/launch/yoke.launch">
    <arg name="yoke" value="copilot"/>
    <arg name="hardware" value="can"/>
    <arg name="bench_config_file" value="$(arg bench_config_file)"/>
    <arg name="can_interface" value="unix:$(arg bus_prefix)_copilot.can"/>
    <arg name="eds_file" value="$(find active_yoke)/config/eds/virtual_cia402_drive.eds"/>
    <arg name="auto_enable" value="$(arg auto_enable)"/>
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
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="manager" value="$(arg _manager)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="wait_for_subscriber" value="$(eval '/record' if record and not lockstep else '')"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    <arg name="cpu" value="$(arg copilot_cpu)"/>
  </include>

  <node name="coupling" required="true" output="$(arg output)"
        pkg="$(eval 'nodelet' if _shared else 'active_yoke')" type="$(eval 'nodelet' if _shared else 'coupling')"
        args="$(eval 'load active_yoke/Coupling ' + _manager if _shared else '')">
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
    <param name="mode" value="$(arg coupling)"/>
  </node>

  <param name="robot_description" textfile="$(find active_yoke)/urdf/yokes.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <param name="publish_frequency" value="50.0"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find active_yoke)/config/yokes.rviz"/>

  <include if="$(arg record)" file="$(find active_yoke)/launch/record.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="manager" value="$(arg _manager)"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
  </include>
</launch>
