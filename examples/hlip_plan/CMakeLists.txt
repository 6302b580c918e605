# hlip_plan: writes an SVG of one planned HLIP horizon (COM path, footholds, swing-foot heights,
# stance intervals) for a command given on the command line.
add_executable(hlip_plan main.cpp)
target_link_libraries(hlip_plan PRIVATE cimpc::cimpc)
if(TARGET CLI11::CLI11)
  target_link_libraries(hlip_plan PRIVATE CLI11::CLI11)
  target_compile_definitions(hlip_plan PRIVATE CIMPC_HAS_CLI11)
endif()
if(COMMAND cimpc_set_warnings)
  cimpc_set_warnings(hlip_plan)
endif()
