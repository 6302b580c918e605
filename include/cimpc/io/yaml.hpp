#pragma once

#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/io/text_file.hpp"

/// Strict reading of YAML configuration files (yaml-cpp; part of the cimpc::io target).
///
/// One mechanism: a YamlNode is a yaml-cpp node that remembers its file and its dotted path
/// ("solver.contact.stiffness", "environment.boxes[2]"); YamlNode::as_map() checks that the node
/// is a mapping whose keys are all in an allowed list and returns a YamlMap, whose typed getters
/// read required (`get<T>(key)`) or optional (`get<T>(key, fallback)`) values. Every error is
/// a cimpc::YamlError (a ConfigError) whose message starts with "file:line:" and names the key:
///
///     problem.yaml:12: unknown key 'Qvv' in 'problem' (expected one of: N, dt, Qq, Qv)
///     problem.yaml:3: missing required key 'dt' in 'problem'
///     problem.yaml:7: 'problem.q_init' has 3 entries, expected 2
///     problem.yaml:5: 'problem.dt' is not finite (.nan)
///     problem.yaml:9:14: YAML syntax error: end of map not found
///
/// Numbers are parsed strictly (the whole scalar, C locale); NaN and infinities are rejected.
///
/// Usage:
///
///     const cimpc::io::YamlNode root = cimpc::io::load_yaml_file("problem.yaml");
///     const auto top = root.as_map({"urdf", "problem"});
///     const std::string urdf = top.get<std::string>("urdf");
///     const auto problem = top.get_map("problem", {"N", "dt", "q_init", "enabled"});
///     const int N = problem.get<int>("N");
///     if (N < 1) problem.fail("N", "must be >= 1");        // error at the key's line
///     const double dt = problem.get<double>("dt", 0.05);   // optional, with a default
///     const Eigen::VectorXd q0 = problem.get_vector("q_init", 7);   // exactly 7 numbers
///     const Eigen::Vector3d g = problem.get<Eigen::Vector3d>("gravity", {0, 0, -9.81});
///     const bool enabled = problem.get<bool>("enabled", true);

namespace cimpc {

/// A configuration file is malformed or a value is out of range. what() starts with
/// "file:line:" (line 1-based; "file:" alone when the position is unknown).
class YamlError : public ConfigError {
 public:
  YamlError(const std::string& message, std::string file, int line)
      : ConfigError(message), file_(std::move(file)), line_(line) {}
  const std::string& file() const { return file_; }
  /// 1-based line of the offending node, 0 when unknown.
  int line() const { return line_; }

 private:
  std::string file_;
  int line_ = 0;
};

}  // namespace cimpc

namespace cimpc::io {

class YamlMap;

/// "Any size" for YamlNode::as_vector and YamlMap::get_vector.
inline constexpr Eigen::Index kAnySize = -1;

/// A yaml-cpp node with the file it came from and its dotted path, for messages.
class YamlNode {
 public:
  YamlNode(YAML::Node node, std::string file, std::string path)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

  const YAML::Node& raw() const { return node_; }
  const std::string& file() const { return file_; }
  /// Dotted path from the document root, "" for the root itself.
  const std::string& path() const { return path_; }
  /// 1-based line of the node, 0 when yaml-cpp does not know it (e.g. an empty value).
  int line() const {
    const YAML::Mark mark = node_.Mark();
    return mark.line >= 0 && !node_.IsNull() ? mark.line + 1 : fallback_line_;
  }

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }

  /// Throws YamlError "file:line: 'path' what" (or "file:line: what" at the root).
  [[noreturn]] void fail(const std::string& what) const {
    throw_error(path_.empty() ? what : "'" + path_ + "' " + what);
  }

  /// Throws YamlError "file:line: what", the message taken as is.
  [[noreturn]] void throw_error(const std::string& what) const {
    const int at = line();
    throw YamlError(file_ + ":" + (at > 0 ? std::to_string(at) + ":" : std::string()) + " " + what,
                    file_, at);
  }

