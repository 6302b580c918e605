// The biped description (multibody/biped_description.hpp, io/biped_yaml.hpp): Achilles'
// file resolves to the layout the controllers use, and every mismatch is a named error.

#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "cimpc/control/biped.hpp"
#include "cimpc/io/biped_yaml.hpp"
#include "test_utils/achilles_biped.hpp"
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
    const BipedDescription d = io::read_biped_description(io::load_yaml_string(text, "robot.yaml"));
    control::make_biped(model, d);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("Achilles' description resolves by name to its joint layout", "[io][biped]") {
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
  // the standing configuration: the named joints, the others 0, the quaternion normalized
  const Eigen::VectorXd expected = test::achilles::standing_configuration();
  REQUIRE(d.q_standing.size() == model.nq);
  CHECK(d.q_standing.head<4>() == expected.head<4>() / expected.head<4>().norm());
  CHECK(d.q_standing.tail(model.nq - 4) == expected.tail(model.nq - 4));
  CHECK(model.frames[static_cast<std::size_t>(d.com_frame_id)].name == "static_com");
}

TEST_CASE("the leg geometry is measured from the model: Achilles' URDF values, exactly", "[io][biped]") {
  const Model model = io::load_urdf(test::achilles_urdf_path());
  const control::Biped biped = control::make_biped(model, io::load_biped_description(achilles_description_path()));
  const hlip::LegGeometry expected = test::achilles::leg_geometry();
  const hlip::LegGeometry& g = biped.legs;
  CHECK(g.thigh_length == expected.thigh_length);
  CHECK(g.shank_length == expected.shank_length);
  CHECK(g.hip_center_left_T == expected.hip_center_left_T);
  CHECK(g.static_com_T == expected.static_com_T);
  CHECK(g.ankle_height == expected.ankle_height);
  CHECK(g.lower_limits == expected.lower_limits);
  CHECK(g.upper_limits == expected.upper_limits);
  CHECK(std::signbit(g.hip_center_left_T.x()) == false);  // +0, not -0
  const hlip::BodyLayout layout = test::achilles::layout();
  CHECK(biped.layout.nq == layout.nq);
  CHECK(biped.layout.nv == layout.nv);
  CHECK(biped.layout.leg_q == layout.leg_q);
  CHECK(biped.layout.arm_q == layout.arm_q);
  // without com_frame: the whole-body COM of the standing configuration, in the torso frame
  BipedDescription no_frame = io::load_biped_description(achilles_description_path());
  no_frame.com_frame.clear();
  const control::Biped by_com = control::make_biped(model, no_frame);
  Data data(model);
  forward_kinematics(model, data, biped.q_standing());
  const Eigen::Vector3d com_T = data.X_WB[1].R.transpose() * (center_of_mass(model, data) - data.X_WB[1].p);
  CHECK((by_com.legs.static_com_T - com_T).norm() < 1e-9);
  CHECK((by_com.legs.static_com_T - expected.static_com_T).norm() < 0.02);  // the marker is near the COM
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
      // resolves, but the legs do not have the IK's topology in this order
      {"[left_hip_yaw_joint, left_hip_roll_joint,", "[left_hip_roll_joint, left_hip_yaw_joint,",
       "left leg: hip yaw joint 'left_hip_roll_joint' turns about (1.000000, 0.000000, 0.000000)"},
      {"left_foot_toe: {side: left, role: toe}", "left_foot_toe: {side: left, role: heel}",
       "left leg: the foot needs a heel and a toe sphere"},
      {"left_foot_heel: {side: left, role: heel}", "left_foot_heel: {side: left, role: toe}",
       "left leg: the foot needs a heel and a toe sphere"},
      {"left_foot_toe: {side: left, role: toe}\n  left_foot_heel: {side: left, role: heel}",
       "left_foot_toe: {side: left, role: heel}\n  left_foot_heel: {side: left, role: toe}",
       "left leg: heel sphere 'left_foot_toe' is not behind toe sphere 'left_foot_heel' (are the roles swapped?)"},
      // the standing configuration
      {"    left_knee_pitch_joint: 1.0012", "    left_knee_joint: 1.0012",
       "standing: the model has no joint 'left_knee_joint'"},
      {"    left_knee_pitch_joint: 1.0012", "    left_knee_pitch_joint: 2.5",
       "standing: joint 'left_knee_pitch_joint' = 2.500000 is outside its limits [0.000000, 2.000000]"},
      {"base_quaternion: [1.0, 0.0, 0.0031, 0.0]", "base_quaternion: [1.0, 0.0, 0.1, 0.0]",
       "'standing.base_quaternion' is not unit (norm 1.004988"},
      {"base_position: [0.0, 0.0, 0.9501]", "base_position: [0.0, 0.9501]",
       "'standing.base_position' has 2 entries, expected 3"},
      {"com_frame: static_com", "com_frame: left_foot", "com_frame: frame 'left_foot' is not fixed to the base body"},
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
    try {
      control::make_biped(model, description);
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
