<?xml version="1.0"?>
<!-- The control-feel test (yoke_feel_test's Part 60 style tests) on the running suite, both yokes, or on a live
     yoke (docs/force_feel.md, "The feel test on the suite and on a live yoke").
     A plan (PLAN_DIR, written by yoke_feel_test with the options profile P and write-scenario PLAN_DIR; the shipped profiles' are
     in config/scenarios/feel_test/<profile>/) is flown, scripts/feel_test_recorder.py records every yoke's position,
     rate and torque and, at the plan's end, analyses each with yoke_feel_test (option recording): OUT/<yoke>.json (the
     same tests[] items), OUT/<yoke>_{sweep,release,table}.png, OUT/summary.json; then the launch ends.
     suite:=sim (default): sim.launch in lockstep, the test pilot a rig (a spring and damper to the plan's path, the
       plant's pilot model: config/scenarios/feel_test/.../feel_test.yaml on both yokes, or the pilot's only with
       coupling:=rigid, the copilot hands off), the force the rig's (the rig is the gauge); feel_player.py plays the
       flight state and the trim commands.
     suite:=bench: bench.launch (CAN), the test pilot a rig or a person moving the yoke along the plan (the plan's
       tests and times are in PLAN_DIR/feel_test_plan.yaml), the force the torque sensor's (force:=sensor).
       roslaunch active_yoke feel_test.launch                                    # light_aircraft_pitch, both yokes
       roslaunch active_yoke feel_test.launch profile:=transport_pitch coupling:=rigid out:=/tmp/ft_rigid
       roslaunch active_yoke feel_test.launch suite:=bench plan_dir:=/tmp/plan profile:=/path/my.yaml -->
