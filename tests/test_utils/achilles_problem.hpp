#pragma once

// The paper's cost weights for Achilles (paper Table III; docs/method/idto.md#achilles-humanoid),
// shared by the IDTO tests and benchmarks (q0 is test::achilles_q0() of models.hpp).

#include <Eigen/Core>

#include "cimpc/idto/problem_definition.hpp"
#include "test_utils/models.hpp"

namespace cimpc::test {

/// Sets Qq, Qv, R (v order: base rotation, base position, left leg, left arm, right leg, right
/// arm) to the paper's weights and the terminal weights to 10x.
inline void set_achilles_weights(idto::ProblemDefinition& p) {
  p.Qq.resize(24);
  p.Qv.resize(24);
  p.R.resize(24);
  const auto set = [&](int i, double q, double v, double r) {
    p.Qq[i] = q;
    p.Qv[i] = v;
    p.R[i] = r;
  };
  for (int i = 0; i < 3; ++i) set(i, 4.0, 0.4, 100);
  for (int i = 3; i < 6; ++i) set(i, 1.0, 0.1, 100);
  for (int side = 0; side < 2; ++side) {
    const int leg = 6 + 9 * side, arm = leg + 5;
    set(leg + 0, 0.4, 0.03, 0.001);    // hip yaw
    set(leg + 1, 0.4, 0.03, 0.001);    // hip roll
    set(leg + 2, 0.4, 0.03, 0.001);    // hip pitch
    set(leg + 3, 0.3, 0.03, 0.001);    // knee
    set(leg + 4, 0.8, 0.08, 0.0005);   // ankle
    set(arm + 0, 0.1, 0.01, 0.005);    // shoulder pitch
    set(arm + 1, 0.1, 0.01, 0.005);    // shoulder roll
    set(arm + 2, 0.01, 0.001, 0.005);  // shoulder (arm) yaw
    set(arm + 3, 0.01, 0.003, 0.005);  // elbow
  }
  p.Qf_q = 10 * p.Qq;
  p.Qf_v = 10 * p.Qv;
}

}  // namespace cimpc::test
