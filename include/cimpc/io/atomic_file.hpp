#pragma once

// Writing an output file whole or not at all (docs/reliability.md#outputs-are-all-or-nothing):
// the text goes to a temporary name next to the target, the stream is checked after closing
// (a full disk or a file-size limit shows there), and only then is it renamed over the target.

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "cimpc/core/exceptions.hpp"

namespace cimpc::io {

/// Writes `text` to `path` atomically. Throws cimpc::Error naming the path; the target is then
/// untouched and no temporary file is left behind.
inline void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError("cannot write '" + path + "'");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw IoError("cannot write '" + path + "' (write failed: disk full or file too large?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw IoError("cannot write '" + path + "': " + ec.message());
  }
}

}  // namespace cimpc::io
