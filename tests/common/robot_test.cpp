// The robot is Table 1's: bodies, joint types, sizes; and each axis moves the way its
// name says.
#include <gtest/gtest.h>

#include <cmath>

#include "robot.hpp"
#include "test_util.hpp"
#include "trial.hpp"

using namespace gaitevo;

TEST(Robot, HasTheBodiesAndJointsOfTable1) {
  const RobotSpec s = make_robot_spec(Config{});
  ASSERT_EQ(s.bodies.size(), 12u);
  ASSERT_EQ(s.joints.size(), 11u);
  int boxes = 0, capsules = 0, spheres = 0, fixed = 0, hinges = 0, balls = 0;
  for (auto& b : s.bodies) (b.shape == Shape::Box ? boxes : b.shape == Shape::Capsule ? capsules : spheres)++;
  for (auto& j : s.joints) (j.type == JointType::Fixed ? fixed : j.type == JointType::Hinge ? hinges : balls)++;
  EXPECT_EQ(boxes, 3);
  EXPECT_EQ(capsules, 8);
  EXPECT_EQ(spheres, 1);
  EXPECT_EQ(fixed, 1);
  EXPECT_EQ(hinges, 8);
  EXPECT_EQ(balls, 2);
  EXPECT_EQ(s.axes.size(), 14u);  // 8 hinges + 2 x 3 ball axes
}

TEST(Robot, DimensionsFollowTable1) {
  const RobotSpec s = make_robot_spec(Config{});
  auto body = [&](const std::string& n) {
    for (auto& b : s.bodies)
      if (b.name == n) return b;
    ADD_FAILURE() << "no body " << n;
    return s.bodies[0];
  };
  EXPECT_DOUBLE_EQ(body("head").size[0], 0.188);
  EXPECT_DOUBLE_EQ(body("torso").size[0], 0.25);
  EXPECT_DOUBLE_EQ(body("torso").size[1], 0.90);
  EXPECT_DOUBLE_EQ(body("torso").size[2], 1.00);
  for (const char* side : {"l_", "r_"}) {
    auto foot = body(std::string(side) + "foot");
    EXPECT_DOUBLE_EQ(foot.size[0], 0.50);
    EXPECT_DOUBLE_EQ(foot.size[1], 0.40);
    EXPECT_DOUBLE_EQ(foot.size[2], 0.10);
    auto thigh = body(std::string(side) + "thigh");
    EXPECT_DOUBLE_EQ(thigh.size[0], 0.10);                       // radius: 0.20 diameter
    EXPECT_NEAR(thigh.size[1] + 2 * thigh.size[0], 0.70, 1e-12);  // 0.70 end to end
    auto arm = body(std::string(side) + "upper_arm");
    EXPECT_DOUBLE_EQ(arm.size[0], 0.07);
    EXPECT_NEAR(arm.size[1] + 2 * arm.size[0], 0.44, 1e-12);
  }
  EXPECT_NEAR(total_mass(s), 71.0, 1e-9);
}

// Drives one axis towards +1 (its upper limit) in zero gravity and reports where the
// child body went relative to its joint.
struct AxisProbe {
  std::array<double, 3> child_offset;  // child centre in the parent's frame, after 1 s
  std::array<double, 3> child_offset0; // the same at the start
  double angle_end;                    // the axis' measured angle at the end, rad
};

