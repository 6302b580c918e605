#include <catch2/catch.hpp>

#include <random>

#include "cimpc/cimpc.hpp"
#include "cimpc/io/urdf.hpp"
#include "test_utils/models.hpp"

using namespace cimpc;
using Eigen::MatrixXd;
using Eigen::VectorXd;


TEST_CASE("frame jacobians match finite differences of forward kinematics", "[jacobian]") {
  std::mt19937 rng(11);
  for (const Model& model : test::sample_models_with_achilles()) {
    Data data(model);
    const auto s = test::random_state(model, rng);
    forward_kinematics(model, data, s.q, s.v);
    update_frame_placements(model, data);
    const int frame_id = static_cast<int>(model.frames.size()) - 1;
    Matrix6X<double> J_world(6, model.nv), J_aligned(6, model.nv), J_local(6, model.nv);
    frame_jacobian(model, data, frame_id, ReferenceFrame::kWorld, J_world);
    frame_jacobian(model, data, frame_id, ReferenceFrame::kLocalWorldAligned, J_aligned);
    frame_jacobian(model, data, frame_id, ReferenceFrame::kLocal, J_local);
    const Transform X_WF = data.X_WF[frame_id];
    // position and orientation derivatives along tangent directions
    Data data_fd(model);
    const MatrixXd dp = test::tangent_finite_difference(model, s.q, [&](const VectorXd& q) {
      forward_kinematics(model, data_fd, q);
      update_frame_placements(model, data_fd);
      return VectorXd(data_fd.X_WF[frame_id].p);
    });
    const MatrixXd dR = test::tangent_finite_difference(model, s.q, [&](const VectorXd& q) {
      forward_kinematics(model, data_fd, q);
      update_frame_placements(model, data_fd);
      const Matrix3<double> R_rel = data_fd.X_WF[frame_id].R * X_WF.R.transpose();
      return VectorXd(quaternion_log<double>(wxyz_from_rotation<double>(R_rel)));
    });
    CHECK(test::relative_error(J_aligned.bottomRows(3), dp) < 1e-7);
    CHECK(test::relative_error(J_aligned.topRows(3), dR) < 1e-7);
    // the three references describe the same motion
    CHECK(test::relative_error(J_local.topRows(3), X_WF.R.transpose() * J_aligned.topRows(3)) < 1e-12);
    CHECK(test::relative_error(J_local.bottomRows(3), X_WF.R.transpose() * J_aligned.bottomRows(3)) < 1e-12);
    const Vector6<double> V_world = J_world * s.v;
    CHECK(test::relative_error(V_world, frame_velocity(model, data, frame_id, ReferenceFrame::kWorld)) < 1e-12);
    CHECK(test::relative_error(J_aligned * s.v,
                               frame_velocity(model, data, frame_id, ReferenceFrame::kLocalWorldAligned)) < 1e-12);
    // point jacobian of the frame origin equals the aligned linear rows
    Matrix3X<double> J_point(3, model.nv);
    point_jacobian(model, data, model.frames[frame_id].body, X_WF.p, J_point);
    CHECK(test::relative_error(J_point, J_aligned.bottomRows(3)) < 1e-12);
  }
}

TEST_CASE("classical frame acceleration is the time derivative of the frame velocity", "[jacobian]") {
  std::mt19937 rng(12);
  for (const Model& model : test::sample_models_with_achilles()) {
    Data data(model);
    const auto s = test::random_state(model, rng);
    const int frame_id = static_cast<int>(model.frames.size()) - 1;
    forward_kinematics(model, data, s.q, s.v, s.a);
    const Vector6<double> acc =
        frame_classical_acceleration(model, data, frame_id, ReferenceFrame::kLocalWorldAligned);
    auto velocity_at = [&](double t) {
      const VectorXd q = integrate(model, s.q, VectorXd(s.v * t + 0.5 * s.a * t * t));
      forward_kinematics(model, data, q, VectorXd(s.v + s.a * t));
      return frame_velocity(model, data, frame_id, ReferenceFrame::kLocalWorldAligned);
    };
    const double h = 1e-5;
    const Vector6<double> acc_fd = (velocity_at(h) - velocity_at(-h)) / (2 * h);
    CHECK(test::relative_error(acc, acc_fd) < 1e-6);
  }
}

TEST_CASE("centre of mass, its jacobian and the centroidal momentum", "[com]") {
  std::mt19937 rng(13);
  for (const Model& model : test::sample_models_with_achilles()) {
    Data data(model);
    const auto s = test::random_state(model, rng);
    forward_kinematics(model, data, s.q, s.v);
    const Vector3<double> com = center_of_mass(model, data, true);
    const Vector3<double> v_com = data.v_com;
    const Matrix3X<double> J_com = center_of_mass_jacobian(model, data);
    Data data_fd(model);
    const MatrixXd dcom = test::tangent_finite_difference(model, s.q, [&](const VectorXd& q) {
      forward_kinematics(model, data_fd, q);
      return VectorXd(center_of_mass(model, data_fd));
    });
    CHECK(test::relative_error(J_com, dcom) < 1e-7);
    CHECK(test::relative_error(J_com * s.v, v_com) < 1e-12);
    const Vector6<double> h_G = centroidal_momentum(model, data);
    CHECK(test::relative_error(h_G.tail<3>(), model.total_mass() * v_com) < 1e-12);
    CHECK((data.com - com).norm() < 1e-14);
  }
}

TEST_CASE("frame_placement is the frame's entry of update_frame_placements; ids are checked", "[kinematics]") {
  std::mt19937 rng(12);
  for (const Model& model : test::sample_models_with_achilles()) {
    Data data(model);
    forward_kinematics(model, data, test::random_state(model, rng).q);
    update_frame_placements(model, data);
    for (int f = 0; f < static_cast<int>(model.frames.size()); ++f) {
      const Transform X = frame_placement(model, data, f);
      CHECK(X.R == data.X_WF[static_cast<std::size_t>(f)].R);  // bit for bit
      CHECK(X.p == data.X_WF[static_cast<std::size_t>(f)].p);
    }
    const int n = static_cast<int>(model.frames.size());
    CHECK_THROWS_WITH(frame_placement(model, data, n),
                      "frame_placement: frame index " + std::to_string(n) + " out of range [0, " + std::to_string(n) + ")");
    CHECK_THROWS_AS(frame_placement(model, data, -1), DimensionError);
  }
}