  /// The value as T: double, int, bool, std::string, or a fixed-size Eigen column vector of
  /// doubles (Eigen::Vector3d, Eigen::Matrix<double, N, 1>), or Eigen::VectorXd (any size).
  template <typename T>
  T as() const;

  /// A sequence of numbers; `size` checks the length unless it is kAnySize.
  Eigen::VectorXd as_vector(Eigen::Index size = kAnySize) const {
    if (!node_.IsSequence()) {
      fail("must be a list of numbers, e.g. [1.0, 2.0]" + describe_found());
    }
    const auto count = static_cast<Eigen::Index>(node_.size());
    if (size != kAnySize && count != size) {
      fail("has " + std::to_string(count) + " entries, expected " + std::to_string(size));
    }
    Eigen::VectorXd out(count);
    for (Eigen::Index i = 0; i < count; ++i) out[i] = element(static_cast<std::size_t>(i)).as<double>();
    return out;
  }

  /// A rows x cols matrix written as a list of rows: [[a, b], [c, d]].
  Eigen::MatrixXd as_matrix(Eigen::Index rows, Eigen::Index cols) const {
    if (!node_.IsSequence() || static_cast<Eigen::Index>(node_.size()) != rows) {
      fail("must be a list of " + std::to_string(rows) + " rows of " + std::to_string(cols) +
           " numbers" + describe_found());
    }
    Eigen::MatrixXd out(rows, cols);
    for (Eigen::Index r = 0; r < rows; ++r) {
      out.row(r) = element(static_cast<std::size_t>(r)).as_vector(cols).transpose();
    }
    return out;
  }

  /// The elements of a sequence, with paths "path[i]".
  std::vector<YamlNode> as_list() const {
    if (!node_.IsSequence()) fail("must be a list" + describe_found());
    std::vector<YamlNode> out;
    out.reserve(node_.size());
    for (std::size_t i = 0; i < node_.size(); ++i) out.push_back(element(i));
    return out;
  }

  /// A mapping whose keys all appear in `allowed_keys`; an unknown or duplicate key throws,
  /// naming it and listing the allowed ones. An empty value (`key:`) reads as an empty mapping.
  YamlMap as_map(std::initializer_list<std::string_view> allowed_keys) const;
  YamlMap as_map(const std::vector<std::string>& allowed_keys) const;

  /// A string from a fixed set of names, mapped to its value; otherwise throws listing them.
  template <typename Enum>
  Enum as_enum(std::initializer_list<std::pair<std::string_view, Enum>> names) const {
    const std::string value = as<std::string>();
    std::string expected;
    for (const auto& [name, e] : names) {
      if (value == name) return e;
      expected += (expected.empty() ? "" : ", ") + std::string(name);
    }
    fail("has unknown value '" + excerpt(value) + "' (expected one of: " + expected + ")");
  }

  /// "" or ", got a list" etc., for type errors.
  std::string describe_found() const {
    if (node_.IsSequence()) return ", got a list";
    if (node_.IsMap()) return ", got a mapping";
    if (node_.IsScalar()) return ", got '" + excerpt(node_.Scalar()) + "'";
    return ", got an empty value";
  }

  /// A child of this node (used by YamlMap); its line falls back to ours when unknown.
  YamlNode child(YAML::Node node, std::string path) const {
    YamlNode out(std::move(node), file_, std::move(path));
    out.fallback_line_ = line();
    return out;
  }

 private:
  friend class YamlMap;

  YamlNode element(std::size_t i) const {
    return child(node_[i], path_ + "[" + std::to_string(i) + "]");
  }

  double parse_double() const {
    if (!node_.IsScalar()) fail("must be a number" + describe_found());
    std::string text = node_.Scalar();
    if (text == ".nan" || text == ".NaN" || text == ".NAN" || text == ".inf" || text == ".Inf" ||
        text == ".INF" || text == "-.inf" || text == "-.Inf" || text == "-.INF" ||
        text == "+.inf" || text == "+.Inf" || text == "+.INF") {
      fail("is not finite (" + excerpt(text) + ")");
    }
    std::string_view digits = text;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    double value = 0.0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (digits.empty() || error == std::errc::invalid_argument || end != digits.data() + digits.size()) {
      fail("must be a number, got '" + excerpt(text) + "'");
    }
    if (error == std::errc::result_out_of_range || !std::isfinite(value)) {
      fail("is not finite (" + excerpt(text) + ")");
    }
    return value;
  }

