// replay.html (cimpc/io/replay.hpp): the page's content and data, and, when chromium and the
// three.js bundle (tools/replay/build.sh) are there, the page in headless Chromium: the
// readiness flag and a screenshot that is not blank. Without either, that part warns and is
// skipped. The PNG is decoded here (a small inflate), so the test needs no zlib.

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "cimpc/io/replay.hpp"
#include "cimpc/io/urdf.hpp"
#include "cimpc/sim/closed_loop.hpp"

using namespace cimpc;
namespace fs = std::filesystem;

namespace {

// ---- a minimal JSON parser (enough to check that the data block parses) ----
struct Json {
  enum Kind { kNull, kBool, kNumber, kString, kArray, kObject } kind = kNull;
  double number = 0;
  bool boolean = false;
  std::string string;
  std::vector<Json> array;
  std::map<std::string, Json> object;
  const Json& operator[](const std::string& key) const {
    const auto it = object.find(key);
    if (kind != kObject || it == object.end()) throw std::runtime_error("no key '" + key + "'");
    return it->second;
  }
  const Json& operator[](std::size_t i) const {
    if (kind != kArray || i >= array.size()) throw std::runtime_error("index out of range");
    return array[i];
  }
  std::size_t size() const { return kind == kArray ? array.size() : object.size(); }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& text) : s_(text) {}
  Json parse() {
    Json v = value();
    ws();
    if (i_ != s_.size()) fail("trailing characters");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("JSON: " + what + " at offset " + std::to_string(i_));
  }
  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\t')) ++i_;
  }
  bool eat(const char* word) {
    const std::string w(word);
    if (s_.compare(i_, w.size(), w) != 0) return false;
    i_ += w.size();
    return true;
  }
  Json value() {
    ws();
    if (i_ >= s_.size()) fail("unexpected end");
    Json v;
    const char c = s_[i_];
    if (c == '{') {
      v.kind = Json::kObject;
      ++i_;
      ws();
      if (i_ < s_.size() && s_[i_] == '}') { ++i_; return v; }
      for (;;) {
        ws();
        if (i_ >= s_.size() || s_[i_] != '"') fail("expected a key");
        const std::string key = string();
        ws();
        if (i_ >= s_.size() || s_[i_++] != ':') fail("expected ':'");
        v.object[key] = value();
        ws();
        if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
        if (i_ < s_.size() && s_[i_] == '}') { ++i_; return v; }
        fail("expected ',' or '}'");
      }
    }
    if (c == '[') {
      v.kind = Json::kArray;
      ++i_;
      ws();
      if (i_ < s_.size() && s_[i_] == ']') { ++i_; return v; }
      for (;;) {
        v.array.push_back(value());
        ws();
        if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
        if (i_ < s_.size() && s_[i_] == ']') { ++i_; return v; }
        fail("expected ',' or ']'");
      }
    }
    if (c == '"') {
      v.kind = Json::kString;
      v.string = string();
      return v;
    }
    if (eat("null")) return v;
    if (eat("true")) { v.kind = Json::kBool; v.boolean = true; return v; }
    if (eat("false")) { v.kind = Json::kBool; return v; }
    // number: -?digits(.digits)?([eE][+-]?digits)?
    const std::size_t start = i_;
    if (i_ < s_.size() && s_[i_] == '-') ++i_;
    auto digits = [&] {
      const std::size_t d = i_;
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
      if (i_ == d) fail("expected a digit");
    };
    digits();
    if (i_ < s_.size() && s_[i_] == '.') { ++i_; digits(); }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
      digits();
    }
    v.kind = Json::kNumber;
    v.number = std::stod(s_.substr(start, i_ - start));
    return v;
  }
  std::string string() {
    std::string out;
    ++i_;  // opening quote
    while (i_ < s_.size() && s_[i_] != '"') {
      const char c = s_[i_++];
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c != '\\') { out += c; continue; }
      if (i_ >= s_.size()) fail("bad escape");
      const char e = s_[i_++];
      if (e == 'u') {
        if (i_ + 4 > s_.size()) fail("bad \\u escape");
        const unsigned code = static_cast<unsigned>(std::stoul(s_.substr(i_, 4), nullptr, 16));
        i_ += 4;
        out += code < 0x80 ? static_cast<char>(code) : '?';
      } else if (e == 'n') out += '\n';
      else if (e == 't') out += '\t';
      else if (e == '"' || e == '\\' || e == '/') out += e;
      else fail("bad escape");
    }
    if (i_ >= s_.size()) fail("unterminated string");
    ++i_;
    return out;
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

