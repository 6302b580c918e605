// URDF loader on small inline models: fixed-joint merging against a hand computation, joint
// kinds, options, contact geometry, and every malformed-input case with its ParseError message.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <string>

#include <catch2/catch.hpp>

#include "cimpc/io/csv.hpp"
#include "cimpc/io/trajopt_output.hpp"
#include "cimpc/io/urdf.hpp"

namespace {

using cimpc::Model;
using cimpc::io::load_urdf_string;
using cimpc::io::UrdfOptions;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();

// URDF rpy, built independently of the library: R = Rz(yaw) Ry(pitch) Rx(roll)
Mat3 rpy_matrix(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Vec3::UnitZ()) * Eigen::AngleAxisd(p, Vec3::UnitY()) *
          Eigen::AngleAxisd(r, Vec3::UnitX()))
      .toRotationMatrix();
}

// about a point at offset d from the COM (parallel-axis theorem)
Mat3 shifted(const Mat3& I_c, double m, const Vec3& d) {
  return I_c + m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
}

std::string robot(const std::string& body) { return "<robot name=\"r\">\n" + body + "</robot>\n"; }

// the ParseError message of a malformed document (fails on no throw or another type)
std::string parse_error(const std::string& xml, const UrdfOptions& options = {}) {
  try {
    load_urdf_string(xml, options, "bad.urdf");
  } catch (const cimpc::ParseError& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("expected cimpc::ParseError, got: " << e.what());
  }
  FAIL("expected cimpc::ParseError, nothing was thrown");
  return "";
}

void check_error(const std::string& xml, std::initializer_list<const char*> parts,
                 const UrdfOptions& options = {}) {
  const std::string msg = parse_error(xml, options);
  INFO("message: " << msg);
  CHECK(msg.rfind("bad.urdf", 0) == 0);
  for (const char* part : parts) CHECK(msg.find(part) != std::string::npos);
}

const char* kLinkA = "<link name=\"a\"/>\n";
const char* kLinkB = "<link name=\"b\"/>\n";

std::string revolute(const std::string& name, const std::string& parent, const std::string& child,
                     const std::string& extra = "") {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/>" + extra + "</joint>\n";
}

}  // namespace

TEST_CASE("urdf: fixed joint merges inertia exactly", "[urdf]") {
  // a (root) --fixed, rotated and shifted--> b; both with rotated inertial frames
  const std::string xml = robot(R"(
  <link name="a">
    <inertial>
      <origin xyz="0.1 -0.2 0.05" rpy="0.3 -0.2 0.7"/>
      <mass value="2.0"/>
      <inertia ixx="0.3" iyy="0.2" izz="0.25" ixy="0.01" ixz="-0.02" iyz="0.03"/>
    </inertial>
  </link>
  <joint name="a_to_b" type="fixed">
    <parent link="a"/><child link="b"/>
    <origin xyz="0.4 0.1 -0.3" rpy="-0.5 0.25 1.1"/>
  </joint>
  <link name="b">
    <inertial>
      <origin xyz="-0.05 0.02 0.1" rpy="0.1 0.9 -0.4"/>
      <mass value="0.5"/>
      <inertia ixx="0.02" iyy="0.03" izz="0.04" ixy="-0.001" ixz="0.002" iyz="0.0005"/>
    </inertial>
  </link>
)");
  const Model model = load_urdf_string(xml);
  REQUIRE(model.nbodies == 2);
  REQUIRE(model.nq == 7);
  REQUIRE(model.nv == 6);

  // hand computation in a's frame
  Mat3 Ia, Ib;
  Ia << 0.3, 0.01, -0.02, 0.01, 0.2, 0.03, -0.02, 0.03, 0.25;
  Ib << 0.02, -0.001, 0.002, -0.001, 0.03, 0.0005, 0.002, 0.0005, 0.04;
  const Mat3 R_ab = rpy_matrix(-0.5, 0.25, 1.1);
  const Vec3 p_ab(0.4, 0.1, -0.3);
  const Mat3 Ra = rpy_matrix(0.3, -0.2, 0.7);
  const Mat3 Rb = R_ab * rpy_matrix(0.1, 0.9, -0.4);
  const Vec3 ca(0.1, -0.2, 0.05);
  const Vec3 cb = R_ab * Vec3(-0.05, 0.02, 0.1) + p_ab;
  const double m = 2.5;
  const Vec3 c = (2.0 * ca + 0.5 * cb) / m;
  const Mat3 I = shifted(Ra * Ia * Ra.transpose(), 2.0, ca - c) +
                 shifted(Rb * Ib * Rb.transpose(), 0.5, cb - c);

  const cimpc::Inertia& merged = model.inertia[1];
  CHECK(merged.mass == Approx(m).epsilon(1e-15));
  CHECK((merged.com - c).norm() < 1e-15);
  CHECK((merged.rotational - I).norm() < 1e-15);
  CHECK((merged.rotational - merged.rotational.transpose()).norm() == 0.0);

  // the merged link is a frame at the joint origin
  const cimpc::Frame& fb = model.frames[model.frame_id("b")];
  CHECK(fb.body == 1);
  CHECK((fb.X_BF.R - R_ab).norm() < 1e-15);
  CHECK((fb.X_BF.p - p_ab).norm() < 1e-15);
  CHECK(model.find_body("b") == -1);
}

