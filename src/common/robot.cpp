#include "robot.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gaitevo {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

RobotSpec make_robot_spec(const Config& cfg) {
  const RobotConfig& r = cfg.robot;
  RobotSpec s;
  s.robot = r;
  s.controller = cfg.controller;

  const double z_ankle = r.foot_height;
  const double z_knee = z_ankle + r.shank_length;
  const double z_hip = z_knee + r.thigh_length;
  const double z_torso = z_hip + r.torso_height / 2;
  const double z_shoulder = z_hip + r.torso_height - r.arm_radius;
  const double y_hip = r.hip_spacing / 2;
  const double y_arm = r.torso_width / 2 + r.arm_radius;

  auto body = [&](std::string name, Shape shape, std::array<double, 3> size, std::array<double, 3> pos,
                  double mass, bool foot = false) {
    s.bodies.push_back({std::move(name), shape, size, pos, mass, foot});
    return int(s.bodies.size()) - 1;
  };
  // Capsule size: radius, cylinder length (the caps end at the joints).
  auto capsule = [](double radius, double joint_to_joint) {
    return std::array<double, 3>{radius, joint_to_joint - 2 * radius, 0};
  };

  s.torso = body("torso", Shape::Box, {r.torso_depth, r.torso_width, r.torso_height}, {0, 0, z_torso}, r.torso_mass);
  s.head = body("head", Shape::Sphere, {r.head_radius, 0, 0}, {0, 0, z_hip + r.torso_height + r.head_radius},
                r.head_mass);
  int arm[2][2], leg[2][3];
  for (int side = 0; side < 2; ++side) {
    const double sy = side == 0 ? 1.0 : -1.0;  // left is +y
    const std::string p = side == 0 ? "l_" : "r_";
    arm[side][0] = body(p + "upper_arm", Shape::Capsule, capsule(r.arm_radius, r.arm_length),
                        {0, sy * y_arm, z_shoulder - r.arm_length / 2}, r.upper_arm_mass);
    arm[side][1] = body(p + "lower_arm", Shape::Capsule, capsule(r.arm_radius, r.arm_length),
                        {0, sy * y_arm, z_shoulder - 1.5 * r.arm_length}, r.lower_arm_mass);
    leg[side][0] = body(p + "thigh", Shape::Capsule, capsule(r.leg_radius, r.thigh_length),
                        {0, sy * y_hip, z_hip - r.thigh_length / 2}, r.thigh_mass);
    leg[side][1] = body(p + "shank", Shape::Capsule, capsule(r.leg_radius, r.shank_length),
                        {0, sy * y_hip, z_knee - r.shank_length / 2}, r.shank_mass);
    leg[side][2] = body(p + "foot", Shape::Box, {r.foot_length, r.foot_width, r.foot_height},
                        {r.ankle_forward, sy * y_hip, r.foot_height / 2}, r.foot_mass, true);
  }
  s.left_foot = leg[0][2];
  s.right_foot = leg[1][2];

  auto joint = [&](std::string name, JointType type, int parent, int child, std::array<double, 3> anchor,
                   std::array<double, 3> axis) {
    s.joints.push_back({std::move(name), type, parent, child, anchor, axis, -1});
    return int(s.joints.size()) - 1;
  };
  auto axis = [&](int j, int dof, std::string name, const JointRange& range, double torque, double sign) {
    if (s.joints[j].first_axis < 0) s.joints[j].first_axis = int(s.axes.size());
    s.axes.push_back({std::move(name), j, dof, range.min_deg * kDeg, range.max_deg * kDeg, 0.0, torque, sign});
  };

  joint("neck", JointType::Fixed, s.torso, s.head, {0, 0, z_hip + r.torso_height}, {0, 0, 0});
  // Hips first: the network's outputs list legs, then arms. ODE angle = sign x anatomical angle
  // (ODE measures the parent's rotation relative to the child); the signs are checked by
  // tests/common/robot_test.cpp (positive flexion moves the foot forward...).
  for (int side = 0; side < 2; ++side) {
    const double sy = side == 0 ? 1.0 : -1.0;
    const std::string p = side == 0 ? "l_" : "r_";
    int j = joint(p + "hip", JointType::Ball, s.torso, leg[side][0], {0, sy * y_hip, z_hip}, {0, 0, 0});
    axis(j, 0, p + "hip_flexion", r.hip_flexion, r.hip_torque, 1.0);
    axis(j, 1, p + "hip_rotation", r.hip_rotation, r.hip_torque, -sy);
    axis(j, 2, p + "hip_abduction", r.hip_abduction, r.hip_torque, -sy);
  }
  for (int side = 0; side < 2; ++side) {
    const double sy = side == 0 ? 1.0 : -1.0;
    const std::string p = side == 0 ? "l_" : "r_";
    int k = joint(p + "knee", JointType::Hinge, leg[side][0], leg[side][1], {0, sy * y_hip, z_knee}, {0, 1, 0});
    axis(k, 0, p + "knee", r.knee, r.knee_torque, -1.0);
    int a = joint(p + "ankle", JointType::Hinge, leg[side][1], leg[side][2], {0, sy * y_hip, z_ankle}, {0, 1, 0});
    axis(a, 0, p + "ankle", r.ankle, r.ankle_torque, 1.0);
  }
  for (int side = 0; side < 2; ++side) {
    const double sy = side == 0 ? 1.0 : -1.0;
    const std::string p = side == 0 ? "l_" : "r_";
    int sh = joint(p + "shoulder", JointType::Hinge, s.torso, arm[side][0], {0, sy * y_arm, z_shoulder}, {0, 1, 0});
    axis(sh, 0, p + "shoulder", r.shoulder, r.shoulder_torque, 1.0);
    int el = joint(p + "elbow", JointType::Hinge, arm[side][0], arm[side][1],
                   {0, sy * y_arm, z_shoulder - r.arm_length}, {0, 1, 0});
    axis(el, 0, p + "elbow", r.elbow, r.elbow_torque, 1.0);
  }
  // The standing pose: 0 on every axis, clamped into its range.
  for (auto& a : s.axes) a.rest_rad = std::clamp(0.0, a.min_rad, a.max_rad);

  // Network inputs.
  s.input_names = {"l_contact", "r_contact"};
  for (auto& a : s.axes)
    if (s.joints[a.joint].type == JointType::Hinge) s.input_names.push_back(a.name + "_angle");
  for (auto& a : s.axes)
    if (s.joints[a.joint].type == JointType::Ball) s.input_names.push_back(a.name + "_rate");
  s.input_names.push_back("heading_sin");
  s.input_names.push_back("heading_cos");
  if (cfg.controller.tilt_inputs) {
    s.input_names.push_back("torso_pitch");
    s.input_names.push_back("torso_roll");
  }
  if (cfg.controller.gyro_inputs) {
    s.input_names.push_back("torso_pitch_rate");
    s.input_names.push_back("torso_roll_rate");
  }
  if (cfg.controller.clock_inputs) {
    s.input_names.push_back("clock_sin");
    s.input_names.push_back("clock_cos");
  }
  return s;
}

double total_mass(const RobotSpec& spec) {
  double m = 0;
  for (auto& b : spec.bodies) m += b.mass;
  return m;
}

}  // namespace gaitevo
