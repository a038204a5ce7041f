<library path="lib/libactive_yoke_nodelets">
  <class name="active_yoke/Hardware" type="active_yoke::HardwareNodelet" base_class_type="nodelet::Nodelet">
    <description>One yoke's hardware over a backend (~backend: sim, the simulated plant; can, the CAN drive): drive state, command guard, yoke-rate estimate, hw/state; real-time or lockstep clock.</description>
  </class>
  <class name="active_yoke/Controller" type="active_yoke::ControllerNodelet" base_class_type="nodelet::Nodelet">
    <description>Inner position loop and outer admittance loop of one yoke, live-tunable impedance.</description>
  </class>
  <class name="active_yoke/Monitor" type="active_yoke::MonitorNodelet" base_class_type="nodelet::Nodelet">
    <description>Current (peak, I2t), sensor, position, velocity, staleness, deadline and instability monitor of one yoke.</description>
  </class>
  <class name="active_yoke/Coupling" type="active_yoke::CouplingNodelet" base_class_type="nodelet::Nodelet">
    <description>Pilot/copilot coupling laws: independent, rigid, spring, priority; dual-input detection; link-loss fallback.</description>
  </class>
  <class name="active_yoke/LockstepClock" type="active_yoke::LockstepClockNodelet" base_class_type="nodelet::Nodelet">
    <description>The single /clock publisher of the lockstep simulation: ticks cycle k + 1 once every yoke answered cycle k (or after ~timeout), at most ~recorder_window cycles ahead of the recorder.</description>
  </class>
  <class name="active_yoke/Recorder" type="active_yoke::RecorderNodelet" base_class_type="nodelet::Nodelet">
    <description>Real-time bag recorder inside the yokes' manager (no TCP link per recorded topic): include/active_yoke/ros/recorder_nodelet.h</description>
  </class>
  <class name="active_yoke/LockstepRecorder" type="active_yoke::LockstepRecorderNodelet" base_class_type="nodelet::Nodelet">
    <description>Bag recorder taking part in the lockstep: unbounded queues, ~ack the last cycle it holds completely.</description>
  </class>
  <class name="active_yoke/BaselinePing" type="active_yoke::BaselinePing" base_class_type="nodelet::Nodelet">
    <description>scripts/loop_benchmark's naive baseline: a stamped header on ping at 1 kHz, each answer timed.</description>
  </class>
  <class name="active_yoke/BaselineEcho" type="active_yoke::BaselineEcho" base_class_type="nodelet::Nodelet">
    <description>scripts/loop_benchmark's naive baseline: answers every ping with a pong.</description>
  </class>
  <class name="active_yoke/Bridge" type="active_yoke::BridgeNodelet" base_class_type="nodelet::Nodelet">
    <description>The Foxglove WebSocket bridge (ros1 encoding) and the console page's HTTP server: the suite's topics for Lichtblick, Foxglove and the browser console; allow-listed controls (impedance and coupling reconfigure, trip reset, enable).</description>
  </class>
  <class name="active_yoke/FlightGearBridge" type="active_yoke::FlightGearBridgeNodelet" base_class_type="nodelet::Nodelet">
    <description>FlightGear's generic-protocol link: the flight state in as the force-feel inputs, the yoke out as the elevator, not while the autopilot owns the pitch axis (docs/flightgear.md).</description>
  </class>
</library>
