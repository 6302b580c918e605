# cimpc-trajopt: solves a trajectory-optimization problem described by a YAML file.
add_executable(cimpc-trajopt main.cpp)
target_link_libraries(cimpc-trajopt PRIVATE cimpc::cimpc cimpc::io)
if(TARGET CLI11::CLI11)
  target_link_libraries(cimpc-trajopt PRIVATE CLI11::CLI11)
else()
  message(FATAL_ERROR "cimpc-trajopt needs CLI11 (Debian package libcli11-dev)")
endif()
# the page bundle that report.html inlines (tools/report/build.sh, run by scripts/setup.sh)
target_compile_definitions(cimpc-trajopt PRIVATE
  CIMPC_REPORT_JS="${PROJECT_SOURCE_DIR}/tools/report/dist/cimpc-report.js")
if(COMMAND cimpc_set_warnings)
  cimpc_set_warnings(cimpc-trajopt)
endif()
if(CIMPC_BUILD_TESTS)
  # exit codes 0 / 1 / 2 / 3 and the best iterate written on a solver stop (tests/cli)
  add_test(NAME trajopt_exit_status
           COMMAND bash "${PROJECT_SOURCE_DIR}/tests/cli/trajopt_exit_status.sh" $<TARGET_FILE:cimpc-trajopt>)
endif()
