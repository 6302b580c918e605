#pragma once

// Statistics of batch experiments: success rates with Wilson score intervals, and the exact
// McNemar test for two controllers run on the same (paired) trials.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "cimpc/core/exceptions.hpp"

namespace cimpc::experiment {

/// A proportion k / n with its Wilson score interval.
struct Proportion {
  std::size_t successes = 0;
  std::size_t trials = 0;
  double rate = 0;  ///< k / n (0 when n = 0)
  double low = 0;   ///< lower end of the interval
  double high = 1;  ///< upper end
};

/// The Wilson score interval of k successes in n trials at the normal quantile z (1.959964:
/// 95 %):  (p + z²/2n ± z sqrt(p(1-p)/n + z²/4n²)) / (1 + z²/n),  p = k/n. Unlike the Wald
/// interval it stays inside [0, 1] and does not collapse at k = 0 or k = n. n = 0 gives
/// [0, 1]. Throws ConfigError when k > n or z is not positive.
inline Proportion wilson_interval(std::size_t k, std::size_t n, double z = 1.959963984540054) {
  if (k > n) throw ConfigError("wilson_interval: " + std::to_string(k) + " successes in " + std::to_string(n) + " trials");
  if (!(z > 0) || !std::isfinite(z)) throw ConfigError("wilson_interval: z must be > 0");
  Proportion p;
  p.successes = k;
  p.trials = n;
  if (n == 0) return p;
  const double nn = static_cast<double>(n), phat = static_cast<double>(k) / nn, z2 = z * z;
  const double denominator = 1.0 + z2 / nn;
  const double centre = (phat + z2 / (2.0 * nn)) / denominator;
  const double half = z * std::sqrt(phat * (1.0 - phat) / nn + z2 / (4.0 * nn * nn)) / denominator;
  p.rate = phat;
  p.low = std::max(0.0, centre - half);
  p.high = std::min(1.0, centre + half);
  // exact ends where the rate is 0 or 1 (the formula gives them up to rounding)
  if (k == 0) p.low = 0.0;
  if (k == n) p.high = 1.0;
  return p;
}

/// Two controllers on the same trials: b trials only A succeeded in, c only B.
struct McNemar {
  std::size_t only_a = 0, only_b = 0;
  /// two-sided exact p-value: 2 P(X <= min(b, c)), X ~ Binomial(b + c, 1/2), capped at 1
  double p_value = 1.0;
};

/// The exact (binomial) McNemar test of b against c discordant pairs. Concordant pairs carry
/// no information about the difference and do not enter.
inline McNemar mcnemar_exact(std::size_t b, std::size_t c) {
  McNemar m;
  m.only_a = b;
  m.only_b = c;
  const std::size_t n = b + c, k = std::min(b, c);
  if (n == 0) return m;
  // sum_{i<=k} C(n, i) / 2^n in logs: lgamma keeps it finite for thousands of trials
  const double nn = static_cast<double>(n);
  double tail = 0.0;
  for (std::size_t i = 0; i <= k; ++i) {
    const double ii = static_cast<double>(i);
    tail += std::exp(std::lgamma(nn + 1) - std::lgamma(ii + 1) - std::lgamma(nn - ii + 1) - nn * std::log(2.0));
  }
  m.p_value = std::min(1.0, 2.0 * tail);
  return m;
}

}  // namespace cimpc::experiment
