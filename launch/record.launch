<?xml version="1.0"?>
<!-- Records every suite topic of both yokes to one bag. /rosout is included so a bag carries the fatal/warning
     messages that explain a trip.
     Real time: `rosbag record` (TCP_NODELAY, 512 MB buffer); the loop never waits for it.
     Lockstep (lockstep:=true): active_yoke's lockstep_recorder, which writes the same standard bag but takes part
     in the lockstep (~ack), so the bag holds every cycle however loaded the machine is. Give lockstep_clock
     ~recorder_ack /record/ack (sim.launch does). -->
<launch>
  <arg name="bag" default="/tmp/active_yoke.bag" doc="output bag file path (-O)"/>
  <arg name="lockstep" default="false" doc="true: lockstep_recorder (also records /clock); false: rosbag record"/>
  <arg name="extra_topics" default="" doc="additional topics to record, space separated"/>

  <arg name="_yoke_topics" value="/pilot/hw/state /pilot/hw/command /pilot/controller/state /pilot/coupling/torque /pilot/safety/state
                                 /pilot/hw/configuration /pilot/controller/configuration
                                 /copilot/hw/state /copilot/hw/command /copilot/controller/state /copilot/coupling/torque /copilot/safety/state
                                 /copilot/hw/configuration /copilot/controller/configuration"/>
  <arg name="_common_topics" value="/coupling/state /joint_states /tf /tf_static /diagnostics /rosout"/>

  <node unless="$(arg lockstep)" pkg="rosbag" type="record" name="record" output="screen"
        args="--tcpnodelay -b 512 -O $(arg bag) $(arg _yoke_topics) $(arg _common_topics) $(arg extra_topics)"/>
  <node if="$(arg lockstep)" pkg="active_yoke" type="lockstep_recorder" name="record" output="screen">
    <param name="bag" value="$(arg bag)"/>
    <param name="topics" value="$(arg _yoke_topics) $(arg _common_topics) /clock $(arg extra_topics)"/>
    <rosparam param="yokes">[pilot, copilot]</rosparam>
  </node>
</launch>
