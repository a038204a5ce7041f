<?xml version="1.0"?>
<!-- The two-seat active-yoke bench. Fixed root `bench` (x forward, y left, z up, REP 103); each yoke:
     <yoke>_base (fixed) -> revolute <yoke>_yoke_joint (pitch, about +y) -> <yoke>_handle.
     Joint limits mirror config/yoke.yaml: limit = safety.theta_max (1.6 rad), effort = safety.hard_torque_clamp
     (25 N.m), velocity = safety.omega_max (10 rad/s). test_urdf_limits checks them against the config.
     No <safety_controller> soft limits: nothing on the bench enforces them (the monitor's theta_max trip and
     the hardware clamp are the limits), and a soft limit that only looks enforced is worse than none.
     Plain URDF on purpose (xacro is not installed on the bench PC). -->
<robot name="active_yoke_bench">
  <material name="grey"><color rgba="0.5 0.5 0.5 1.0"/></material>
  <material name="black"><color rgba="0.1 0.1 0.1 1.0"/></material>
  <material name="blue"><color rgba="0.2 0.3 0.8 1.0"/></material>
  <material name="orange"><color rgba="0.9 0.5 0.1 1.0"/></material>

  <link name="bench">
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.6 1.2 0.04"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <!-- pilot: left seat -->
  <joint name="pilot_base_joint" type="fixed">
    <parent link="bench"/>
    <child link="pilot_base"/>
    <origin xyz="0 0.35 0.3" rpy="0 0 0"/>
  </joint>
  <link name="pilot_base">
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><box size="0.12 0.12 0.3"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="pilot_yoke_joint" type="revolute">
    <parent link="pilot_base"/>
    <child link="pilot_handle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="25.0" velocity="10.0"/>
  </joint>
  <link name="pilot_handle">
    <visual>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.4"/></geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.4" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.02" length="0.3"/></geometry>
      <material name="blue"/>
    </visual>
  </link>

  <!-- copilot: right seat -->
  <joint name="copilot_base_joint" type="fixed">
    <parent link="bench"/>
    <child link="copilot_base"/>
    <origin xyz="0 -0.35 0.3" rpy="0 0 0"/>
  </joint>
  <link name="copilot_base">
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><box size="0.12 0.12 0.3"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="copilot_yoke_joint" type="revolute">
    <parent link="copilot_base"/>
    <child link="copilot_handle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="25.0" velocity="10.0"/>
  </joint>
  <link name="copilot_handle">
    <visual>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.4"/></geometry>
      <material name="orange"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.4" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.02" length="0.3"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
</robot>
