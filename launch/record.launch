<?xml version="1.0"?>
<!-- Records every suite topic of both yokes (rosbag, TCP_NODELAY, 512 MB buffer). /rosout is included so a
     bag carries the fatal/warning messages that explain a trip. -->
<launch>
  <arg name="bag" default="/tmp/active_yoke.bag" doc="output bag file path (-O)"/>
  <arg name="lockstep" default="false" doc="also record /clock (lockstep simulation)"/>
  <arg name="extra_topics" default="" doc="additional topics to record, space separated"/>

  <arg name="_yoke_topics" value="/pilot/hw/state /pilot/hw/command /pilot/controller/state /pilot/coupling/torque /pilot/safety/state
                                 /copilot/hw/state /copilot/hw/command /copilot/controller/state /copilot/coupling/torque /copilot/safety/state"/>
  <arg name="_common_topics" value="/coupling/state /joint_states /tf /tf_static /diagnostics /rosout"/>
  <arg name="_clock" value="$(eval '/clock' if lockstep else '')"/>

  <node pkg="rosbag" type="record" name="record" output="screen"
        args="--tcpnodelay -b 512 -O $(arg bag) $(arg _yoke_topics) $(arg _common_topics) $(arg _clock) $(arg extra_topics)"/>
</launch>