AxisProbe probe(const std::string& engine, const std::string& axis_name, double bias_gene,
                const std::string& measured = "") {
  Config cfg;
  cfg.trial.engine = engine;
  cfg.trial.gravity = 0;
  cfg.trial.duration = 1.0;
  cfg.trial.stop_on_fall = false;
  cfg.trial.fall_on_body_contact = false;
  cfg.robot.foot_height = 0.1;
  const RobotSpec s = make_robot_spec(cfg);
  std::vector<double> bias(s.axes.size(), 0.5);
  // range mapping: output 0 is the middle of the range; use "rest" so 0 holds the pose.
  cfg.controller.output_mapping = "rest";
  int ax = -1;
  for (std::size_t i = 0; i < s.axes.size(); ++i)
    if (s.axes[i].name == axis_name) ax = int(i);
  EXPECT_GE(ax, 0) << axis_name;
  bias[std::size_t(ax)] = bias_gene;
  TrialRecording rec;
  rec.want_frames = true;
  rec.want_trace = true;
  const RobotSpec s2 = make_robot_spec(cfg);
  run_trial(s2, test::constant_output_genes(s2, bias), cfg, &rec);
  const JointSpec& j = s2.joints[std::size_t(s2.axes[std::size_t(ax)].joint)];
  std::size_t c = std::size_t(j.child);
  for (std::size_t b = 0; b < s2.bodies.size(); ++b)
    if (s2.bodies[b].name == measured) c = b;
  AxisProbe p;
  const auto& f1 = rec.frames.back();
  // The child's centre in the parent's frame (the whole robot floats and counter-rotates,
  // so world coordinates would mislead). At the start both frames are the world's.
  const std::size_t pb = std::size_t(j.parent);
  const double* pp = &f1[1 + 7 * pb];
  const double w = pp[3], x = pp[4], y = pp[5], z = pp[6];
  // rotation matrix of the parent (body to world)
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  double d[3];
  for (int k = 0; k < 3; ++k) d[k] = f1[1 + 7 * c + std::size_t(k)] - pp[k];
  for (int k = 0; k < 3; ++k) {
    const std::size_t uk = std::size_t(k);
    p.child_offset0[uk] = s2.bodies[c].pos[uk] - s2.bodies[pb].pos[uk];
    p.child_offset[uk] = R[0][k] * d[0] + R[1][k] * d[1] + R[2][k] * d[2];  // R^T d
  }
  p.angle_end = rec.trace.back()[1 + std::size_t(ax)];
  return p;
}

// The signed joint directions, in every engine this build has.
class RobotAxes : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Engines, RobotAxes, ::testing::ValuesIn(test::engines()),
                         [](const auto& info) { return info.param; });

TEST_P(RobotAxes, PositiveHipFlexionSwingsTheLegForward) {
  for (const char* side : {"l_", "r_"}) {
    auto p = probe(GetParam(), std::string(side) + "hip_flexion", 1.0);
    EXPECT_GT(p.child_offset[0] - p.child_offset0[0], 0.1) << side;
    EXPECT_GT(p.angle_end, 0.3) << side;
  }
}

TEST_P(RobotAxes, PositiveHipAbductionMovesTheLegOutward) {
  auto l = probe(GetParam(), "l_hip_abduction", 1.0);
  auto r = probe(GetParam(), "r_hip_abduction", 1.0);
  EXPECT_GT(l.child_offset[1] - l.child_offset0[1], 0.05);
  EXPECT_LT(r.child_offset[1] - r.child_offset0[1], -0.05);
  EXPECT_GT(l.angle_end, 0.2);
  EXPECT_GT(r.angle_end, 0.2);
}

TEST_P(RobotAxes, PositiveKneeFlexionMovesTheShankBack) {
  for (const char* side : {"l_", "r_"}) {
    auto p = probe(GetParam(), std::string(side) + "knee", 1.0);
    EXPECT_LT(p.child_offset[0] - p.child_offset0[0], -0.1) << side;
    EXPECT_GT(p.angle_end, 0.5) << side;
  }
}

TEST_P(RobotAxes, PositiveAnkleLiftsTheToes) {
  for (const char* side : {"l_", "r_"}) {
    auto p = probe(GetParam(), std::string(side) + "ankle", 1.0);
    EXPECT_GT(p.child_offset[2] - p.child_offset0[2], 0.01) << side;  // foot centre (ahead of ankle) rises
    EXPECT_GT(p.angle_end, 0.2) << side;
  }
}

TEST_P(RobotAxes, PositiveShoulderAndElbowSwingTheArmForward) {
  for (const char* side : {"l_", "r_"}) {
    auto p = probe(GetParam(), std::string(side) + "shoulder", 1.0);
    EXPECT_GT(p.child_offset[0] - p.child_offset0[0], 0.05) << side;
    auto e = probe(GetParam(), std::string(side) + "elbow", 1.0);
    EXPECT_GT(e.child_offset[0] - e.child_offset0[0], 0.05) << side;
  }
}

TEST_P(RobotAxes, HipRotationTurnsTheToesOutward) {
  // the foot's centre lies ahead of the ankle, so turning the toes out moves it outward
  auto l = probe(GetParam(), "l_hip_rotation", 1.0, "l_foot");
  EXPECT_GT(l.angle_end, 0.1);
  EXPECT_GT(l.child_offset[1] - l.child_offset0[1], 0.02);
  auto r = probe(GetParam(), "r_hip_rotation", 1.0, "r_foot");
  EXPECT_GT(r.angle_end, 0.1);
  EXPECT_LT(r.child_offset[1] - r.child_offset0[1], -0.02);
}
