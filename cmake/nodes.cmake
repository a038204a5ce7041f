# Nodes and nodelets: roscpp wiring around the core (parameters, topics, threads, diagnostics).
# Every node is a nodelet in active_yoke_nodelets; each plain node executable (src/nodes/<name>_main.cpp) loads the
# same nodelet class in-process, so a node and a nodelet run identical code.
add_library(active_yoke_nodelets
  src/nodes/hardware_nodelet.cpp src/nodes/controller_nodelet.cpp src/nodes/monitor_nodelet.cpp
  src/nodes/coupling_nodelet.cpp src/nodes/lockstep_clock_nodelet.cpp src/nodes/lockstep_recorder_nodelet.cpp
  src/nodes/recorder_nodelet.cpp src/nodes/flightgear_bridge_nodelet.cpp
  src/nodes/common/hardware_guard.cpp src/nodes/common/nodelet_as_node.cpp
  src/nodes/common/config_params.cpp
  src/nodes/controller_feel.cpp
  src/benchmark/loop_baseline_nodelets.cpp)
# ROS include directories PRIVATE: a target using the nodelets adds ${catkin_INCLUDE_DIRS} itself (as ay_node does).
target_include_directories(active_yoke_nodelets PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                           PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(active_yoke_nodelets active_yoke_robust active_yoke_scenario active_yoke_coupling
  active_yoke_can_hardware active_yoke_flightgear_config active_yoke_feel_config active_yoke_feel_check
  ${catkin_LIBRARIES})
add_dependencies(active_yoke_nodelets ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
install(TARGETS active_yoke_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

function(ay_node name)
  set(src src/nodes/${name}_main.cpp)
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/${src})
    set(src src/benchmark/${name}_main.cpp)
  endif()
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include ${catkin_INCLUDE_DIRS})
  target_link_libraries(${name} active_yoke_nodelets ${ARGN} ${catkin_LIBRARIES})
  add_dependencies(${name} ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()
ay_node(hardware)
ay_node(controller)
ay_node(monitor)
ay_node(coupling)
ay_node(lockstep_clock)
ay_node(lockstep_recorder)
ay_node(flightgear_bridge)  # FlightGear's generic-protocol link (docs/flightgear.md)
ay_node(yoke_manager)  # the nodelet manager of a yoke (SCHED_FIFO with ~realtime_priority)
ay_node(baseline_ping)  # scripts/loop_benchmark's naive two-process baseline
ay_node(baseline_echo)

# The Foxglove WebSocket bridge (issue 21, docs/console.md): a nodelet of the same library, run as its own node.
target_sources(active_yoke_nodelets PRIVATE src/nodes/bridge_nodelet.cpp)
target_link_libraries(active_yoke_nodelets active_yoke_bridge)
ay_node(bridge)

# Issue 19: an identified plant overlay (~plant_overlay) is loaded by every node's yoke config (config_params).
target_link_libraries(active_yoke_nodelets active_yoke_plant_overlay)
# The identification experiment through the suite (docs/identification.md): a plain node over
# core/identify/experiment.h, not a nodelet (it links Ceres and FFTW, which the nodelet library does not need).
add_executable(identify src/nodes/identify_node.cpp src/tools/yoke_identify_report.cpp
               src/tools/yoke_identify_verdict.cpp)
target_include_directories(identify PRIVATE ${PROJECT_SOURCE_DIR}/include ${catkin_INCLUDE_DIRS})
target_link_libraries(identify active_yoke_nodelets active_yoke_identify active_yoke_robust active_yoke_scenario
                      ${catkin_LIBRARIES})
add_dependencies(identify ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
install(TARGETS identify RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
