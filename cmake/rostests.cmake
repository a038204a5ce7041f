# rostest suite of the node suite (included by cmake/tests.cmake inside if(CATKIN_ENABLE_TESTING)).
# Every test runs the nodes in lockstep with use_sim_time, so what it asserts (cycles, sim time) does not depend on
# the CPU load; wall-clock limits only bound the wait. Run one:
#   make -C build run_tests_active_yoke_rostest_test_ros_<name>.test   or   rostest active_yoke <name>.test
find_package(rostest REQUIRED)
find_package(roslaunch REQUIRED)

# Everything a suite launch starts: nodelet library (also loaded by the plain nodes), node executables.
set(ACTIVE_YOKE_ROSTEST_RUNTIME active_yoke_nodelets hardware controller monitor coupling lockstep_clock
    lockstep_recorder can_hub virtual_can_bench flightgear_bridge)

# gtest rostest: test/ros/<name>.test starts the stack and the C++ test node rostest_<name> (test/ros/<name>.cpp).
function(active_yoke_add_rostest_gtest name)
  set(target rostest_${name})
  add_rostest_gtest(${target} test/ros/${name}.test test/ros/${name}.cpp)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "rostest ${name} was not created (is gtest installed?)")
  endif()
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/include ${CATKIN_DEVEL_PREFIX}/include
                             ${catkin_INCLUDE_DIRS})
  target_link_libraries(${target} active_yoke_scenario ${catkin_LIBRARIES})  # config loaders for expectations
  target_compile_definitions(${target} PRIVATE ACTIVE_YOKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${target} ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg ${ACTIVE_YOKE_ROSTEST_RUNTIME})
endfunction()

active_yoke_add_rostest_gtest(free_step)     # 1. free-yoke torque step settles at C/Ka
active_yoke_add_rostest_gtest(reconfigure)   # 2. live Ja change through a dynamic_reconfigure client, refusals
active_yoke_add_rostest_gtest(coupling)      # 3. rigid, spring, priority, dual input, link loss
active_yoke_add_rostest_gtest(monitor)       # 4. peak, I2t, short peak, stale, reset
active_yoke_add_rostest_gtest(controller_kill)  # 5. hardware watchdog after the controller dies
active_yoke_add_rostest_gtest(command_guard)    # 6. NaN command, unauthorized publisher
active_yoke_add_rostest_gtest(fig7_clench)      # 8. PD, Ja = 0.1, clench -> trip
active_yoke_add_rostest_gtest(safe_impedance)   # 10. unsafe Ja refused with the limit named, safe Ja accepted
active_yoke_add_rostest_gtest(safety_chain)     # 11. monitor killed + a fake verdict publisher -> zero torque within verdict_timeout
# 11b, 11c: the same test binary on other stacks (the .test files choose the test by --gtest_filter)
add_rostest(test/ros/safety_chain_unload.test DEPENDENCIES rostest_safety_chain)  # unloaded + a second monitor nodelet
add_rostest(test/ros/safety_chain_stop.test DEPENDENCIES rostest_safety_chain)    # SIGSTOP, then SIGCONT
add_rostest(test/ros/safety_chain_reload.test DEPENDENCIES rostest_safety_chain)  # reloaded after a trip (issue 18 item 11)
active_yoke_add_rostest_gtest(coupling_safety)  # 12. live Kc change without a step, unsafe Kc refused with the largest safe, fake coupling torque ignored, tripped copilot in rigid -> fade to independent
active_yoke_add_rostest_gtest(can_free_step)    # issue 10: free step over CAN = over the sim backend
active_yoke_add_rostest_gtest(can_faults)       # issue 10: EMCY, heartbeat loss, malformed frames over CAN
active_yoke_add_rostest_gtest(can_bus_off_kill) # issue 10: bus-off, no re-enable; hardware killed -> the drive quick-stops itself
active_yoke_add_rostest_gtest(can_startup)      # issue 10: start-up SDO abort / SDO timeout -> named error, drive never enabled
active_yoke_add_rostest_gtest(config_loading)   # issue 18: a duplicate key in the launched file, a stale key on the master -> the node stops naming it
active_yoke_add_rostest_gtest(recorder_disk_full)  # issue 18: a failed bag write (file-size limit) stops the recording, not the shared manager
add_dependencies(rostest_recorder_disk_full yoke_manager)
active_yoke_add_rostest_gtest(bridge)           # issue 21: the Foxglove WebSocket bridge on the lockstep bench (docs/console.md)
target_link_libraries(rostest_bridge active_yoke_bridge)
target_include_directories(rostest_bridge SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR} ${ASIO_INCLUDE_DIR})
target_compile_definitions(rostest_bridge PRIVATE ASIO_STANDALONE)
add_dependencies(rostest_bridge bridge)
active_yoke_add_rostest_gtest(flightgear_bridge)  # issue 22: a fake FlightGear at 8 Hz: flight state in, elevator out, autopilot, stale
target_link_libraries(rostest_flightgear_bridge active_yoke_flightgear)
# The CAN rostests watch the bus themselves (test/ros/can_spy.h).
foreach(t can_faults can_bus_off_kill can_startup)
  target_link_libraries(rostest_${t} active_yoke_can)
