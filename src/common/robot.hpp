#pragma once
// The paper's humanoid (Table 1): 12 bodies, 11 joints, assembled as chains from the feet.
// RobotSpec is the read-only model of a trial: bodies, joints, the actuator table (axes) and
// the sensor table (sensors.hpp). The world stage (world.hpp) builds it in a physics engine.
#include <array>
#include <string>
#include <vector>

#include "config.hpp"
#include "sensors.hpp"

namespace gaitevo {

enum class Shape { Box, Capsule, Sphere };
enum class JointType { Fixed, Hinge, Ball };

struct BodySpec {
  std::string name;
  Shape shape;
  std::array<double, 3> size;  // box: x y z extents; capsule: radius, cylinder length, 0;
                               // sphere: radius, 0, 0 (m). Capsules lie along z.
  std::array<double, 3> pos;   // centre at the start, m (x forward, y left, z up)
  double mass;                 // kg
  bool is_foot;
};

struct JointSpec {
  std::string name;
  JointType type;
  int parent;                   // body index (closer to the torso)
  int child;                    // body index
  std::array<double, 3> anchor; // m, world frame at the start
  std::array<double, 3> axis;   // hinge axis (world frame) such that + is the named motion
};

// What an actuated axis does, for controllers and reflexes that act on particular joints.
enum class AxisRole { HipFlexion, HipRotation, HipAbduction, Knee, Ankle, Shoulder, Elbow };

// One actuated degree of freedom: a hinge, or one axis of a ball joint's AMotor.
struct AxisSpec {
  std::string name;        // e.g. "l_knee", "r_hip_flexion"
  int joint;               // joint index
  int dof;                 // 0 for hinges; 0 flexion, 1 rotation, 2 abduction for balls
  double min_rad, max_rad; // range
  double rest_rad;         // standing pose (0: straight)
  double max_torque;       // N m
  double sign;             // +1, or -1 where the right side mirrors the left
  AxisRole role;
  int side;                // 0 left, 1 right
  int mirror;              // index of the same axis on the other side
};

// An axis's range in the engine's sign (engine angle = sign x anatomical angle): {lo, hi}, rad.
inline std::array<double, 2> engine_range(const AxisSpec& a) {
  return a.sign > 0 ? std::array<double, 2>{a.min_rad, a.max_rad} : std::array<double, 2>{-a.max_rad, -a.min_rad};
}

struct RobotSpec {
  std::vector<BodySpec> bodies;
  std::vector<JointSpec> joints;
  std::vector<AxisSpec> axes;   // the actuator table: network outputs, in this order
  int torso = -1, head = -1, left_foot = -1, right_foot = -1;
  std::vector<SensorSpec> sensors;       // the sensor table: network inputs, in order
  std::vector<std::string> input_names;  // sensors[i].name, for listing
  ControllerConfig controller;
};

// The axis of `role` on `side`, or -1.
int find_axis(const RobotSpec& spec, AxisRole role, int side);

// Builds the description from the configuration (pure; no ODE calls).
RobotSpec make_robot_spec(const Config& cfg);

// The axis of joint `joint`'s degree of freedom `dof` (0 for a hinge), or nullptr (a fixed joint).
const AxisSpec* axis_of_joint(const RobotSpec& spec, std::size_t joint, int dof);

// Total mass, kg.
double total_mass(const RobotSpec& spec);

}  // namespace gaitevo