<launch>
  <arg name="profile" default="light_aircraft_pitch" doc="the feel profile: a name under config/profiles or a YAML path (then give plan_dir)"/>
  <arg name="plan_dir" default="$(find active_yoke)/config/scenarios/feel_test/$(arg profile)"
       doc="the plan: feel_test.yaml (the rig as the pilot model), feel_test_inputs.yaml, feel_test_plan.yaml (yoke_feel_test --write-scenario)"/>
  <arg name="suite" default="sim" doc="sim: sim.launch in lockstep, the rig in the sim's pilot model | bench: bench.launch on the CAN bench"/>
  <arg name="coupling" default="independent" doc="independent: the rig on both yokes, each analysed on its own | rigid: the rig on the pilot's yoke, the copilot's hands off, both analysed against the pilot's force | spring: the rig on the pilot's yoke, the copilot's hands off, the pilot's analysed against the spring-coupled pair (a plan written with the option coupling spring)"/>
  <arg name="out" default="/tmp/active_yoke_feel_test" doc="the directory of the recordings (CSV), the reports (JSON) and the figures (PNG)"/>
  <arg name="force" default="$(eval 'rig' if suite == 'sim' else 'sensor')" doc="rig: the rig's spring on the plan's path is the force gauge | sensor: the bench's torque sensor"/>
  <arg name="copilot_scenario" default="$(eval '' if coupling in ('rigid', 'spring') else plan_dir + '/feel_test.yaml')"
       doc="suite:=sim: the copilot yoke's scenario (a wrong bench on purpose: a plan written with --true-sensor-stiffness); empty = hands off"/>
  <arg name="compensate_yoke" default="" doc="suite:=sim: overrides admittance.compensate_yoke (false: a wrong bench on purpose); empty = config value"/>
  <arg name="safe_impedance" default="true" doc="suite:=sim: false lets a profile the safety check refuses fly under the monitors (a wrong bench on purpose: compensation off)"/>
  <arg name="copilot_compensate_yoke" default="" doc="suite:=sim: overrides admittance.compensate_yoke of the copilot's yoke only (false: a wrong bench on one yoke, the pilot's the right one in the same session); empty = as compensate_yoke"/>
  <arg name="copilot_safe_impedance" default="$(arg safe_impedance)" doc="suite:=sim: the copilot controller's safe_impedance_check (false with copilot_compensate_yoke:=false: the safety check refuses that bench)"/>
  <arg name="controller" default="pd" doc="inner position controller (the plan's tool_args name the one it was written for)"/>
  <arg name="output" default="log" doc="roslaunch output of the suite nodes: screen | log"/>
  <arg name="exit" default="true" doc="true: the launch ends once the reports are written (the recorder is required)"/>

  <include if="$(eval suite == 'sim')" file="$(find active_yoke)/launch/sim.launch">
    <arg name="lockstep" value="true"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="controller" value="$(arg controller)"/>
    <arg name="coupling" value="$(arg coupling)"/>
    <arg name="scenario" value="$(arg plan_dir)/feel_test.yaml"/>
    <arg name="copilot_scenario" value="$(arg copilot_scenario)"/>
    <arg name="compensate_yoke" value="$(arg compensate_yoke)"/>
    <arg name="safe_impedance" value="$(arg safe_impedance)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <!-- Lockstep: cycle 0 waits for the recorder to subscribe to both yokes' hw/state, and the clock keeps at most
       recorder_window cycles ahead of its acknowledgements, so no cycle is lost however slow the machine. -->
  <param if="$(eval suite == 'sim')" name="/lockstep_clock/wait_for_subscriber" value="/feel_test_recorder"/>
  <param if="$(eval suite == 'sim')" name="/lockstep_clock/recorder_ack" value="/feel_test_recorder/ack"/>
  <!-- A Python node may take long to start on a loaded machine: without it the session would be lost anyway. -->
  <param if="$(eval suite == 'sim')" name="/lockstep_clock/wait_for_subscriber_timeout" value="600.0"/>
  <param if="$(eval suite == 'sim')" name="/lockstep_clock/recorder_timeout" value="600.0"/>
  <!-- Deterministic on a loaded machine: the clock waits up to 30 s (wall) for a cycle's commands and coupling
       torques, and the coupling up to 10 s for both yokes' states of a cycle, before either goes on without them
       (the defaults, 2 s and 0.5 s, let a stalled copilot drop the rigid coupling to independent for a moment). -->
  <param if="$(eval suite == 'sim')" name="/lockstep_clock/timeout" value="30.0"/>
  <param if="$(eval suite == 'sim')" name="/coupling/lockstep_timeout" value="10.0"/>
  <!-- A wrong bench on the copilot's yoke only (set after sim.launch's values, which they override). -->
  <param if="$(eval suite == 'sim' and copilot_compensate_yoke != '')" name="/copilot/yoke_config/admittance/compensate_yoke"
         type="bool" value="$(arg copilot_compensate_yoke)"/>
  <param if="$(eval suite == 'sim')" name="/copilot/controller/safe_impedance_check" type="bool" value="$(arg copilot_safe_impedance)"/>
  <node if="$(eval suite == 'sim')" pkg="active_yoke" type="feel_player.py" name="feel_player"
        args="$(arg plan_dir)/feel_test_inputs.yaml"/>

  <include if="$(eval suite == 'bench')" file="$(find active_yoke)/launch/bench.launch">
    <arg name="profile" value="$(arg profile)"/>
    <arg name="controller" value="$(arg controller)"/>
    <arg name="coupling" value="$(arg coupling)"/>
  </include>

  <arg name="_recorder_args" value="$(eval '--plan ' + plan_dir + '/feel_test_plan.yaml --out ' + out + ' --profile ' + profile
      + ' --coupling ' + coupling + ' --force ' + force + (' --force-from pilot' if coupling in ('rigid', 'spring') else '')
      + (' --exit' if exit else '') + ('' if suite == 'sim' else ' --clock first'))"/>
  <node pkg="active_yoke" type="feel_test_recorder.py" name="feel_test_recorder" output="screen" required="$(arg exit)"
        args="$(arg _recorder_args)"/>
</launch>
