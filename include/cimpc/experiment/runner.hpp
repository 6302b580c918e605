#pragma once

// A batch runner for seeded trials: runs a list of trials on a pool of threads, appends one
// JSON line per finished trial to a log (flushed as it finishes), resumes a killed run by
// skipping the trials its log already holds, and runs a deterministic 1/N shard of the list so
// that shards on several machines can be merged. Generic: what a trial does is a function.
//
// A trial is identified by (experiment, row, controller, index); its record must depend only
// on that key and the settings, never on the thread or shard that ran it. Wall-clock figures,
// which do, go to a separate timing log.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/io/atomic_file.hpp"

namespace cimpc::experiment {

using Json = nlohmann::ordered_json;

/// One trial of an experiment. rows and controllers are ordered by the experiment; the
/// canonical order of trials is (row, index, controller).
struct TrialKey {
  std::string experiment;
  std::string row;
  std::string controller;
  int index = 0;
  bool operator<(const TrialKey& o) const {
    return std::tie(experiment, row, controller, index) < std::tie(o.experiment, o.row, o.controller, o.index);
  }
  bool operator==(const TrialKey& o) const {
    return experiment == o.experiment && row == o.row && controller == o.controller && index == o.index;
  }
  std::string label() const { return experiment + " " + row + " " + controller + " #" + std::to_string(index); }
};

inline Json key_json(const TrialKey& k) {
  return Json{{"experiment", k.experiment}, {"row", k.row}, {"controller", k.controller}, {"trial", k.index}};
}

/// The key of a trial record (the fields key_json writes). Throws Error naming what is missing.
inline TrialKey key_of(const Json& record) {
  try {
    return TrialKey{record.at("experiment").get<std::string>(), record.at("row").get<std::string>(),
                    record.at("controller").get<std::string>(), record.at("trial").get<int>()};
  } catch (const nlohmann::json::exception& e) {
    throw ParseError(std::string("trial record without its key (experiment, row, controller, trial): ") + e.what());
  }
}

/// A shard "K/N": K in 1..N.
struct Shard {
  int index = 1;
  int count = 1;
};

/// Parses "K/N" (1 <= K <= N). Throws ConfigError naming the text.
inline Shard parse_shard(const std::string& text) {
  Shard s;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> s.index >> slash >> s.count) || slash != '/' || !in.eof() || s.count < 1 || s.index < 1 ||
      s.index > s.count)
    throw ConfigError("--shard must be K/N with 1 <= K <= N, got '" + text + "'");
  return s;
}

/// The trials of shard K/N: every N-th of the list in its given (canonical) order, starting at
/// the K-th, so each shard gets every row and controller in equal parts.
template <typename T>
std::vector<T> select_shard(const std::vector<T>& all, const Shard& shard) {
  std::vector<T> out;
  for (std::size_t i = static_cast<std::size_t>(shard.index - 1); i < all.size(); i += static_cast<std::size_t>(shard.count))
    out.push_back(all[i]);
  return out;
}

/// Reads a JSON-lines file: one object per line; a truncated last line (a run killed while
/// writing) is dropped with a warning, any other malformed line is an error naming file and line.
inline std::vector<Json> read_json_lines(const std::string& path, std::string* warning = nullptr) {
  std::vector<Json> out;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return out;
  if (std::filesystem::is_directory(path, ec)) throw IoError("'" + path + "' is a directory, not a trial log");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read '" + path + "'");
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  const bool ends_with_newline = [&] {
    std::ifstream tail(path, std::ios::binary | std::ios::ate);
    const auto size = tail.tellg();
    if (size <= 0) return true;
    tail.seekg(-1, std::ios::end);
    return tail.get() == '\n';
  }();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    try {
      Json j = Json::parse(lines[i]);
      if (!j.is_object()) throw ParseError("not an object");
      out.push_back(std::move(j));
    } catch (const std::exception& e) {
      if (i + 1 == lines.size() && !ends_with_newline) {
        if (warning) *warning = path + ":" + std::to_string(i + 1) + ": dropped a truncated last line";
        break;
      }
      throw ParseError(path + ":" + std::to_string(i + 1) + ": not a JSON object (" + e.what() + ")");
    }
  }
  return out;
}

/// A progress line on stderr: "label done/total [=====>    ] 2m10s left, 3.2 trials/s". On a
/// terminal it redraws one line; otherwise it prints a plain line at most every 10 % or 30 s.
class Progress {
 public:
  Progress(std::string label, std::size_t total, bool quiet)
      : label_(std::move(label)), total_(total), quiet_(quiet), tty_(::isatty(2) == 1),
        start_(std::chrono::steady_clock::now()), last_print_(start_) {
    if (!quiet_ && !tty_) std::fprintf(stderr, "%s: %zu trials\n", label_.c_str(), total_);
  }

  void set_label(const std::string& label) { label_ = label; }

