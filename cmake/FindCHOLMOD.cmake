# FindCHOLMOD
# -----------
# Finds CHOLMOD from SuiteSparse. SuiteSparse 5.x (Debian 12) ships no package config, so this
# module looks for the header and libraries directly; SuiteSparse >= 7 configs are used if present.
#
# Result: imported target CHOLMOD::CHOLMOD, and CHOLMOD_FOUND, CHOLMOD_VERSION,
# CHOLMOD_INCLUDE_DIR, CHOLMOD_LIBRARY, SUITESPARSE_CONFIG_LIBRARY.

include(FindPackageHandleStandardArgs)

# SuiteSparse >= 7 installs CHOLMODConfig.cmake with target SuiteSparse::CHOLMOD.
find_package(CHOLMOD CONFIG QUIET)
if(CHOLMOD_FOUND AND TARGET SuiteSparse::CHOLMOD)
  if(NOT TARGET CHOLMOD::CHOLMOD)
    add_library(CHOLMOD::CHOLMOD INTERFACE IMPORTED)
    set_target_properties(CHOLMOD::CHOLMOD PROPERTIES
      INTERFACE_LINK_LIBRARIES SuiteSparse::CHOLMOD)
  endif()
  find_package_handle_standard_args(CHOLMOD CONFIG_MODE)
  return()
endif()

find_path(CHOLMOD_INCLUDE_DIR NAMES cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY NAMES cholmod)
find_library(SUITESPARSE_CONFIG_LIBRARY NAMES suitesparseconfig)

# The version macros live in cholmod_core.h in 5.x and in cholmod.h from 7.x on.
set(CHOLMOD_VERSION "")
foreach(header cholmod_core.h cholmod.h)
  if(CHOLMOD_INCLUDE_DIR AND EXISTS "${CHOLMOD_INCLUDE_DIR}/${header}" AND NOT CHOLMOD_VERSION)
    file(STRINGS "${CHOLMOD_INCLUDE_DIR}/${header}" _cholmod_version_lines
         REGEX "^#define CHOLMOD_(MAIN|SUB|SUBSUB)_VERSION +[0-9]+")
    if(_cholmod_version_lines)
      foreach(part MAIN SUB SUBSUB)
        string(REGEX MATCH "CHOLMOD_${part}_VERSION +([0-9]+)" _ "${_cholmod_version_lines}")
        set(_cholmod_${part} "${CMAKE_MATCH_1}")
      endforeach()
      set(CHOLMOD_VERSION "${_cholmod_MAIN}.${_cholmod_SUB}.${_cholmod_SUBSUB}")
    endif()
  endif()
endforeach()

find_package_handle_standard_args(CHOLMOD
  REQUIRED_VARS CHOLMOD_LIBRARY CHOLMOD_INCLUDE_DIR
  VERSION_VAR CHOLMOD_VERSION)

if(CHOLMOD_FOUND AND NOT TARGET CHOLMOD::CHOLMOD)
  add_library(CHOLMOD::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(CHOLMOD::CHOLMOD PROPERTIES
    IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}")
  # SuiteSparse_config (SuiteSparse_start, the version query) is a separate library.
  if(SUITESPARSE_CONFIG_LIBRARY)
    set_property(TARGET CHOLMOD::CHOLMOD APPEND PROPERTY
      INTERFACE_LINK_LIBRARIES "${SUITESPARSE_CONFIG_LIBRARY}")
  endif()
endif()

mark_as_advanced(CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY SUITESPARSE_CONFIG_LIBRARY)