endforeach()

# 7 and 9 (Python): complete sim.launch sessions run by the test node itself (own master per run), recorded bag
# read back with the rosbag API; the runs need every node executable. The lockstep bag is written by
# lockstep_recorder, which the clock waits for (nothing waits for rosbag record). Also: rosparam shows the
# configuration in force in both clock modes, the bag records it, the session report prints it.
add_rostest(test/ros/sessions.test DEPENDENCIES ${ACTIVE_YOKE_ROSTEST_RUNTIME} ${PROJECT_NAME}_generate_messages_py)

# Static checks of every shipped launch file (node executables must exist, hence the dependencies).
# yoke.launch: its required arg `yoke` (no default) feeds $(eval), which IGNORE_UNSET_ARGS cannot skip, so it is
# checked through test/ros/yoke_check.launch (both the nodelet and the plain-node form).
foreach(launch_file launch/sim.launch launch/sim_can.launch launch/bench.launch launch/record.launch launch/flight.launch
                    test/ros/yoke_check.launch)
  roslaunch_add_file_check(${launch_file} DEPENDENCIES ${ACTIVE_YOKE_ROSTEST_RUNTIME})
endforeach()
# issue 21: the console in Debian's chromium headless and the @foxglove/ws-protocol client (test/web/; node >= 18 and
# `npm ci` in web/, which scripts/test.sh runs; skipped with the reason where node is older).
add_rostest(test/web/console_browser.test
  DEPENDENCIES bridge ${ACTIVE_YOKE_ROSTEST_RUNTIME} ${PROJECT_NAME}_generate_messages_py ${PROJECT_NAME}_gencfg)
# issue 21: the console's launch file (its node is not in the runtime list above).
roslaunch_add_file_check(launch/console.launch DEPENDENCIES bridge)
# issue 20: the force feel on the running suite (profile at start-up, inputs and staleness, FeelState, live switch)
active_yoke_add_rostest_gtest(feel_inputs)      # transport_pitch: q schedule, shaker, NaN and stale link, autopilot back-drive and override, trim
active_yoke_add_rostest_gtest(feel_switch)      # live switch by name and path, blended (FeelState.blend, Ja), unsafe / malformed / unknown refused
add_rostest(test/ros/feel_startup.test DEPENDENCIES ${ACTIVE_YOKE_ROSTEST_RUNTIME})  # a malformed / unsafe / unknown profile stops the controller, named
active_yoke_add_rostest_gtest(feel_shaker)      # Fig. 7 with a 1 N.m 14 Hz shaker on: no trip under the relaxed grip, the detector before the current limit
add_rostest(test/ros/feel_scenarios.test DEPENDENCIES ${ACTIVE_YOKE_ROSTEST_RUNTIME} ${PROJECT_NAME}_generate_messages_py)  # sim.sh's feel_autopilot on both yokes with feel_player.py
# the feel test through the suite (launch/feel_test.launch, recorded and analysed by yoke_feel_test --recording), short
# plans (9 s of session each); their verdicts (OUT/verdict.json) join the CI's feel report (scripts/feel_report.sh).
add_rostest(test/ros/feel_test_rigid.test  # both yokes, rigid coupling, transport_pitch: pass against Ja + Jy
  DEPENDENCIES ${ACTIVE_YOKE_ROSTEST_RUNTIME} yoke_feel_test ${PROJECT_NAME}_generate_messages_py)
