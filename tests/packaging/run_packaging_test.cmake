# Run by the CTest test `packaging` (see tests/CMakeLists.txt) as `cmake -D... -P`.
# Installs the configured cimpc build tree into a fresh prefix and builds the downstream
# project in this folder against it, the way a user would.

foreach(var CIMPC_BINARY_DIR CIMPC_PACKAGING_SOURCE_DIR CIMPC_PACKAGING_WORK_DIR CIMPC_GENERATOR
            CIMPC_CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_packaging_test.cmake: ${var} is not set")
  endif()
endforeach()
if("${CIMPC_CONFIG}" STREQUAL "")
  set(CIMPC_CONFIG Release)
endif()

function(run_step description)
  message(STATUS "packaging: ${description}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "packaging: '${description}' failed (${result})")
  endif()
endfunction()

set(prefix "${CIMPC_PACKAGING_WORK_DIR}/install")
file(REMOVE_RECURSE "${CIMPC_PACKAGING_WORK_DIR}")
file(MAKE_DIRECTORY "${CIMPC_PACKAGING_WORK_DIR}")

run_step("install cimpc into ${prefix}"
  "${CMAKE_COMMAND}" --install "${CIMPC_BINARY_DIR}" --prefix "${prefix}" --config "${CIMPC_CONFIG}")

# 1. Core target only: find_package(cimpc CONFIG REQUIRED) + cimpc::cimpc.
# 2. With the optional components, when this build provides them.
set(variants core)
if(NOT "${CIMPC_COMPONENTS}" STREQUAL "")
  list(APPEND variants components)
endif()
foreach(variant IN LISTS variants)
  set(build_dir "${CIMPC_PACKAGING_WORK_DIR}/build-${variant}")
  set(extra_args "")
  if(variant STREQUAL "components")
    # Comma-separated: a ';' list does not survive the command line.
    set(extra_args "-DCIMPC_PACKAGING_COMPONENTS=${CIMPC_COMPONENTS}")
  endif()
  run_step("configure downstream (${variant})"
    "${CMAKE_COMMAND}" -S "${CIMPC_PACKAGING_SOURCE_DIR}" -B "${build_dir}"
      -G "${CIMPC_GENERATOR}"
      "-DCMAKE_CXX_COMPILER=${CIMPC_CXX_COMPILER}"
      "-DCMAKE_BUILD_TYPE=${CIMPC_CONFIG}"
      "-DCMAKE_PREFIX_PATH=${prefix}"
      # Only the installed tree may satisfy find_package(cimpc), never the build tree.
      -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
      ${extra_args})
  run_step("build downstream (${variant})"
    "${CMAKE_COMMAND}" --build "${build_dir}" --config "${CIMPC_CONFIG}")
  run_step("run downstream (${variant})" "${build_dir}/cimpc_packaging_app")
endforeach()

# 3. Non-CMake users: compile the same main.cpp with the flags cimpc.pc gives.
if(NOT "${CIMPC_PKG_CONFIG}" STREQUAL "")
  set(ENV{PKG_CONFIG_PATH} "${prefix}/share/pkgconfig")
  execute_process(COMMAND "${CIMPC_PKG_CONFIG}" --cflags cimpc
                  OUTPUT_VARIABLE pc_cflags OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE pc_result)
  if(NOT pc_result EQUAL 0)
    message(FATAL_ERROR "packaging: pkg-config --cflags cimpc failed (${pc_result})")
  endif()
  message(STATUS "packaging: pkg-config --cflags cimpc = ${pc_cflags}")
  execute_process(COMMAND "${CIMPC_PKG_CONFIG}" --variable=includedir cimpc
                  OUTPUT_VARIABLE pc_includedir OUTPUT_STRIP_TRAILING_WHITESPACE)
  file(REAL_PATH "${pc_includedir}" pc_includedir)
  file(REAL_PATH "${prefix}/include" expected_includedir)
  if(NOT pc_includedir STREQUAL expected_includedir)
    message(FATAL_ERROR "packaging: cimpc.pc says includedir=${pc_includedir}, "
                        "expected ${expected_includedir}")
  endif()
  separate_arguments(pc_cflags UNIX_COMMAND "${pc_cflags}")
  run_step("compile downstream main.cpp with pkg-config flags"
    "${CIMPC_CXX_COMPILER}" ${pc_cflags} "${CIMPC_PACKAGING_SOURCE_DIR}/main.cpp"
      -o "${CIMPC_PACKAGING_WORK_DIR}/cimpc_packaging_app_pkgconfig")
  run_step("run downstream (pkg-config)" "${CIMPC_PACKAGING_WORK_DIR}/cimpc_packaging_app_pkgconfig")
else()
  message(STATUS "packaging: pkg-config not found, cimpc.pc not checked")
endif()

# 4. The Python package, when this build has it: imported from the installed site-packages only
#    (python3 -I ignores PYTHONPATH and the user's site), its model data included.
if(NOT "${CIMPC_PYTHON_EXECUTABLE}" STREQUAL "")
  set(site "${prefix}/${CIMPC_PYTHON_INSTALLDIR}")
  if(IS_ABSOLUTE "${CIMPC_PYTHON_INSTALLDIR}")
    message(STATUS "packaging: CIMPC_INSTALL_PYTHONDIR is absolute; the Python package is not checked")
  else()
    run_step("import the installed Python package from ${site}"
      "${CIMPC_PYTHON_EXECUTABLE}" -I -c
      "import sys; sys.path.insert(0, sys.argv[1]); import cimpc, numpy as np; \
assert cimpc.__file__.startswith(sys.argv[1]), cimpc.__file__; \
m = cimpc.load_urdf(cimpc.ACHILLES_URDF); d = cimpc.Data(m); \
tau = cimpc.rnea(m, d, cimpc.neutral(m), np.zeros(m.nv), np.zeros(m.nv)); \
assert tau.shape == (m.nv,) and abs(tau[5]) > 1; print('packaging: import cimpc', cimpc.__version__, 'from', cimpc.__file__)"
      "${site}")
  endif()
endif()

message(STATUS "packaging: all downstream builds passed")