TEST_CASE("urdf: chains of fixed joints compose; geometry moves to the body", "[urdf]") {
  // a --revolute--> b --fixed--> c --fixed--> d --revolute--> e
  const std::string xml = robot(R"(
  <link name="a"/>
  <link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial></link>
  <link name="c">
    <inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1"/></inertial>
    <collision><origin xyz="0 0 0.5"/><geometry><sphere radius="0.2"/></geometry></collision>
    <collision><origin xyz="0.1 0 0" rpy="0 0 1.5707963267948966"/>
      <geometry><box size="0.2 0.4 0.6"/></geometry></collision>
    <collision><geometry><cylinder radius="0.1" length="0.3"/></geometry></collision>
    <visual><geometry><sphere radius="5"/></geometry></visual>
  </link>
  <link name="d">
    <collision><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="e"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial></link>
  <joint name="ab" type="revolute"><parent link="a"/><child link="b"/>
    <axis xyz="0 0 2"/></joint>
  <joint name="bc" type="fixed"><parent link="b"/><child link="c"/>
    <origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/></joint>
  <joint name="cd" type="fixed"><parent link="c"/><child link="d"/>
    <origin xyz="0 2 0"/></joint>
  <joint name="de" type="continuous"><parent link="d"/><child link="e"/>
    <origin xyz="0 0 3"/><limit effort="7"/></joint>
)");
  UrdfOptions fixed_base;
  fixed_base.floating_base = false;
  const Model model = load_urdf_string(xml, fixed_base);
  REQUIRE(model.nbodies == 3);  // world, b, e
  REQUIRE(model.nq == 2);
  CHECK(!model.has_floating_base());
  const int b = model.body_id("b"), e = model.body_id("e");
  CHECK(model.parent[b] == 0);  // the root a is welded to the world
  CHECK(model.parent[e] == b);
  CHECK(model.axis[b] == Vec3::UnitZ());  // normalized

  // X_bd = X_bc X_cd: rotation 90 deg about z, then 2 along c's y = -2 along b's x
  const Mat3 Rz = rpy_matrix(0, 0, std::numbers::pi / 2);
  const cimpc::Frame& fd = model.frames[model.frame_id("d")];
  CHECK(fd.body == b);
  CHECK((fd.X_BF.p - Vec3(-1, 0, 0)).norm() < 1e-15);
  CHECK((fd.X_BF.R - Rz).norm() < 1e-15);
  CHECK((model.X_PJ[e].p - Vec3(-1, 0, 3)).norm() < 1e-15);
  CHECK((model.X_PJ[e].R - Rz).norm() < 1e-15);
  CHECK(model.frames[model.frame_id("a")].body == 0);

  // mass of c merged into b at c's origin (1, 0, 0)
  CHECK(model.inertia[b].mass == 2.0);
  CHECK((model.inertia[b].com - Vec3(0.5, 0, 0)).norm() < 1e-15);

  // contact geometry: c has a sphere and a box (the cylinder is skipped), d one sphere
  REQUIRE(model.contact_spheres.size() == 2);
  REQUIRE(model.contact_boxes.size() == 1);
  CHECK(model.contact_spheres[0].name == "c_0");
  CHECK(model.contact_spheres[0].body == b);
  CHECK((model.contact_spheres[0].p_BC - Vec3(1, 0, 0.5)).norm() < 1e-15);
  CHECK(model.contact_spheres[0].radius == 0.2);
  CHECK(model.contact_boxes[0].name == "c_1");
  CHECK((model.contact_boxes[0].X_BO.p - Vec3(1, 0.1, 0)).norm() < 1e-15);
  CHECK((model.contact_boxes[0].X_BO.R - Rz * Rz).norm() < 1e-15);
  CHECK(model.contact_boxes[0].half_extents == Vec3(0.1, 0.2, 0.3));
  CHECK(model.contact_spheres[1].name == "d");
  CHECK((model.contact_spheres[1].p_BC - Vec3(-1, 0, 0)).norm() < 1e-15);

  // continuous: no position bounds, effort kept, velocity unbounded
  CHECK(model.lower_position_limit[1] == -kInf);
  CHECK(model.upper_position_limit[1] == kInf);
  CHECK(model.effort_limit[1] == 7.0);
  CHECK(model.velocity_limit[1] == kInf);
  // revolute without <limit>: unbounded (Drake's rule)
  CHECK(model.lower_position_limit[0] == -kInf);
  CHECK(model.effort_limit[0] == kInf);
}

