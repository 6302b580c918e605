# Every folder tests/<module>/ holding *_test.cpp files becomes one executable
# cimpc_test_<module> and one CTest test <module>. New folders and files are picked up on the
# next build (CONFIGURE_DEPENDS), with no edit here.

find_package(Catch2 2 REQUIRED)

# The Catch2 main is compiled once and shared: it is the slowest translation unit to build.
add_library(cimpc_catch_main STATIC main.cpp)
target_link_libraries(cimpc_catch_main PUBLIC Catch2::Catch2)
target_compile_features(cimpc_catch_main PUBLIC cxx_std_20)
cimpc_set_warnings(cimpc_catch_main)

set(cimpc_test_timeout 600 CACHE STRING "CTest timeout of each test executable, in seconds")

# Folders that are not test modules.
set(cimpc_test_excluded_dirs packaging test_utils)

# Glob the test files themselves, so CONFIGURE_DEPENDS sees new files and new folders alike.
file(GLOB cimpc_test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/*_test.cpp")
list(SORT cimpc_test_sources)

set(cimpc_test_modules "")
foreach(source IN LISTS cimpc_test_sources)
  get_filename_component(dir "${source}" DIRECTORY)
  get_filename_component(module "${dir}" NAME)
  if(NOT module IN_LIST cimpc_test_excluded_dirs AND NOT module IN_LIST cimpc_test_modules)
    list(APPEND cimpc_test_modules ${module})
  endif()
endforeach()

foreach(module IN LISTS cimpc_test_modules)
  set(module_sources "${cimpc_test_sources}")
  list(FILTER module_sources INCLUDE REGEX "/${module}/[^/]*_test\\.cpp$")
  set(target cimpc_test_${module})
  add_executable(${target} ${module_sources})
  target_link_libraries(${target} PRIVATE cimpc_catch_main)
  cimpc_link_all(${target})
  cimpc_link_mujoco(${target})
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${target} PRIVATE
    CIMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CIMPC_SHARED_MODELS_DIR="${cimpc_shared_models_dir}"
    # Tests guard hot paths with Eigen::internal::set_is_malloc_allowed(false).
    EIGEN_RUNTIME_NO_MALLOC)
  cimpc_set_warnings(${target})
  # The files of a module instantiate the same templates (TrajectoryOptimizer, the simulator,
  # the closed loop); compiled as one unit they are instantiated once: the tests build in a third
  # less time (docs/building.md). Helpers local to a test file must then have distinct names.
  if(CIMPC_UNITY_BUILD_TESTS)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()

  add_test(NAME ${module} COMMAND ${target})
  set_tests_properties(${module} PROPERTIES TIMEOUT ${cimpc_test_timeout})
endforeach()

list(LENGTH cimpc_test_modules cimpc_test_module_count)
message(STATUS "cimpc: ${cimpc_test_module_count} test modules: ${cimpc_test_modules}")

# Installs cimpc into a prefix under the build tree, then configures, builds and runs the small
# downstream project tests/packaging against it: with cimpc::cimpc only, then with the io and
# suitesparse components, and once more by hand with the flags of cimpc.pc.
if(CIMPC_TEST_PACKAGING)
  find_program(CIMPC_PKG_CONFIG_EXECUTABLE NAMES pkg-config pkgconf)
  set(cimpc_packaging_components "")
  if(CIMPC_WITH_IO)
    list(APPEND cimpc_packaging_components io)
  endif()
  if(CIMPC_WITH_SUITESPARSE)
    list(APPEND cimpc_packaging_components suitesparse)
  endif()
  string(REPLACE ";" "," cimpc_packaging_components "${cimpc_packaging_components}")
  add_test(NAME packaging
    COMMAND "${CMAKE_COMMAND}"
      "-DCIMPC_BINARY_DIR=${PROJECT_BINARY_DIR}"
      "-DCIMPC_PACKAGING_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/packaging"
      "-DCIMPC_PACKAGING_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/packaging"
      "-DCIMPC_GENERATOR=${CMAKE_GENERATOR}"
      "-DCIMPC_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
      "-DCIMPC_CONFIG=$<CONFIG>"
      "-DCIMPC_COMPONENTS=${cimpc_packaging_components}"
      "-DCIMPC_PKG_CONFIG=${CIMPC_PKG_CONFIG_EXECUTABLE}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/packaging/run_packaging_test.cmake")
  set_tests_properties(packaging PROPERTIES TIMEOUT ${cimpc_test_timeout})
endif()
