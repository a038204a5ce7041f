# Nodes and nodelets: thin roscpp wrappers around the core.
#  - every src/nodes/*_nodelet.cpp (and src/nodes/common/*.cpp) goes into the nodelet library;
#  - every src/nodes/*_main.cpp becomes a plain node executable named after it (mock_hardware_main.cpp ->
#    mock_hardware) that loads the same nodelet class in-process, so a node and a nodelet run identical code.
file(GLOB ACTIVE_YOKE_NODELET_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/nodes/*_nodelet.cpp ${PROJECT_SOURCE_DIR}/src/nodes/common/*.cpp)
if(ACTIVE_YOKE_NODELET_SOURCES)
  add_library(active_yoke_nodelets ${ACTIVE_YOKE_NODELET_SOURCES})
  target_include_directories(active_yoke_nodelets PUBLIC ${catkin_INCLUDE_DIRS})
  target_link_libraries(active_yoke_nodelets active_yoke_robust active_yoke_core ${catkin_LIBRARIES})
  add_dependencies(active_yoke_nodelets ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
  install(TARGETS active_yoke_nodelets
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endif()

file(GLOB ACTIVE_YOKE_NODE_MAINS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/nodes/*_main.cpp)
foreach(main_src ${ACTIVE_YOKE_NODE_MAINS})
  get_filename_component(main_name ${main_src} NAME_WE)
  string(REGEX REPLACE "_main$" "" node_name ${main_name})
  add_executable(${node_name} ${main_src})
  target_include_directories(${node_name} PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${node_name} active_yoke_nodelets active_yoke_robust active_yoke_core ${catkin_LIBRARIES})
  add_dependencies(${node_name} ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
  install(TARGETS ${node_name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()

catkin_install_python(PROGRAMS
  scripts/plot_csv.py scripts/session_report.py scripts/plot_analysis.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION} OPTIONAL)
