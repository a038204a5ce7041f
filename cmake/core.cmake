# The ROS-free core: one library per folder of include/active_yoke/core and src/core, each from an explicit
# source list and linking only the folders below it (docs/architecture.md draws them). cmake/layers.cmake fails
# the configuration when a file includes a folder its own may not use.
#
#   util      bounds and their messages                       (nothing)
#   lti       state space, discrete LTI runtime, discretization  util
#   model     yoke plant eq. (1), pilot model and envelope    lti
#   control   admittance, PD / state-space servo, control law lti util         (real time)
#   safety    monitor, current, oscillation, command guard    util             (real time)
#   coupling  coupling laws                                   util             (real time)
#   hardware  backend interface, drive supervisor, rate estimate  safety        (real time)
#   sim       plant simulation, simulated drive backend       model control safety hardware
#   config    YAML schemas (yoke, controller, bench) + factories  model control safety can + yaml-cpp
#   scenario  the scenario schema (config/scenario_config)    config sim
#   robust    mu, margins, H-inf, synthesis, safe impedance   config + NLopt
#   identify  excitation, FRFs, two-mass fit, static fit      lti + Ceres, FFTW (identify_sim: + sim)
# The real-time libraries (lti, control, safety, coupling, hardware) link neither yaml-cpp, NLopt nor the simulator.

set(AY_CORE_SRC ${PROJECT_SOURCE_DIR}/src/core)
set(AY_CORE_INCLUDE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)

