#pragma once
// The scene of a trial from its configuration (the ground plane, and what later keys add),
// and queries on it that do not need a physics engine.
#include "config.hpp"
#include "robot.hpp"
#include "world.hpp"
#include "world_spec.hpp"

namespace gaitevo {

// The static scene the configuration asks for: the ground plane through the origin, inclined
// by world.slope_deg about the lateral axis (+ uphill along +x), its surface from
// robot.friction, robot.contact_erp and robot.contact_cfm.
WorldSpec make_world_spec(const Config& cfg);

// How the robot stands on the terrain at the start: upright, each foot turned about its
// ankle to lie flat on the slope, the whole robot raised or lowered onto it. Keeps
// `pose`'s yaw and velocity.
StartPose stand_on_terrain(const RobotSpec& spec, const WorldConfig& wc, StartPose pose);

// Height of the ground (the highest "ground" plane) under the point (x, y), m. Obstacles do
// not count: the fall criterion measures the torso above the terrain, not above a box.
double ground_height(const WorldSpec& scene, double x, double y);

}  // namespace gaitevo
