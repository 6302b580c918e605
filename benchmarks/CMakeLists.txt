# Every benchmarks/<name>_bench.cpp becomes cimpc_bench_<name>. Numbers are only meaningful
# from a Release build (see benchmarks/README.md).

file(GLOB cimpc_bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
list(SORT cimpc_bench_sources)
if(NOT cimpc_bench_sources)
  return()
endif()

find_package(benchmark REQUIRED)

if(NOT CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT CMAKE_CONFIGURATION_TYPES)
  message(STATUS "cimpc: benchmarks built in a '${CMAKE_BUILD_TYPE}' build; "
                 "measure only from a Release build directory")
endif()

foreach(source IN LISTS cimpc_bench_sources)
  get_filename_component(name "${source}" NAME_WE)
  string(REGEX REPLACE "_bench$" "" name "${name}")
  set(target cimpc_bench_${name})
  add_executable(${target} "${source}")
  target_link_libraries(${target} PRIVATE benchmark::benchmark)
  cimpc_link_all(${target})
  cimpc_link_mujoco(${target})
  # benchmarks/ for fixture.hpp, tests/ for test_utils/ shared with the tests.
  target_include_directories(${target} PRIVATE
    "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/tests")
  target_compile_definitions(${target} PRIVATE CIMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  cimpc_set_warnings(${target})
endforeach()
