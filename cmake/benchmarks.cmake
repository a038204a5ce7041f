# Google Benchmark programs: built with the package, run by hand or by scripts/run_benchmarks.sh
# (see docs/performance.md).
# (find_package(benchmark QUIET) is in CMakeLists.txt, once.)
if(benchmark_FOUND)
  foreach(bench_name bench_analysis bench_safe_impedance)
    add_executable(${bench_name} ${PROJECT_SOURCE_DIR}/test/benchmark/${bench_name}.cpp)
    target_link_libraries(${bench_name} active_yoke_robust active_yoke_scenario benchmark::benchmark)
    target_compile_definitions(${bench_name} PRIVATE ACTIVE_YOKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
# The identification's cost (issue 19, docs/performance.md).
if(benchmark_FOUND)
  add_executable(bench_identify ${PROJECT_SOURCE_DIR}/test/benchmark/bench_identify.cpp)
  # with the verdict (issue 19 item "the verdict's cost"): the box re-checks of src/tools/yoke_identify_verdict.cpp
  target_sources(bench_identify PRIVATE ${PROJECT_SOURCE_DIR}/src/tools/yoke_identify_verdict.cpp)
  target_link_libraries(bench_identify active_yoke_identify_sim active_yoke_robust active_yoke_scenario
                        active_yoke_plant_overlay benchmark::benchmark ${YAML_CPP_LIBRARIES})
  target_include_directories(bench_identify PRIVATE ${YAML_CPP_INCLUDE_DIR})
  target_compile_definitions(bench_identify PRIVATE ACTIVE_YOKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
