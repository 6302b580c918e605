// The project's own Achilles URDF (examples/achilles/achilles.urdf), loaded with
// cimpc::io::load_urdf, checked by value against the facts of the published Achilles description:
// the masses, the joint table (offsets, axes, limits), the contact spheres and the coordinate
// layout. Only files inside the repository are read.

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "cimpc/io/urdf.hpp"

namespace {

using cimpc::Model;
using cimpc::Transform;
using Vec3 = Eigen::Vector3d;

const std::string kOwnUrdf = std::string(CIMPC_SOURCE_DIR) + "/examples/achilles/achilles.urdf";

const Model& achilles() {
  static const Model model = cimpc::io::load_urdf(kOwnUrdf);
  return model;
}

// the published joint table, one row per joint in Drake's order
struct JointRow {
  std::string link;    // child link; the joint is link + "_joint"
  std::string parent;  // body that carries the joint (torso is merged into base_link)
  Vec3 offset;
  Vec3 axis;
  double lower, upper, effort, velocity, damping;
};

std::vector<JointRow> readme_joints() {
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY(), z = Vec3::UnitZ();
  const double pi = std::numbers::pi;
  return {
      {"left_hip_yaw", "base_link", {0, 0.090, -0.334}, z, -1, 1, 35, 20, 0.01},
      {"left_hip_roll", "left_hip_yaw", {-0.055, 0, -0.083}, x, -1, 1, 35, 10, 0.01},
      {"left_hip_pitch", "left_hip_roll", {0.055, 0.0395, 0}, y, -1.5, 1.5, 35, 20, 0.01},
      {"left_knee_pitch", "left_hip_pitch", {0, -0.0395, -0.275}, y, 0, 2, 35, 10, 0.01},
      {"left_ankle_pitch", "left_knee_pitch", {0, 0, -0.275}, y, -1, 1, 35, 20, 0.01},
      {"left_shoulder_pitch", "base_link", {0, 0.159, 0}, y, -1.58, 1.58, 35, 20, 0.01},
      {"left_shoulder_roll", "left_shoulder_pitch", {0, 0.063, 0}, x, 0, pi, 9, 20, 0.01},
      {"left_shoulder_yaw", "left_shoulder_roll", {0, 0, -0.0986}, z, -1.58, 1.58, 9, 20, 0},
      {"left_elbow_pitch", "left_shoulder_yaw", {0, 0, -0.133}, y, -1.58, 0, 9, 10, 0.01},
      {"right_hip_yaw", "base_link", {0, -0.090, -0.334}, z, -1, 1, 35, 20, 0.01},
      {"right_hip_roll", "right_hip_yaw", {-0.055, 0, -0.083}, x, -1, 1, 35, 10, 0.01},
      {"right_hip_pitch", "right_hip_roll", {0.055, -0.0395, 0}, y, -1.5, 1.5, 35, 20, 0.01},
      {"right_knee_pitch", "right_hip_pitch", {0, 0.0395, -0.275}, y, 0, 2, 35, 10, 0.01},
      {"right_ankle_pitch", "right_knee_pitch", {0, 0, -0.275}, y, -1, 1, 35, 20, 0.01},
      {"right_shoulder_pitch", "base_link", {0, -0.159, 0}, y, -1.58, 1.58, 35, 20, 0.01},
      {"right_shoulder_roll", "right_shoulder_pitch", {0, -0.063, 0}, x, -3.14, 0, 9, 20, 0.01},
      {"right_shoulder_yaw", "right_shoulder_roll", {0, 0, -0.0986}, z, -1.58, 1.58, 9, 20, 0},
      {"right_elbow_pitch", "right_shoulder_yaw", {0, 0, -0.133}, y, -1.58, 0, 9, 20, 0.01},
  };
}

// pose of a frame in the base body frame with every joint at zero (X_J = identity)
Transform pose_in_base_at_zero(const Model& model, const std::string& frame) {
  const cimpc::Frame& f = model.frames[model.frame_id(frame)];
  Transform X = f.X_BF;
  for (int b = f.body; b > 1; b = model.parent[b]) X = model.X_PJ[b] * X;
  return X;
}

}  // namespace

