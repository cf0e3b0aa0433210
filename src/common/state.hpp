#pragma once
// The engine-neutral state of a trial: what the world stage observes after each physics step
// and what sensors, controllers, metrics and recorders read. No physics-engine types here:
// another engine fills the same struct.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace gaitevo {

// One rigid body, world frame.
struct BodyState {
  std::array<double, 3> pos{0, 0, 0};    // m, centre of mass
  std::array<double, 4> quat{1, 0, 0, 0};  // orientation, w x y z
  std::array<double, 9> rot{1, 0, 0, 0, 1, 0, 0, 0, 1};  // rotation matrix, row-major
  std::array<double, 3> vel{0, 0, 0};    // m/s
  std::array<double, 3> omega{0, 0, 0};  // rad/s
};

// What touches something in this physics step.
struct Contacts {
  bool left = false;       // the left foot touches the ground or an obstacle
  bool right = false;      // the right foot
  bool other = false;      // any other body touches the ground
  bool obstacle = false;   // any body but the feet touches an obstacle
};

struct State {
  double time = 0.0;                 // s simulated
  std::vector<BodyState> bodies;     // in RobotSpec::bodies order
  std::vector<double> angle;         // rad, per actuated axis (RobotSpec::axes), anatomical sign
  std::vector<double> rate;          // rad/s, per actuated axis
  std::array<double, 3> com{0, 0, 0};      // m, centre of mass of the robot
  std::array<double, 3> com_vel{0, 0, 0};  // m/s
  Contacts touch;                    // of the physics step being taken
  std::array<double, 2> goal{1e3, 0};  // m: what the heading inputs point at: the next waypoint, or with
                                       // controller.heading_lookahead_m the path ahead (course.hpp's tracker sets it)
  std::vector<double> ranges;        // range sensors' readings, one per ray (sensors.hpp)
  std::array<double, 2> walk{0, 0};  // m: the CoM's horizontal displacement over the last second (the course
                                     // stage sets it at the end of each control period while the robot is up
                                     // within the trial; in the hold and after a fall it keeps its last value)
  double joint_power = 0.0;          // W: sum over the actuated joints of |mechanical power|
                                     // in the step just taken (for the energy and cost of transport)
};

// Below this displacement in the last second (m) the robot has no walking direction: the
// heading inputs with controller.heading_reference = "walk" read the torso's heading instead.
inline constexpr double kWalkMinMoveM = 0.05;

// Orientation of a body from its rotation matrix R (row-major), radians.
// Tilt: the angle of its up axis from vertical.
inline double tilt_of(const std::array<double, 9>& R) { return std::acos(std::clamp(R[8], -1.0, 1.0)); }
// Pitch (+ leaning forward) and roll (+ leaning right), from its up axis.
inline double pitch_of(const std::array<double, 9>& R) { return std::atan2(R[2], R[8]); }
inline double roll_of(const std::array<double, 9>& R) { return std::atan2(-R[5], R[8]); }
// Heading: the angle of its forward axis about vertical.
inline double yaw_of(const std::array<double, 9>& R) { return std::atan2(R[3], R[0]); }
// Pitch (+ leaning forward) and roll (+ leaning right) in the body's own heading frame: the
// lean along and across the direction it faces, whatever that direction is (pitch_of and
// roll_of measure along the world's x and y).
inline double heading_pitch_of(const std::array<double, 9>& R) {
  const double yaw = yaw_of(R);
  return std::atan2(std::cos(yaw) * R[2] + std::sin(yaw) * R[5], R[8]);
}
inline double heading_roll_of(const std::array<double, 9>& R) {
  const double yaw = yaw_of(R);
  return std::atan2(std::sin(yaw) * R[2] - std::cos(yaw) * R[5], R[8]);
}
// Angular velocity w (world frame) about the body's own lateral (pitch) and forward (roll)
// axes, rad/s.
inline double pitch_rate_of(const std::array<double, 9>& R, const std::array<double, 3>& w) {
  return R[1] * w[0] + R[4] * w[1] + R[7] * w[2];
}
inline double roll_rate_of(const std::array<double, 9>& R, const std::array<double, 3>& w) {
  return R[0] * w[0] + R[3] * w[1] + R[6] * w[2];
}

}  // namespace gaitevo
