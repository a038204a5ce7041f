# Precompiled headers for the ROS-heavy targets (build time: docs/performance.md, "Build time"). Most of the time a
# node, nodelet or rostest file takes to compile goes to roscpp's headers (ros/ros.h pulls in boost, the message
# templates, XmlRpc), parsed again in every file. Here they are parsed once per kind of object code:
#   ay_pch_ros_lib  -fPIC, for libraries  (active_yoke_nodelets and any other library with ROS include directories)
#   ay_pch_ros_exe  -fPIE, for programs   (the node executables, the rostest binaries, other ROS programs)
# (GCC refuses a PCH made with the other of -fPIC / -fPIE, so one host per kind.) A target gets one when it links
# roscpp and is built from C++ here; the ROS-free core never does and gets none, so its
# files keep seeing only what they include. Without a valid PCH GCC reads the headers themselves: a target whose flags
# differ still builds, only slower. -DAY_PCH=OFF switches it off (CMake < 3.16: off).
# ccache caches files compiled with a PCH only with sloppiness pch_defines,time_macros: set here for a ccache launcher.
option(AY_PCH "precompile the roscpp headers of the ROS libraries (active_yoke_nodelets)" ON)
# Programs (nodes, rostests) off: measured on this 2-core VM under load, a rostest file took 16.0 s of CPU with the
# 380 MB PCH against 12.7 s without, a nodelet file 10.6 s against 14.3 s (docs/performance.md, "Build time").
option(AY_PCH_PROGRAMS "also precompile them for the node executables and the rostest binaries" OFF)
if(NOT AY_PCH OR CMAKE_VERSION VERSION_LESS 3.16)
  return()
endif()

if(CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache" AND NOT CMAKE_CXX_COMPILER_LAUNCHER MATCHES "SLOPPINESS")
  set(CMAKE_CXX_COMPILER_LAUNCHER
      ${CMAKE_COMMAND} -E env CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      ${CMAKE_CXX_COMPILER_LAUNCHER})
  set(ay_pch_launcher ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()

# What the nodes, nodelets and rostests include most (grep -h '#include <' src/nodes test/ros | sort | uniq -c).
set(AY_PCH_ROS_HEADERS
  <ros/ros.h> <ros/callback_queue.h> <nodelet/nodelet.h> <pluginlib/class_list_macros.hpp>
  <dynamic_reconfigure/server.h> <diagnostic_updater/diagnostic_updater.h> <diagnostic_msgs/DiagnosticArray.h>
  <sensor_msgs/JointState.h> <geometry_msgs/WrenchStamped.h> <rosgraph_msgs/Clock.h> <std_msgs/String.h>
  <std_srvs/SetBool.h> <std_srvs/Trigger.h> <Eigen/Dense>
  <algorithm> <atomic> <functional> <map> <memory> <optional> <sstream> <string> <thread> <vector>)
# The rostest binaries also include gtest and the reconfigure client; the node executables get the same PCH (their
# files include nothing that gtest's macro names clash with).
set(AY_PCH_ROS_EXE_HEADERS ${AY_PCH_ROS_HEADERS} <dynamic_reconfigure/client.h> <gtest/gtest.h>)

set(ay_pch_dir ${CMAKE_CURRENT_BINARY_DIR}/ay_pch)
file(WRITE ${ay_pch_dir}/lib_host.cpp "// compiles the precompiled header of the ROS libraries (cmake/pch.cmake)\n")
file(WRITE ${ay_pch_dir}/exe_host.cpp "// compiles the precompiled header of the ROS programs (cmake/pch.cmake)\nint main() { return 0; }\n")

add_library(ay_pch_ros_lib OBJECT ${ay_pch_dir}/lib_host.cpp)
target_include_directories(ay_pch_ros_lib PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(ay_pch_ros_lib PRIVATE Eigen3::Eigen)
target_precompile_headers(ay_pch_ros_lib PRIVATE ${AY_PCH_ROS_HEADERS})

set_target_properties(ay_pch_ros_lib PROPERTIES AY_NO_INSTALL TRUE)
if(AY_PCH_PROGRAMS)
  add_executable(ay_pch_ros_exe EXCLUDE_FROM_ALL ${ay_pch_dir}/exe_host.cpp)
  target_include_directories(ay_pch_ros_exe PRIVATE ${catkin_INCLUDE_DIRS} ${GTEST_INCLUDE_DIRS})
  target_link_libraries(ay_pch_ros_exe PRIVATE Eigen3::Eigen)
  target_precompile_headers(ay_pch_ros_exe PRIVATE ${AY_PCH_ROS_EXE_HEADERS})
  set_target_properties(ay_pch_ros_exe PROPERTIES AY_NO_INSTALL TRUE)
endif()

function(ay_apply_ros_pch)
  get_property(targets DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${targets})
    if(t MATCHES "^ay_pch_")
      continue()
    endif()
    get_target_property(type ${t} TYPE)
    get_target_property(links ${t} LINK_LIBRARIES)
    get_target_property(sources ${t} SOURCES)
    if(NOT links OR NOT sources)
      continue()
    endif()
    # ROS-heavy: links roscpp (through ${catkin_LIBRARIES}); the core never does.
    set(ros "")
    foreach(l ${links})
      if(l MATCHES "roscpp")
        set(ros 1)
      endif()
    endforeach()
    set(cxx "")
    foreach(s ${sources})
      if(s MATCHES "\\.(cpp|cc|cxx)$")
        set(cxx 1)
      endif()
    endforeach()
    if(NOT ros OR NOT cxx)
      continue()
    endif()
    if(type STREQUAL "EXECUTABLE" AND AY_PCH_PROGRAMS)
      target_precompile_headers(${t} REUSE_FROM ay_pch_ros_exe)
    elseif(type STREQUAL "EXECUTABLE")
      continue()
    elseif(type MATCHES "^(SHARED|STATIC|MODULE|OBJECT)_LIBRARY$")
      target_precompile_headers(${t} REUSE_FROM ay_pch_ros_lib)
    endif()
    if(ay_pch_launcher)
      set_target_properties(${t} PROPERTIES CXX_COMPILER_LAUNCHER "${ay_pch_launcher}")
    endif()
  endforeach()
endfunction()
ay_apply_ros_pch()
