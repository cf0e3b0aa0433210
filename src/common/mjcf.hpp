#pragma once
// The robot and its scene as MuJoCo's MJCF (issue 15): what `gaitevo export --mjcf` writes and
// what the MuJoCo world compiles. Engine-neutral text; the mapping is docs/MODEL.md, "MuJoCo":
//   - one body per RobotSpec body, its frame at the body's centre with ODE's start
//     orientation, an explicit inertial (mass, ODE's principal moments: body_inertia);
//   - the torso is the root (a free joint), the tree follows the joints; a fixed joint is a
//     welded child, a hinge one hinge, a hip (ODE's ball joint + Euler AMotor) three hinges
//     in ODE's Euler order: flexion, rotation, abduction;
//   - each hinge's axis is minus ODE's, so that qpos is ODE's angle (ODE measures the parent's
//     rotation relative to the child); ranges in ODE's sign (engine_range), in radians;
//   - the servos (with_servos): each actuated hinge has frictionloss = its torque limit, a
//     dof-friction constraint that the MuJoCo world drives to the commanded speed
//     (world_mujoco.cpp, drive_servos), solreffriction = trial.mujoco_servo_timeconst;
//   - one torque motor per RobotSpec axis, in network-output order, limited to the axis's
//     torque: the actuators a user of the export drives (gaitevo leaves them at 0);
//   - robot geoms collide only with the scene (contype 1, conaffinity 0; scene 0 and 1), the
//     robot's friction is 0 and the scene's its surface's (MuJoCo takes the larger);
//   - a keyframe "stand": the reference pose.
#include <string>

#include "config.hpp"
#include "robot.hpp"
#include "world_spec.hpp"

namespace gaitevo {

// The MJCF document of `spec` standing in `scene` under cfg.trial's MuJoCo settings.
// with_servos: the dof-friction servo rows the MuJoCo world uses (off in an export for others,
// where they would be 150-250 N m of joint friction).
std::string mjcf_text(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg, bool with_servos = true);

// dmax of the servo rows' solimpfriction: the MuJoCo world's servo damping depends on it.
inline constexpr double kServoImpedance = 0.99;

// Names in the document: the geom of static geom i, and the MuJoCo joint of axis a.
std::string mjcf_static_name(std::size_t i);

// The three hinges of a hip, in ODE's Euler order, as axes in the thigh's frame (minus ODE's
// AMotor axes 0, 1, 2 at the reference pose).
inline constexpr std::array<std::array<double, 3>, 3> kHipHingeAxes{{{0, -1, 0}, {0, 0, -1}, {-1, 0, 0}}};

}  // namespace gaitevo
