#pragma once
// The world stage: the robot and everything it can touch in a physics engine, behind an
// engine-neutral interface. The trial calls these in order every physics step:
// collide -> (sensors, controller at the control rate) -> actuate -> apply forces -> step ->
// observe. ODE's implementation is world_ode.cpp; another engine is another implementation.
#include <array>
#include <memory>
#include <span>

#include "config.hpp"
#include "robot.hpp"
#include "state.hpp"
#include "world_spec.hpp"

namespace gaitevo {

// How the robot is placed at the start (the world stage turns this into body poses).
struct StartPose {
  double yaw_rad = 0.0;                    // about vertical, through the origin
  std::array<double, 3> velocity{0, 0, 0};  // m/s given to every body (a push at t = 0)
  double foot_pitch_rad = 0.0;             // each foot turned about its ankle (+ toes up)
  double lift_m = 0.0;                     // every body raised by this (feet on the terrain)
  double pitch_rad = 0.0;                  // the whole robot tipped forward (+) about a lateral line
  double pitch_pivot_x = 0.0;              // m: that line's x in the robot's frame (on the ground)
  std::array<double, 2> offset{0, 0};      // m: every body moved by this horizontally (a course's start)
  bool joint_power = false;                // fill State::joint_power (costs a little per step)
};

class World {
 public:
  virtual ~World() = default;
  // Finds this step's contacts (fills s.touch) and creates the contact constraints.
  virtual void collide(Contacts& touch) = 0;
  // Commands each actuated axis's motor speed, rad/s in anatomical sign (RobotSpec::axes).
  virtual void actuate(std::span<const double> speed) = 0;
  // Adds a force (N, world frame) at the centre of mass of a body, for this step only.
  virtual void add_force(int body, const std::array<double, 3>& force) = 0;
  // Advances by dt and removes this step's contacts.
  virtual void step(double dt) = 0;
  // Body poses and velocities, joint angles and rates, centre of mass (not time or contacts).
  virtual void observe(State& s) const = 0;
  // NaN, a body flying off (faster than max_speed m/s), or the solver tearing a joint apart.
  virtual bool diverged(const State& s, double max_speed) const = 0;
};

// The engine-neutral part of World::diverged: a NaN, a body beyond 1e4 m, faster than
// max_speed m/s or spinning faster than 100 rad/s.
bool bodies_diverged(const State& s, double max_speed);

// A body's pose under the start's rigid tilt (StartPose::pitch_rad about the lateral line at
// pitch_pivot_x on the ground, in the robot's frame before the yaw): both worlds place the
// robot with it.
void tilt_pose(const StartPose& start, std::array<double, 3>& pos, std::array<double, 9>& rot);

// The world of cfg.trial.engine ("ode" or "mujoco"; ConfigError for an engine this build
// lacks).
std::unique_ptr<World> make_world(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg,
                                  const StartPose& start);

// Principal moments of inertia of a body about its centre (kg m^2, body axes), as ODE's dMass
// computes them from its shape and mass: what every engine and export uses.
std::array<double, 3> body_inertia(const BodySpec& b);

// The ODE world for a robot in a scene, with the trial's integrator settings (trial.dt is
// passed to step; trial.solver_iterations, trial.gravity, robot.joint_damping here).
std::unique_ptr<World> make_ode_world(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg,
                                      const StartPose& start);

// Builds the ODE robot at its reference pose, moves every body to s.bodies (poses and
// velocities) and sets s.angle and s.rate to what ODE's joints read there: the reference
// another engine's joint readers are checked against.
void ode_read_joints(const RobotSpec& spec, const Config& cfg, State& s);

// What ODE's own bodies and joints hold at the reference pose, read back through ODE's API:
// what another engine's model and the exports are checked against (not the writers' inputs).
struct OdeReadback {
  std::vector<double> mass;                   // kg, per body (dBodyGetMass)
  std::vector<std::array<double, 3>> inertia; // kg m^2, per body: the diagonal, body axes
  std::vector<double> inertia_offdiag;        // kg m^2, per body: the largest off-diagonal term
  std::vector<std::array<double, 3>> axis;    // per robot axis (spec.axes order), world frame:
                                              // a hinge's axis; a hip AMotor's axes 0 and 2 and
                                              // axis 1 = axis 2 x axis 0 (ODE's Euler mode)
  std::vector<std::array<double, 2>> range;   // rad, per robot axis: ODE's lo and hi stops
};
OdeReadback ode_readback(const RobotSpec& spec, const Config& cfg);

// Sets ODE's process-wide state for a trial: initialises ODE once per process and this
// thread's collision data, and reseeds ODE's random generator (QuickStep reorders
// constraints with it), so that no trial sees what an earlier one left behind.
void ode_prepare_trial();

}  // namespace gaitevo
