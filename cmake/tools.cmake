# Command-line tools on the core libraries; they need no ROS master.
add_executable(yoke_sim src/tools/yoke_sim.cpp)
target_link_libraries(yoke_sim active_yoke_scenario CLI11::CLI11)
install(TARGETS yoke_sim RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

add_executable(yoke_analysis
  src/tools/yoke_analysis_main.cpp src/tools/yoke_analysis_setup.cpp src/tools/yoke_analysis_freqresp.cpp
  src/tools/yoke_analysis_margin.cpp src/tools/yoke_analysis_ja_limit.cpp src/tools/yoke_analysis_synth.cpp
  src/tools/yoke_analysis_controller.cpp src/tools/yoke_analysis_tradeoff.cpp
  src/tools/yoke_analysis_modes.cpp)
target_link_libraries(yoke_analysis active_yoke_robust active_yoke_scenario CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS yoke_analysis RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Plant identification on the simulator and the re-check of the safe envelope (issue 19, docs/identification.md).
add_executable(yoke_identify src/tools/yoke_identify.cpp src/tools/yoke_identify_verdict.cpp)
target_link_libraries(yoke_identify active_yoke_identify_sim active_yoke_robust active_yoke_scenario CLI11::CLI11)
install(TARGETS yoke_identify RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
