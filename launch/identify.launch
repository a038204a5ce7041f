<?xml version="1.0"?>
<!-- Identification of one yoke's plant through the suite (issue 19, docs/identification.md): the yoke's hardware
     node and monitor (yoke.launch) with the identify node in the controller's place (~authorized_publisher
     identify: the hardware takes its commands, the monitor judges them), the usual enable path, the monitor's limits
     in force. Free yoke, then the blocked-yoke fixture, then the analysis; it ends by itself and writes
     OUTPUT/plant.yaml (plant:, intervals:, verdict:), the report beside it and the session bag OUTPUT/session.bag.
     Examples:
       roslaunch active_yoke identify.launch yoke:=pilot output:=/tmp/id                        # sim backend
       roslaunch active_yoke identify.launch true_plant:=$(rospack find active_yoke)/config/identify/true_plant_example.yaml
       roslaunch active_yoke identify.launch backend:=can                                       # virtual CAN bench
       roslaunch active_yoke identify.launch backend:=can virtual_bench:=false fixture:=operator  # a real bench
       roslaunch active_yoke identify.launch suite:=running yoke:=pilot setups:=free              # on a running suite
     suite:=running attaches to a suite already running (sim.launch, bench.launch): only the identify node starts;
     it takes the yoke's drive commands from its controller (hw/command_source, the drive disabled first), the
     controller pauses, the monitor judges the identify node's commands, and at the end the commands go back.
     Stop it at any time with Ctrl-C or `rosservice call /pilot/identify/stop`. Contract: docs/interfaces.md. -->
