#pragma once

#include <sstream>
#include <string>

#include "cimpc/core/exceptions.hpp"

/// Always-on check at public entry points: throws cimpc::Error with the message.
#define CIMPC_CHECK(cond, message)                            \
  do {                                                        \
    if (!(cond)) {                                            \
      std::ostringstream cimpc_check_stream_;                 \
      cimpc_check_stream_ << message;                         \
      throw ::cimpc::Error(cimpc_check_stream_.str());        \
    }                                                         \
  } while (false)

/// Always-on size check: throws cimpc::DimensionError naming the argument.
#define CIMPC_CHECK_SIZE(actual, expected, name)                                         \
  do {                                                                                   \
    const long cimpc_actual_ = static_cast<long>(actual);                                \
    const long cimpc_expected_ = static_cast<long>(expected);                            \
    if (cimpc_actual_ != cimpc_expected_) {                                              \
      throw ::cimpc::DimensionError(std::string("wrong size for '") + (name) +           \
                                    "': expected " + std::to_string(cimpc_expected_) +   \
                                    ", got " + std::to_string(cimpc_actual_));           \
    }                                                                                    \
  } while (false)

/// Internal invariant, checked in debug builds only.
#ifndef NDEBUG
#define CIMPC_ASSERT(cond, message) CIMPC_CHECK(cond, "internal error: " << message)
#else
#define CIMPC_ASSERT(cond, message) \
  do {                              \
  } while (false)
#endif
