#pragma once
// The scene of a trial from its configuration (the ground plane, and what later keys add),
// and queries on it that do not need a physics engine.
#include "config.hpp"
#include "course.hpp"
#include "robot.hpp"
#include "world.hpp"
#include "world_spec.hpp"

namespace gaitevo {

// The static scene the configuration asks for: the ground plane through the origin, inclined
// by world.slope_deg about the lateral axis (+ uphill along +x), its surface from
// robot.friction, robot.contact_erp and robot.contact_cfm.
// With a course (world.course), its obstacles, waypoints and path (course.hpp) follow.
WorldSpec make_world_spec(const Config& cfg);
WorldSpec make_world_spec(const Config& cfg, const Course& course);

// The start pose moved to a course's start: its position, and its heading added to the pose's.
StartPose at_course_start(const Course& course, const WorldSpec& scene, StartPose pose);

// How the robot stands on the terrain at the start: upright, each foot turned about its
// ankle to lie flat on the slope, the whole robot raised or lowered onto it. Keeps
// `pose`'s yaw and velocity.
StartPose stand_on_terrain(const RobotSpec& spec, const WorldConfig& wc, StartPose pose);

// Height of the ground (the highest "ground" plane) under the point (x, y), m. Obstacles do
// not count: the fall criterion measures the torso above the terrain, not above a box.
double ground_height(const WorldSpec& scene, double x, double y);

}  // namespace gaitevo
