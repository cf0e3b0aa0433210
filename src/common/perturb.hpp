#pragma once
// The perturbation stage: what the trial does to the robot that the controller does not ask
// for (perturb.* keys, docs/MODEL.md "Perturbations"): pushes on the torso, noise on the
// inputs and on the commanded targets, a delay between the controller and the servos.
// Deterministic: every stream is seeded from perturb.seed.
#include <deque>
#include <span>
#include <vector>

#include <Eigen/Dense>
#include <boost/random/mersenne_twister.hpp>

#include "config.hpp"
#include "robot.hpp"
#include "world.hpp"

namespace gaitevo {

class Perturber {
 public:
  Perturber(const Config& cfg, const RobotSpec& spec);

  // Sensor noise on the inputs of this control step.
  void sense(Eigen::VectorXd& inputs);
  // What reaches the servos of the controller's targets: delayed, then noisy.
  void command(std::span<const double> target, std::span<double> applied);
  // Forces of the physics step starting at step index `step`.
  void push(World& world, long step) const;

 private:
  const RobotSpec& spec_;
  const PerturbConfig& pc_;
  long push_first_ = 0, push_end_ = 0;      // physics steps [first, end) of the push
  std::array<double, 3> push_force_{0, 0, 0};  // N
  boost::random::mt19937_64 sensor_rng_, motor_rng_;
  std::size_t delay_ = 0;                      // control periods
  std::deque<std::vector<double>> queue_;      // targets waiting for the servos
};

// The start of a trial under perturb.start_*: heading and the velocity of every body, added to
// `velocity` (TrialOptions::push_velocity).
StartPose perturbed_start(const PerturbConfig& pc, const std::array<double, 3>& velocity);

}  // namespace gaitevo
