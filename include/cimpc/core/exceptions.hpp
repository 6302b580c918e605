#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace cimpc {

/// Base of every exception cimpc throws on bad input or failed numerics.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// A vector or matrix argument has the wrong size.
class DimensionError : public Error {
 public:
  explicit DimensionError(const std::string& what) : Error(what) {}
};

/// A file (URDF, YAML) is malformed; the message names the file, the element and the reason.
class ParseError : public Error {
 public:
  explicit ParseError(const std::string& what) : Error(what) {}
};

/// A setting or an argument's value is out of range or inconsistent with the model or problem
/// (a time step <= 0, a non-unit quaternion, an unknown name).
class ConfigError : public Error {
 public:
  explicit ConfigError(const std::string& what) : Error(what) {}
};

/// An input or an intermediate result is not finite, or a factorization failed.
class NumericalError : public Error {
 public:
  explicit NumericalError(const std::string& what) : Error(what) {}
};

/// A file or folder cannot be read or written (missing, a directory, disk full); the message
/// names the path.
class IoError : public Error {
 public:
  explicit IoError(const std::string& what) : Error(what) {}
};

/// A call out of order or an internal invariant broken (solve before a factorization, ...): a
/// bug in the calling code or in cimpc, never a property of the input data.
class LogicError : public Error {
 public:
  explicit LogicError(const std::string& what) : Error(what) {}
};

/// Input text as an error message quotes it: whole when short, otherwise its first `limit`
/// characters and its length, so that a 10 MB value does not become a 10 MB message.
inline std::string excerpt(const std::string& text, std::size_t limit = 80) {
  if (text.size() <= limit) return text;
  return text.substr(0, limit) + "... (" + std::to_string(text.size()) + " characters)";
}

}  // namespace cimpc
