# Every folder tests/<module>/ holding *_test.cpp files becomes one executable
# cimpc_test_<module> and one CTest test <module>. New folders and files are picked up on the
# next build (CONFIGURE_DEPENDS), with no edit here.
#
# Optional parts (MuJoCo, a browser, ...): a test case that needs one is tagged [optional] and
# starts with CIMPC_REQUIRE_OPTIONAL (tests/test_utils/optional.hpp). A module with such cases
# gets two CTest tests:
#   <module>           the cases without the tag (Catch2 spec ~[optional]);
#   <module>_optional  the tagged cases ([optional]), reported by CTest as "Skipped" when a part
#                      is missing.
# CTest semantics (cmCTestRunTest::EndTest): a matching SKIP_REGULAR_EXPRESSION wins over a
# non-zero exit code and over FAIL_REGULAR_EXPRESSION (only a crash or a timeout still fails). A
# plain "CIMPC-TEST-SKIPPED" would therefore turn a failure of any other case in the same run
# into a skip. The skip expression below also needs the closing summary of Catch2's console
# reporter (the default) for a run without a failed test case ("All tests passed", or "test
# cases: N | N passed" when nothing asserted), so a failure elsewhere in <module>_optional stays
# a failure. Within one case, the macro comes first,
# before any check (one or more in a row), so a skipped case has checked nothing a skip could
# hide. CIMPC_REQUIRE_OPTIONAL=1 in the environment (CI) turns every skip into a failure.
# Every plain <module> test fails when the marker appears: an untagged case cannot skip.
# Catch2 2.13 exits 0 when a test spec matches no test case ("No test cases matched"); with
# -w NoTests it exits 2. Both filtered runs pass -w NoTests, so an empty selection fails, and a
# module whose cases are all optional gets no plain <module> test.

find_package(Catch2 2 REQUIRED)

# The Catch2 main is compiled once and shared: it is the slowest translation unit to build.
add_library(cimpc_catch_main STATIC main.cpp)
target_link_libraries(cimpc_catch_main PUBLIC Catch2::Catch2)
target_compile_features(cimpc_catch_main PUBLIC cxx_std_20)
cimpc_set_warnings(cimpc_catch_main)

set(cimpc_test_timeout 600 CACHE STRING "CTest timeout of each test executable, in seconds")

# Folders that are not test modules.
set(cimpc_test_excluded_dirs packaging test_utils layers)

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
    # Tests guard hot paths with Eigen::internal::set_is_malloc_allowed(false).
    EIGEN_RUNTIME_NO_MALLOC)
  cimpc_set_warnings(${target})
  # The files of a module instantiate the same templates (TrajectoryOptimizer, the simulator,
  # the closed loop); compiled as one unit they are instantiated once: the tests build in a third
  # less time (docs/building.md). Helpers local to a test file must then have distinct names.
  if(CIMPC_UNITY_BUILD_TESTS)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()

  # Test cases (lines opening a Catch2 test macro) and tag strings holding [optional] (a string
  # literal opening with the tag or with tags before it, on the macro's line or the next).
  set(case_count 0)
  set(optional_count 0)
  foreach(source IN LISTS module_sources)
    file(STRINGS "${source}" lines REGEX "^[ \t]*[A-Z_]*(TEST_CASE|SCENARIO)[A-Z_]*[ \t]*\\(")
    list(LENGTH lines n)
    math(EXPR case_count "${case_count} + ${n}")
    file(STRINGS "${source}" lines REGEX "\"(\\[[^\"]*)?\\[optional\\]")
    list(LENGTH lines n)
    math(EXPR optional_count "${optional_count} + ${n}")
  endforeach()

  set(skip_marker "CIMPC-TEST-SKIPPED")
  if(optional_count EQUAL 0)
    add_test(NAME ${module} COMMAND ${target})
    set(module_tests ${module})
  else()
    set(module_tests "")
    if(case_count GREATER optional_count)
      add_test(NAME ${module} COMMAND ${target} "~[optional]" -w NoTests)
      list(APPEND module_tests ${module})
    endif()
    add_test(NAME ${module}_optional COMMAND ${target} "[optional]" -w NoTests)
    set_tests_properties(${module}_optional PROPERTIES
      TIMEOUT ${cimpc_test_timeout}
      SKIP_REGULAR_EXPRESSION
        "${skip_marker}: .*(All tests passed|test cases: [0-9]+ \\| [0-9]+ passed\n)")
  endif()
  if(module_tests)
    set_tests_properties(${module_tests} PROPERTIES
      TIMEOUT ${cimpc_test_timeout}
      FAIL_REGULAR_EXPRESSION "${skip_marker}")
  endif()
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
  if(TARGET cimpc_mujoco)
    list(APPEND cimpc_packaging_components mujoco)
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
      "-DCIMPC_PYTHON_EXECUTABLE=$<$<BOOL:${CIMPC_BUILD_PYTHON}>:${Python_EXECUTABLE}>"
      "-DCIMPC_PYTHON_INSTALLDIR=${CIMPC_INSTALL_PYTHONDIR}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/packaging/run_packaging_test.cmake")
  set_tests_properties(packaging PROPERTIES TIMEOUT ${cimpc_test_timeout})
