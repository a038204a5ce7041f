cmake_minimum_required(VERSION 3.16)
project(active_yoke)
# Every program and library is installed by cmake/install.cmake's sweep, which catkin_lint cannot evaluate (it would
# call each target uninstalled); scripts/lib/install_check.sh checks the install space against the devel space instead.
#catkin_lint: ignore uninstalled_target

# Builds unchanged standalone on Debian 12 (Debian's ROS 1 packages) and in a catkin workspace on
# Ubuntu 20.04 + ROS Noetic. Keep to CMake 3.16 / Eigen 3.3 features.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  roscpp std_msgs std_srvs sensor_msgs rosgraph_msgs geometry_msgs diagnostic_msgs diagnostic_updater
  dynamic_reconfigure nodelet tf2_ros rosbag_storage topic_tools roslib message_generation)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt QUIET)
if(NOT NLopt_FOUND AND NOT NLOPT_LIBRARIES)
  find_library(NLOPT_LIBRARIES NAMES nlopt_cxx nlopt REQUIRED)
  find_path(NLOPT_INCLUDE_DIRS nlopt.hpp REQUIRED)
endif()
# Google Benchmark: the bench_* programs (cmake/benchmarks.cmake, cmake/can.cmake), built and installed when found.
find_package(benchmark QUIET)
if(NOT YAML_CPP_LIBRARIES)
  set(YAML_CPP_LIBRARIES yaml-cpp)
endif()

add_message_files(FILES
  YokeState.msg MotorCommand.msg ControllerState.msg CouplingTorque.msg CouplingState.msg SafetyState.msg
  SafetyVerdict.msg
  FeelFlightState.msg FeelAutopilot.msg FeelTrim.msg FeelState.msg)
add_service_files(FILES SetPriority.srv SetFeelProfile.srv CommandSource.srv)
generate_messages(DEPENDENCIES std_msgs)
# A .cfg file is named after the class it generates (ControllerReconfigureConfig.h): dynamic_reconfigure installs
# the header by the file's name.
generate_dynamic_reconfigure_options(cfg/ControllerReconfigure.cfg cfg/Coupling.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES active_yoke_util active_yoke_lti active_yoke_model active_yoke_control active_yoke_safety
            active_yoke_coupling active_yoke_hardware active_yoke_can active_yoke_can_hardware active_yoke_sim
            active_yoke_config active_yoke_scenario active_yoke_robust active_yoke_identify active_yoke_identify_sim active_yoke_plant_overlay
            active_yoke_feel active_yoke_feel_config active_yoke_feel_check
            active_yoke_nodelets
  CATKIN_DEPENDS roscpp roslib std_msgs std_srvs sensor_msgs rosgraph_msgs geometry_msgs diagnostic_msgs
                 diagnostic_updater dynamic_reconfigure nodelet tf2_ros rosbag_storage topic_tools message_runtime
  DEPENDS EIGEN3 YAML_CPP NLOPT)

# Each part of the build lives in its own file; the core ones never see a ROS include directory.
include(cmake/core.cmake)       # the ROS-free core, one library per folder (see the file's header)
include(cmake/can.cmake)        # active_yoke_can: SocketCAN + CANopen master layer, ROS-free
include(cmake/flightgear.cmake) # active_yoke_flightgear: the FlightGear generic-protocol link, ROS-free
include(cmake/tools.cmake)      # yoke_sim, yoke_analysis command-line tools (no ROS master)
include(cmake/nodes.cmake)      # nodes and nodelets (roscpp)
include(cmake/tests.cmake)      # gtest unit tests, rostests, launch-file checks
include(cmake/benchmarks.cmake) # Google Benchmark programs (not run by the tests)

include(cmake/web.cmake)        # the console page's bundle web/dist, rebuilt when web/src changed
include(cmake/install.cmake)    # make install: every built program and library, headers, launch, config, scripts
include(cmake/pch.cmake)        # precompiled roscpp headers for the ROS-heavy targets (build time, docs/performance.md)
