# Command-line tools on the core libraries; they need no ROS master.
add_executable(yoke_sim src/tools/yoke_sim.cpp)
target_link_libraries(yoke_sim active_yoke_scenario CLI11::CLI11)
install(TARGETS yoke_sim RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

add_executable(yoke_analysis
  src/tools/yoke_analysis_main.cpp src/tools/yoke_analysis_setup.cpp src/tools/yoke_analysis_freqresp.cpp
  src/tools/yoke_analysis_margin.cpp src/tools/yoke_analysis_ja_limit.cpp src/tools/yoke_analysis_synth.cpp
  src/tools/yoke_analysis_controller.cpp src/tools/yoke_analysis_tradeoff.cpp
  src/tools/yoke_analysis_modes.cpp)
target_link_libraries(yoke_analysis active_yoke_robust active_yoke_scenario active_yoke_plant_overlay CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS yoke_analysis RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Plant identification on the simulator and the re-check of the safe envelope (issue 19, docs/identification.md).
add_executable(yoke_identify src/tools/yoke_identify.cpp src/tools/yoke_identify_verdict.cpp src/tools/yoke_identify_report.cpp)
target_link_libraries(yoke_identify active_yoke_identify_sim active_yoke_robust active_yoke_scenario CLI11::CLI11)
install(TARGETS yoke_identify RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# yoke_feel_test (issue 20): the control-feel tests of a feel profile; the bench is a library for its gtest.
add_library(yoke_feel_test_bench STATIC src/tools/yoke_feel_test_bench.cpp)
target_link_libraries(yoke_feel_test_bench active_yoke_feel_config active_yoke_feel active_yoke_scenario)
target_link_libraries(yoke_feel_test_bench active_yoke_coupling active_yoke_hardware)  # the spring-coupled pair (issue 20)
add_executable(yoke_feel_test src/tools/yoke_feel_test_main.cpp)
target_link_libraries(yoke_feel_test yoke_feel_test_bench active_yoke_feel_check CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS yoke_feel_test RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
