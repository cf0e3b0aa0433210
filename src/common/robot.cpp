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

  // perturb.torso_mass_scale is a trial condition that changes only this mass.
  const double torso_mass = cfg.perturb.torso_mass_scale == 1.0 ? r.torso_mass : r.torso_mass * cfg.perturb.torso_mass_scale;
  s.torso = body("torso", Shape::Box, {r.torso_depth, r.torso_width, r.torso_height}, {0, 0, z_torso}, torso_mass);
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
    s.joints.push_back({std::move(name), type, parent, child, anchor, axis});
    return int(s.joints.size()) - 1;
  };
  auto axis = [&](int j, int dof, AxisRole role, int side, std::string name, const JointRange& range, double torque,
                  double sign) {
    s.axes.push_back({std::move(name), j, dof, range.min_deg * kDeg, range.max_deg * kDeg, 0.0, torque, sign, role,
                      side, -1});
  };

  joint("neck", JointType::Fixed, s.torso, s.head, {0, 0, z_hip + r.torso_height}, {0, 0, 0});
  // Hips first: the network's outputs list legs, then arms. ODE angle = sign x anatomical angle
  // (ODE measures the parent's rotation relative to the child); the signs are checked by
  // tests/common/robot_test.cpp (positive flexion moves the foot forward...).
  for (int side = 0; side < 2; ++side) {
    const double sy = side == 0 ? 1.0 : -1.0;
    const std::string p = side == 0 ? "l_" : "r_";
    int j = joint(p + "hip", JointType::Ball, s.torso, leg[side][0], {0, sy * y_hip, z_hip}, {0, 0, 0});
    axis(j, 0, AxisRole::HipFlexion, side, p + "hip_flexion", r.hip_flexion, r.hip_torque, 1.0);
    axis(j, 1, AxisRole::HipRotation, side, p + "hip_rotation", r.hip_rotation, r.hip_torque, -sy);
    axis(j, 2, AxisRole::HipAbduction, side, p + "hip_abduction", r.hip_abduction, r.hip_torque, -sy);
  }
  for (int side = 0; side < 2; ++side) {
    const double sy = side == 0 ? 1.0 : -1.0;
    const std::string p = side == 0 ? "l_" : "r_";
    int k = joint(p + "knee", JointType::Hinge, leg[side][0], leg[side][1], {0, sy * y_hip, z_knee}, {0, 1, 0});
    axis(k, 0, AxisRole::Knee, side, p + "knee", r.knee, r.knee_torque, -1.0);
    int a = joint(p + "ankle", JointType::Hinge, leg[side][1], leg[side][2], {0, sy * y_hip, z_ankle}, {0, 1, 0});
    axis(a, 0, AxisRole::Ankle, side, p + "ankle", r.ankle, r.ankle_torque, 1.0);
  }
  for (int side = 0; side < 2; ++side) {
    const double sy = side == 0 ? 1.0 : -1.0;
    const std::string p = side == 0 ? "l_" : "r_";
    int sh = joint(p + "shoulder", JointType::Hinge, s.torso, arm[side][0], {0, sy * y_arm, z_shoulder}, {0, 1, 0});
    axis(sh, 0, AxisRole::Shoulder, side, p + "shoulder", r.shoulder, r.shoulder_torque, 1.0);
    int el = joint(p + "elbow", JointType::Hinge, arm[side][0], arm[side][1],
                   {0, sy * y_arm, z_shoulder - r.arm_length}, {0, 1, 0});
    axis(el, 0, AxisRole::Elbow, side, p + "elbow", r.elbow, r.elbow_torque, 1.0);
  }
  // The standing pose: 0 on every axis, clamped into its range.
  for (auto& a : s.axes) a.rest_rad = std::clamp(0.0, a.min_rad, a.max_rad);

  // Each axis's counterpart on the other side (the mirrored controller, symmetric reflexes).
  for (auto& a : s.axes) a.mirror = find_axis(s, a.role, 1 - a.side);

  s.sensors = make_sensor_table(s, cfg.controller);
  for (const SensorSpec& x : s.sensors) s.input_names.push_back(x.name);
  return s;
}

int find_axis(const RobotSpec& spec, AxisRole role, int side) {
  for (std::size_t i = 0; i < spec.axes.size(); ++i)
    if (spec.axes[i].role == role && spec.axes[i].side == side) return int(i);
  return -1;
}

const AxisSpec* axis_of_joint(const RobotSpec& spec, std::size_t joint, int dof) {
  for (const AxisSpec& a : spec.axes)
    if (std::size_t(a.joint) == joint && a.dof == dof) return &a;
  return nullptr;
}

double total_mass(const RobotSpec& spec) {
  double m = 0;
  for (auto& b : spec.bodies) m += b.mass;
  return m;
}

}  // namespace gaitevo
