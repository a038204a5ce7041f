# ROS-free core: plain C++17 + Eigen (+ yaml-cpp for the configuration loader, NLopt for synthesis).
# Sources are globbed so that each idea can live in its own file without touching this list.
file(GLOB ACTIVE_YOKE_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/*.cpp)
add_library(active_yoke_core ${ACTIVE_YOKE_CORE_SOURCES})
target_include_directories(active_yoke_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(active_yoke_core PUBLIC Eigen3::Eigen ${YAML_CPP_LIBRARIES})

file(GLOB ACTIVE_YOKE_ROBUST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/robust/*.cpp)
if(ACTIVE_YOKE_ROBUST_SOURCES)
  add_library(active_yoke_robust ${ACTIVE_YOKE_ROBUST_SOURCES})
else()
  add_library(active_yoke_robust INTERFACE)
endif()
if(ACTIVE_YOKE_ROBUST_SOURCES)
  target_include_directories(active_yoke_robust PUBLIC ${NLOPT_INCLUDE_DIRS})
  target_link_libraries(active_yoke_robust PUBLIC active_yoke_core ${NLOPT_LIBRARIES})
endif()

install(TARGETS active_yoke_core active_yoke_robust
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
