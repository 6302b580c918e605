#pragma once

#include <sstream>
#include <string>

#include "cimpc/core/exceptions.hpp"

/// Always-on check at public entry points: throws `ErrorType` (one of core/exceptions.hpp:
/// ConfigError for a setting out of range, DimensionError for a size or an index, NumericalError
/// for a non-finite value or a failed factorization, LogicError for a call out of order) with the
/// streamed message, e.g. CIMPC_CHECK_AS(ConfigError, dt > 0, "time_step must be > 0, got " << dt).
#define CIMPC_CHECK_AS(ErrorType, cond, message)              \
  do {                                                        \
    if (!(cond)) {                                            \
      std::ostringstream cimpc_check_stream_;                 \
      cimpc_check_stream_ << message;                         \
      throw ::cimpc::ErrorType(cimpc_check_stream_.str());    \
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

/// Internal invariant, checked in debug builds only: a failure is a bug in cimpc (LogicError).
#ifndef NDEBUG
#define CIMPC_ASSERT(cond, message) CIMPC_CHECK_AS(LogicError, cond, "internal error: " << message)
#else
#define CIMPC_ASSERT(cond, message) \
  do {                              \
  } while (false)
#endif