function(ay_core_library name)
  cmake_parse_arguments(L "" "" "SOURCES;LINK" ${ARGN})
  add_library(${name} ${L_SOURCES})
  target_include_directories(${name} PUBLIC ${AY_CORE_INCLUDE})
  target_link_libraries(${name} PUBLIC ${L_LINK})
  install(TARGETS ${name}
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
endfunction()

ay_core_library(active_yoke_util SOURCES ${AY_CORE_SRC}/util/bound.cpp)

ay_core_library(active_yoke_lti
  SOURCES ${AY_CORE_SRC}/lti/state_space.cpp ${AY_CORE_SRC}/lti/discrete_lti.cpp ${AY_CORE_SRC}/lti/discretization.cpp
  LINK active_yoke_util Eigen3::Eigen)

ay_core_library(active_yoke_model
  SOURCES ${AY_CORE_SRC}/model/yoke_plant.cpp ${AY_CORE_SRC}/model/pilot_model.cpp
  LINK active_yoke_lti)

ay_core_library(active_yoke_control
  SOURCES ${AY_CORE_SRC}/control/admittance_model.cpp ${AY_CORE_SRC}/control/admittance_limits.cpp
          ${AY_CORE_SRC}/control/position_controller.cpp ${AY_CORE_SRC}/control/pd_controller.cpp
          ${AY_CORE_SRC}/control/state_space_controller.cpp ${AY_CORE_SRC}/control/control_law.cpp
          ${AY_CORE_SRC}/control/impedance_request.cpp ${AY_CORE_SRC}/control/coupling_torque_input.cpp
  LINK active_yoke_lti active_yoke_util)

ay_core_library(active_yoke_safety
  SOURCES ${AY_CORE_SRC}/safety/safety_monitor.cpp ${AY_CORE_SRC}/safety/safety_limits.cpp
          ${AY_CORE_SRC}/safety/current_monitor.cpp ${AY_CORE_SRC}/safety/oscillation_detector.cpp
          ${AY_CORE_SRC}/safety/command_guard.cpp ${AY_CORE_SRC}/safety/deadline_judge.cpp
          ${AY_CORE_SRC}/safety/sender_identity.cpp
          ${AY_CORE_SRC}/safety/sensor_plausibility.cpp ${AY_CORE_SRC}/safety/verdict_heartbeat.cpp
          ${AY_CORE_SRC}/safety/awake_silence.cpp
  LINK active_yoke_util)

ay_core_library(active_yoke_coupling
  SOURCES ${AY_CORE_SRC}/coupling/coupling_law.cpp ${AY_CORE_SRC}/coupling/state_pairing.cpp
  LINK active_yoke_util)

ay_core_library(active_yoke_hardware
  SOURCES ${AY_CORE_SRC}/hardware/drive_supervisor.cpp ${AY_CORE_SRC}/hardware/rate_estimator.cpp
          ${AY_CORE_SRC}/hardware/latency_histogram.cpp ${AY_CORE_SRC}/hardware/command_authorization.cpp
  LINK active_yoke_safety)

ay_core_library(active_yoke_sim
  SOURCES ${AY_CORE_SRC}/sim/yoke_plant_sim.cpp ${AY_CORE_SRC}/sim/sensor_model.cpp ${AY_CORE_SRC}/sim/simulator.cpp
          ${AY_CORE_SRC}/sim/monitored_simulation.cpp ${AY_CORE_SRC}/sim/command_pipeline.cpp
          ${AY_CORE_SRC}/sim/fault_injection.cpp ${AY_CORE_SRC}/sim/simulated_drive.cpp
          ${AY_CORE_SRC}/sim/lockstep_gate.cpp
  LINK active_yoke_model active_yoke_control active_yoke_safety active_yoke_hardware)

ay_core_library(active_yoke_config
  SOURCES ${AY_CORE_SRC}/config/config_reader.cpp ${AY_CORE_SRC}/config/yoke_config.cpp
          ${AY_CORE_SRC}/config/controller_config.cpp ${AY_CORE_SRC}/config/factories.cpp
          ${AY_CORE_SRC}/config/package_root.cpp ${AY_CORE_SRC}/config/bench_config.cpp
          ${AY_CORE_SRC}/config/server_tree_check.cpp
  LINK active_yoke_model active_yoke_control active_yoke_safety active_yoke_can ${YAML_CPP_LIBRARIES})
target_include_directories(active_yoke_config PRIVATE ${YAML_CPP_INCLUDE_DIR})

ay_core_library(active_yoke_scenario
  SOURCES ${AY_CORE_SRC}/config/scenario_config.cpp
  LINK active_yoke_config active_yoke_sim)
target_include_directories(active_yoke_scenario PRIVATE ${YAML_CPP_INCLUDE_DIR})

ay_core_library(active_yoke_robust
  SOURCES ${AY_CORE_SRC}/robust/admittance_response.cpp ${AY_CORE_SRC}/robust/box_margin.cpp
          ${AY_CORE_SRC}/robust/controller_model.cpp ${AY_CORE_SRC}/robust/eigen_balance.cpp ${AY_CORE_SRC}/robust/hinf_norm.cpp
          ${AY_CORE_SRC}/robust/ja_limit.cpp ${AY_CORE_SRC}/robust/margin.cpp ${AY_CORE_SRC}/robust/peak_gain.cpp ${AY_CORE_SRC}/robust/real_mu.cpp
          ${AY_CORE_SRC}/robust/safe_impedance.cpp ${AY_CORE_SRC}/robust/synth_hinfstruct.cpp ${AY_CORE_SRC}/robust/felt_synth.cpp
          ${AY_CORE_SRC}/robust/synth_io.cpp ${AY_CORE_SRC}/robust/synth_plant.cpp ${AY_CORE_SRC}/robust/yoke_loop.cpp
          ${AY_CORE_SRC}/robust/coupled_pair_stability.cpp ${AY_CORE_SRC}/robust/instability_modes.cpp
          ${AY_CORE_SRC}/robust/coupled_pair_guard.cpp
  LINK active_yoke_config active_yoke_model active_yoke_control active_yoke_coupling ${NLOPT_LIBRARIES} ${YAML_CPP_LIBRARIES})
target_include_directories(active_yoke_robust PRIVATE ${NLOPT_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIR})  # no header includes nlopt.hpp

# The Foxglove WebSocket bridge (issue 21): protocol, per-client queues and decimation, access policy, static files
# and the websocketpp/asio transport. Not real time; it links nothing of the suite.
find_package(Threads REQUIRED)
find_path(WEBSOCKETPP_INCLUDE_DIR websocketpp/server.hpp)
find_path(ASIO_INCLUDE_DIR asio.hpp)
if(NOT WEBSOCKETPP_INCLUDE_DIR OR NOT ASIO_INCLUDE_DIR)
  message(FATAL_ERROR "active_yoke: the bridge needs websocketpp and standalone asio (apt: libwebsocketpp-dev libasio-dev)")
endif()
ay_core_library(active_yoke_bridge
  SOURCES ${AY_CORE_SRC}/bridge/protocol.cpp ${AY_CORE_SRC}/bridge/client_queue.cpp
          ${AY_CORE_SRC}/bridge/access_policy.cpp ${AY_CORE_SRC}/bridge/static_files.cpp
          ${AY_CORE_SRC}/bridge/bridge.cpp ${AY_CORE_SRC}/bridge/websocket_server.cpp
          ${AY_CORE_SRC}/bridge/session_recording.cpp
  LINK nlohmann_json::nlohmann_json Threads::Threads)
# websocketpp and asio stay private (websocket_server.h hides them): whatever links the bridge, e.g. the nodelet
# library, compiles with its flags unchanged. The tests that speak WebSocket themselves add them (tests.cmake).
target_include_directories(active_yoke_bridge SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR} ${ASIO_INCLUDE_DIR})
target_compile_definitions(active_yoke_bridge PRIVATE ASIO_STANDALONE)
# identify: plant identification (issue 19): excitation, periodic FRFs (FFTW), the two-mass fit (Ceres Solver with
# its covariance), the static ramp fit, validation. identify_sim: the experiment on the core simulator.
find_package(Ceres REQUIRED)
find_path(FFTW3_INCLUDE_DIR fftw3.h REQUIRED)
find_library(FFTW3_LIBRARY NAMES fftw3 REQUIRED)
ay_core_library(active_yoke_identify
  SOURCES ${AY_CORE_SRC}/identify/excitation.cpp ${AY_CORE_SRC}/identify/frf.cpp ${AY_CORE_SRC}/identify/two_mass_fit.cpp
          ${AY_CORE_SRC}/identify/static_fit.cpp ${AY_CORE_SRC}/identify/validation.cpp
          ${AY_CORE_SRC}/identify/identification.cpp ${AY_CORE_SRC}/identify/experiment.cpp
  LINK active_yoke_lti ${CERES_LIBRARIES} ${FFTW3_LIBRARY})
