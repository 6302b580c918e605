# FindMuJoCo
# ----------
# Finds MuJoCo (Debian libmujoco-dev 2.2.2: /usr/include/mujoco/mujoco.h, libmujoco.so).
# The package config MuJoCo ships pulls in OpenGL, which cimpc never needs, so look for the
# header and library directly.
#
# Result: imported target MuJoCo::MuJoCo, and MuJoCo_FOUND, MuJoCo_VERSION,
# MuJoCo_INCLUDE_DIR, MuJoCo_LIBRARY.

include(FindPackageHandleStandardArgs)

find_path(MuJoCo_INCLUDE_DIR NAMES mujoco/mujoco.h)
find_library(MuJoCo_LIBRARY NAMES mujoco)

set(MuJoCo_VERSION "")
if(MuJoCo_INCLUDE_DIR AND EXISTS "${MuJoCo_INCLUDE_DIR}/mujoco/mujoco.h")
  # mjVERSION_HEADER is major*100 + minor*10 + patch in 2.x (222 for 2.2.2).
  file(STRINGS "${MuJoCo_INCLUDE_DIR}/mujoco/mujoco.h" _mujoco_version_line
       REGEX "^#define mjVERSION_HEADER +[0-9]+")
  if(_mujoco_version_line MATCHES "mjVERSION_HEADER +([0-9]+)")
    math(EXPR _mj_major "${CMAKE_MATCH_1} / 100")
    math(EXPR _mj_minor "(${CMAKE_MATCH_1} / 10) % 10")
    math(EXPR _mj_patch "${CMAKE_MATCH_1} % 10")
    set(MuJoCo_VERSION "${_mj_major}.${_mj_minor}.${_mj_patch}")
  endif()
endif()

find_package_handle_standard_args(MuJoCo
  REQUIRED_VARS MuJoCo_LIBRARY MuJoCo_INCLUDE_DIR
  VERSION_VAR MuJoCo_VERSION)

if(MuJoCo_FOUND AND NOT TARGET MuJoCo::MuJoCo)
  add_library(MuJoCo::MuJoCo UNKNOWN IMPORTED)
  set_target_properties(MuJoCo::MuJoCo PROPERTIES
    IMPORTED_LOCATION "${MuJoCo_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${MuJoCo_INCLUDE_DIR}")
endif()

mark_as_advanced(MuJoCo_INCLUDE_DIR MuJoCo_LIBRARY)
