<?xml version="1.0"?>
<package format="3">
  <name>active_yoke</name>
  <version>0.1.0</version>
  <description>
    Active force-feedback aircraft yoke bench: admittance control (apparent inertia Ja, damping Da,
    stiffness Ka) around an inner position servo (PD or structured H-infinity), pilot/copilot coupling,
    a current and stability monitor, mock hardware for simulation and rostest, and robustness analysis
    (exact real mu, discrete-time margins). ROS-free numerical core plus thin roscpp/nodelet wrappers.
  </description>
  <maintainer email="active-yoke@example.org">active_yoke developers</maintainer>
  <license>BSD-3-Clause</license>

  <!-- rosdep keys as rosdistro's rosdep/base.yaml and python.yaml spell them (Noetic, Debian):
       rosdep install (README, Noetic route) installs every one. -->
  <buildtool_depend>catkin</buildtool_depend>

  <!-- roscpp nodes and nodelets: headers to build, libraries to run -->
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>nodelet</depend>
  <depend>tf2_ros</depend>
  <depend>rosbag_storage</depend>
  <depend>topic_tools</depend>
  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <!-- the ROS-free core and the tools (exported: the core's headers include Eigen; yaml-cpp and NLopt are linked) -->
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>libnlopt-cxx-dev</depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <build_depend>cli11</build_depend>
  <!-- identification (Ceres, FFTW), the Foxglove bridge (websocketpp on standalone asio), the FlightGear link
       (tinyxml2) -->
  <depend>libceres-dev</depend>
  <depend>fftw3</depend>
  <build_depend>libwebsocketpp-dev</build_depend>
  <build_depend>asio</build_depend>
  <depend>tinyxml2</depend>
  <!-- Google Benchmark: the bench_* programs, built and installed when it is found (static library) -->
  <build_depend>benchmark</build_depend>

  <!-- what the launch files and scripts start -->
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>google-mock</test_depend>
  <test_depend>python3-can</test_depend>
  <!-- the console (web/, issue 21): its bundle is built with npm; its browser tests drive the system's chromium -->
  <build_depend>nodejs</build_depend>
  <build_depend>npm</build_depend>
  <test_depend>chromium</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