// ---- PNG decoding: zlib inflate (RFC 1950/1951, after puff.c) and the scanline filters ----
class Inflater {
 public:
  Inflater(const std::vector<std::uint8_t>& in, std::size_t start) : in_(in), pos_(start) {}
  std::vector<std::uint8_t> run() {
    int last = 0;
    do {
      last = bit();
      const int type = static_cast<int>(bits(2));
      if (type == 0) stored();
      else if (type == 1) fixed();
      else if (type == 2) dynamic();
      else throw std::runtime_error("inflate: bad block type");
    } while (!last);
    return out_;
  }

 private:
  struct Huffman {
    std::array<int, 16> count{};
    std::vector<int> symbol;
  };
  int bit() {
    if (nbits_ == 0) {
      if (pos_ >= in_.size()) throw std::runtime_error("inflate: out of input");
      buf_ = in_[pos_++];
      nbits_ = 8;
    }
    const int b = static_cast<int>(buf_ & 1u);
    buf_ >>= 1;
    --nbits_;
    return b;
  }
  unsigned bits(int n) {
    unsigned v = 0;
    for (int k = 0; k < n; ++k) v |= static_cast<unsigned>(bit()) << k;
    return v;
  }
  static Huffman build(const std::vector<int>& lengths) {
    Huffman h;
    for (const int l : lengths) h.count[static_cast<std::size_t>(l)]++;
    h.count[0] = 0;
    std::array<int, 16> offset{};
    for (int l = 1; l < 15; ++l) offset[l + 1] = offset[l] + h.count[l];
    h.symbol.assign(lengths.size(), 0);
    for (std::size_t s = 0; s < lengths.size(); ++s)
      if (lengths[s] != 0) h.symbol[static_cast<std::size_t>(offset[lengths[s]]++)] = static_cast<int>(s);
    return h;
  }
  int decode(const Huffman& h) {
    int code = 0, first = 0, index = 0;
    for (int len = 1; len <= 15; ++len) {
      code |= bit();
      const int count = h.count[len];
      if (code - count < first) return h.symbol[static_cast<std::size_t>(index + (code - first))];
      index += count;
      first += count;
      first <<= 1;
      code <<= 1;
    }
    throw std::runtime_error("inflate: bad code");
  }
  void stored() {
    nbits_ = 0;
    if (pos_ + 4 > in_.size()) throw std::runtime_error("inflate: short stored block");
    const unsigned len = in_[pos_] | (in_[pos_ + 1] << 8);
    pos_ += 4;
    if (pos_ + len > in_.size()) throw std::runtime_error("inflate: short stored block");
    out_.insert(out_.end(), in_.begin() + static_cast<long>(pos_), in_.begin() + static_cast<long>(pos_ + len));
    pos_ += len;
  }
  void codes(const Huffman& lit, const Huffman& dist) {
    static const int lbase[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                  31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
    static const int lext[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    static const int dbase[30] = {1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
                                  193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
    static const int dext[30] = {0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
    for (;;) {
      int sym = decode(lit);
      if (sym < 256) { out_.push_back(static_cast<std::uint8_t>(sym)); continue; }
      if (sym == 256) return;
      sym -= 257;
      if (sym >= 29) throw std::runtime_error("inflate: bad length");
      const int len = lbase[sym] + static_cast<int>(bits(lext[sym]));
      const int ds = decode(dist);
      if (ds >= 30) throw std::runtime_error("inflate: bad distance");
      const std::size_t d = static_cast<std::size_t>(dbase[ds] + static_cast<int>(bits(dext[ds])));
      if (d > out_.size()) throw std::runtime_error("inflate: distance too far");
      for (int k = 0; k < len; ++k) out_.push_back(out_[out_.size() - d]);
    }
  }
  void fixed() {
    std::vector<int> l(288);
    for (int s = 0; s < 288; ++s) l[s] = s < 144 ? 8 : s < 256 ? 9 : s < 280 ? 7 : 8;
    codes(build(l), build(std::vector<int>(30, 5)));
  }
  void dynamic() {
    static const int order[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
    const int nlen = static_cast<int>(bits(5)) + 257, ndist = static_cast<int>(bits(5)) + 1;
    const int ncode = static_cast<int>(bits(4)) + 4;
    std::vector<int> cl(19, 0);
    for (int k = 0; k < ncode; ++k) cl[order[k]] = static_cast<int>(bits(3));
    const Huffman clh = build(cl);
    std::vector<int> lengths;
    while (static_cast<int>(lengths.size()) < nlen + ndist) {
      const int sym = decode(clh);
      if (sym < 16) { lengths.push_back(sym); continue; }
      int value = 0, repeat = 0;
      if (sym == 16) {
        if (lengths.empty()) throw std::runtime_error("inflate: repeat with no length");
        value = lengths.back();
        repeat = 3 + static_cast<int>(bits(2));
      } else if (sym == 17) {
        repeat = 3 + static_cast<int>(bits(3));
      } else {
        repeat = 11 + static_cast<int>(bits(7));
      }
      for (int k = 0; k < repeat; ++k) lengths.push_back(value);
    }
    const std::vector<int> ll(lengths.begin(), lengths.begin() + nlen), dl(lengths.begin() + nlen, lengths.end());
    codes(build(ll), build(dl));
  }
  const std::vector<std::uint8_t>& in_;
  std::size_t pos_;
  unsigned buf_ = 0;
  int nbits_ = 0;
  std::vector<std::uint8_t> out_;
};

struct Image {
  int width = 0, height = 0;
  std::vector<std::array<std::uint8_t, 3>> rgb;
};

Image decode_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const std::uint8_t signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  if (file.size() < 8 || !std::equal(signature, signature + 8, file.begin())) throw std::runtime_error("not a PNG");
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t(file[at]) << 24) | (std::uint32_t(file[at + 1]) << 16) | (std::uint32_t(file[at + 2]) << 8) |
           std::uint32_t(file[at + 3]);
  };
  Image img;
  int color_type = -1, depth = 0;
  std::vector<std::uint8_t> idat;
  for (std::size_t at = 8; at + 12 <= file.size();) {
    const std::uint32_t len = be32(at);
    const std::string type(file.begin() + static_cast<long>(at + 4), file.begin() + static_cast<long>(at + 8));
    if (at + 12 + len > file.size()) throw std::runtime_error("PNG: truncated chunk");
    const std::size_t data = at + 8;
    if (type == "IHDR") {
      img.width = static_cast<int>(be32(data));
      img.height = static_cast<int>(be32(data + 4));
      depth = file[data + 8];
      color_type = file[data + 9];
      if (file[data + 12] != 0) throw std::runtime_error("PNG: interlaced");
    } else if (type == "IDAT") {
      idat.insert(idat.end(), file.begin() + static_cast<long>(data), file.begin() + static_cast<long>(data + len));
    } else if (type == "IEND") {
      break;
    }
    at += 12 + len;
  }
  if (depth != 8 || (color_type != 2 && color_type != 6)) throw std::runtime_error("PNG: not 8-bit RGB(A)");
  const int channels = color_type == 6 ? 4 : 3;
  const std::vector<std::uint8_t> raw = Inflater(idat, 2).run();  // 2: the zlib header
  const std::size_t stride = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(channels);
  if (raw.size() < (stride + 1) * static_cast<std::size_t>(img.height)) throw std::runtime_error("PNG: short data");
  std::vector<std::uint8_t> prev(stride, 0), line(stride);
  img.rgb.reserve(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height));
  for (int y = 0; y < img.height; ++y) {
    const std::uint8_t* src = &raw[static_cast<std::size_t>(y) * (stride + 1)];
    const int filter = src[0];
    for (std::size_t x = 0; x < stride; ++x) {
      const int a = x >= static_cast<std::size_t>(channels) ? line[x - static_cast<std::size_t>(channels)] : 0;
      const int b = prev[x];
      const int c = x >= static_cast<std::size_t>(channels) ? prev[x - static_cast<std::size_t>(channels)] : 0;
      int pred = 0;
      if (filter == 1) pred = a;
      else if (filter == 2) pred = b;
      else if (filter == 3) pred = (a + b) / 2;
      else if (filter == 4) {
        const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      } else if (filter != 0) {
        throw std::runtime_error("PNG: bad filter");
      }
      line[x] = static_cast<std::uint8_t>(src[1 + x] + pred);
    }
    for (int x = 0; x < img.width; ++x) {
      const std::size_t o = static_cast<std::size_t>(x) * static_cast<std::size_t>(channels);
      img.rgb.push_back({line[o], line[o + 1], line[o + 2]});
    }
    std::swap(prev, line);
  }
  return img;
}

// ---- helpers ----
std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string data_block(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"cimpc-replay-data\">";
  const std::size_t a = html.find(open);
  if (a == std::string::npos) return "";
  const std::size_t b = html.find("</script>", a);
  return html.substr(a + open.size(), b - a - open.size());
}

/// Full path of an executable on PATH, empty when absent.
std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) return candidate.string();
  }
  return "";
}

