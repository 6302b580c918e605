// Wilson intervals and the exact McNemar test against published table values and exact sums
// (C(n, i) summed in integers).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "cimpc/experiment/statistics.hpp"

using namespace cimpc::experiment;

TEST_CASE("statistics: Wilson intervals match tabulated values", "[experiment][statistics]") {
  // Newcombe (1998), Table I, and the paper's 62 % with 100 trials
  const Proportion a = wilson_interval(5, 10);
  CHECK(a.rate == 0.5);
  CHECK(a.low == Approx(0.2366).margin(5e-5));
  CHECK(a.high == Approx(0.7634).margin(5e-5));
  const Proportion none = wilson_interval(0, 10);
  CHECK(none.low == 0.0);
  CHECK(none.high == Approx(0.2775).margin(5e-5));
  const Proportion all = wilson_interval(10, 10);
  CHECK(all.low == Approx(0.7225).margin(5e-5));
  CHECK(all.high == 1.0);
  const Proportion paper = wilson_interval(62, 100);
  CHECK(paper.low == Approx(0.52210).margin(5e-6));
  CHECK(paper.high == Approx(0.70902).margin(5e-6));
  // the interval narrows as sqrt(n) and always holds the rate
  const Proportion big = wilson_interval(620, 1000);
  CHECK(big.high - big.low < 0.35 * (paper.high - paper.low));
  CHECK(big.low < big.rate);
  CHECK(big.rate < big.high);
  const Proportion empty = wilson_interval(0, 0);
  CHECK(empty.low == 0.0);
  CHECK(empty.high == 1.0);
  CHECK_THROWS_AS(wilson_interval(3, 2), cimpc::ConfigError);
}

TEST_CASE("statistics: exact McNemar equals the binomial sum", "[experiment][statistics]") {
  const auto exact = [](std::uint64_t b, std::uint64_t c) {
    const std::uint64_t n = b + c, k = std::min(b, c);
    long double sum = 0, binom = 1;  // C(n, i), built up exactly in long double for n <= 60
    for (std::uint64_t i = 0; i <= k; ++i) {
      if (i > 0) binom = binom * static_cast<long double>(n - i + 1) / static_cast<long double>(i);
      sum += binom;
    }
    return std::min<double>(1.0, static_cast<double>(2 * sum / std::pow(2.0L, static_cast<long double>(n))));
  };
  for (const auto& [b, c] : std::vector<std::pair<int, int>>{{11, 18}, {0, 5}, {3, 3}, {1, 20}, {25, 30}, {0, 0}})
    CHECK(mcnemar_exact(b, c).p_value == Approx(exact(b, c)).epsilon(1e-10));
  CHECK(mcnemar_exact(11, 18).p_value == Approx(0.264930896).epsilon(1e-8));
  CHECK(mcnemar_exact(0, 5).p_value == Approx(0.0625));
  CHECK(mcnemar_exact(3, 3).p_value == 1.0);
  // large counts stay finite: 100 vs 140 of 240 discordant pairs
  CHECK(mcnemar_exact(100, 140).p_value == Approx(0.0116640923).epsilon(1e-7));
  CHECK(mcnemar_exact(18, 11).only_a == 18);
}