  int parse_int() const {
    if (!node_.IsScalar()) fail("must be an integer" + describe_found());
    const std::string text = node_.Scalar();
    std::string_view digits = text;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    int value = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (error == std::errc::result_out_of_range) fail("is out of the int range (" + excerpt(text) + ")");
    if (digits.empty() || error != std::errc() || end != digits.data() + digits.size()) {
      fail("must be an integer, got '" + excerpt(text) + "'");
    }
    return value;
  }

  bool parse_bool() const {
    if (!node_.IsScalar()) fail("must be true or false" + describe_found());
    bool value = false;
    // yaml-cpp's YAML 1.1 spellings: true/false, yes/no, on/off, y/n in three cases
    if (!YAML::convert<bool>::decode(node_, value)) {
      fail("must be true or false, got '" + excerpt(node_.Scalar()) + "'");
    }
    return value;
  }

  YAML::Node node_;
  std::string file_;
  std::string path_;
  int fallback_line_ = 0;
};

/// A checked mapping (see YamlNode::as_map) with typed getters.
class YamlMap {
 public:
  explicit YamlMap(YamlNode node) : node_(std::move(node)) {}

  const YamlNode& node() const { return node_; }
  bool has(const std::string& key) const { return lookup(key).has_value(); }

  /// The value at `key`, or nullopt when absent.
  std::optional<YamlNode> find(const std::string& key) const { return lookup(key); }

  /// The value at `key`; throws "missing required key 'key' in 'path'" when absent.
  YamlNode at(const std::string& key) const {
    if (auto value = lookup(key)) return *value;
    node_.throw_error("missing required key '" + key + "' " + where());
  }

  /// Required value of type T (see YamlNode::as).
  template <typename T>
  T get(const std::string& key) const {
    return at(key).template as<T>();
  }

  /// Optional value of type T: `fallback` when the key is absent.
  template <typename T>
  T get(const std::string& key, const T& fallback) const {
    if (auto value = lookup(key)) return value->template as<T>();
    return fallback;
  }

  /// Required list of numbers of the given size (kAnySize: any).
  Eigen::VectorXd get_vector(const std::string& key, Eigen::Index size = kAnySize) const {
    return at(key).as_vector(size);
  }

  /// A list of `size` numbers, or one number standing for `size` equal entries.
  Eigen::VectorXd get_vector_or_scalar(const std::string& key, Eigen::Index size) const {
    const YamlNode value = at(key);
    if (value.is_scalar()) return Eigen::VectorXd::Constant(size, value.as<double>());
    return value.as_vector(size);
  }

  /// Required nested mapping with its own allowed keys.
  YamlMap get_map(const std::string& key,
                  std::initializer_list<std::string_view> allowed_keys) const {
    return at(key).as_map(allowed_keys);
  }

  /// Required enum by name (see YamlNode::as_enum).
  template <typename Enum>
  Enum get_enum(const std::string& key,
                std::initializer_list<std::pair<std::string_view, Enum>> names) const {
    return at(key).as_enum(names);
  }

  /// Optional enum by name: `fallback` when the key is absent.
  template <typename Enum>
  Enum get_enum(const std::string& key,
                std::initializer_list<std::pair<std::string_view, Enum>> names,
                Enum fallback) const {
    if (auto value = lookup(key)) return value->as_enum(names);
    return fallback;
  }

  /// Throws at the line of `key` (or of the mapping when absent): "'path.key' what".
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    if (auto value = lookup(key)) value->fail(what);
    node_.throw_error("'" + child_path(key) + "' " + what);
  }

  /// "in 'path'" or "at the top level", for messages.
  std::string where() const {
    return node_.path().empty() ? std::string("at the top level") : "in '" + node_.path() + "'";
  }

  std::string child_path(const std::string& key) const {
    return node_.path().empty() ? key : node_.path() + "." + key;
  }

 private:
  std::optional<YamlNode> lookup(const std::string& key) const {
    if (!node_.raw().IsMap()) return std::nullopt;  // an empty value, read as {}
    for (auto it = node_.raw().begin(); it != node_.raw().end(); ++it) {
      if (it->first.Scalar() != key) continue;
      // an empty value has no position of its own: report the key's line
      YamlNode value = node_.child(it->second, child_path(key));
      value.fallback_line_ = node_.child(it->first, "").line();
      return value;
    }
    return std::nullopt;
  }

  YamlNode node_;
};

}  // namespace cimpc::io