Model achilles() { return io::load_urdf(std::string(CIMPC_SOURCE_DIR) + "/examples/achilles/achilles.urdf"); }

/// 0.3 s of standing under the cheap HLIP-only controller.
const sim::RunResult& standing_run(const Model& model) {
  static const sim::RunResult run = [&] {
    sim::Scenario scenario = sim::make_scenario("stand");
    scenario.duration = 0.3;
    return sim::run_closed_loop(model, scenario, sim::ControllerKind::kHlip, sim::WalkerParameters::paper_defaults());
  }();
  return run;
}

Environment test_environment() {
  Environment env = Environment::flat_ground();
  Box step;
  step.name = "step </script> & <!-- x";  // must not break the page
  step.p_WO = Eigen::Vector3d(1.0, 0.0, 0.05);
  step.half_extents = Eigen::Vector3d(0.2, 0.5, 0.05);
  step.R_WO = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  env.boxes.push_back(step);
  Sphere rock;
  rock.name = "rock";
  rock.p_WO = Eigen::Vector3d(0.6, 0.4, -0.05);
  rock.radius = 0.1;
  env.spheres.push_back(rock);
  return env;
}

fs::path test_dir() {
  const fs::path dir = fs::temp_directory_path() / "cimpc_replay_test";  // kept for a look
  fs::create_directories(dir);
  return dir;
}