add_rostest(test/ros/feel_test_spring.test  # the spring coupling, transport_pitch: the pilot's release passes against the pair's reference
  DEPENDENCIES ${ACTIVE_YOKE_ROSTEST_RUNTIME} yoke_feel_test ${PROJECT_NAME}_generate_messages_py)
add_rostest(test/ros/feel_test_wrong_bench.test  # both yokes, independent, light: the pilot's passes, the copilot's (compensation off) fails P0
  DEPENDENCIES ${ACTIVE_YOKE_ROSTEST_RUNTIME} yoke_feel_test ${PROJECT_NAME}_generate_messages_py)
# The lockstep clock's wait for its recorder, whatever the interleaving of its onInit and its check timer (the race
# that let the clock release cycle 0 without the recorder): the clock nodelet in the test node, no suite.
active_yoke_add_rostest_gtest(feel_test_clock_wait)
target_link_libraries(rostest_feel_test_clock_wait active_yoke_nodelets)

# Issue 18, the fault campaign of the CAN devices on the virtual CAN bench (sim_can.launch, lockstep): faults from
# another tool on the pilot's bus, cycles to zero torque at the drive, recovery; one-process and per-yoke layouts.
active_yoke_add_rostest_gtest(campaign_can)
target_link_libraries(rostest_campaign_can active_yoke_can)
add_dependencies(rostest_campaign_can yoke_manager)  # sim_can.launch's one-process layout
add_rostest(test/ros/campaign_can_per_yoke.test DEPENDENCIES rostest_campaign_can)

# issue 18: the fault campaign of the ROS chain (docs/safety.md section 4): one test binary, four stacks (sim / CAN
# backend x one-process / per-yoke layout), each running the faults one after the other and writing its rows.
add_rostest_gtest(rostest_campaign_chain test/ros/campaign_chain_sim_one_process.test test/ros/campaign_chain.cpp)
target_include_directories(rostest_campaign_chain PRIVATE ${PROJECT_SOURCE_DIR}/include ${CATKIN_DEVEL_PREFIX}/include
                           ${catkin_INCLUDE_DIRS})
target_link_libraries(rostest_campaign_chain active_yoke_can ${catkin_LIBRARIES})
target_compile_definitions(rostest_campaign_chain PRIVATE ACTIVE_YOKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           ACTIVE_YOKE_PYTHON="${PYTHON_EXECUTABLE}")  # runs test/ros/campaign_voice.py
add_dependencies(rostest_campaign_chain ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_generate_messages_py
                 ${ACTIVE_YOKE_ROSTEST_RUNTIME})
foreach(t campaign_chain_sim_per_yoke campaign_chain_can_one_process campaign_chain_can_per_yoke)
  add_rostest(test/ros/${t}.test DEPENDENCIES rostest_campaign_chain)
endforeach()
# The plain-node layout (use_nodelets:=false): the controller and the monitor killed and stopped alone, a stale
# hw/state with the hardware running (test/ros/campaign_chain_nodes.cpp restarts the nodes it killed).
add_rostest_gtest(rostest_campaign_chain_nodes test/ros/campaign_chain_sim_nodes.test test/ros/campaign_chain_nodes.cpp)
target_include_directories(rostest_campaign_chain_nodes PRIVATE ${PROJECT_SOURCE_DIR}/include
                           ${CATKIN_DEVEL_PREFIX}/include ${catkin_INCLUDE_DIRS})
target_link_libraries(rostest_campaign_chain_nodes active_yoke_can ${catkin_LIBRARIES})
target_compile_definitions(rostest_campaign_chain_nodes PRIVATE ACTIVE_YOKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           ACTIVE_YOKE_PYTHON="${PYTHON_EXECUTABLE}"
                           ACTIVE_YOKE_NODE_DIR="${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}")
