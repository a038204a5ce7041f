# The FlightGear link (issue 22): core/flightgear, ROS-free (generic-protocol files, datagram codec, flight state,
# the link's filters and autopilot ownership), on tinyxml2 (Debian/Ubuntu libtinyxml2-dev, a ROS dependency
# anyway), its gtests are in cmake/tests.cmake.
find_path(AY_TINYXML2_INCLUDE_DIR tinyxml2.h)
find_library(AY_TINYXML2_LIBRARY tinyxml2)
if(NOT AY_TINYXML2_INCLUDE_DIR OR NOT AY_TINYXML2_LIBRARY)
  message(FATAL_ERROR "active_yoke: tinyxml2 not found (apt-get install libtinyxml2-dev)")
endif()

ay_core_library(active_yoke_flightgear
  SOURCES ${AY_CORE_SRC}/flightgear/generic_protocol.cpp ${AY_CORE_SRC}/flightgear/generic_codec.cpp
          ${AY_CORE_SRC}/flightgear/flight_state.cpp ${AY_CORE_SRC}/flightgear/flight_link.cpp
          ${AY_CORE_SRC}/flightgear/udp_socket.cpp ${AY_CORE_SRC}/flightgear/flightgear_bridge.cpp
  LINK active_yoke_util ${AY_TINYXML2_LIBRARY})
target_include_directories(active_yoke_flightgear PRIVATE ${AY_TINYXML2_INCLUDE_DIR})


# config/flightgear/<aircraft>.yaml's schema: its own library so that the loop's configuration does not link tinyxml2.
ay_core_library(active_yoke_flightgear_config
  SOURCES ${AY_CORE_SRC}/config/flightgear_config.cpp
  LINK active_yoke_config active_yoke_flightgear ${YAML_CPP_LIBRARIES})
target_include_directories(active_yoke_flightgear_config PRIVATE ${YAML_CPP_INCLUDE_DIR})