const std::string kBundle = std::string(CIMPC_SOURCE_DIR) + "/tools/replay/dist/cimpc-three.js";

}  // namespace

TEST_CASE("replay: the page holds the run as JSON, the bundle and no external reference", "[replay]") {
  const Model model = achilles();
  const sim::RunResult& run = standing_run(model);
  REQUIRE(run.log.size() >= 25);
  io::ReplayOptions options;
  options.three_js_source = "window.THREE = {}; /* a '</script>' and '<!--' in a comment */";
  options.title = "stand <test>";
  options.fps = 50;
  const fs::path path = test_dir() / "replay.html";
  io::write_replay_html(path.string(), model, test_environment(), run, options);
  const std::string html = read_text(path.string());

  CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(html.find("<title>stand &lt;test&gt;</title>") != std::string::npos);
  CHECK(html.find("data-ready=\"false\"") != std::string::npos);
  CHECK(html.find("window.cimpcReplayReady = true") != std::string::npos);
  CHECK(html.find("window.THREE = {}; /* a '<\\/script>' and '<\\!--' in a comment */") != std::string::npos);
  // standalone: no external script, stylesheet or module
  CHECK(html.find("src=") == std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
  CHECK(html.find("type=\"module\"") == std::string::npos);
  CHECK(html.find("import ") == std::string::npos);
  // exactly three scripts: the data, the bundle, the page; the data has no "<"
  std::size_t scripts = 0;
  for (std::size_t at = html.find("<script"); at != std::string::npos; at = html.find("<script", at + 1)) ++scripts;
  CHECK(scripts == 3);
  const std::string block = data_block(html);
  REQUIRE_FALSE(block.empty());
  CHECK(block.find('<') == std::string::npos);

  const Json data = JsonParser(block).parse();
  CHECK(data["version"].number == 1);
  CHECK(data["title"].string == "stand <test>");
  CHECK(data["fps"].number == 50);
  const std::size_t nb = static_cast<std::size_t>(model.nbodies - 1), ns = model.contact_spheres.size();
  CHECK(data["bodies"].size() == nb);
  CHECK(data["spheres"].size() == 6);
  CHECK(data["points"].size() == nb + ns);
  CHECK(data["env"]["half_spaces"].size() == 1);
  CHECK(data["env"]["boxes"].size() == 1);
  CHECK(data["env"]["boxes"][0]["name"].string == "step </script> & <!-- x");
  CHECK(data["env"]["boxes"][0]["q"][2].number == Approx(std::sin(0.15)).margin(1e-6));
  CHECK(data["env"]["spheres"][0]["r"].number == Approx(0.1));
  // links: parent -> child for every body with an offset, origin -> sphere for every sphere
  const Json& links = data["links"];
  CHECK(links.size() >= nb - 1);
  for (const Json& l : links.array) {
    CHECK(l[0].number >= 0);
    CHECK(l[1].number < static_cast<double>(nb + ns));
  }

  // frames: 50 fps over the logged time, nearest row
  const double t_end = run.log.back().t - run.log.front().t;
  const std::size_t expected = static_cast<std::size_t>(std::floor(t_end * 50 + 1e-6)) + 1;
  const Json& frames = data["frames"];
  CHECK(frames.size() == expected);
  CHECK(frames.size() >= 14);
  const std::size_t last = frames.size() - 1;
  CHECK(frames[last]["t"].number == Approx(run.log.front().t + static_cast<double>(last) / 50).margin(0.006));
  // frame 0 is forward kinematics of the first row (0.1 mm rounding)
  Data fk(model);
  forward_kinematics(model, fk, run.log.front().q);
  for (const Json& f : frames.array) REQUIRE(f["p"].size() == 3 * (nb + ns));
  for (std::size_t b = 0; b < nb; ++b)
    for (int i = 0; i < 3; ++i)
      CHECK(frames[0]["p"][3 * b + static_cast<std::size_t>(i)].number ==
            Approx(fk.X_WB[b + 1].p[i]).margin(6e-5));
  const auto& s0 = model.contact_spheres[0];
  const Eigen::Vector3d c0 = fk.X_WB[s0.body].act_point(s0.p_BC);
  CHECK(frames[0]["p"][3 * nb].number == Approx(c0.x()).margin(6e-5));
  CHECK(frames[0]["p"][3 * nb + 2].number == Approx(c0.z()).margin(6e-5));
  // standing (the HLIP controller steps in place): the torso stays high, some foot sphere
  // touches the ground in every frame, the hands never do
  CHECK(frames[last]["p"][2].number > 0.85);
  for (const Json& f : frames.array) {
    std::size_t feet = 0;
    for (const Json& c : f["c"].array) {
      const std::string& name = model.contact_spheres[static_cast<std::size_t>(c.number)].name;
      CHECK(name.find("hand") == std::string::npos);
      feet += name.find("foot") != std::string::npos ? 1 : 0;
    }
    CHECK(feet > 0);
  }
  const Json& q = frames[0]["q"];
  CHECK(q[0].number * q[0].number + q[1].number * q[1].number + q[2].number * q[2].number +
            q[3].number * q[3].number == Approx(1.0).margin(1e-3));
}

TEST_CASE("replay: size of a 20 s run stays far below 10 MB", "[replay]") {
  // 20 s of log rows at 100 Hz (the standing pose swaying), without the bundle
  const Model model = achilles();
  const sim::RunResult& stand = standing_run(model);
  sim::RunResult run;
  run.sphere_names = stand.sphere_names;
  for (int k = 0; k <= 2000; ++k) {
    sim::LogRow row = stand.log[static_cast<std::size_t>(k) % stand.log.size()];
    row.t = 0.01 * k;
    row.q[4] = 0.5 * row.t;  // walking forward
    run.log.push_back(row);
  }
  io::ReplayOptions options;
  options.three_js_source = "window.THREE = {};";
  const std::string data = io::replay_data_json(model, Environment::flat_ground(), run, options);
  const Json parsed = JsonParser(data).parse();
  CHECK(parsed["frames"].size() == 1001);
  INFO("data bytes: " << data.size());
  CHECK(data.size() < 2'000'000);  // + the 0.77 MB bundle: < 3 MB per 20 s page
}

TEST_CASE("replay: errors name the path", "[replay]") {
  const Model model = achilles();
  const sim::RunResult& run = standing_run(model);
  io::ReplayOptions options;
  options.three_js_path = (test_dir() / "no_such_bundle.js").string();
  const std::string out = (test_dir() / "replay.html").string();
  CHECK_THROWS_AS(io::write_replay_html(out, model, Environment::flat_ground(), run, options), Error);
  CHECK_THROWS_WITH(io::write_replay_html(out, model, Environment::flat_ground(), run, options),
                    Catch::Contains("no_such_bundle.js"));
  CHECK_THROWS_WITH(io::write_replay_html(out, model, Environment::flat_ground(), run, io::ReplayOptions()),
                    Catch::Contains("no three.js bundle"));
  options.three_js_source = "window.THREE = {};";
  const std::string bad = (test_dir() / "no_such_dir" / "replay.html").string();
  CHECK_THROWS_AS(io::write_replay_html(bad, model, Environment::flat_ground(), run, options), Error);
  CHECK_THROWS_WITH(io::write_replay_html(bad, model, Environment::flat_ground(), run, options),
                    Catch::Contains(bad));
  CHECK_THROWS_WITH(io::write_replay_html(out, model, Environment::flat_ground(), sim::RunResult(), options),
                    Catch::Contains("no log rows"));
  sim::RunResult wrong = run;
  wrong.log[3].q.resize(7);
  CHECK_THROWS_WITH(io::write_replay_html(out, model, Environment::flat_ground(), wrong, options),
                    Catch::Contains("model 25"));
}

TEST_CASE("replay: the page renders in headless Chromium", "[replay][chromium]") {
  // CI sets CIMPC_REQUIRE_BROWSER=1: there a missing browser or bundle is a failure, not a skip
  const bool required = std::getenv("CIMPC_REQUIRE_BROWSER") != nullptr;
  const std::string chromium = find_on_path("chromium");
  if (chromium.empty()) {
    if (required) FAIL("chromium is not on PATH and CIMPC_REQUIRE_BROWSER is set");
    WARN("SKIPPED: chromium is not on PATH (apt-get install chromium; scripts/setup.sh tries it)");
    return;
  }
  if (!fs::exists(kBundle)) {
    if (required) FAIL("the three.js bundle " << kBundle << " is missing and CIMPC_REQUIRE_BROWSER is set");
    WARN("SKIPPED: the three.js bundle " << kBundle
                                         << " is missing (bash tools/replay/build.sh; needs node and npm)");
    return;
  }
  const Model model = achilles();
  const sim::RunResult& run = standing_run(model);
  io::ReplayOptions options;
  options.three_js_path = kBundle;
  options.title = "cimpc replay test: stand";
  const fs::path dir = test_dir();
  const fs::path page = dir / "replay.html";
  io::write_replay_html(page.string(), model, test_environment(), run, options);

  // one profile per run, so that concurrent runs do not share a lock
  const auto chromium_with_budget = [&](int virtual_ms) {
    return "timeout 120 '" + chromium +
           "' --headless=new --no-sandbox --disable-gpu --enable-unsafe-swiftshader "
           "--use-angle=swiftshader --no-first-run --disable-extensions --hide-scrollbars "
           "--disable-dev-shm-usage --user-data-dir='" +
           (dir / ("profile_" + std::to_string(::getpid()))).string() +
           "' --window-size=800,600 --virtual-time-budget=" + std::to_string(virtual_ms) + " ";
  };
  const std::string common = chromium_with_budget(3000);
  // the DOM after some virtual time, playing at 0.1x: ready, and the playback has advanced.
  // On a loaded machine (CI runs two test programs at once) SwiftShader may draw too few
  // frames within 3 s of virtual time, so the budget grows before the check fails.
  const std::string playing = "'file://" + page.string() + "?speed=0.1'";
  const fs::path dom = dir / "dom.html", log = dir / "chromium.log";
  std::string html;
  for (int budget : {3000, 10000, 30000}) {
    const int dump = std::system((chromium_with_budget(budget) + "--dump-dom " + playing + " >'" +
                                  dom.string() + "' 2>'" + log.string() + "'").c_str());
    INFO("chromium log: " << read_text(log.string()));
    REQUIRE(dump == 0);
    html = read_text(dom.string());
    if (html.find("data-frame=\"0\"") == std::string::npos) break;
    WARN("replay: playback had not advanced after " << budget << " ms of virtual time; retrying");
  }
  INFO("body: " << html.substr(0, html.find('>', html.find("<body")) + 1));
  CHECK(html.find("data-error") == std::string::npos);
  REQUIRE(html.find("data-ready=\"true\"") != std::string::npos);
  CHECK(html.find("data-frames=\"15\"") != std::string::npos);
  CHECK(html.find("data-frame=\"0\"") == std::string::npos);
  CHECK(html.find("data-frame=\"") != std::string::npos);

  // a screenshot of a paused frame with both feet shown and one of them touching
  const std::string url = "'file://" + page.string() + "?paused&t=0.25'";

  const fs::path png = dir / "replay.png";
  const int shot = std::system((common + "--screenshot='" + png.string() + "' " + url + " >'" + log.string() + "' 2>&1").c_str());
  REQUIRE(shot == 0);
  REQUIRE(fs::exists(png));
  const Image img = decode_png(png.string());
  CHECK(img.width == 800);
  CHECK(img.height == 600);
  std::set<std::uint32_t> colors;
  std::size_t robot_blue = 0, lit_orange = 0;
  for (const auto& p : img.rgb) {
    colors.insert((std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | p[2]);
    if (p[2] > p[0] + 40 && p[2] > 120) ++robot_blue;    // links and torso
    if (p[0] > 180 && p[1] > 60 && p[1] < 170 && p[2] < 80) ++lit_orange;  // spheres in contact
  }
  INFO("screenshot " << png.string() << ": " << colors.size() << " colours, " << robot_blue
                     << " blue pixels, " << lit_orange << " orange pixels");
  CHECK(colors.size() > 200);
  CHECK(robot_blue > 1000);
  CHECK(lit_orange > 50);
  std::error_code ignored;
  fs::remove_all(dir / ("profile_" + std::to_string(::getpid())), ignored);
}
