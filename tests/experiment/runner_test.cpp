// The batch runner (cimpc/experiment/runner.hpp) with a synthetic trial function: records do
// not depend on --jobs or on the shard, a resumed run skips what is done, a truncated last line
// (a killed run) is dropped and rerun, and errors stop the batch instead of being counted.

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <unistd.h>

#include "cimpc/experiment/runner.hpp"

using namespace cimpc::experiment;
namespace fs = std::filesystem;

namespace {

std::vector<TrialKey> keys() {
  std::vector<TrialKey> out;
  for (const char* row : {"a", "b"})
    for (int i = 0; i < 7; ++i)
      for (const char* c : {"proposed", "hlip"}) out.push_back(TrialKey{"toy", row, c, i});
  return out;
}

/// A record that depends on the key only (as a seeded simulation does).
TrialOutput toy(const TrialKey& k) {
  TrialOutput out;
  const bool success = (k.index * 7 + static_cast<int>(k.row[0]) + (k.controller == "hlip" ? 3 : 0)) % 3 != 0;
  out.record["success"] = success;
  out.record["draws"] = Json{{"x", k.index * 0.25}};
  out.timing["wall_s"] = 0.001;
  return out;
}

fs::path test_root() { return fs::temp_directory_path() / ("cimpc_runner_test_" + std::to_string(::getpid())); }

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = test_root() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

RunnerOptions options_in(const fs::path& dir, int jobs) {
  RunnerOptions o;
  o.jobs = jobs;
  o.quiet = true;
  o.trials_path = (dir / "trials.jsonl").string();
  o.timing_path = (dir / "timing.jsonl").string();
  o.settings_hash = "h1";
  return o;
}

}  // namespace

TEST_CASE("runner: shards partition the trials", "[experiment][runner]") {
  const std::vector<TrialKey> all = keys();
  std::set<TrialKey> seen;
  for (int k = 1; k <= 4; ++k) {
    const std::vector<TrialKey> part = select_shard(all, Shard{k, 4});
    CHECK(part.size() >= all.size() / 4);
    for (const TrialKey& key : part) CHECK(seen.insert(key).second);  // no trial in two shards
  }
  CHECK(seen.size() == all.size());
  CHECK(parse_shard("3/8").index == 3);
  CHECK(parse_shard("3/8").count == 8);
  for (const char* bad : {"0/4", "5/4", "1/0", "1-4", "a/b", "2/4x", ""})
    CHECK_THROWS_WITH(parse_shard(bad), Catch::Contains("--shard"));
}

TEST_CASE("runner: records depend on the key, not on jobs or shards", "[experiment][runner]") {
  const std::vector<TrialKey> all = keys();
  const std::vector<Json> one = run_trials(all, toy, options_in(fresh_dir("jobs1"), 1));
  const std::vector<Json> three = run_trials(all, toy, options_in(fresh_dir("jobs3"), 3));
  REQUIRE(one.size() == all.size());
  CHECK(one == three);  // returned in the given order, whatever finished first
  for (std::size_t i = 0; i < all.size(); ++i) {
    CHECK(key_of(one[i]) == all[i]);
    CHECK(one[i]["settings"] == "h1");
  }
  std::vector<Json> sharded;
  for (int k = 1; k <= 3; ++k) {
    const auto part = run_trials(select_shard(all, Shard{k, 3}), toy, options_in(fresh_dir("shard" + std::to_string(k)), 2));
    sharded.insert(sharded.end(), part.begin(), part.end());
  }
  std::sort(sharded.begin(), sharded.end(), [](const Json& a, const Json& b) { return key_of(a) < key_of(b); });
  std::vector<Json> sorted = one;
  std::sort(sorted.begin(), sorted.end(), [](const Json& a, const Json& b) { return key_of(a) < key_of(b); });
  CHECK(sharded == sorted);
  // every finished trial is in the log, one line each
  CHECK(read_json_lines((test_root() / "jobs3" / "trials.jsonl").string()).size() == all.size());
}

TEST_CASE("runner: resume skips finished trials and reruns a truncated one", "[experiment][runner]") {
  const fs::path dir = fresh_dir("resume");
  const std::vector<TrialKey> all = keys();
  std::atomic<int> calls{0};
  const TrialFunction counted = [&](const TrialKey& k) {
    ++calls;
    return toy(k);
  };
  // a first run that only got through part of the list
  const std::vector<TrialKey> first(all.begin(), all.begin() + 9);
  run_trials(first, counted, options_in(dir, 2));
  CHECK(calls == 9);
  // killed while writing the 10th record: half a line at the end of the log
  {
    std::ofstream log(dir / "trials.jsonl", std::ios::app);
    log << R"({"experiment":"toy","row":"b","contr)";
  }
  calls = 0;
  const std::vector<Json> all_records = run_trials(all, counted, options_in(dir, 2));
  CHECK(calls == static_cast<int>(all.size() - first.size()));
  CHECK(all_records == run_trials(all, toy, options_in(fresh_dir("reference"), 1)));
  // the log now parses whole and holds every trial once
  CHECK(read_json_lines((dir / "trials.jsonl").string()).size() == all.size());
  // other settings: nothing is reused
  calls = 0;
  RunnerOptions other = options_in(dir, 1);
  other.settings_hash = "h2";
  run_trials(all, counted, other);
  CHECK(calls == static_cast<int>(all.size()));
}

TEST_CASE("runner: errors stop the batch; logs are checked", "[experiment][runner]") {
  const fs::path dir = fresh_dir("errors");
  const std::vector<TrialKey> all = keys();
  const TrialFunction failing = [](const TrialKey& k) -> TrialOutput {
    if (k.index == 3) throw cimpc::ConfigError("bad input in " + k.label());
    return toy(k);
  };
  CHECK_THROWS_WITH(run_trials(all, failing, options_in(dir, 2)), Catch::Contains("bad input in toy"));
  RunnerOptions zero = options_in(dir, 0);
  CHECK_THROWS_WITH(run_trials(all, toy, zero), Catch::Contains("--jobs"));
  // a malformed line that is not the last is an error naming file and line
  const fs::path bad = dir / "bad.jsonl";
  {
    std::ofstream out(bad);
    out << R"({"experiment":"toy","row":"a","controller":"hlip","trial":0})" << "\n"
        << "not json\n"
        << R"({"experiment":"toy","row":"a","controller":"hlip","trial":1})" << "\n";
  }
  CHECK_THROWS_WITH(read_json_lines(bad.string()), Catch::Contains("bad.jsonl:2"));
  CHECK_THROWS_WITH(read_json_lines(dir.string()), Catch::Contains("is a directory"));
  CHECK(read_json_lines((dir / "absent.jsonl").string()).empty());
  CHECK_THROWS_WITH(key_of(Json{{"row", "a"}}), Catch::Contains("without its key"));
}
