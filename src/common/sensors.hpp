#pragma once
// The sensor table: each network input is one row (name, reader, mirror rule). Adding a
// sensor is one row in make_sensor_table and, if no reader fits, one reader function.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "config.hpp"
#include "state.hpp"

namespace gaitevo {

struct RobotSpec;

// Reads one input from the state, in input units (most are clamped to [-1, 1]).
using SensorReader = std::function<double(const State&)>;

struct SensorSpec {
  std::string name;          // e.g. "l_contact", "torso_pitch"
  SensorReader read;
  // The mirrored controller (the right side's copy) reads, in this sensor's place,
  // mirror_sign x the value of sensor `mirror` (left and right swapped, lateral quantities
  // negated). Filled by link_mirrors from mirror_name.
  std::string mirror_name;   // the counterpart's name (this sensor's own for central ones)
  double mirror_sign = 1.0;
  int mirror = -1;
};

// The table for a robot (its bodies and axes) and controller configuration, in input order:
// foot contacts, hinge angles, hip rates, heading, then the optional groups.
std::vector<SensorSpec> make_sensor_table(const RobotSpec& spec, const ControllerConfig& cc);

// Reads every sensor into `out` (size = table size).
template <class Vector>
void read_sensors(const std::vector<SensorSpec>& table, const State& s, Vector& out) {
  for (std::size_t i = 0; i < table.size(); ++i) out[static_cast<decltype(out.size())>(i)] = table[i].read(s);
}

}  // namespace gaitevo
