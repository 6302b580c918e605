#pragma once

// The ground the MPC does not know, measured under a resting foot (docs/walker.md#foothold-patches).

#include <algorithm>
#include <limits>
#include <vector>
#include <Eigen/Core>

#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/contact/environment.hpp"
#include "cimpc/contact/signed_distance.hpp"
#include "cimpc/control/biped.hpp"
#include "cimpc/control/run_metrics.hpp"
#include "cimpc/control/walker_parameters.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/multibody/data.hpp"
#include "cimpc/multibody/configuration.hpp"

namespace cimpc::control {

/// The MPC's environment: the known one plus one box per foot sphere. The stance foot rests on
/// unknown ground when it is still (every sphere slower than max_speed) and entirely above the known
/// environment (every sphere's signed distance > min_height, the lowest <= max_height): then a
/// horizontal patch is put under each of its spheres with its top at the sphere's lowest point,
/// so that the MPC's contact model supports the foot where the robot stands. Otherwise a sphere's
/// box is parked far below, out of the query cutoff. On the known ground no foot is ever above
/// min_height at rest, so the MPC sees exactly the known environment.
class FootholdPatches {
 public:
  /// A sphere's box when its foot does not rest on unknown ground: 1 km below the origin.
  static constexpr double kParkedDepth = 1000.0;  ///< [m]

  FootholdPatches(const Biped& biped, const Environment& known, const FootholdPatchParameters& parameters)
      : model_(biped.model), data_(model_), known_(known), environment_(known), parameters_(parameters) {
    parameters_.validate();
    const std::vector<RunMetrics::SphereUse> uses = RunMetrics::sphere_uses(model_, biped.description);
    for (std::size_t k = 0; k < uses.size(); ++k)
      if (uses[k].role != SphereRole::kHand) feet_[uses[k].side == Side::kLeft ? 0 : 1].push_back(static_cast<int>(k));
    Box parked;
    parked.half_extents = Eigen::Vector3d(parameters_.half_size, parameters_.half_size, kPatchHalfDepth);
    parked.p_WO = Eigen::Vector3d(0, 0, -kParkedDepth);
    environment_.boxes.insert(environment_.boxes.end(), feet_[0].size() + feet_[1].size(), parked);
    pairs_.reserve(static_cast<std::size_t>(known_.num_shapes()));
    centres_.resize(model_.contact_spheres.size());
    q_ahead_.resize(model_.nq);
    dv_.resize(model_.nv);
  }

  /// The environment with the patches of state (q, v) under the stance foot (the gait clock's:
  /// a swing foot can hover as slowly as a foot rocks on a bump, e.g. stepping in place).
  /// Does not allocate.
  const Environment& update(const Eigen::VectorXd& q, const Eigen::VectorXd& v, Side stance) {
    constexpr double kLookAhead = 1e-3;  // [s] sphere velocities by a forward difference
    dv_ = kLookAhead * v;
    integrate(model_, q, dv_, q_ahead_);
    forward_kinematics(model_, data_, q_ahead_);
    for (std::size_t k = 0; k < centres_.size(); ++k) {
      const auto& s = model_.contact_spheres[k];
      centres_[k] = data_.X_WB[static_cast<std::size_t>(s.body)].act_point(s.p_BC);
    }
    forward_kinematics(model_, data_, q);
    active_ = 0;
    std::size_t box = known_.boxes.size();
    for (int side = 0; side < 2; ++side) {
      const std::vector<int>& foot = feet_[side];
      bool rests = !foot.empty() && (side == 0) == (stance == Side::kLeft);
      double lowest = std::numeric_limits<double>::infinity();
      for (const int s : foot) {
        const auto& sphere = model_.contact_spheres[static_cast<std::size_t>(s)];
        const Eigen::Vector3d c = data_.X_WB[static_cast<std::size_t>(sphere.body)].act_point(sphere.p_BC);
        const double speed = (centres_[static_cast<std::size_t>(s)] - c).norm() / kLookAhead;
        const double phi = known_distance(c, sphere.radius);
        lowest = std::min(lowest, phi);
        rests = rests && speed < parameters_.max_speed && phi > parameters_.min_height;
        centres_[static_cast<std::size_t>(s)] = c;
      }
      rests = rests && lowest <= parameters_.max_height;
      for (const int s : foot) {
        Box& b = environment_.boxes[box++];
        if (rests) {
          const auto& sphere = model_.contact_spheres[static_cast<std::size_t>(s)];
          const Eigen::Vector3d& c = centres_[static_cast<std::size_t>(s)];
          b.p_WO = Eigen::Vector3d(c.x(), c.y(), c.z() - sphere.radius - kPatchHalfDepth);
          ++active_;
        } else {
          b.p_WO = Eigen::Vector3d(0, 0, -kParkedDepth);
        }
      }
    }
    return environment_;
  }

  const Environment& environment() const { return environment_; }
  /// Patches in place after the last update().
  int active() const { return active_; }

 private:
  static constexpr double kPatchHalfDepth = 0.025;  ///< [m] a 5 cm thick slab

  // signed distance of a sphere to the known environment (+inf without shapes)
  double known_distance(const Eigen::Vector3d& c, double radius) {
    calc_signed_distances(known_, c, radius, std::numeric_limits<double>::infinity(), pairs_);
    double phi = std::numeric_limits<double>::infinity();
    for (const auto& p : pairs_) phi = std::min(phi, p.phi);
    return phi;
  }

  Model model_;
  Data data_;
  Environment known_, environment_;
  FootholdPatchParameters parameters_;
  std::vector<int> feet_[2];  ///< contact-sphere indices of the left and right foot
  std::vector<SignedDistance> pairs_;
  std::vector<Eigen::Vector3d> centres_;
  Eigen::VectorXd q_ahead_, dv_;
  int active_ = 0;
};

}  // namespace cimpc::control
