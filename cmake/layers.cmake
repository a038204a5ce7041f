# What each folder of the core may include (besides itself), checked at configure time: a file that includes a
# folder its own may not use stops the configuration with the file, the line and the rule. The same table is
# drawn in docs/architecture.md; change both together.
set(AY_LAYER_util "")
set(AY_LAYER_lti "util")
set(AY_LAYER_model "util;lti")
set(AY_LAYER_control "util;lti")
set(AY_LAYER_safety "util")
set(AY_LAYER_coupling "util")
set(AY_LAYER_can "util")
set(AY_LAYER_hardware "util;safety")
# The CAN backend of the hardware node: the CAN layer behind the hardware interface; bench.yaml's structs
# (header only: it does not link yaml-cpp).
set(AY_LAYER_can_hardware "util;safety;hardware;can;config")
set(AY_LAYER_sim "util;lti;model;control;safety;hardware")
set(AY_LAYER_config "util;lti;model;control;safety;can")  # can: bench.yaml is checked by the PDO/SDO validators
set(AY_LAYER_robust "util;lti;model;control;config")
# The Foxglove WebSocket bridge (protocol, queues, access policy, transport): knows nothing of the suite.
set(AY_LAYER_bridge "")
# Force feel (issue 20): the force law is an AdmittanceForce of control/ (the interface only).
set(AY_LAYER_feel "util;control")
# The profile schema and the profile safety check are the files of config/ and robust/ that know core/feel.
set(AY_LAYER_EXTRA_feel_profile_config "feel")
set(AY_LAYER_EXTRA_feel_profile_check "feel")
# The coupled pair against the coupling in force (issue 18): the one file of robust/ that knows the coupling modes.
set(AY_LAYER_EXTRA_coupled_pair_guard "coupling")
# The scenario schema is the one file of config/ that describes a simulated session.
set(AY_LAYER_EXTRA_scenario_config "sim")
# Plant identification (issue 19); its experiment on the simulator is the one file that needs sim.
set(AY_LAYER_identify "util;lti;model")
set(AY_LAYER_EXTRA_sim_experiment "sim;model;control;safety;hardware")
# The FlightGear link: protocol files, datagrams, flight state (tinyxml2).
set(AY_LAYER_flightgear "util")
# config/flightgear/<aircraft>.yaml is read into the FlightGear link's structs.
set(AY_LAYER_EXTRA_flightgear_config "flightgear")

function(ay_check_layers)
  set(violations "")
  file(GLOB folders LIST_DIRECTORIES true RELATIVE ${PROJECT_SOURCE_DIR}/include/active_yoke/core
       ${PROJECT_SOURCE_DIR}/include/active_yoke/core/*)
  file(GLOB src_folders LIST_DIRECTORIES true RELATIVE ${PROJECT_SOURCE_DIR}/src/core ${PROJECT_SOURCE_DIR}/src/core/*)
  list(APPEND folders ${src_folders})
  list(REMOVE_DUPLICATES folders)
  foreach(folder ${folders})
    if(NOT IS_DIRECTORY ${PROJECT_SOURCE_DIR}/include/active_yoke/core/${folder} AND
       NOT IS_DIRECTORY ${PROJECT_SOURCE_DIR}/src/core/${folder})
      continue()
    endif()
    if(NOT DEFINED AY_LAYER_${folder})
      list(APPEND violations "core folder '${folder}' has no rule in cmake/layers.cmake (add AY_LAYER_${folder})")
      continue()
    endif()
    file(GLOB_RECURSE files CONFIGURE_DEPENDS
      ${PROJECT_SOURCE_DIR}/include/active_yoke/core/${folder}/*.h ${PROJECT_SOURCE_DIR}/src/core/${folder}/*.h
      ${PROJECT_SOURCE_DIR}/src/core/${folder}/*.cpp)
    foreach(f ${files})
      get_filename_component(stem ${f} NAME_WE)
      set(allowed ${AY_LAYER_${folder}} ${folder} ${AY_LAYER_EXTRA_${stem}})
      file(STRINGS ${f} includes REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
      foreach(line ${includes})
        file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${f})
        if(line MATCHES "[<\"](ros|nodelet|roscpp|std_msgs|sensor_msgs|dynamic_reconfigure)/" OR
           line MATCHES "[<\"]active_yoke/(ros/|[A-Z])")
          list(APPEND violations "${rel}: '${line}': the core is ROS-free")
        elseif(line MATCHES "active_yoke/core/([a-z_]+)/")
          set(used ${CMAKE_MATCH_1})
          list(FIND allowed ${used} found)
          if(found EQUAL -1)
            string(REPLACE ";" ", " allowed_text "${AY_LAYER_${folder}}")
            list(APPEND violations "${rel}: '${line}': core/${folder} may use only: ${allowed_text}")
          endif()
        elseif(line MATCHES "active_yoke/core/[a-z_]+\\.h")
          list(APPEND violations "${rel}: '${line}': core headers live in a folder (active_yoke/core/<folder>/)")
        endif()
      endforeach()
    endforeach()
  endforeach()
  if(violations)
    string(REPLACE ";" "\n  " text "${violations}")
    message(FATAL_ERROR "active_yoke: the core's layering rules are broken (cmake/layers.cmake):\n  ${text}")
  endif()
endfunction()
ay_check_layers()
