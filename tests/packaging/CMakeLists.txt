# A downstream project, built by the CTest test `packaging` against an installed cimpc.
cmake_minimum_required(VERSION 3.22)
project(cimpc_packaging LANGUAGES CXX)

# Comma-separated list of optional components to ask for and link: io, suitesparse, mujoco.
set(CIMPC_PACKAGING_COMPONENTS "" CACHE STRING "cimpc components to request, comma-separated")
string(REPLACE "," ";" components "${CIMPC_PACKAGING_COMPONENTS}")

find_package(cimpc 0.1 CONFIG REQUIRED COMPONENTS ${components})

add_executable(cimpc_packaging_app main.cpp)
target_link_libraries(cimpc_packaging_app PRIVATE cimpc::cimpc)
foreach(component IN LISTS components)
  target_link_libraries(cimpc_packaging_app PRIVATE cimpc::${component})
  string(TOUPPER "${component}" upper)
  target_compile_definitions(cimpc_packaging_app PRIVATE CIMPC_PACKAGING_WITH_${upper}=1)
endforeach()

message(STATUS "cimpc ${cimpc_VERSION} found in ${cimpc_DIR}; components: ${components}")
