<?xml version="1.0"?>
<package format="3">
  <name>active_yoke_downstream_check</name>
  <version>0.1.0</version>
  <description>
    A downstream catkin package that uses the installed active_yoke's ROS-free core (test/install/install_check.py
    builds it against an install space; it is never part of a workspace build).
  </description>
  <maintainer email="active-yoke@example.org">active_yoke developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>active_yoke</depend>
</package>