add_dependencies(rostest_campaign_chain_nodes ${PROJECT_NAME}_generate_messages_cpp ${ACTIVE_YOKE_ROSTEST_RUNTIME})
add_rostest(test/ros/campaign_chain_can_nodes.test DEPENDENCIES rostest_campaign_chain_nodes)
# The coupling's rows: two spring-coupled yokes, the coupling unloaded (one-process), killed and stopped (per-yoke).
add_rostest_gtest(rostest_campaign_coupling test/ros/campaign_coupling_sim_one_process.test test/ros/campaign_coupling.cpp)
target_include_directories(rostest_campaign_coupling PRIVATE ${PROJECT_SOURCE_DIR}/include
                           ${CATKIN_DEVEL_PREFIX}/include ${catkin_INCLUDE_DIRS})
target_link_libraries(rostest_campaign_coupling active_yoke_can ${catkin_LIBRARIES})
target_compile_definitions(rostest_campaign_coupling PRIVATE ACTIVE_YOKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           ACTIVE_YOKE_PYTHON="${PYTHON_EXECUTABLE}"
                           ACTIVE_YOKE_NODE_DIR="${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}")
add_dependencies(rostest_campaign_coupling ${PROJECT_NAME}_generate_messages_cpp yoke_manager ${ACTIVE_YOKE_ROSTEST_RUNTIME})
foreach(t campaign_coupling_sim_per_yoke campaign_coupling_can_one_process campaign_coupling_can_per_yoke)
  add_rostest(test/ros/${t}.test DEPENDENCIES rostest_campaign_coupling)
endforeach()

# Issue 19: identify.launch through the suite (docs/identification.md). One test node (test/ros/identify.cpp)
# judges several launches: the sim backend with the issue's truth, the virtual CAN bench, the stops (a hand on
# the yoke at the start, a monitor trip) and a wrong configured plant that the verdict names.
active_yoke_add_rostest_gtest(identify_sim)  # the sim backend with a true plant that differs: the accuracy
foreach(t identify_can identify_hand identify_trip identify_wrong_plant)
  add_rostest(test/ros/${t}.test DEPENDENCIES rostest_identify_sim)
endforeach()
add_dependencies(rostest_identify_sim identify)
target_include_directories(rostest_identify_sim PRIVATE ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(rostest_identify_sim ${YAML_CPP_LIBRARIES})
roslaunch_add_file_check(launch/identify.launch DEPENDENCIES identify ${ACTIVE_YOKE_ROSTEST_RUNTIME})
active_yoke_add_rostest_gtest(identify_overlay)  # plant_overlay:= in force in the nodes, said in the configuration and the refusals
# Issue 19: identify.launch suite:=running on sim.launch's running suite (the hand-over of the pilot's commands,
# the copilot undisturbed, the controller back in charge, hw/command_source's refusals, the owner's reclaim).
active_yoke_add_rostest_gtest(identify_running)
add_dependencies(rostest_identify_running identify)
target_include_directories(rostest_identify_running PRIVATE ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(rostest_identify_running ${YAML_CPP_LIBRARIES})
# Issue 19: HardwareGuard follows the holder of the drive's commands (no master: MessageEvents fed by hand).
catkin_add_gtest(test_hardware_guard_holder test/ros/test_hardware_guard_holder.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
target_include_directories(test_hardware_guard_holder PRIVATE ${PROJECT_SOURCE_DIR}/include ${CATKIN_DEVEL_PREFIX}/include
                           ${catkin_INCLUDE_DIRS})
target_link_libraries(test_hardware_guard_holder active_yoke_nodelets ${catkin_LIBRARIES})
if(TARGET GTest::gtest_main)
  target_link_libraries(test_hardware_guard_holder GTest::gtest_main)
else()
  target_link_libraries(test_hardware_guard_holder gtest_main)
endif()
add_dependencies(test_hardware_guard_holder ${PROJECT_NAME}_generate_messages_cpp)