TEST_CASE("urdf: body numbering is depth-first in joint file order", "[urdf]") {
  // links listed in a scrambled order; joints: r->x, x->x1, r->y, x1->x2 (x2 still inside x)
  const std::string xml = robot(R"(
  <link name="x2"/><link name="y"/><link name="r"/><link name="x1"/><link name="x"/>
  <joint name="jx" type="prismatic"><parent link="r"/><child link="x"/></joint>
  <joint name="jx1" type="revolute"><parent link="x"/><child link="x1"/><axis xyz="0 1 0"/></joint>
  <joint name="jy" type="revolute"><parent link="r"/><child link="y"/></joint>
  <joint name="jx2" type="revolute"><parent link="x1"/><child link="x2"/></joint>
)");
  const Model model = load_urdf_string(xml);
  REQUIRE(model.nbodies == 6);
  const char* order[] = {"world", "r", "x", "x1", "x2", "y"};
  for (int b = 0; b < 6; ++b) CHECK(model.body_names[b] == order[b]);
  CHECK(model.joint_names[1] == "root_joint");
  CHECK(model.joint_type[1] == cimpc::JointType::kFree);
  CHECK(model.joint_type[2] == cimpc::JointType::kPrismatic);
  CHECK(model.axis[2] == Vec3::UnitX());  // URDF default axis
  CHECK(model.idx_v[5] == 9);
}

TEST_CASE("urdf: a floating joint under a world-welded root", "[urdf]") {
  const std::string xml = robot(R"(
  <link name="world"/>
  <link name="base"><inertial><mass value="3"/><inertia ixx="1" iyy="1" izz="1"/></inertial>
  </link>
  <link name="arm"/>
  <joint name="float" type="floating"><parent link="world"/><child link="base"/></joint>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/></joint>
)");
  UrdfOptions fixed_base;
  fixed_base.floating_base = false;
  const Model model = load_urdf_string(xml, fixed_base);
  CHECK(model.nq == 8);
  CHECK(model.nv == 7);
  CHECK(model.has_floating_base());
  CHECK(model.joint_names[1] == "float");
  CHECK(model.body_id("base") == 1);
  CHECK(model.inertia[1].mass == 3.0);
  // with the default floating base, a floating joint would sit inside the tree
  check_error(xml, {"link 'world'", "floating_base = false"});
  std::string ground = xml;
  for (std::size_t at; (at = ground.find("\"world\"")) != std::string::npos;)
    ground.replace(at, 7, "\"ground\"");
  check_error(ground, {"bad.urdf:7:", "joint 'float'", "floating joint inside the tree"});
}

