#pragma once

// One CSV field (RFC 4180): names of joints and spheres come from the URDF and may hold a comma,
// a quote or a line break, which would otherwise break the header into the wrong columns.

#include <string>

namespace cimpc::io {

/// `text` as a CSV field: unchanged when it holds no comma, quote, CR or LF; otherwise in
/// double quotes with its quotes doubled.
inline std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace cimpc::io
