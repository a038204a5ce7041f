cmake_minimum_required(VERSION 3.16)
project(active_yoke_downstream_check)
# Built by test/install/install_check.py against an installed active_yoke: finds it the catkin way and links only
# its ROS-free core libraries (the program must not need roscpp).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(catkin REQUIRED COMPONENTS active_yoke)
catkin_package()

# active_yoke_LIBRARIES holds the core, the nodelets and what they link; keep the core.
set(core_libraries ${active_yoke_LIBRARIES})
list(FILTER core_libraries INCLUDE REGEX "libactive_yoke_[a-z_]+\\.(so|a)$")
list(FILTER core_libraries EXCLUDE REGEX "nodelets")
if(NOT core_libraries)
  message(FATAL_ERROR "no active_yoke core library in active_yoke_LIBRARIES: ${active_yoke_LIBRARIES}")
endif()
message(STATUS "active_yoke core libraries: ${core_libraries}")

add_executable(use_core src/use_core.cpp)
target_include_directories(use_core PRIVATE ${active_yoke_INCLUDE_DIRS})
target_link_libraries(use_core ${core_libraries})
install(TARGETS use_core RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
