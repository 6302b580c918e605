# cimpc-experiments: the paper's evaluation as batch experiments (docs/experiments.md).
add_executable(cimpc-experiments main.cpp)
target_link_libraries(cimpc-experiments PRIVATE cimpc::cimpc cimpc::io)
find_package(Threads REQUIRED)
target_link_libraries(cimpc-experiments PRIVATE Threads::Threads)
if(TARGET CLI11::CLI11)
  target_link_libraries(cimpc-experiments PRIVATE CLI11::CLI11)
else()
  message(FATAL_ERROR "cimpc-experiments needs CLI11 (Debian package libcli11-dev)")
endif()
target_compile_definitions(cimpc-experiments PRIVATE
  CIMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CIMPC_ACHILLES_URDF="${PROJECT_SOURCE_DIR}/examples/achilles/achilles.urdf"
  CIMPC_ACHILLES_DIR="${PROJECT_SOURCE_DIR}/examples/achilles")
# --simulator mujoco, when MuJoCo was found
if(TARGET cimpc::mujoco)
  target_link_libraries(cimpc-experiments PRIVATE cimpc::mujoco)
endif()
if(COMMAND cimpc_set_warnings)
  cimpc_set_warnings(cimpc-experiments)
endif()
