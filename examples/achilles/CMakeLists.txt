# achilles_walk: the Achilles humanoid in closed loop in the built-in simulator.
add_executable(achilles_walk walk.cpp)
target_link_libraries(achilles_walk PRIVATE cimpc::cimpc cimpc::io)
if(TARGET CLI11::CLI11)
  target_link_libraries(achilles_walk PRIVATE CLI11::CLI11)
else()
  message(FATAL_ERROR "achilles_walk needs CLI11 (Debian package libcli11-dev)")
endif()
target_compile_definitions(achilles_walk PRIVATE
  # holds achilles.yaml (the robot description, naming achilles.urdf), walker.yaml (cimpc's
  # settings) and paper.yaml (the paper's)
  CIMPC_ACHILLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  # the page bundle (three.js, uPlot, the page) that report.html inlines (tools/report/build.sh, run by
  # scripts/setup.sh); may be missing when node/npm are not installed
  CIMPC_REPORT_JS="${PROJECT_SOURCE_DIR}/tools/report/dist/cimpc-report.js")
# --simulator mujoco, when MuJoCo was found
if(TARGET cimpc::mujoco)
  target_link_libraries(achilles_walk PRIVATE cimpc::mujoco)
endif()
if(COMMAND cimpc_set_warnings)
  cimpc_set_warnings(achilles_walk)
endif()
if(CIMPC_BUILD_TESTS)
  # bad input: named errors, exit 1, the output folder untouched (tests/cli)
  add_test(NAME achilles_walk_bad_inputs
           COMMAND bash "${PROJECT_SOURCE_DIR}/tests/cli/achilles_walk_bad_inputs.sh" $<TARGET_FILE:achilles_walk>)
  # scaled copies of Achilles and the second example biped walk with their own descriptions
  add_test(NAME other_bipeds
           COMMAND bash "${PROJECT_SOURCE_DIR}/tests/cli/other_bipeds.sh" $<TARGET_FILE:achilles_walk>)
  set_tests_properties(other_bipeds PROPERTIES TIMEOUT 600)
endif()
