#pragma once
// The recorder: an observer of the trial loop that fills a TrialRecording (trace rows, body
// frames) at the end of each control period within the trial.
#include <span>

#include <Eigen/Dense>

#include "robot.hpp"
#include "state.hpp"
#include "trial.hpp"

namespace gaitevo {

class TrialRecorder {
 public:
  // Clears `rec` and names the trace columns; the scene is what the trial runs in.
  TrialRecorder(TrialRecording& rec, const RobotSpec& spec, const WorldSpec& scene);
  // One trace row and one frame (each when asked for) of the state after a control period.
  void record(const State& s, std::span<const double> outputs);
  // What the controller read and answered at one control step, and the servo command that
  // followed (rec.want_io).
  void io(const State& s, const Eigen::VectorXd& inputs, std::span<const double> outputs,
          std::span<const double> targets, std::span<const double> speeds);
  // The motor commands of one physics step (rec.want_commands).
  void command(std::span<const double> speed);

 private:
  TrialRecording& rec_;
  int torso_ = 0;
};

}  // namespace gaitevo
