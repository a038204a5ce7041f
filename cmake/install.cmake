# What `make install` puts into a prefix (catkin_make install, catkin build with an install space and a Debian package
# built by bloom all run it), so that a bench PC runs the installed package as the devel space runs:
#   <prefix>/lib/active_yoke/        every program (nodes, tools, CAN tools, benchmarks) and the user scripts
#   <prefix>/lib/                    every library (the ROS-free core, active_yoke_nodelets)
#   <prefix>/include/active_yoke/    the headers (core/ and ros/, the generated messages and reconfigure configs)
#   <prefix>/share/active_yoke/      package.xml, nodelet_plugins.xml, launch/, config/ (YAML, EDS, RViz), urdf/,
#                                    flightgear/ (the generic-protocol files), web/ (the console page)
# Included last by CMakeLists.txt. scripts/lib/install_check.sh installs into a temporary prefix and runs from it.

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config urdf flightgear web DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
  PATTERN node_modules EXCLUDE REGEX "/web/src$" EXCLUDE)  # web/: the page and its bundle web/dist, not npm's tree
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/web/dist/console.js)
  message(STATUS "active_yoke: web/dist/console.js missing: the console page needs `npm ci` in web/ (docs/console.md)")
endif()
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# The scripts a user runs (rosrun active_yoke <name>); each finds the package through the package path. The source
# tree's own tools (scripts/fault_campaign.py, scripts/fault_campaign_realtime: they read test/) are not executable
# and not installed: `python3 scripts/<name>` in a checkout.
catkin_install_python(PROGRAMS
  scripts/plot_csv.py scripts/session_report.py scripts/plot_analysis.py scripts/plot_sessions.py
  scripts/plot_tradeoff.py scripts/loop_benchmark scripts/trip_latency_benchmark
  scripts/plot_identify.py scripts/plot_feel_test.py scripts/plot_flight.py
  scripts/feel_player.py scripts/feel_test_recorder.py scripts/feel_scenario_recorder.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/sim.sh scripts/run_benchmarks.sh scripts/feel_report.sh scripts/fly_flightgear.sh
  scripts/fly_feel_scenarios.sh DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Every program and library this package builds, found after all cmake/*.cmake files have run, so that a target a
# new file adds (ay_core_library, add_executable, add_library) is installed without an install() line of its own.
# Left out: test binaries (catkin_add_gtest and add_rostest_gtest build them EXCLUDE_FROM_ALL) and targets marked
# AY_NO_INSTALL (the precompiled-header hosts of cmake/pch.cmake). catkin_lint cannot evaluate this loop (it sees
# no target in install(TARGETS)); scripts/lib/install_check.sh checks instead that every program and library of
# the devel space is in the install space.
function(ay_install_all_targets)
  get_property(targets DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY BUILDSYSTEM_TARGETS)
  set(programs "")
  set(libraries "")
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    get_target_property(excluded ${t} EXCLUDE_FROM_ALL)
    get_target_property(skip ${t} AY_NO_INSTALL)
    if(excluded OR skip)
      continue()
    endif()
    if(type STREQUAL "EXECUTABLE")
      list(APPEND programs ${t})
    elseif(type MATCHES "^(SHARED|STATIC|MODULE)_LIBRARY$")
      list(APPEND libraries ${t})
    endif()
  endforeach()
  if(programs)
    install(TARGETS ${programs} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endif()
  if(libraries)
    install(TARGETS ${libraries}
      ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
      LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
      RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
  endif()
endfunction()
ay_install_all_targets()
