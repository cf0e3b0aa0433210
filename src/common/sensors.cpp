#include "sensors.hpp"

#include <cmath>
#include <numbers>
#include <utility>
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
SensorSpec row(std::string name, SensorReader read, SensorDef def, double mirror_sign = 1.0) {
  std::string mirror = other_side(name);
  return {std::move(name), std::move(read), std::move(mirror), mirror_sign, -1, std::move(def)};
}

}  // namespace

std::vector<SensorSpec> make_sensor_table(const RobotSpec& spec, const ControllerConfig& cc) {
  std::vector<SensorSpec> t;
  const std::size_t torso = std::size_t(spec.torso);
  const double vel_scale = 1.0 / cc.angular_velocity_scale;
  const double tilt_gain = 180.0 / (std::numbers::pi * cc.tilt_scale_deg);
  const double two_pi_f = 2 * std::numbers::pi * cc.clock_hz;
  // 1 - Foot contacts: +1 touching, -1 not.
  t.push_back(row("l_contact", [](const State& s) { return s.touch.left ? 1.0 : -1.0; }, {"contact", 0}));
  t.push_back(row("r_contact", [](const State& s) { return s.touch.right ? 1.0 : -1.0; }, {"contact", 1}));
  // 2 - Hinge angles, their range mapped to [-1, 1].
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    const AxisSpec& a = spec.axes[i];
    if (spec.joints[std::size_t(a.joint)].type != JointType::Hinge) continue;
    const double lo = a.min_rad, span = a.max_rad - a.min_rad;
    t.push_back(row(a.name + "_angle", [i, lo, span](const State& s) { return clamp1(2 * (s.angle[i] - lo) / span - 1); },
                    {"hinge_angle", int(i)}));
  }
  // 3 - Hip (ball joint) angular rates.
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    const AxisSpec& a = spec.axes[i];
    if (spec.joints[std::size_t(a.joint)].type != JointType::Ball) continue;
    t.push_back(row(a.name + "_rate", [i, vel_scale](const State& s) { return clamp1(s.rate[i] * vel_scale); },
                    {"hip_rate", int(i), vel_scale}));
  }
  // 4 - Compass: sin and cos of the torso's heading (sin flips in the mirror).
  t.push_back(row("heading_sin", [torso](const State& s) { return std::sin(yaw_of(s.bodies[torso].rot)); }, {"heading_sin"}, -1.0));
  t.push_back(row("heading_cos", [torso](const State& s) { return std::cos(yaw_of(s.bodies[torso].rot)); }, {"heading_cos"}));
  // 5 - Optional groups.
  if (cc.tilt_inputs) {
    // In the world's x and y, or along and across the torso's heading (controller.heading_frame).
    double (*const pitch)(const std::array<double, 9>&) = cc.heading_frame ? heading_pitch_of : pitch_of;
    double (*const roll)(const std::array<double, 9>&) = cc.heading_frame ? heading_roll_of : roll_of;
    t.push_back(row("torso_pitch", [torso, tilt_gain, pitch](const State& s) { return clamp1(pitch(s.bodies[torso].rot) * tilt_gain); },
                    {"torso_pitch", -1, tilt_gain}));
    t.push_back(row("torso_roll", [torso, tilt_gain, roll](const State& s) { return clamp1(roll(s.bodies[torso].rot) * tilt_gain); },
                    {"torso_roll", -1, tilt_gain}, -1.0));
  }
  if (cc.gyro_inputs) {
    t.push_back(row("torso_pitch_rate", [torso, vel_scale](const State& s) {
      const BodyState& b = s.bodies[torso];
      return clamp1(pitch_rate_of(b.rot, b.omega) * vel_scale);
    }, {"torso_pitch_rate", -1, vel_scale}));
    t.push_back(row("torso_roll_rate", [torso, vel_scale](const State& s) {
      const BodyState& b = s.bodies[torso];
      return clamp1(roll_rate_of(b.rot, b.omega) * vel_scale);
    }, {"torso_roll_rate", -1, vel_scale}, -1.0));
  }
  if (cc.clock_inputs) {
    // The mirrored copy runs half a period later: both components negated.
    t.push_back(row("clock_sin", [two_pi_f](const State& s) { return std::sin(two_pi_f * s.time); }, {"clock_sin", -1, two_pi_f}, -1.0));
    t.push_back(row("clock_cos", [two_pi_f](const State& s) { return std::cos(two_pi_f * s.time); }, {"clock_cos", -1, two_pi_f}, -1.0));
  }
  if (cc.foot_angle_inputs) {
    // The paper's two angle sensors per foot: pitch (toes up +) and roll of the sole in the
    // foot's own heading frame, scaled like the torso's; roll flips sign in the mirror.
    for (const auto& [side, foot] : {std::pair{"l_", spec.left_foot}, std::pair{"r_", spec.right_foot}}) {
      const std::size_t f = std::size_t(foot);
      t.push_back(row(std::string(side) + "foot_pitch",
                      [f, tilt_gain](const State& s) { return clamp1(-heading_pitch_of(s.bodies[f].rot) * tilt_gain); },
                      {"foot_pitch", side[0] == 'l' ? 0 : 1, tilt_gain}));
      t.push_back(row(std::string(side) + "foot_roll",
                      [f, tilt_gain](const State& s) { return clamp1(heading_roll_of(s.bodies[f].rot) * tilt_gain); },
                      {"foot_roll", side[0] == 'l' ? 0 : 1, tilt_gain}, -1.0));
    }
  }
  if (cc.heading_inputs) {
    // The compass made relative: the bearing of the goal (s.goal: the next waypoint, or the
    // lookahead point on the path) from the torso's heading, or with heading_reference "walk"
    // from the direction walked in the last second, + to the left; sin flips in the mirror.
    const bool by_walk = cc.heading_reference == "walk";
    auto error = [torso, by_walk](const State& s) {
      const BodyState& b = s.bodies[torso];
      const bool walking = by_walk && std::hypot(s.walk[0], s.walk[1]) >= kWalkMinMoveM;
      const double reference = walking ? std::atan2(s.walk[1], s.walk[0]) : yaw_of(b.rot);
      return std::atan2(s.goal[1] - b.pos[1], s.goal[0] - b.pos[0]) - reference;
    };
    t.push_back(row("goal_sin", [error](const State& s) { return std::sin(error(s)); }, {"goal_sin"}, -1.0));
    t.push_back(row("goal_cos", [error](const State& s) { return std::cos(error(s)); }, {"goal_cos"}));
  }
  for (int k = 0; k < cc.range_rays; ++k) {
    // Ray k's mirror is ray N-1-k (left and right swap).
    const std::size_t i = std::size_t(k);
    t.push_back({"ray_" + std::to_string(k), [i](const State& s) { return i < s.ranges.size() ? s.ranges[i] : -1.0; },
                 "ray_" + std::to_string(cc.range_rays - 1 - k), 1.0, -1, {"ray", k}});
  }
  link_mirrors(t);
  return t;
}