  void advance(std::size_t done) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const bool finished = done >= total_;
    if (!tty_) {
      const std::size_t decile = total_ ? 10 * done / total_ : 10;
      const double since = std::chrono::duration<double>(now - last_print_).count();
      if (!finished && decile == last_decile_ && since < 30.0) return;
      last_decile_ = decile;
      last_print_ = now;
      std::fprintf(stderr, "%s %zu/%zu, %s elapsed, %s left\n", label_.c_str(), done, total_,
                   duration(elapsed).c_str(), remaining(done, elapsed).c_str());
      return;
    }
    constexpr int kWidth = 24;
    const int filled = total_ ? static_cast<int>(kWidth * static_cast<double>(done) / static_cast<double>(total_)) : kWidth;
    std::string bar(static_cast<std::size_t>(kWidth), ' ');
    for (int i = 0; i < filled && i < kWidth; ++i) bar[static_cast<std::size_t>(i)] = '=';
    if (filled < kWidth) bar[static_cast<std::size_t>(filled)] = '>';
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    std::fprintf(stderr, "\r\033[K%s %zu/%zu [%s] %s left, %.2f trials/s", label_.c_str(), done, total_, bar.c_str(),
                 remaining(done, elapsed).c_str(), rate);
    if (finished) std::fprintf(stderr, "\n");
  }

  static std::string duration(double seconds) {
    const long s = std::lround(std::max(0.0, seconds));
    char buf[32];
    if (s >= 3600) std::snprintf(buf, sizeof(buf), "%ldh%02ldm", s / 3600, (s / 60) % 60);
    else if (s >= 60) std::snprintf(buf, sizeof(buf), "%ldm%02lds", s / 60, s % 60);
    else std::snprintf(buf, sizeof(buf), "%lds", s);
    return buf;
  }

 private:
  std::string remaining(std::size_t done, double elapsed) const {
    if (done == 0) return "?";
    return duration(elapsed * static_cast<double>(total_ - std::min(done, total_)) / static_cast<double>(done));
  }

  std::string label_;
  std::size_t total_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_print_;
  std::size_t last_decile_ = 0;
};

struct RunnerOptions {
  int jobs = 1;                 ///< threads
  bool quiet = false;           ///< no progress line
  std::string trials_path;      ///< JSON lines: one record per finished trial (appended)
  std::string timing_path;      ///< JSON lines: wall-clock figures per trial (appended); optional
  std::string settings_hash;    ///< written into every record; resume keeps only matching ones
  std::string progress_label;   ///< shown in front of the progress bar
};

/// What a trial returns: its record (besides the key and settings hash, which the runner adds)
/// and its wall-clock figures (timing log only).
struct TrialOutput {
  Json record;
  Json timing;
};

using TrialFunction = std::function<TrialOutput(const TrialKey&)>;

/// Runs the trials not yet in options.trials_path (same key and settings hash) on
/// options.jobs threads; appends each record as one line, flushed when the trial finishes.
/// Returns every record of the log for these keys (resumed and new). A trial function that
/// throws stops the batch with that error (after the running trials finish): a programming or
/// input error must not be counted as an outcome.
inline std::vector<Json> run_trials(const std::vector<TrialKey>& trials, const TrialFunction& run,
                                    const RunnerOptions& options) {
  if (options.jobs < 1) throw ConfigError("--jobs must be >= 1, got " + std::to_string(options.jobs));
  if (options.trials_path.empty()) throw ConfigError("run_trials: no trial log path");
  std::string warning;
  std::map<TrialKey, Json> done;
  for (Json& r : read_json_lines(options.trials_path, &warning)) {
    if (r.value("settings", std::string()) != options.settings_hash) continue;  // other settings: rerun
    const TrialKey key = key_of(r);  // before the move: `a = b` evaluates b first
    done[key] = std::move(r);
  }
  if (!warning.empty()) std::fprintf(stderr, "warning: %s\n", warning.c_str());
  std::vector<TrialKey> todo;
  for (const TrialKey& k : trials)
    if (!done.count(k)) todo.push_back(k);

  // a truncated last line must not glue onto the next record: rewrite the log from what parsed
  if (!warning.empty()) {
    std::string text;
    for (const auto& [k, r] : done) text += r.dump() + "\n";
    io::write_file_atomically(options.trials_path, text);
  }
  std::ofstream log(options.trials_path, std::ios::app | std::ios::binary);
  if (!log) throw IoError("cannot append to '" + options.trials_path + "'");
  std::ofstream timing;
  if (!options.timing_path.empty()) {
    timing.open(options.timing_path, std::ios::app | std::ios::binary);
    if (!timing) throw IoError("cannot append to '" + options.timing_path + "'");
  }

  Progress progress(options.progress_label, trials.size(), options.quiet);
  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  std::size_t finished = trials.size() - todo.size();
  std::exception_ptr failure;
  progress.advance(finished);
  auto worker = [&] {
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (failure) return;
      }
      const std::size_t i = next.fetch_add(1);
      if (i >= todo.size()) return;
      const TrialKey& key = todo[i];
      try {
        TrialOutput out = run(key);
        Json record = key_json(key);
        for (auto& [name, value] : out.record.items()) record[name] = value;
        record["settings"] = options.settings_hash;
        std::lock_guard<std::mutex> lock(mutex);
        log << record.dump() << '\n';
        log.flush();
        if (!log) throw IoError("cannot append to '" + options.trials_path + "' (write failed: disk full?)");
        if (timing.is_open()) {
          Json t = key_json(key);
          for (auto& [name, value] : out.timing.items()) t[name] = value;
          timing << t.dump() << '\n';
          timing.flush();
        }
        done[key] = std::move(record);
        progress.advance(++finished);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  const int threads = std::min<int>(options.jobs, static_cast<int>(std::max<std::size_t>(1, todo.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  std::vector<Json> out;
  for (const TrialKey& k : trials) {
    const auto it = done.find(k);
    if (it != done.end()) out.push_back(it->second);
  }
  return out;
}

}  // namespace cimpc::experiment
