#pragma once
// The scene of a trial from its configuration (the ground plane, and what later keys add),
// and queries on it that do not need a physics engine.
#include "config.hpp"
#include "world_spec.hpp"

namespace gaitevo {

// The static scene the configuration asks for: today the ground plane z = 0, its surface from
// robot.friction, robot.contact_erp and robot.contact_cfm.
WorldSpec make_world_spec(const Config& cfg);

// Height of the ground (the highest "ground" plane) under the point (x, y), m. Obstacles do
// not count: the fall criterion measures the torso above the terrain, not above a box.
double ground_height(const WorldSpec& scene, double x, double y);

}  // namespace gaitevo