std::vector<double> range_ray_angles(const ControllerConfig& cc) {
  const int n = cc.range_rays;
  const double fov = cc.range_fov_deg * std::numbers::pi / 180.0;
  std::vector<double> angles;
  for (int k = 0; k < n; ++k) angles.push_back(n == 1 ? 0.0 : fov * (double(k) / double(n - 1) - 0.5));
  return angles;
}

RangeFinder::RangeFinder(const RobotSpec& spec, const WorldSpec& scene, const ControllerConfig& cc)
    : torso_(std::size_t(spec.torso)) {
  angles_ = range_ray_angles(cc);
  if (angles_.empty()) return;
  const double h = spec.bodies[torso_].pos[2];
  height_ = cc.range_height_m;
  pitch_ = height_ > 0 ? 0.0 : std::atan2(h, cc.range_m);
  length_ = height_ > 0 ? cc.range_m : std::hypot(h, cc.range_m);
  for (const StaticGeom& g : scene.geoms) {
    if (g.shape != StaticShape::Box || g.role != "obstacle") continue;
    const double w = g.quat[0], x = g.quat[1], y = g.quat[2], z = g.quat[3];
    boxes_.push_back({g.pos,
                      {1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                       2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                       2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)},
                      {g.size[0] / 2, g.size[1] / 2, g.size[2] / 2}});
  }
}

// Distance along the unit ray origin + t dir to box b (slab method in the box's frame), or
// length_ when it misses within the ray's length.
double RangeFinder::hit(const Box& b, const std::array<double, 3>& origin, const std::array<double, 3>& dir) const {
  double t0 = 0.0, t1 = length_;
  for (int a = 0; a < 3; ++a) {
    // Coordinate a of the box frame: column a of rot.
    const double o = b.rot[std::size_t(a)] * (origin[0] - b.centre[0]) + b.rot[std::size_t(3 + a)] * (origin[1] - b.centre[1]) +
                     b.rot[std::size_t(6 + a)] * (origin[2] - b.centre[2]);
    const double d = b.rot[std::size_t(a)] * dir[0] + b.rot[std::size_t(3 + a)] * dir[1] + b.rot[std::size_t(6 + a)] * dir[2];
    const double h = b.half[std::size_t(a)];
    if (std::fabs(d) < 1e-12) {
      if (std::fabs(o) > h) return length_;
      continue;
    }
    double near = (-h - o) / d, far = (h - o) / d;
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (t0 > t1) return length_;
  }
  return t0;
}

template <class F>
void RangeFinder::cast(const State& s, F&& f) const {
  const BodyState& torso = s.bodies[torso_];
  const double yaw = yaw_of(torso.rot), c = std::cos(pitch_), z = -std::sin(pitch_);
  const std::array<double, 3> origin{torso.pos[0], torso.pos[1], height_ > 0 ? height_ : torso.pos[2]};
  for (std::size_t k = 0; k < angles_.size(); ++k) {
    const std::array<double, 3> dir{c * std::cos(yaw + angles_[k]), c * std::sin(yaw + angles_[k]), z};
    double t = length_;
    for (const Box& b : boxes_) t = std::min(t, hit(b, origin, dir));
    f(k, t, origin, dir);
  }
}

void RangeFinder::scan(State& s) const {
  s.ranges.assign(angles_.size(), -1.0);
  cast(s, [&](std::size_t k, double t, const std::array<double, 3>&, const std::array<double, 3>&) {
    if (t < length_) s.ranges[k] = 1.0 - 2.0 * t / length_;
  });
}

void RangeFinder::hits(const State& s, std::vector<std::array<double, 2>>& out) const {
  cast(s, [&](std::size_t, double t, const std::array<double, 3>& origin, const std::array<double, 3>& dir) {
    if (t < length_) out.push_back({origin[0] + t * dir[0], origin[1] + t * dir[1]});
  });
}

}  // namespace gaitevo