TEST_CASE("urdf: Achilles coordinates follow the published joint table", "[urdf][achilles]") {
  const Model& model = achilles();
  CHECK(model.name == "achilles");
  REQUIRE(model.nq == 25);
  REQUIRE(model.nv == 24);
  REQUIRE(model.nbodies == 20);  // world, base, 18 joint bodies

  // the free joint sits on the root link; the merged torso is a frame there
  REQUIRE(model.has_floating_base());
  CHECK(model.body_id("base_link") == 1);
  CHECK(model.idx_q[1] == 0);
  CHECK(model.idx_v[1] == 0);
  CHECK(model.find_body("torso") == -1);
  const cimpc::Frame& torso = model.frames[model.frame_id("torso")];
  CHECK(torso.body == 1);
  CHECK(torso.X_BF.R.isIdentity(0.0));
  CHECK(torso.X_BF.p.isZero(0.0));

  const std::vector<JointRow> rows = readme_joints();
  for (int k = 0; k < 18; ++k) {
    const JointRow& row = rows[k];
    INFO("link " << row.link);
    const int b = k + 2;
    REQUIRE(model.joint_names[b] == row.link + "_joint");
    CHECK(model.body_names[b] == row.link);
    CHECK(model.joint_type[b] == cimpc::JointType::kRevolute);
    CHECK(model.body_names[model.parent[b]] == row.parent);
    // q index 7 + k, v index 6 + k (the published coordinate layout)
    CHECK(model.idx_q[b] == 7 + k);
    CHECK(model.idx_v[b] == 6 + k);
    CHECK(model.body_of_v[6 + k] == b);
    CHECK(model.X_PJ[b].R.isIdentity(0.0));
    CHECK((model.X_PJ[b].p - row.offset).norm() < 1e-15);
    CHECK(model.axis[b] == row.axis);
    CHECK(model.lower_position_limit[7 + k] == row.lower);
    CHECK(model.upper_position_limit[7 + k] == row.upper);
    CHECK(model.effort_limit[6 + k] == row.effort);
    CHECK(model.velocity_limit[6 + k] == row.velocity);
    CHECK(model.damping[6 + k] == row.damping);
  }
  // leg index lists of the original controller: q {0..11, 16..20}, v {0..10, 15..19}
  CHECK(model.idx_q[model.body_id("left_ankle_pitch")] == 11);
  CHECK(model.idx_q[model.body_id("right_hip_yaw")] == 16);
  CHECK(model.idx_v[model.body_id("right_ankle_pitch")] == 19);
  // the free joint declares no limits
  for (int i = 0; i < 6; ++i) {
    CHECK(model.effort_limit[i] == std::numeric_limits<double>::infinity());
    CHECK(model.damping[i] == 0.0);
  }
}

TEST_CASE("urdf: Achilles masses after merging the fixed links", "[urdf][achilles]") {
  const Model& model = achilles();
  CHECK(model.total_mass() == Approx(22.23614).epsilon(1e-13));

  struct MassRow {
    const char* body;
    double mass;
  };
  // links plus their merged 1 g markers (the published masses)
  const std::vector<MassRow> masses = {
      {"base_link", 8.3 + 0.001},  // torso + static_com
      {"hip_yaw", 0.80187},
      {"hip_roll", 0.843},
      {"hip_pitch", 2.42 + 0.001},  // + hip_center
      {"knee_pitch", 0.556},
      {"ankle_pitch", 0.180 + 0.002},  // + toe, heel (the foot frame is massless)
      {"shoulder_pitch", 0.796},
      {"shoulder_roll", 0.484 + 0.001},  // + shoulder_center
      {"shoulder_yaw", 0.5847},
      {"elbow_pitch", 0.297 + 0.001},  // + hand
  };
  for (const MassRow& row : masses) {
    for (const std::string side : {"left_", "right_"}) {
      const std::string name = row.body == std::string("base_link") ? row.body : side + row.body;
      INFO(name);
      CHECK(model.inertia[model.body_id(name)].mass == Approx(row.mass).epsilon(1e-14));
    }
  }
  // one leg 4.80 kg, one arm 2.16 kg (without markers)
  double leg = 0, arm = 0;
  for (const char* l : {"hip_yaw", "hip_roll", "hip_pitch", "knee_pitch", "ankle_pitch"})
    leg += model.inertia[model.body_id(std::string("left_") + l)].mass;
  for (const char* a : {"shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow_pitch"})
    arm += model.inertia[model.body_id(std::string("left_") + a)].mass;
  CHECK(leg == Approx(4.80087 + 0.003).epsilon(1e-13));
  CHECK(arm == Approx(2.1617 + 0.002).epsilon(1e-13));

  // merged COM: mass-weighted mean of the ankle link and its two sphere markers
  const cimpc::Inertia& ankle = model.inertia[model.body_id("left_ankle_pitch")];
  const Vec3 com = (0.180 * Vec3(0.0272, 0, -0.0156) + 0.001 * Vec3(0.09932, 0, -0.01259) +
                    0.001 * Vec3(-0.01859, 0, -0.01259)) /
                   0.182;
  CHECK((ankle.com - com).norm() < 1e-15);
  // an unmerged body keeps its URDF inertia as written
  const cimpc::Inertia& knee = model.inertia[model.body_id("right_knee_pitch")];
  CHECK((knee.com - Vec3(0.001, -0.003, -0.131)).norm() == 0.0);
  CHECK(knee.rotational ==
        Eigen::Vector3d(0.00666, 0.006613, 0.000226).asDiagonal().toDenseMatrix());
}

