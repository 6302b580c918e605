#pragma once

// Kept equal to project(cimpc VERSION ...) in CMakeLists.txt; configure fails if they differ.
#define CIMPC_VERSION_MAJOR 0
#define CIMPC_VERSION_MINOR 1
#define CIMPC_VERSION_PATCH 0

/// Single number for preprocessor comparisons: 10000 * major + 100 * minor + patch.
#define CIMPC_VERSION \
  (CIMPC_VERSION_MAJOR * 10000 + CIMPC_VERSION_MINOR * 100 + CIMPC_VERSION_PATCH)

/// True when cimpc is at least version major.minor.patch.
#define CIMPC_VERSION_AT_LEAST(major, minor, patch) \
  (CIMPC_VERSION >= ((major)*10000 + (minor)*100 + (patch)))