TEST_CASE("urdf: a chain of 30 000 fixed links loads (no recursion on the call stack)", "[urdf]") {
  // 3.2 MB of URDF: the recursive builder overflowed the stack (exit 139) here
  constexpr int kLinks = 30000;
  std::string body = "<link name=\"l0\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\"/>"
                     "</inertial></link>\n";
  for (int i = 1; i < kLinks; ++i) {
    body += "<link name=\"l" + std::to_string(i) + "\"/>\n";
    body += "<joint name=\"j" + std::to_string(i) + "\" type=\"fixed\"><origin xyz=\"0 0 0.001\"/><parent link=\"l" +
            std::to_string(i - 1) + "\"/><child link=\"l" + std::to_string(i) + "\"/></joint>\n";
  }
  const Model model = load_urdf_string(robot(body));
  CHECK(model.nbodies == 2);  // world and the floating root; every other link merged into it
  CHECK(static_cast<int>(model.frames.size()) >= kLinks);
  const int last = model.frame_id("l" + std::to_string(kLinks - 1));
  CHECK(model.frames[last].X_BF.p.z() == Approx(0.001 * (kLinks - 1)));
}

TEST_CASE("urdf: an axis with huge entries is normalized, not zeroed", "[urdf]") {
  // |(0, 1e200, 0)| overflows to inf: the axis became (0, 0, 0) and the joint carried no load
  const Model model = load_urdf_string(robot(std::string(kLinkA) + kLinkB +
                                             "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/>"
                                             "<child link=\"b\"/><axis xyz=\"0 1e200 0\"/></joint>\n"));
  CHECK(model.axis[2] == Vec3::UnitY());
  CHECK_NOTHROW(load_urdf_string(robot(std::string(kLinkA) + kLinkB +
                                       "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/>"
                                       "<child link=\"b\"/><axis xyz=\"1e300 -1e300 0\"/></joint>\n")));
}

TEST_CASE("urdf: load_urdf names an unreadable file", "[urdf][errors]") {
  CHECK_THROWS_AS(cimpc::io::load_urdf("/nonexistent/robot.urdf"), cimpc::ParseError);
  CHECK_THROWS_WITH(cimpc::io::load_urdf("/nonexistent/robot.urdf"),
                    Catch::Contains("/nonexistent/robot.urdf: cannot open"));
}

TEST_CASE("urdf: malformed XML and document structure", "[urdf][errors]") {
  check_error("<robot>\n<link name=\"a\">\n</robot>\n", {"bad.urdf:", "XML syntax error"});
  check_error("<model/>", {"bad.urdf:1:", "no <robot>"});
  check_error("", {"bad.urdf: the document is empty"});
  check_error(" \n\t\n", {"the document is empty"});
  check_error(robot(""), {"no <link>"});
  check_error(robot("<link/>"), {"<link>", "missing name"});
  check_error(robot(std::string(kLinkA) + kLinkA), {"bad.urdf:3:", "link 'a'", "duplicate"});
  check_error(robot(std::string(kLinkA) + kLinkB + "<link name=\"c\"/>\n" +
                    revolute("j", "a", "b") + revolute("j", "a", "c")),
              {"bad.urdf:6:", "joint 'j'", "duplicate joint name"});
}

TEST_CASE("urdf: malformed tree", "[urdf][errors]") {
  const std::string ab = std::string(kLinkA) + kLinkB;
  // missing parent or child, unknown link
  check_error(robot(ab + "<joint name=\"j\" type=\"fixed\"><child link=\"b\"/></joint>\n"),
              {"bad.urdf:4:", "joint 'j'", "missing <parent"});
  check_error(robot(ab + "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/></joint>\n"),
              {"joint 'j'", "missing <child"});
  check_error(robot(ab + "<joint name=\"j\" type=\"fixed\"><parent/><child link=\"b\"/></joint>"),
              {"joint 'j'", "missing <parent"});
  check_error(robot(ab + revolute("j", "a", "zz")), {"joint 'j' <child>", "unknown link 'zz'"});
  // two parents
  check_error(
      robot(ab + "<link name=\"c\"/>\n" + revolute("j1", "a", "b") + revolute("j2", "c", "b")),
      {"bad.urdf:6:", "joint 'j2'", "link 'b' has two parents", "'j1'"});
  // several roots
  check_error(robot(ab + "<link name=\"c\"/>\n" + revolute("j", "a", "b")),
              {"several root links", "'a'", "'c'"});
  // a cycle beside a valid root
  check_error(
      robot(ab + "<link name=\"c\"/>\n" + revolute("j1", "b", "c") + revolute("j2", "c", "b")),
      {"cycle", "'b'", "'c'"});
  // every link in a cycle: no root at all
  check_error(robot(ab + revolute("j1", "a", "b") + revolute("j2", "b", "a")),
              {"cycle", "no root link"});
  check_error(robot(std::string(kLinkA) + revolute("self", "a", "a")), {"joint 'self'", "cycle"});
}

