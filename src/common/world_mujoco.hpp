#pragma once
// The MuJoCo world (world_mujoco.cpp, built with GAITEVO_MUJOCO): make_world chooses it for
// trial.engine = "mujoco". The functions below exist only in a build with MuJoCo.
#include <memory>
#include <span>
#include <string>

#include "world.hpp"

namespace gaitevo {

std::unique_ptr<World> make_mujoco_world(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg,
                                         const StartPose& start);

// Sets every actuated hinge's MuJoCo position and velocity (per RobotSpec axis, in the
// engine's sign: qpos = ODE's angle) and recomputes the state: the bent poses of the tests
// that compare MuJoCo's readers with ODE's.
void mujoco_set_joints(World& world, std::span<const double> qpos_axes, std::span<const double> qvel_axes);

}  // namespace gaitevo
