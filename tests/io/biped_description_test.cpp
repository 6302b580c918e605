// The biped description (multibody/biped_description.hpp, io/biped_yaml.hpp): Achilles'
// file resolves to the layout the controllers use, and every mismatch is a named error.

#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "cimpc/control/walker_parameters.hpp"
#include "cimpc/io/biped_yaml.hpp"
#include "test_utils/models.hpp"

using namespace cimpc;

namespace {

std::string achilles_description_path() {
  return std::string(CIMPC_SOURCE_DIR) + "/examples/achilles/achilles.yaml";
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// the description text with one substring replaced (it must occur)
std::string achilles_description_with(const std::string& from, const std::string& to) {
  std::string text = read_text(achilles_description_path());
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

// the message of the error a description text gives against the Achilles model
std::string description_error(const std::string& text, const Model& model) {
  try {
    BipedDescription d = io::read_biped_description(io::load_yaml_string(text, "robot.yaml"));
    resolve_biped(model, d);
    control::check_walker_layout(model, d);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("Achilles' description resolves to the controllers' joint layout", "[io][biped]") {
  const Model model = io::load_urdf(test::achilles_urdf_path());
  const BipedDescription d = io::load_biped_description(achilles_description_path(), model);
  CHECK(d.name == "achilles");
  CHECK(d.urdf == std::string(CIMPC_SOURCE_DIR) + "/examples/achilles/achilles.urdf");
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const BipedSideDescription& s = d.side(side);
    const int first = 6 + 9 * static_cast<int>(side);
    INFO(side_name(side));
    REQUIRE(s.leg_v.size() == 5);
    REQUIRE(s.arm_v.size() == 4);
    for (int k = 0; k < 5; ++k) {
      CHECK(s.leg_v[k] == first + k);
      CHECK(s.leg_q[k] == first + k + 1);  // nq = nv + 1: the quaternion
    }
    for (int k = 0; k < 4; ++k) CHECK(s.arm_v[k] == first + 5 + k);
    CHECK(model.frames[s.foot_frame_id].name == std::string(side_name(side)) + "_foot");
  }
  REQUIRE(d.spheres.size() == model.contact_spheres.size());
  int heels = 0, toes = 0, hands = 0;
  for (const SphereRoleEntry& e : d.spheres) {
    heels += e.role == SphereRole::kHeel;
    toes += e.role == SphereRole::kToe;
    hands += e.role == SphereRole::kHand;
  }
  CHECK(heels == 2);
  CHECK(toes == 2);
  CHECK(hands == 2);
  CHECK_NOTHROW(control::check_walker_layout(model, d));
}

TEST_CASE("a description that does not match its robot is a named error", "[io][biped][errors]") {
  const Model model = io::load_urdf(test::achilles_urdf_path());
  struct Case {
    std::string from, to, message;
  };
  const std::vector<Case> cases = {
      {"left_knee_pitch_joint,", "left_knee_joint,",
       "robot description 'achilles': left leg: the model has no joint 'left_knee_joint'"},
      {"foot: left_foot", "foot: left_sole", "left foot: the model has no frame 'left_sole'"},
      {"  left_foot_toe: {side: left, role: toe}\n", "",
       "contact sphere 'left_foot_toe' has no role (heel, toe or hand)"},
      {"left_hand: {side: left, role: hand}", "left_palm: {side: left, role: hand}",
       "contact sphere 'left_palm': the model has no such sphere"},
      {"role: toe}", "role: sole}", "'contact_spheres.left_foot_toe.role' has unknown value 'sole'"},
      {"[left_hip_yaw_joint, left_hip_roll_joint,", "[left_hip_roll_joint,",
       "'legs.left.joints' has 4 names, expected 5"},
      {"[right_shoulder_pitch_joint,", "[left_shoulder_pitch_joint,",
       "right arm: joint 'left_shoulder_pitch_joint' is named twice"},
      // resolves, but the controllers' layout is not this one
      {"[left_hip_yaw_joint, left_hip_roll_joint,", "[left_hip_roll_joint, left_hip_yaw_joint,",
       "joint 'left_hip_roll_joint' is at v 7, expected 6"},
      {"{side: left, role: heel}", "{side: left, role: toe}",
       "contact sphere 'left_foot_heel' is described as left toe, but the metrics read left heel"},
      {"legs:", "lgs:", "unknown key 'lgs'"},
  };
  for (const Case& c : cases) {
    INFO(c.from << " -> " << c.to);
    const std::string message = description_error(achilles_description_with(c.from, c.to), model);
    CHECK_THAT(message, Catch::Contains(c.message));
  }
}

TEST_CASE("a URDF that does not match the description is a named error", "[io][biped][errors]") {
  const std::string urdf = read_text(test::achilles_urdf_path());
  const BipedDescription description = io::load_biped_description(achilles_description_path());
  const auto error = [&](const std::string& from, const std::string& to) {
    std::string text = urdf;
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    const Model model = io::load_urdf_string(text, {}, "robot.urdf");
    BipedDescription d = description;
    try {
      resolve_biped(model, d);
      control::check_walker_layout(model, d);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(error(R"(<joint name="left_elbow_pitch_joint" type="revolute")",
                   R"(<joint name="left_elbow_pitch_joint" type="prismatic")"),
             Catch::Contains("left arm: joint 'left_elbow_pitch_joint' is prismatic, expected revolute"));
  CHECK_THAT(error(R"(<joint name="right_hip_yaw_joint" type="revolute")",
                   R"(<joint name="right_hip_yaw_joint" type="fixed")"),
             Catch::Contains("right leg: the model has no joint 'right_hip_yaw_joint'"));
}