TEST_CASE("urdf: malformed joints", "[urdf][errors]") {
  const std::string ab = std::string(kLinkA) + kLinkB;
  check_error(robot(ab + "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>\n"
                         "<mimic joint=\"k\" multiplier=\"2\"/></joint>\n"),
              {"joint 'j' <mimic>", "mimic joints are not supported"});
  check_error(robot(ab + "<joint name=\"j\" type=\"ball\"><parent link=\"a\"/>"
                         "<child link=\"b\"/></joint>\n"),
              {"bad.urdf:4:", "joint 'j'", "unknown joint type 'ball'"});
  check_error(robot(ab + "<joint name=\"j\"><parent link=\"a\"/><child link=\"b\"/></joint>"),
              {"joint 'j'", "missing attribute 'type'"});
  check_error(robot(ab + "<joint name=\"j\" type=\"planar\"><parent link=\"a\"/>"
                         "<child link=\"b\"/></joint>"),
              {"joint 'j'", "planar"});
  check_error(robot(ab + revolute("j", "a", "b", "<axis xyz=\"0 0 0\"/>")),
              {"joint 'j' <axis>", "zero axis"});
  check_error(robot(ab + revolute("j", "a", "b", "<limit lower=\"1\" upper=\"-1\"/>")),
              {"joint 'j' <limit>", "lower limit 1 > upper limit -1"});
  check_error(robot(ab + revolute("j", "a", "b", "<limit effort=\"-1\"/>")),
              {"joint 'j' <limit>", "negative effort"});
  check_error(robot(ab + revolute("j", "a", "b", "<limit velocity=\"-2\"/>")),
              {"joint 'j' <limit>", "negative velocity"});
  check_error(robot(ab + revolute("j", "a", "b", "<dynamics damping=\"-0.1\"/>")),
              {"joint 'j' <dynamics>", "negative damping"});
  // a zero axis is fine where no axis is used
  CHECK_NOTHROW(load_urdf_string(robot(ab + "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/>"
                                            "<child link=\"b\"/><axis xyz=\"0 0 0\"/></joint>")));
}

TEST_CASE("urdf: bad numbers", "[urdf][errors]") {
  const std::string ab = std::string(kLinkA) + kLinkB;
  for (const char* xyz :
       {"1 2", "1 2 3 4", "a b c", "1 nan 0", "inf 0 0", "1.0x 0 0", "1,2,3", "", "1e999 0 0"}) {
    INFO("xyz = \"" << xyz << "\"");
    check_error(robot(ab + revolute("j", "a", "b", std::string("<origin xyz=\"") + xyz + "\"/>")),
                {"bad.urdf:4:", "joint 'j' <origin>", "attribute 'xyz'", "3 finite numbers"});
  }
  check_error(robot(ab + revolute("j", "a", "b", "<limit upper=\"pi\"/>")),
              {"joint 'j' <limit>", "attribute 'upper' = \"pi\"", "a finite number"});
  check_error(robot("<link name=\"a\"><inertial><mass value=\"NaN\"/>"
                    "<inertia ixx=\"1\" iyy=\"1\" izz=\"1\"/></inertial></link>"),
              {"link 'a' <inertial> <mass>", "'value'"});
  check_error(robot("<link name=\"a\"><collision><geometry><sphere radius=\"x\"/></geometry>"
                    "</collision></link>"),
              {"link 'a' <collision> <sphere>", "'radius'"});
  // leading '+' and surrounding whitespace are valid numbers
  const Model model =
      load_urdf_string(robot(ab + revolute("j", "a", "b", "<origin xyz=\" +1  -2e-1\t3 \"/>")));
  CHECK(model.X_PJ[2].p == Vec3(1, -0.2, 3));
}

