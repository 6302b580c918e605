# The cimpc Python module (docs/python.md): the extension _cimpc (pybind11) and the package
# around it, laid out as an importable package in the build tree (build/python/cimpc):
#   PYTHONPATH=build/python python3 -c "import cimpc"
# and installed by `cmake --install` into CIMPC_INSTALL_PYTHONDIR.
set(cimpc_python_dir "${PROJECT_BINARY_DIR}/python")
set(cimpc_python_package "${cimpc_python_dir}/cimpc")

# NO_EXTRAS: no link-time optimization or stripping (a 3x longer link for a few percent)
pybind11_add_module(cimpc_python MODULE NO_EXTRAS
  src/module.cpp src/dynamics.cpp src/optimizer.cpp src/walker.cpp)
set_target_properties(cimpc_python PROPERTIES
  OUTPUT_NAME _cimpc
  LIBRARY_OUTPUT_DIRECTORY "${cimpc_python_package}")
find_package(Threads REQUIRED)
target_link_libraries(cimpc_python PRIVATE cimpc::cimpc cimpc::io Threads::Threads)
if(TARGET cimpc::mujoco)
  target_link_libraries(cimpc_python PRIVATE cimpc::mujoco)
endif()
# the experiment runner's protocols live with the cimpc-experiments program
target_include_directories(cimpc_python PRIVATE "${PROJECT_SOURCE_DIR}/examples/experiments")
target_compile_definitions(cimpc_python PRIVATE
  CIMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CIMPC_ACHILLES_URDF="${PROJECT_SOURCE_DIR}/examples/achilles/achilles.urdf"
  CIMPC_ACHILLES_DIR="${PROJECT_SOURCE_DIR}/examples/achilles")
cimpc_set_warnings(cimpc_python)
# GCC 12 reports a false -Wmaybe-uninitialized in pybind11's Eigen caster for fixed-size
# matrices (pybind11/eigen/matrix.h: value = Type(rows, cols)): not ours to fix
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(cimpc_python PRIVATE -Wno-maybe-uninitialized)
endif()

# The package's Python files and the model data, copied next to the extension.
set(cimpc_python_sources cimpc/__init__.py)
set(cimpc_python_data achilles.urdf achilles.yaml walker.yaml paper.yaml estimator.yaml long_horizon.yaml)
set(cimpc_python_copies "")
foreach(file IN LISTS cimpc_python_sources)
  add_custom_command(OUTPUT "${cimpc_python_dir}/${file}"
    COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${CMAKE_CURRENT_SOURCE_DIR}/${file}" "${cimpc_python_dir}/${file}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${file}" VERBATIM)
  list(APPEND cimpc_python_copies "${cimpc_python_dir}/${file}")
endforeach()
foreach(file IN LISTS cimpc_python_data)
  set(src "${PROJECT_SOURCE_DIR}/examples/achilles/${file}")
  set(dst "${cimpc_python_package}/data/achilles/${file}")
  add_custom_command(OUTPUT "${dst}" COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${src}" "${dst}"
    DEPENDS "${src}" VERBATIM)
  list(APPEND cimpc_python_copies "${dst}")
endforeach()
add_custom_target(cimpc_python_files ALL DEPENDS ${cimpc_python_copies})
add_dependencies(cimpc_python cimpc_python_files)

if(CIMPC_INSTALL)
  install(TARGETS cimpc_python LIBRARY DESTINATION "${CIMPC_INSTALL_PYTHONDIR}/cimpc" COMPONENT python)
  install(FILES ${cimpc_python_sources} DESTINATION "${CIMPC_INSTALL_PYTHONDIR}/cimpc" COMPONENT python)
  list(TRANSFORM cimpc_python_data PREPEND "${PROJECT_SOURCE_DIR}/examples/achilles/")
  install(FILES ${cimpc_python_data} DESTINATION "${CIMPC_INSTALL_PYTHONDIR}/cimpc/data/achilles" COMPONENT python)
endif()