endif()

# The static figures' script (tools/plots/plot_run.py) and its unittest; exit 77 is a skip
# (Debian's python3 with matplotlib missing).
add_test(NAME plots COMMAND bash "${PROJECT_SOURCE_DIR}/tools/plots/run_tests.sh")
set_tests_properties(plots PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${cimpc_test_timeout})

# The tuning program (tools/tuning/tune.py) and its unittest, with a fake runner; exit 77 is a
# skip (Debian's python3 with Optuna missing).
add_test(NAME tuning COMMAND bash "${PROJECT_SOURCE_DIR}/tools/tuning/run_tests.sh")
set_tests_properties(tuning PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${cimpc_test_timeout})

# The layers of include/cimpc (docs/building.md#layers): which layer may include which; the
# self-test checks that the check finds planted violations.
add_test(NAME layers COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.sh")
add_test(NAME layers_self_test COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.sh" --self-test)

# Every reference in code and docs resolves inside the repository (docs/building.md#references):
# docs/<page>.md#anchor paths, Markdown links, no section numbers of notes a clone does not have.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME references COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/references/check_references.py" "${PROJECT_SOURCE_DIR}")
  add_test(NAME references_self_test COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/references/check_references.py" --self-test)
else()
  # no silent pass: without an interpreter the check fails and says why
  add_test(NAME references COMMAND sh -c "echo 'references: python3 is needed (scripts/setup.sh installs it)'; exit 1")
endif()

# The Python module (bindings/python, docs/python.md): pytest runs tests/python against the
# C++ results of cimpc_python_reference, and the examples of examples/python in quick mode.
if(CIMPC_BUILD_PYTHON)
  add_executable(cimpc_python_reference python/reference.cpp)
  target_link_libraries(cimpc_python_reference PRIVATE cimpc::cimpc cimpc::io)
  cimpc_set_warnings(cimpc_python_reference)
  set(cimpc_python_env
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "CIMPC_PYTHON_REFERENCE=$<TARGET_FILE:cimpc_python_reference>"
    "CIMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "CIMPC_ACHILLES_WALK=$<$<TARGET_EXISTS:achilles_walk>:$<TARGET_FILE:achilles_walk>>"
    "CIMPC_EXPERIMENTS=$<$<TARGET_EXISTS:cimpc-experiments>:$<TARGET_FILE:cimpc-experiments>>"
    # one BLAS thread: the tests time nothing, and two cores are shared with the other tests
    "OPENBLAS_NUM_THREADS=1")
  add_test(NAME python
           COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/python")
  set_tests_properties(python PROPERTIES ENVIRONMENT "${cimpc_python_env}" TIMEOUT ${cimpc_test_timeout})
  file(GLOB cimpc_python_examples CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/examples/python/*.py")
  foreach(example IN LISTS cimpc_python_examples)
    get_filename_component(name "${example}" NAME_WE)
    add_test(NAME python_example_${name}
             COMMAND "${Python_EXECUTABLE}" "${example}" --quick --out "${CMAKE_CURRENT_BINARY_DIR}/python_examples/${name}")
    set_tests_properties(python_example_${name} PROPERTIES ENVIRONMENT "${cimpc_python_env};MPLBACKEND=Agg"
                         TIMEOUT ${cimpc_test_timeout})
  endforeach()
endif()
