#pragma once
// The robot as URDF (issue 15, `gaitevo export --urdf FILE`): links with ODE's masses and
// inertias, revolute joints with ODE's axes and ranges (docs/MODEL.md, "URDF"). URDF has no
// capsule, no spherical joint and no floating base: a capsule is a cylinder and two spheres
// (its inertial stays ODE's capsule's), a hip three revolute joints through two dummy links
// (kDummyMass, kDummyInertia), the torso the root (floating in the world, which URDF does not
// say). What it leaves out: the servo law, contacts, the ground (mjcf.hpp has those).
#include <string>

#include "robot.hpp"

namespace gaitevo {

// max_joint_speed: the servo cap (robot.max_joint_speed), every revolute joint's velocity limit.
std::string urdf_text(const RobotSpec& spec, double max_joint_speed);

inline constexpr double kDummyMass = 1e-3;     // kg, each of a hip's two dummy links
inline constexpr double kDummyInertia = 1e-6;  // kg m^2, their principal moments

}  // namespace gaitevo