TEST_CASE("urdf: malformed inertials and geometry", "[urdf][errors]") {
  auto link_with = [](const std::string& inside) {
    return robot("<link name=\"a\">\n" + inside + "\n</link>\n");
  };
  auto inertial = [](const std::string& mass, const std::string& inertia) {
    return "<inertial><mass value=\"" + mass + "\"/><inertia " + inertia + "/></inertial>";
  };
  check_error(link_with(inertial("-1", "ixx=\"1\" iyy=\"1\" izz=\"1\"")),
              {"bad.urdf:3:", "link 'a' <inertial> <mass>", "negative mass"});
  check_error(link_with(inertial("1", "ixx=\"1\" iyy=\"-1\" izz=\"1\"")),
              {"link 'a' <inertial> <inertia>", "not positive definite"});
  check_error(link_with(inertial("1", "ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"2\"")),
              {"link 'a' <inertial> <inertia>", "not positive definite"});
  check_error(link_with(inertial("1", "ixx=\"1\" iyy=\"1\" izz=\"3\"")),
              {"link 'a' <inertial> <inertia>", "triangle inequality"});
  check_error(link_with("<inertial><inertia ixx=\"1\" iyy=\"1\" izz=\"1\"/></inertial>"),
              {"link 'a' <inertial>", "missing <mass>"});
  check_error(link_with("<inertial><mass value=\"1\"/></inertial>"),
              {"link 'a' <inertial>", "missing <inertia>"});
  check_error(link_with("<collision><geometry><sphere radius=\"0\"/></geometry></collision>"),
              {"link 'a' <collision> <sphere>", "non-positive sphere radius"});
  check_error(link_with("<collision><geometry><sphere radius=\"-1\"/></geometry></collision>"),
              {"non-positive sphere radius"});
  check_error(link_with("<collision><geometry><box size=\"1 0 1\"/></geometry></collision>"),
              {"link 'a' <collision> <box>", "non-positive box size"});
  check_error(link_with("<collision><origin xyz=\"0 0\"/>"
                        "<geometry><sphere radius=\"1\"/></geometry></collision>"),
              {"link 'a' <collision> <origin>", "attribute 'xyz'"});
  check_error(link_with("<collision><sphere radius=\"1\"/></collision>"),
              {"link 'a' <collision>", "missing <geometry>"});

  // allowed: zero-mass links, point masses, a triangle inequality met with equality
  CHECK_NOTHROW(load_urdf_string(link_with(inertial("0", "ixx=\"0\""))));
  CHECK_NOTHROW(load_urdf_string(link_with(inertial("1", "ixx=\"0\""))));
  CHECK_NOTHROW(load_urdf_string(link_with(inertial("1", "ixx=\"1\" iyy=\"1\" izz=\"2\""))));
}

TEST_CASE("urdf: joint names with commas, quotes or line breaks stay one CSV column", "[urdf][csv]") {
  CHECK(cimpc::io::csv_field("hip") == "hip");
  CHECK(cimpc::io::csv_field("q_a,b") == "\"q_a,b\"");
  CHECK(cimpc::io::csv_field("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(cimpc::io::csv_field("two\nlines") == "\"two\nlines\"");
  // a joint named "knee, left" through the trajectory writer's header: 1 + nq fields
  const Model model = load_urdf_string(robot(std::string(kLinkA) + kLinkB +
                                             "<joint name=\"knee, left\" type=\"revolute\"><parent link=\"a\"/>"
                                             "<child link=\"b\"/></joint>\n"));
  cimpc::idto::Solution solution;
  solution.q = {cimpc::neutral(model), cimpc::neutral(model)};
  solution.v = solution.tau = {Eigen::VectorXd::Zero(model.nv), Eigen::VectorXd::Zero(model.nv)};
  const std::string dir = (std::filesystem::temp_directory_path() / "cimpc_urdf_csv_test").string();
  std::filesystem::remove_all(dir);
  cimpc::io::write_trajopt_output(dir, model, 0.1, solution, cimpc::idto::SolverStats());
  std::ifstream q_csv(dir + "/q.csv");
  std::string header;
  std::getline(q_csv, header);
  // fields outside quotes: t, the 7 free-joint coordinates, the joint
  int fields = 1;
  bool quoted = false;
  for (char c : header) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) ++fields;
  }
  CHECK(fields == 1 + model.nq);
  CHECK(header.substr(header.rfind(",\"") + 1) == "\"knee, left\"");
  std::filesystem::remove_all(dir);
}
