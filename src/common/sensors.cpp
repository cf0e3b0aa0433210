#include "sensors.hpp"

#include <numbers>
#include <stdexcept>

#include "robot.hpp"

namespace gaitevo {
namespace {

double clamp1(double x) { return std::clamp(x, -1.0, 1.0); }

// "l_x" <-> "r_x"; other names are their own counterpart.
std::string other_side(const std::string& n) {
  if (n.rfind("l_", 0) == 0) return "r_" + n.substr(2);
  if (n.rfind("r_", 0) == 0) return "l_" + n.substr(2);
  return n;
}

void link_mirrors(std::vector<SensorSpec>& table) {
  for (SensorSpec& s : table) {
    for (std::size_t j = 0; j < table.size() && s.mirror < 0; ++j)
      if (table[j].name == s.mirror_name) s.mirror = int(j);
    if (s.mirror < 0) throw std::logic_error("sensor table: no counterpart named " + s.mirror_name + " for " + s.name);
  }
}

// A row whose mirror is the same name on the other side, with the given sign.
SensorSpec row(std::string name, SensorReader read, double mirror_sign = 1.0) {
  std::string mirror = other_side(name);
  return {std::move(name), std::move(read), std::move(mirror), mirror_sign, -1};
}

}  // namespace

std::vector<SensorSpec> make_sensor_table(const RobotSpec& spec, const ControllerConfig& cc) {
  std::vector<SensorSpec> t;
  const std::size_t torso = std::size_t(spec.torso);
  const double vel_scale = 1.0 / cc.angular_velocity_scale;
  const double tilt_gain = 180.0 / (std::numbers::pi * cc.tilt_scale_deg);
  const double two_pi_f = 2 * std::numbers::pi * cc.clock_hz;
  // 1 - Foot contacts: +1 touching, -1 not.
  t.push_back(row("l_contact", [](const State& s) { return s.touch.left ? 1.0 : -1.0; }));
  t.push_back(row("r_contact", [](const State& s) { return s.touch.right ? 1.0 : -1.0; }));
  // 2 - Hinge angles, their range mapped to [-1, 1].
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    const AxisSpec& a = spec.axes[i];
    if (spec.joints[std::size_t(a.joint)].type != JointType::Hinge) continue;
    const double lo = a.min_rad, span = a.max_rad - a.min_rad;
    t.push_back(row(a.name + "_angle", [i, lo, span](const State& s) { return clamp1(2 * (s.angle[i] - lo) / span - 1); }));
  }
  // 3 - Hip (ball joint) angular rates.
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    const AxisSpec& a = spec.axes[i];
    if (spec.joints[std::size_t(a.joint)].type != JointType::Ball) continue;
    t.push_back(row(a.name + "_rate", [i, vel_scale](const State& s) { return clamp1(s.rate[i] * vel_scale); }));
  }
  // 4 - Compass: sin and cos of the torso's heading (sin flips in the mirror).
  t.push_back(row("heading_sin", [torso](const State& s) { return std::sin(yaw_of(s.bodies[torso].rot)); }, -1.0));
  t.push_back(row("heading_cos", [torso](const State& s) { return std::cos(yaw_of(s.bodies[torso].rot)); }));
  // 5 - Optional groups.
  if (cc.tilt_inputs) {
    t.push_back(row("torso_pitch", [torso, tilt_gain](const State& s) { return clamp1(pitch_of(s.bodies[torso].rot) * tilt_gain); }));
    t.push_back(row("torso_roll", [torso, tilt_gain](const State& s) { return clamp1(roll_of(s.bodies[torso].rot) * tilt_gain); }, -1.0));
  }
  if (cc.gyro_inputs) {
    t.push_back(row("torso_pitch_rate", [torso, vel_scale](const State& s) {
      const BodyState& b = s.bodies[torso];
      return clamp1(pitch_rate_of(b.rot, b.omega) * vel_scale);
    }));
    t.push_back(row("torso_roll_rate", [torso, vel_scale](const State& s) {
      const BodyState& b = s.bodies[torso];
      return clamp1(roll_rate_of(b.rot, b.omega) * vel_scale);
    }, -1.0));
  }
  if (cc.clock_inputs) {
    // The mirrored copy runs half a period later: both components negated.
    t.push_back(row("clock_sin", [two_pi_f](const State& s) { return std::sin(two_pi_f * s.time); }, -1.0));
    t.push_back(row("clock_cos", [two_pi_f](const State& s) { return std::cos(two_pi_f * s.time); }, -1.0));
  }
  link_mirrors(t);
  return t;
}

}  // namespace gaitevo
