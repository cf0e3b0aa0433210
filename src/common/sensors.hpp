#pragma once
// The sensor table: each network input is one row (name, reader, mirror rule). Adding a
// sensor is one row in make_sensor_table and, if no reader fits, one reader function.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "config.hpp"
#include "state.hpp"
#include "world_spec.hpp"

namespace gaitevo {

struct RobotSpec;

// Reads one input from the state, in input units (most are clamped to [-1, 1]).
using SensorReader = std::function<double(const State&)>;

// What a sensor reads, for a reader outside gaitevo (`export --controller`, docs/FORMATS.md):
// value = clamp(scale x source, -1, 1) for rates, tilts and the clock's phase; the source is
// named by `kind`, `index` is the axis (angles, rates) or the side (contacts, feet: 0 left).
struct SensorDef {
  std::string kind;          // contact, hinge_angle, hip_rate, heading_sin, heading_cos, torso_pitch,
                             // torso_roll, torso_pitch_rate, torso_roll_rate, clock_sin, clock_cos,
                             // foot_pitch, foot_roll, goal_sin, goal_cos, ray
  int index = -1;
  double scale = 1.0;        // 1/(rad/s) for rates, 1/rad for tilts, rad/s for the clock
};

struct SensorSpec {
  std::string name;          // e.g. "l_contact", "torso_pitch"
  SensorReader read;
  // The mirrored controller (the right side's copy) reads, in this sensor's place,
  // mirror_sign x the value of sensor `mirror` (left and right swapped, lateral quantities
  // negated). Filled by link_mirrors from mirror_name.
  std::string mirror_name;   // the counterpart's name (this sensor's own for central ones)
  double mirror_sign = 1.0;
  int mirror = -1;
  SensorDef def;
};

// The table for a robot (its bodies and axes) and controller configuration, in input order:
// foot contacts, hinge angles, hip rates, heading, then the optional groups.
std::vector<SensorSpec> make_sensor_table(const RobotSpec& spec, const ControllerConfig& cc);

// The rays' directions about vertical from the torso's heading (rad, + to the left), ray 0
// first (the rightmost); empty when controller.range_rays = 0.
std::vector<double> range_ray_angles(const ControllerConfig& cc);

// The range sensors (controller.range_rays, docs/MODEL.md "Course sensors"): rays from the
// torso's centre, turned with its heading only, spread evenly over range_fov_deg (ray 0 the
// rightmost), each pitched down to meet flat ground range_m ahead of a torso at its start
// height. They see the scene's obstacles, not the ground, and fill s.ranges: 1 - 2 t / L for
// the nearest hit at t along a ray of length L, -1 for none. With range_height_m > 0 the rays
// are level instead, that high above the (flat) ground under the torso, range_m long: they see
// what stands taller than that height. Engine-neutral: boxes of the WorldSpec, intersected
// analytically.
class RangeFinder {
 public:
  RangeFinder(const RobotSpec& spec, const WorldSpec& scene, const ControllerConfig& cc);
  bool active() const { return !angles_.empty(); }
  void scan(State& s) const;
  // The world x, y of each ray's nearest hit (rays that hit nothing add none), ray 0 first.
  void hits(const State& s, std::vector<std::array<double, 2>>& out) const;

 private:
  struct Box {
    std::array<double, 3> centre;
    std::array<double, 9> rot;   // box frame to world, row-major
    std::array<double, 3> half;  // half extents, m
  };
  double hit(const Box& b, const std::array<double, 3>& origin, const std::array<double, 3>& dir) const;
  // Calls f(k, t, origin, dir) for each ray k: t the distance to its nearest hit, length_ for none.
  template <class F>
  void cast(const State& s, F&& f) const;

  std::vector<Box> boxes_;
  std::vector<double> angles_;   // rad, about vertical from the torso's heading
  double pitch_ = 0, length_ = 0;
  double height_ = 0;  // m above the ground of level rays; 0: from the torso, pitched down
  std::size_t torso_ = 0;
};

// Reads every sensor into `out` (size = table size).
template <class Vector>
void read_sensors(const std::vector<SensorSpec>& table, const State& s, Vector& out) {
  for (std::size_t i = 0; i < table.size(); ++i) out[static_cast<decltype(out.size())>(i)] = table[i].read(s);
}

}  // namespace gaitevo