// Not cimpc::io::internal: that name would hide cimpc::internal inside cimpc::io.
namespace cimpc::io::internal::yaml {

template <typename T>
struct IsFixedVector : std::false_type {};
template <int N>
struct IsFixedVector<Eigen::Matrix<double, N, 1>> : std::bool_constant<(N > 0)> {};

}  // namespace cimpc::io::internal::yaml

namespace cimpc::io {

template <typename T>
T YamlNode::as() const {
  if constexpr (std::is_same_v<T, double>) {
    return parse_double();
  } else if constexpr (std::is_same_v<T, int>) {
    return parse_int();
  } else if constexpr (std::is_same_v<T, bool>) {
    return parse_bool();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!node_.IsScalar()) fail("must be a string" + describe_found());
    return node_.Scalar();
  } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
    return as_vector(kAnySize);
  } else {
    static_assert(cimpc::io::internal::yaml::IsFixedVector<T>::value,
                  "YamlNode::as<T>: T must be double, int, bool, std::string, Eigen::VectorXd "
                  "or Eigen::Matrix<double, N, 1>");
    return T(as_vector(T::RowsAtCompileTime));
  }
}

inline YamlMap YamlNode::as_map(const std::vector<std::string>& allowed_keys) const {
  if (node_.IsNull()) return YamlMap(*this);  // `key:` with nothing after it
  if (!node_.IsMap()) fail("must be a mapping of keys to values" + describe_found());
  std::set<std::string> seen;
  const std::string where = path_.empty() ? std::string("at the top level") : "in '" + path_ + "'";
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const YamlNode key = child(it->first, path_);
    if (!it->first.IsScalar()) key.throw_error("keys " + where + " must be plain names");
    const std::string& name = it->first.Scalar();
    bool known = false;
    for (const auto& allowed : allowed_keys) known = known || allowed == name;
    if (!known) {
      std::string expected;
      for (const auto& allowed : allowed_keys) expected += (expected.empty() ? "" : ", ") + allowed;
      key.throw_error("unknown key '" + excerpt(name) + "' " + where + " (expected one of: " +
                      (expected.empty() ? std::string("none") : expected) + ")");
    }
    if (!seen.insert(name).second) key.throw_error("duplicate key '" + excerpt(name) + "' " + where);
  }
  return YamlMap(*this);
}

inline YamlMap YamlNode::as_map(std::initializer_list<std::string_view> allowed_keys) const {
  std::vector<std::string> keys;
  for (const auto& key : allowed_keys) keys.emplace_back(key);
  return as_map(keys);
}

/// Parse YAML text; syntax errors throw YamlError "source:line:column: YAML syntax error: ...".
inline YamlNode load_yaml_string(const std::string& text, const std::string& source_name = "<string>") {
  try {
    return YamlNode(YAML::Load(text), source_name, "");
  } catch (const YAML::Exception& e) {
    std::ostringstream message;
    message << source_name << ":";
    if (e.mark.line >= 0) message << e.mark.line + 1 << ":" << e.mark.column + 1 << ":";
    message << " YAML syntax error: " << e.msg;
    throw YamlError(message.str(), source_name, e.mark.line >= 0 ? e.mark.line + 1 : 0);
  }
}

/// Read and parse a YAML file; messages name it by `path` as given.
inline YamlNode load_yaml_file(const std::string& path) {
  std::string error;
  const std::optional<std::string> text = read_text_file(path, "YAML", error);
  if (!text) throw YamlError(error, path, 0);
  return load_yaml_string(*text, path);
}

}  // namespace cimpc::io