<launch>
  <arg name="suite" default="own" doc="own: start the yoke's hardware node and monitor (and the clock, the virtual bench) for the identification; running: attach to a suite already running (its lockstep or real-time mode, backend and plant are the suite's; the backend, true_plant, scenario_file, faults_file, lockstep, realtime_priority and cpu arguments do not apply)"/>
  <arg name="yoke" default="pilot" doc="the yoke identified: pilot | copilot (its namespace and bench.yaml entry)"/>
  <arg name="output" default="$(env PWD)/output/identify/$(arg yoke)" doc="directory of plant.yaml, the report and the session bag"/>
  <arg name="backend" default="sim" doc="sim: the hardware node's simulated yoke; can: the CAN backend (with virtual_bench, over the virtual CAN bench)"/>
  <arg name="virtual_bench" default="true" doc="backend:=can: true = a can_hub and a virtual_can_bench stand for the drive and the sensor module; false = the real bus of bench.yaml (or can_interface)"/>
  <arg name="config_file" default="$(find active_yoke)/config/yoke.yaml" doc="the configured yoke (its plant is what the analysis checks against)"/>
  <arg name="true_plant" default="" doc="simulation only: a YAML with a plant: section (any subset of k, f, Jm, Jy, coulomb_friction, torque_offset, motor_kt) that the simulated yoke IS, without changing what the nodes and the analysis are configured with; empty = the configured plant"/>
  <arg name="plant_overlay" default="" doc="an earlier identification's plant.yaml loaded over config_file's plant by every node (e.g. to check it)"/>
  <arg name="scenario_file" default="$(find active_yoke)/config/identify/sim_bench.yaml" doc="simulation only: the scenario of the simulated yoke (its sensor noise; a pilot for the hand-on-the-yoke check)"/>
  <arg name="faults_file" default="" doc="sim backend: fault injection (hardware/faults), e.g. to see the experiment stop on a monitor trip"/>
  <arg name="lockstep" default="false" doc="true: deterministic lockstep on /clock (the rostests); false: real time"/>
  <arg name="record" default="true" doc="record the session to OUTPUT/session.bag (scripts/session_report.py draws it)"/>
  <arg name="bag" default="$(arg output)/session.bag" doc="the session bag with record:=true"/>
  <arg name="setups" default="both" doc="both | free | blocked: the set-ups run (blocked needs the fixture)"/>
  <arg name="fixture" default="$(eval 'sim_service' if backend == 'sim' else ('file:/tmp/active_yoke_identify_' + yoke + '.fixture' if virtual_bench else 'operator'))"
       doc="how the blocked-yoke fixture is mounted: operator (the node asks, then waits for ~fixture_mounted), sim_service (the sim backend's hw/sim/fixture), file:PATH (the virtual CAN bench's --fixture-file)"/>
  <arg name="realizations" default="10" doc="multisine realizations per set-up, the last held out for validation [-]"/>
  <arg name="periods" default="3" doc="periods per realization, the first a transient [-] (1 s each)"/>
  <arg name="peak" default="6.0" doc="multisine peak motor torque [N.m]; its RMS must stay below the continuous-current torque"/>
  <arg name="seed" default="1" doc="multisine phases [-]"/>
  <arg name="ramp_time" default="1.0" doc="the blocked ramp: 0 to its peak (8 N.m) in this time [s]; 3 cycles of 4 ramp_time"/>
  <arg name="plot" default="true" doc="draw OUTPUT/identify.png (python3 + matplotlib)"/>
  <arg name="bench_config_file" default="$(find active_yoke)/config/bench.yaml" doc="backend:=can: the CAN side"/>
  <arg name="can_interface" default="$(eval 'unix:/tmp/active_yoke_identify_' + yoke + '.can' if virtual_bench else '')" doc="backend:=can: the bus (virtual: a can_hub's unix:PATH)"/>
  <arg name="output_mode" default="screen" doc="roslaunch output of the nodes: screen | log"/>
  <arg name="required" default="true" doc="the launch ends when the identify node ends (false: a rostest judges it)"/>
  <arg name="realtime_priority" default="$(eval 0 if lockstep else 50)"
       doc="real time: SCHED_FIFO priority of the hardware loop and the monitor (yoke.launch), and of the identify node's process at one below (chrt: needs the right to it, else set 0); on a busy machine normal scheduling delays the loop's answers past the monitor's deadline (10 cycles) and it trips, which stops the experiment"/>
  <arg name="cpu" default="0" doc="with realtime_priority &gt; 0: the CPU of the yoke's real-time threads and of the identify node (-1 = any)"/>

  <arg name="_running" value="$(eval suite == 'running')"/>
  <arg name="_own" value="$(eval suite == 'own')"/>
  <arg name="_can" value="$(eval backend == 'can')"/>
  <arg name="_virtual" value="$(eval backend == 'can' and virtual_bench and suite == 'own')"/>
  <arg name="_true_plant_args" value="$(eval '' if true_plant == '' else '--true-plant ' + true_plant)"/>
  <arg name="_bench_fixture_args" value="$(eval '--fixture-file ' + fixture[5:] if fixture.startswith('file:') else '')"/>

  <group if="$(arg _own)">
  <param name="/use_sim_time" value="$(arg lockstep)"/>
  <param name="/active_yoke/lockstep" value="$(arg lockstep)"/>
  <rosparam command="load" file="$(arg config_file)" ns="yoke_config"/>
  </group>

  <node if="$(eval lockstep and _own)" pkg="active_yoke" type="lockstep_clock" name="lockstep_clock" required="true" output="$(arg output_mode)">
    <rosparam param="yokes" subst_value="true">[$(arg yoke)]</rosparam>
    <param if="$(arg record)" name="wait_for_subscriber" value="/record"/>
    <param if="$(arg record)" name="recorder_ack" value="/record/ack"/>
  </node>

  <group if="$(arg _virtual)">
    <node pkg="active_yoke" type="can_hub" name="can_hub_$(arg yoke)" args="$(arg can_interface)" required="true" output="$(arg output_mode)"/>
    <node pkg="active_yoke" type="virtual_can_bench" name="virtual_can_bench_$(arg yoke)" required="true" output="$(arg output_mode)"
          args="$(arg can_interface) --yoke $(arg yoke) --bench-config $(arg bench_config_file) --yoke-config $(arg config_file) --scenario $(arg scenario_file) $(arg _true_plant_args) $(arg _bench_fixture_args)"/>
  </group>

  <include if="$(arg _own)" file="$(find active_yoke)/launch/yoke.launch">
    <arg name="yoke" value="$(arg yoke)"/>
    <arg name="config_file" value="$(arg config_file)"/>
    <arg name="hardware" value="$(eval 'can' if _can else 'mock')"/>
    <arg name="bench_config_file" value="$(arg bench_config_file)"/>
    <arg name="can_interface" value="$(arg can_interface)"/>
    <arg if="$(arg _virtual)" name="eds_file" value="$(find active_yoke)/config/eds/virtual_cia402_drive.eds"/>
    <arg name="scenario_file" value="$(eval '' if _can else scenario_file)"/>
    <arg name="true_plant_file" value="$(eval '' if _can else true_plant)"/>
    <arg name="faults_file" value="$(arg faults_file)"/>
    <arg name="plant_overlay" value="$(arg plant_overlay)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="run_controller" value="false"/>
    <arg name="authorized_publisher" value="identify"/>
    <arg name="handover_publisher" value=""/>  <!-- the identify node is the owner here -->
    <!-- the identify node calls hw/enable (refused while the yoke is held or the monitor tripped) -->
    <arg name="auto_enable" value="false"/>
    <arg name="use_nodelets" value="true"/>
    <arg name="manager_threads" value="2"/>
    <arg name="output" value="$(arg output_mode)"/>
    <arg name="wait_for_subscriber" value="$(eval '/record' if record and not lockstep else '')"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    <arg name="cpu" value="$(arg cpu)"/>
  </include>

  <node ns="$(arg yoke)" pkg="active_yoke" type="identify" name="identify" required="$(arg required)" output="$(arg output_mode)"
        launch-prefix="$(eval '' if int(realtime_priority) == 0 or suite == 'running' else ('' if int(cpu) &lt; 0 else 'taskset -c ' + str(int(cpu)) + ' ') + 'chrt -f ' + str(int(realtime_priority) - 1))">
    <param name="suite" value="$(arg suite)"/>
    <param name="output" value="$(arg output)"/>
    <param name="plant_overlay" value="$(arg plant_overlay)"/>
    <param name="fixture" value="$(arg fixture)"/>
    <param name="setups" value="$(arg setups)"/>
    <param name="realizations" value="$(arg realizations)"/>
    <param name="periods" value="$(arg periods)"/>
    <param name="peak" value="$(arg peak)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="ramp_time" value="$(arg ramp_time)"/>
    <param name="plot" value="$(arg plot)"/>
    <param if="$(arg record)" name="bag" value="$(arg bag)"/>
  </node>

  <!-- a running suite: its own recording (sim.launch record:=true) is the lossless one; this bag is the yoke's
       topics as rosbag record gets them -->
  <node if="$(eval record and _running)" pkg="rosbag" type="record" name="record" output="$(arg output_mode)"
        args="-O $(arg bag) /$(arg yoke)/hw/state /$(arg yoke)/hw/command /$(arg yoke)/safety/state /$(arg yoke)/hw/configuration /$(arg yoke)/controller/state /$(arg yoke)/identify/status /rosout"/>
  <node if="$(eval record and lockstep and _own)" pkg="active_yoke" type="lockstep_recorder" name="record" output="$(arg output_mode)">
    <param name="bag" value="$(arg bag)"/>
    <param name="topics" value="/$(arg yoke)/hw/state /$(arg yoke)/hw/command /$(arg yoke)/safety/state /$(arg yoke)/hw/configuration /$(arg yoke)/identify/status /diagnostics /rosout /clock"/>
    <rosparam param="yokes" subst_value="true">[$(arg yoke)]</rosparam>
  </node>
  <!-- real time: the in-process recorder in the yoke's manager (no TCP link per topic; the hardware waits for it) -->
  <node if="$(eval record and not lockstep and _own)" pkg="nodelet" type="nodelet" name="record" output="$(arg output_mode)"
        clear_params="true" args="load active_yoke/Recorder /$(arg yoke)/manager">
    <param name="bag" value="$(arg bag)"/>
    <!-- its writer at SCHED_FIFO P - 2: at normal priority, preempted while it holds its queue's lock, it would hold
         up the hardware loop's publish (the recorder's subscriptions are fed by the loop) -->
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
    <param name="topics" value="/$(arg yoke)/hw/state /$(arg yoke)/hw/command /$(arg yoke)/safety/state /$(arg yoke)/hw/configuration /$(arg yoke)/identify/status /diagnostics /rosout"/>
  </node>
</launch>
