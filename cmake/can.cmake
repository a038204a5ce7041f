# The ROS-free CAN layer (include/active_yoke/core/can/, src/core/can/): SocketCAN / hub transport, candump
# log format, CANopen master pieces (CiA 301), PDO mapping, CiA 402 drive and CiA 401 sensor logic.
# Explicit source lists; links only the C++ runtime and pthread, nothing from ROS or yaml-cpp.

set(ACTIVE_YOKE_CAN_SOURCES
  src/core/can/error_frame.cpp
  src/core/can/can_transport.cpp
  src/core/can/candump.cpp
  src/core/can/scripted_bus.cpp
  src/core/can/nmt.cpp
  src/core/can/sdo_abort.cpp
  src/core/can/sdo_client.cpp
  src/core/can/sdo_sequence.cpp
  src/core/can/heartbeat.cpp
  src/core/can/emcy.cpp
  src/core/can/pdo_mapping.cpp
  src/core/can/cia402.cpp
  src/core/can/cia401.cpp
  src/core/can/sync_cycle.cpp
  src/core/can/bus_load.cpp
  src/core/can/can_hub.cpp
  src/core/can/object_dictionary.cpp
  src/core/can/sdo_server.cpp
  src/core/can/nmt_slave.cpp
  src/core/can/virtual_drive.cpp
  src/core/can/virtual_sensor_module.cpp
  src/core/can/eds.cpp
  src/core/can/nmt_watch.cpp
  src/core/can/identity.cpp
)
add_library(active_yoke_can ${ACTIVE_YOKE_CAN_SOURCES})
target_include_directories(active_yoke_can PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(active_yoke_can PUBLIC Threads::Threads)
install(TARGETS active_yoke_can
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})

# The hardware node's CAN backend (core/can_hardware/): real time, ROS-free, no yaml-cpp.
add_library(active_yoke_can_hardware src/core/can_hardware/can_drive_backend.cpp
  src/core/can_hardware/loop_watchdog.cpp)
target_include_directories(active_yoke_can_hardware PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(active_yoke_can_hardware PUBLIC active_yoke_can active_yoke_hardware)
install(TARGETS active_yoke_can_hardware
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})

# can_hub unix:<path> (the virtual bus) and can_dump (candump -L lines), ROS-free programs.
add_executable(can_hub src/tools/can_hub.cpp)
target_link_libraries(can_hub active_yoke_can CLI11::CLI11)
add_executable(can_dump src/tools/can_dump.cpp)
target_link_libraries(can_dump active_yoke_can CLI11::CLI11)
# The virtual CAN bench: one yoke's drive and sensor module on a bus, with the plant simulator behind them.
add_executable(virtual_can_bench src/tools/virtual_can_bench.cpp)
target_link_libraries(virtual_can_bench active_yoke_scenario active_yoke_config active_yoke_can CLI11::CLI11)
install(TARGETS virtual_can_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS can_hub can_dump RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # One gtest binary per file, each linked with gtest's main (Debian's catkin links GTest::gtest only).
  function(active_yoke_can_gtest name)
    catkin_add_gtest(${name} test/core/can/${name}.cpp ${ARGN} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    if(TARGET ${name})
      target_link_libraries(${name} active_yoke_can)
      if(TARGET GTest::gtest_main)
        target_link_libraries(${name} GTest::gtest_main)
      else()
        target_link_libraries(${name} gtest_main)
      endif()
      target_compile_definitions(${name} PRIVATE ACTIVE_YOKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    endif()
  endfunction()
  active_yoke_can_gtest(test_can_transport)
  active_yoke_can_gtest(test_candump)
  active_yoke_can_gtest(test_sdo_client)
  active_yoke_can_gtest(test_sdo_sequence)
  active_yoke_can_gtest(test_canopen_301)
  active_yoke_can_gtest(test_pdo_mapping)
  active_yoke_can_gtest(test_cia402)
  active_yoke_can_gtest(test_sync_cycle)
  active_yoke_can_gtest(test_can_hub)
  active_yoke_can_gtest(test_can_tools)
  active_yoke_can_gtest(test_virtual_drive)
  active_yoke_can_gtest(test_can_over_hub)
  active_yoke_can_gtest(test_eds)
  active_yoke_can_gtest(test_nmt_watch)
  if(TARGET test_eds)
    target_link_libraries(test_eds active_yoke_config)  # config/bench.yaml's writes against the shipped EDS
  endif()
  if(TARGET test_can_tools)
    add_dependencies(test_can_tools can_hub can_dump)
    target_compile_definitions(test_can_tools PRIVATE CAN_HUB_BIN="$<TARGET_FILE:can_hub>"
                                                      CAN_DUMP_BIN="$<TARGET_FILE:can_dump>")
  endif()
endif()

# The per-cycle benchmark (docs/can.md), when Google Benchmark is installed.
if(benchmark_FOUND AND NOT TARGET bench_can_cycle)  # find_package(benchmark) in CMakeLists.txt
  add_executable(bench_can_cycle test/benchmark/bench_can_cycle.cpp)
  target_link_libraries(bench_can_cycle active_yoke_can benchmark::benchmark)
endif()

if(CATKIN_ENABLE_TESTING)
  # The CAN backend against the virtual devices on a hub (config/bench.yaml and config/yoke.yaml).
  catkin_add_gtest(test_can_drive_backend test/core/can_hardware/test_can_drive_backend.cpp
                   WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(TARGET test_can_drive_backend)
    target_link_libraries(test_can_drive_backend active_yoke_can_hardware active_yoke_config)
    if(TARGET GTest::gtest_main)
      target_link_libraries(test_can_drive_backend GTest::gtest_main)
    else()
      target_link_libraries(test_can_drive_backend gtest_main)
    endif()
    target_compile_definitions(test_can_drive_backend PRIVATE ACTIVE_YOKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()

if(CATKIN_ENABLE_TESTING)
  # Issue 18: the loop watchdog against the virtual drive, in explicit time (no threads, no sockets).
  catkin_add_gtest(test_loop_watchdog test/core/can_hardware/test_loop_watchdog.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(TARGET test_loop_watchdog)
    target_link_libraries(test_loop_watchdog active_yoke_can_hardware)
    if(TARGET GTest::gtest_main)
      target_link_libraries(test_loop_watchdog GTest::gtest_main)
    else()
      target_link_libraries(test_loop_watchdog gtest_main)
    endif()
  endif()
endif()