target_include_directories(active_yoke_identify PRIVATE ${FFTW3_INCLUDE_DIR} ${CERES_INCLUDE_DIRS})
ay_core_library(active_yoke_identify_sim
  SOURCES ${AY_CORE_SRC}/identify/sim_experiment.cpp
  LINK active_yoke_identify active_yoke_sim)

# An identified plant.yaml over the yoke config (issue 19); its own library so the control path's config
# library is unchanged until the nodes load it (plant_overlay).
ay_core_library(active_yoke_plant_overlay SOURCES ${AY_CORE_SRC}/config/plant_overlay.cpp LINK active_yoke_config)
target_include_directories(active_yoke_plant_overlay PRIVATE ${YAML_CPP_INCLUDE_DIR})
# Force feel (issue 20): force law, trim, autopilot back-drive, q schedule, cues, profile blend (real time).
ay_core_library(active_yoke_feel
  SOURCES ${AY_CORE_SRC}/feel/force_gradient.cpp ${AY_CORE_SRC}/feel/force_law.cpp ${AY_CORE_SRC}/feel/trim.cpp
          ${AY_CORE_SRC}/feel/autopilot_backdrive.cpp ${AY_CORE_SRC}/feel/q_schedule.cpp ${AY_CORE_SRC}/feel/cues.cpp
          ${AY_CORE_SRC}/feel/feel_profile.cpp ${AY_CORE_SRC}/feel/feel_system.cpp
          ${AY_CORE_SRC}/feel/feel_runtime.cpp
          ${AY_CORE_SRC}/feel/coupled_feel_reference.cpp  # the static reference with the coupling on (offline)
  LINK active_yoke_control active_yoke_util)
# The feel profile schema (config/feel_profile_config) and the safety check of a profile (robust/feel_profile_check):
# libraries of their own, so that neither active_yoke_config nor active_yoke_robust depends on core/feel.
ay_core_library(active_yoke_feel_config
  SOURCES ${AY_CORE_SRC}/config/feel_profile_config.cpp
  LINK active_yoke_config active_yoke_feel ${YAML_CPP_LIBRARIES})
target_include_directories(active_yoke_feel_config PRIVATE ${YAML_CPP_INCLUDE_DIR})
ay_core_library(active_yoke_feel_check
  SOURCES ${AY_CORE_SRC}/robust/feel_profile_check.cpp
  LINK active_yoke_robust active_yoke_feel)

include(${PROJECT_SOURCE_DIR}/cmake/layers.cmake)
