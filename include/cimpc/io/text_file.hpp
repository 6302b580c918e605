#pragma once

// Reading an input file whole, with the errors every loader shares: missing, a directory, not
// a regular file, unreadable, or larger than the limit that protects memory (docs/reliability.md).

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

namespace cimpc::io {

/// Input files larger than this are refused before they are read [bytes]: 64 MiB, 20x the
/// largest URDF the loader is tested with (a 30 000-link chain is 3.2 MB).
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t(64) << 20;

/// The text of `path`, or nullopt with the reason in `error` ("x: is a directory, not a YAML
/// file"; every message starts with the path).
/// `what` names the kind of file in the message ("URDF", "YAML").
inline std::optional<std::string> read_text_file(const std::string& path, const std::string& what,
                                                 std::string& error,
                                                 std::uintmax_t max_bytes = kMaxInputFileBytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    error = path + ": cannot open " + what + " file: no such file";
    return std::nullopt;
  }
  if (fs::is_directory(status)) {
    error = path + ": is a directory, not a " + what + " file";
    return std::nullopt;
  }
  if (!fs::is_regular_file(status)) {
    error = path + ": is not a regular file (a " + what + " file is expected)";
    return std::nullopt;
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) {
    error = path + ": " + what + " file of " + std::to_string(size >> 20) + " MiB; the limit is " +
            std::to_string(max_bytes >> 20) + " MiB";
    return std::nullopt;
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    error = path + ": cannot open " + what + " file (permission denied?)";
    return std::nullopt;
  }
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) {
    error = path + ": cannot read " + what + " file";
    return std::nullopt;
  }
  return text.str();
}

}  // namespace cimpc::io
