<?xml version="1.0"?>
<!-- Records every suite topic of both yokes to one bag. /rosout is included so a bag carries the fatal/warning
     messages that explain a trip.
     Real time: with ~manager (sim.launch's one-process layout) active_yoke's Recorder nodelet in that manager,
     which writes the same bag without a TCP link per topic (recorder_nodelet.h); otherwise `rosbag record`
     (TCP_NODELAY, 512 MB buffer). The loop never waits for either.
     Lockstep (lockstep:=true): active_yoke's lockstep_recorder, which writes the same standard bag but takes part
     in the lockstep (~ack), so the bag holds every cycle however loaded the machine is. Give lockstep_clock
     ~recorder_ack /record/ack (sim.launch does). -->
<launch>
  <arg name="bag" default="/tmp/active_yoke.bag" doc="output bag file path (-O)"/>
  <arg name="lockstep" default="false" doc="true: lockstep_recorder (also records /clock); false: rosbag record"/>
  <arg name="extra_topics" default="" doc="additional topics to record, space separated"/>
  <arg name="realtime_priority" default="0" doc="with manager: the suite's SCHED_FIFO priority P; the recorder's writer runs at P - 2 (0 = normal)"/>
  <arg name="manager" default=""
       doc="real time: the nodelet manager hosting both yokes (sim.launch's /yokes_manager): record with active_yoke's in-process Recorder nodelet there (no TCP link per topic; the same standard bag); empty = rosbag record"/>

  <arg name="_yoke_topics" value="/pilot/hw/state /pilot/hw/command /pilot/controller/state /pilot/coupling/torque /pilot/safety/state
                                 /pilot/hw/configuration /pilot/controller/configuration /pilot/controller/feel_state
                                 /copilot/hw/state /copilot/hw/command /copilot/controller/state /copilot/coupling/torque /copilot/safety/state
                                 /copilot/hw/configuration /copilot/controller/configuration /copilot/controller/feel_state"/>
  <arg name="_common_topics" value="/coupling/state /joint_states /tf /tf_static /diagnostics /rosout"/>

  <node if="$(eval not lockstep and manager == '')" pkg="rosbag" type="record" name="record" output="screen"
        clear_params="true"
        args="--tcpnodelay -b 512 -O $(arg bag) $(arg _yoke_topics) $(arg _common_topics) $(arg extra_topics)"/>
  <node if="$(eval not lockstep and manager != '')" pkg="nodelet" type="nodelet" name="record" output="screen"
        clear_params="true" args="load active_yoke/Recorder $(arg manager)">
    <param name="bag" value="$(arg bag)"/>
    <param name="topics" value="$(arg _yoke_topics) $(arg _common_topics) $(arg extra_topics)"/>
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
  </node>
  <node if="$(arg lockstep)" pkg="active_yoke" type="lockstep_recorder" name="record" output="screen">
    <param name="bag" value="$(arg bag)"/>
    <param name="topics" value="$(arg _yoke_topics) $(arg _common_topics) /clock $(arg extra_topics)"/>
    <rosparam param="yokes">[pilot, copilot]</rosparam>
  </node>
</launch>