TEST_CASE("urdf: Achilles contact spheres", "[urdf][achilles]") {
  const Model& model = achilles();
  REQUIRE(model.contact_spheres.size() == 6);
  CHECK(model.contact_boxes.empty());
  struct SphereRow {
    const char* name;
    const char* body;
    Vec3 centre;
    double radius;
  };
  const std::vector<SphereRow> rows = {
      {"left_foot_toe", "left_ankle_pitch", {0.09932, 0, -0.01259}, 0.039},
      {"left_foot_heel", "left_ankle_pitch", {-0.01859, 0, -0.01259}, 0.039},
      {"left_hand", "left_elbow_pitch", {0, 0, -0.192}, 0.031},
      {"right_foot_toe", "right_ankle_pitch", {0.09932, 0, -0.01259}, 0.039},
      {"right_foot_heel", "right_ankle_pitch", {-0.01859, 0, -0.01259}, 0.039},
      {"right_hand", "right_elbow_pitch", {0, 0, -0.192}, 0.031},
  };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    INFO(rows[i].name);
    const cimpc::ContactSphere& s = model.contact_spheres[i];
    CHECK(s.name == rows[i].name);
    CHECK(model.body_names[s.body] == rows[i].body);
    CHECK((s.p_BC - rows[i].centre).norm() < 1e-15);
    CHECK(s.radius == rows[i].radius);
  }
  // heel and toe centres 0.11791 m apart; foot origin 0.05159 m above flat ground
  CHECK((model.contact_spheres[0].p_BC - model.contact_spheres[1].p_BC).norm() ==
        Approx(0.11791).epsilon(1e-12));
  CHECK(-model.contact_spheres[0].p_BC.z() + model.contact_spheres[0].radius ==
        Approx(0.05159).epsilon(1e-12));
}

TEST_CASE("urdf: Achilles frames for every link", "[urdf][achilles]") {
  const Model& model = achilles();
  CHECK(model.frames.size() == 33);  // one per URDF link
  struct FrameRow {
    std::string name, body;
    Vec3 p;
  };
  std::vector<FrameRow> rows = {{"base_link", "base_link", Vec3::Zero()},
                                {"torso", "base_link", Vec3::Zero()},
                                {"static_com", "base_link", {-0.001, 0, -0.28}}};
  for (const std::string side : {"left", "right"}) {
    const double s = side == "left" ? 1.0 : -1.0;
    for (const char* l : {"hip_yaw", "hip_roll", "hip_pitch", "knee_pitch", "ankle_pitch",
                          "shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow_pitch"})
      rows.push_back({side + "_" + l, side + "_" + l, Vec3::Zero()});
    rows.push_back({side + "_hip_center", side + "_hip_pitch", {0, -s * 0.0395, 0}});
    rows.push_back({side + "_foot", side + "_ankle_pitch", Vec3::Zero()});
    rows.push_back({side + "_foot_toe", side + "_ankle_pitch", {0.09932, 0, -0.01259}});
    rows.push_back({side + "_foot_heel", side + "_ankle_pitch", {-0.01859, 0, -0.01259}});
    rows.push_back({side + "_shoulder_center", side + "_shoulder_roll", Vec3::Zero()});
    rows.push_back({side + "_hand", side + "_elbow_pitch", {0, 0, -0.192}});
  }
  REQUIRE(rows.size() == 33);
  for (const FrameRow& row : rows) {
    INFO("frame " << row.name);
    const int f = model.find_frame(row.name);
    REQUIRE(f >= 0);
    CHECK(model.body_names[model.frames[f].body] == row.body);
    CHECK(model.frames[f].X_BF.R.isIdentity(0.0));
    CHECK((model.frames[f].X_BF.p - row.p).norm() < 1e-15);
  }

  // geometric facts of the published joint table, with every joint at zero
  for (const std::string side : {"left", "right"}) {
    const double s = side == "left" ? 1.0 : -1.0;
    INFO(side);
    const Vec3 hip = pose_in_base_at_zero(model, side + "_hip_center").p;
    const Vec3 knee = pose_in_base_at_zero(model, side + "_knee_pitch").p;
    const Vec3 ankle = pose_in_base_at_zero(model, side + "_foot").p;
    CHECK((hip - Vec3(0, s * 0.090, -0.417)).norm() < 1e-14);
    CHECK((ankle - Vec3(0, s * 0.090, -0.967)).norm() < 1e-14);
    CHECK((knee - hip).norm() == Approx(0.275).epsilon(1e-13));
    CHECK((ankle - knee).norm() == Approx(0.275).epsilon(1e-13));
    // shoulders level with the base origin
    CHECK(pose_in_base_at_zero(model, side + "_shoulder_center").p.z() == 0.0);
  }
  // torso origin at 1.0186 m with the feet flat: 0.967 + 0.05159
  CHECK(-pose_in_base_at_zero(model, "left_foot").p.z() + 0.05159 == Approx(1.01859));
}
