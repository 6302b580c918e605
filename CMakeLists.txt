cmake_minimum_required(VERSION 3.22)

project(cimpc VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only contact-implicit MPC for legged robots")

include(CMakePackageConfigHelpers)
include(CMakeDependentOption)
include(GNUInstallDirs)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")

# Tests, benchmarks and examples are ours to build only when cimpc is the top-level project,
# so an add_subdirectory(cimpc) user gets the library targets and nothing else.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(cimpc_is_top_level ON)
else()
  set(cimpc_is_top_level OFF)
endif()

option(CIMPC_BUILD_TESTS "Build the Catch2 tests" ${cimpc_is_top_level})
option(CIMPC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${cimpc_is_top_level})
option(CIMPC_BUILD_EXAMPLES "Build the examples" ${cimpc_is_top_level})
cmake_dependent_option(CIMPC_TEST_PACKAGING
  "Add the CTest test that installs cimpc and builds tests/packaging against it"
  ${cimpc_is_top_level} "CIMPC_BUILD_TESTS" OFF)
option(CIMPC_WITH_IO "Provide cimpc::io (needs tinyxml2, yaml-cpp and nlohmann_json)" ON)
option(CIMPC_WITH_SUITESPARSE "Provide cimpc::suitesparse (needs CHOLMOD)" ON)
option(CIMPC_WITH_MUJOCO "Use MuJoCo in tests and benchmarks when it is found" ON)
option(CIMPC_REQUIRE_MUJOCO
  "Fail the configure when MuJoCo is not found, instead of skipping its tests (CI sets ON)" OFF)
option(CIMPC_WERROR "Turn warnings into errors on our own targets (CI sets ON)" OFF)
option(CIMPC_SANITIZE "Build our own targets with AddressSanitizer and UBSan" OFF)
option(CIMPC_NATIVE "Compile our own targets with -march=native" OFF)
option(CIMPC_UNITY_BUILD_TESTS
  "Compile each test module as one translation unit (its files share their template instances)" ON)
option(CIMPC_INSTALL "Generate the install rules" ON)
option(CIMPC_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (needs Clang; scripts/fuzz.sh)" OFF)
# CIMPC_BUILD_PYTHON (the Python module, bindings/python): decided after the dependencies below

if(cimpc_is_top_level)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
    message(STATUS "cimpc: no CMAKE_BUILD_TYPE given, using Release")
  endif()
  # Our own targets compile as ISO C++20 (-std=c++20, not gnu++20), so GNU extensions fail here
  # rather than in a user's build with another compiler.
  if(NOT DEFINED CMAKE_CXX_EXTENSIONS)
    set(CMAKE_CXX_EXTENSIONS OFF)
  endif()
  # For clangd and clang-tidy.
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()

# version.hpp is the single place C++ code reads the version from; keep it equal to project().
file(STRINGS "${PROJECT_SOURCE_DIR}/include/cimpc/version.hpp" cimpc_version_lines
     REGEX "^#define CIMPC_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(part MAJOR MINOR PATCH)
  string(REGEX MATCH "CIMPC_VERSION_${part} ([0-9]+)" _ "${cimpc_version_lines}")
  set(cimpc_header_${part} "${CMAKE_MATCH_1}")
endforeach()
set(cimpc_header_version "${cimpc_header_MAJOR}.${cimpc_header_MINOR}.${cimpc_header_PATCH}")
if(NOT cimpc_header_version VERSION_EQUAL PROJECT_VERSION)
  message(FATAL_ERROR "include/cimpc/version.hpp says ${cimpc_header_version}, "
                      "CMakeLists.txt says ${PROJECT_VERSION}")
endif()

# ---------------------------------------------------------------------------------------------
# Dependencies: system packages only, nothing downloaded at configure time.
find_package(Eigen3 3.4 CONFIG REQUIRED)

if(CIMPC_WITH_IO)
  find_package(tinyxml2 CONFIG REQUIRED)
  find_package(yaml-cpp CONFIG REQUIRED)
  find_package(nlohmann_json 3.10 CONFIG REQUIRED)
  # yaml-cpp 0.7 (Debian 12) exports `yaml-cpp`; 0.8 adds the namespaced name.
  if(TARGET yaml-cpp::yaml-cpp)
    set(cimpc_yaml_target yaml-cpp::yaml-cpp)
  else()
    set(cimpc_yaml_target yaml-cpp)
  endif()
endif()

if(CIMPC_WITH_SUITESPARSE)
  find_package(CHOLMOD REQUIRED)
endif()

if(CIMPC_REQUIRE_MUJOCO)
  if(NOT CIMPC_WITH_MUJOCO)
    message(FATAL_ERROR "CIMPC_REQUIRE_MUJOCO=ON contradicts CIMPC_WITH_MUJOCO=OFF")
  endif()
  find_package(MuJoCo REQUIRED)
elseif(CIMPC_WITH_MUJOCO)
  # Without MuJoCo there is no cimpc::mujoco, --simulator mujoco says so, and the tests that
  # need it show as skipped (*_optional).
  find_package(MuJoCo)
endif()

# The Python module needs pybind11, the Python headers and NumPy (Debian: pybind11-dev,
# python3-dev, python3-numpy). Unset, CIMPC_BUILD_PYTHON is ON when all three are found; ON
# makes them required. The interpreter is FindPython's (choose one with -DPython_EXECUTABLE=).
set(cimpc_python_found OFF)
if(cimpc_is_top_level AND CIMPC_WITH_IO AND (NOT DEFINED CIMPC_BUILD_PYTHON OR CIMPC_BUILD_PYTHON))
  find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG)
    execute_process(COMMAND "${Python_EXECUTABLE}" -c "import numpy"
                    RESULT_VARIABLE cimpc_numpy_status OUTPUT_QUIET ERROR_QUIET)
    if(pybind11_FOUND AND cimpc_numpy_status EQUAL 0)
      set(cimpc_python_found ON)
    endif()
  endif()
  if(NOT cimpc_python_found)
    string(CONCAT cimpc_python_missing "Python '${Python_EXECUTABLE}' with headers: ${Python_FOUND}, "
           "pybind11: ${pybind11_FOUND}, numpy import status: ${cimpc_numpy_status}")
  endif()
endif()
if(NOT DEFINED CIMPC_BUILD_PYTHON AND NOT cimpc_python_found AND cimpc_is_top_level)
  message(STATUS "cimpc: no Python module (${cimpc_python_missing})")
endif()
option(CIMPC_BUILD_PYTHON "Build the Python module (pybind11; docs/python.md)" ${cimpc_python_found})
if(CIMPC_BUILD_PYTHON AND NOT cimpc_python_found)
  if(NOT CIMPC_WITH_IO)
    message(FATAL_ERROR "CIMPC_BUILD_PYTHON=ON needs CIMPC_WITH_IO=ON")
  endif()
  message(FATAL_ERROR "CIMPC_BUILD_PYTHON=ON, but ${cimpc_python_missing} "
                      "(Debian: apt-get install pybind11-dev python3-dev python3-numpy)")
endif()
if(CIMPC_BUILD_PYTHON)
  # Where `cmake --install` puts the package: the interpreter's site-packages when it lies under
  # the install prefix (Debian: lib/python3.11/dist-packages under /usr/local), else the
  # prefix's lib/pythonX.Y/site-packages (then add it to PYTHONPATH).
  execute_process(COMMAND "${Python_EXECUTABLE}" -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE cimpc_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(cimpc_default_pythondir "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages")
  string(FIND "${cimpc_platlib}" "${CMAKE_INSTALL_PREFIX}/" cimpc_platlib_at)
  if(cimpc_platlib_at EQUAL 0)
    file(RELATIVE_PATH cimpc_default_pythondir "${CMAKE_INSTALL_PREFIX}" "${cimpc_platlib}")
  endif()
  set(CIMPC_INSTALL_PYTHONDIR "${cimpc_default_pythondir}"
      CACHE STRING "Where the cimpc Python package is installed, relative to the prefix")
endif()

# ---------------------------------------------------------------------------------------------
# Library targets. All INTERFACE: the library is header-only.
add_library(cimpc INTERFACE)
add_library(cimpc::cimpc ALIAS cimpc)
target_compile_features(cimpc INTERFACE cxx_std_20)
target_include_directories(cimpc INTERFACE
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(cimpc INTERFACE Eigen3::Eigen)

if(CIMPC_WITH_IO)
  add_library(cimpc_io INTERFACE)
  add_library(cimpc::io ALIAS cimpc_io)
  set_target_properties(cimpc_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(cimpc_io INTERFACE cimpc tinyxml2::tinyxml2 ${cimpc_yaml_target}
                        nlohmann_json::nlohmann_json)
endif()

if(CIMPC_WITH_SUITESPARSE)
  add_library(cimpc_suitesparse INTERFACE)
  add_library(cimpc::suitesparse ALIAS cimpc_suitesparse)
  set_target_properties(cimpc_suitesparse PROPERTIES EXPORT_NAME suitesparse)
  target_link_libraries(cimpc_suitesparse INTERFACE cimpc CHOLMOD::CHOLMOD)
endif()

# MuJoCo as a second simulator (cimpc/sim/mujoco_simulator.hpp); defines CIMPC_HAS_MUJOCO.
if(TARGET MuJoCo::MuJoCo)
  add_library(cimpc_mujoco INTERFACE)
  add_library(cimpc::mujoco ALIAS cimpc_mujoco)
  set_target_properties(cimpc_mujoco PROPERTIES EXPORT_NAME mujoco)
  target_link_libraries(cimpc_mujoco INTERFACE cimpc MuJoCo::MuJoCo)
  target_compile_definitions(cimpc_mujoco INTERFACE CIMPC_HAS_MUJOCO=1)
endif()

# ---------------------------------------------------------------------------------------------
# Flags for our own tests, benchmarks and examples; never put on the interface targets.
function(cimpc_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  # GCC 12 flags the free() inside Eigen's aligned_free as a use after free when enough of a
  # test is inlined into one unit (GCC bug 104075 family): a false positive, not ours to fix
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
    target_compile_options(${target} PRIVATE -Wno-use-after-free)
  endif()
  if(CIMPC_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(CIMPC_SANITIZE)
    set(_san -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_compile_options(${target} PRIVATE ${_san})
    target_link_options(${target} PRIVATE ${_san})
    # GCC 12's flow analysis misfires on sanitizer-instrumented libstdc++ code (std::function
    # inside std::regex in Catch2's main): a false -Wmaybe-uninitialized, not ours to fix
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    endif()
  endif()
  if(CIMPC_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
    # GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 kernels
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    endif()
  endif()
endfunction()

if(CIMPC_BUILD_TESTS OR CIMPC_BUILD_BENCHMARKS OR CIMPC_BUILD_EXAMPLES)
  # Links cimpc::mujoco (MuJoCo plus CIMPC_HAS_MUJOCO) into an own target, when MuJoCo was found.
  function(cimpc_link_mujoco target)
    if(TARGET cimpc::mujoco)
      target_link_libraries(${target} PRIVATE cimpc::mujoco)
    endif()
  endfunction()
  # Links every cimpc target this configuration provides.
  function(cimpc_link_all target)
    target_link_libraries(${target} PRIVATE cimpc::cimpc)
    if(TARGET cimpc::io)
      target_link_libraries(${target} PRIVATE cimpc::io)
    endif()
    if(TARGET cimpc::suitesparse)
      target_link_libraries(${target} PRIVATE cimpc::suitesparse)
    endif()
  endfunction()
endif()

if(CIMPC_BUILD_PYTHON)
  add_subdirectory(bindings/python)
endif()
if(CIMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CIMPC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(CIMPC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(CIMPC_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CIMPC_BUILD_FUZZERS needs Clang (libFuzzer); configure with CXX=clang++")
  endif()
  add_subdirectory(tests/fuzz)
endif()

# ---------------------------------------------------------------------------------------------
# Install: headers, export sets (one per component), package config, version, pkg-config.
if(CIMPC_INSTALL)
  set(CIMPC_INSTALL_CMAKEDIR "${CMAKE_INSTALL_DATADIR}/cimpc/cmake"
      CACHE STRING "Where cimpcConfig.cmake is installed, relative to the prefix")
  set(CIMPC_INSTALL_PKGCONFIGDIR "${CMAKE_INSTALL_DATADIR}/pkgconfig"
      CACHE STRING "Where cimpc.pc is installed, relative to the prefix")

  install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/cimpc"
          DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*.hxx")

  install(TARGETS cimpc EXPORT cimpcTargets)
  install(EXPORT cimpcTargets NAMESPACE cimpc:: DESTINATION "${CIMPC_INSTALL_CMAKEDIR}")
  if(CIMPC_WITH_IO)
    install(TARGETS cimpc_io EXPORT cimpcIoTargets)
    install(EXPORT cimpcIoTargets NAMESPACE cimpc:: DESTINATION "${CIMPC_INSTALL_CMAKEDIR}")
  endif()
  if(CIMPC_WITH_SUITESPARSE)
    install(TARGETS cimpc_suitesparse EXPORT cimpcSuiteSparseTargets)
    install(EXPORT cimpcSuiteSparseTargets NAMESPACE cimpc::
            DESTINATION "${CIMPC_INSTALL_CMAKEDIR}")
    install(FILES "${PROJECT_SOURCE_DIR}/cmake/FindCHOLMOD.cmake"
            DESTINATION "${CIMPC_INSTALL_CMAKEDIR}")
  endif()
  if(TARGET cimpc_mujoco)
    install(TARGETS cimpc_mujoco EXPORT cimpcMujocoTargets)
    install(EXPORT cimpcMujocoTargets NAMESPACE cimpc:: DESTINATION "${CIMPC_INSTALL_CMAKEDIR}")
    install(FILES "${PROJECT_SOURCE_DIR}/cmake/FindMuJoCo.cmake"
            DESTINATION "${CIMPC_INSTALL_CMAKEDIR}")
  endif()

  configure_package_config_file(
    "${PROJECT_SOURCE_DIR}/cmake/cimpcConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/cimpcConfig.cmake"
    INSTALL_DESTINATION "${CIMPC_INSTALL_CMAKEDIR}")
  write_basic_package_version_file(
    "${PROJECT_BINARY_DIR}/cimpcConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion
    ARCH_INDEPENDENT)
  install(FILES "${PROJECT_BINARY_DIR}/cimpcConfig.cmake"
                "${PROJECT_BINARY_DIR}/cimpcConfigVersion.cmake"
          DESTINATION "${CIMPC_INSTALL_CMAKEDIR}")

  # The .pc file finds its prefix from its own location (${pcfiledir}), so an install moved or
  # made with `cmake --install --prefix` still points at its own headers.
  if(IS_ABSOLUTE "${CIMPC_INSTALL_PKGCONFIGDIR}")
    set(cimpc_pc_prefix "${CMAKE_INSTALL_PREFIX}")
  else()
    file(RELATIVE_PATH cimpc_pc_up "/${CIMPC_INSTALL_PKGCONFIGDIR}" "/")
    string(REGEX REPLACE "/$" "" cimpc_pc_up "${cimpc_pc_up}")
    set(cimpc_pc_prefix "\${pcfiledir}/${cimpc_pc_up}")
  endif()
  if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
    set(cimpc_pc_includedir "${CMAKE_INSTALL_INCLUDEDIR}")
  else()
    set(cimpc_pc_includedir "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
  endif()
  configure_file("${PROJECT_SOURCE_DIR}/cmake/cimpc.pc.in" "${PROJECT_BINARY_DIR}/cimpc.pc" @ONLY)
  install(FILES "${PROJECT_BINARY_DIR}/cimpc.pc" DESTINATION "${CIMPC_INSTALL_PKGCONFIGDIR}")
endif()
