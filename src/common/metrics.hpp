#pragma once
// The metrics stage: what a trial measures of the robot's motion. The fall predicate, the gait
// bookkeeping (touch-downs, support phases), tilt and the path of the centre of mass, then the
// TrialResult they add up to (fitness.hpp turns it into a fitness).
#include <array>
#include <vector>

#include "config.hpp"
#include "result.hpp"
#include "robot.hpp"
#include "state.hpp"
#include "world_spec.hpp"

namespace gaitevo {

class TrialMetrics {
 public:
  // `start`: the state before the first step (start CoM and torso height above the terrain).
  TrialMetrics(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg, const State& start);

  // Every physics step: contacts that count towards the fall (any body but the feet).
  void contact(const Contacts& touch) {
    body_contact_ |= touch.other;
    obstacle_contact_ |= touch.obstacle;
  }
  // At the end of each control period: the fall criterion of docs/MODEL.md (torso below
  // trial.fall_height_fraction of its start height above the terrain, tilted beyond
  // trial.fall_tilt_deg, or a body other than the feet touching), over the contacts since
  // the previous call.
  bool fallen(const State& s);
  // At the end of each control period within the trial: tilt, CoM path and gait phases.
  void sample(const State& s);
  // Every physics step within the trial: the joints' work.
  void work(const State& s, double dt) { energy_ += s.joint_power * dt; }
  // Records the first fall (time and CoM); returns whether this call was the first.
  bool mark_fall(const State& s);
  void mark_diverged() { diverged_ = true; }
  bool has_fallen() const { return fell_; }
  // The CoM at the first fall, else at the last sample (where a course's progress ends).
  const std::array<double, 3>& fall_or_end() const { return fell_ ? com_fall_ : com_end_; }

  // Where the trial's distance ends: the CoM at the fall (with trial.stop_on_fall) or the end.
  const std::array<double, 3>& distance_end() const { return (fell_ && tc_.stop_on_fall) ? com_fall_ : com_end_; }
  // The result of a trial that ran `steps` physics steps (fitness not yet set).
  TrialResult result(int steps) const;

 private:
  GaitSummary gait(const TrialResult& r, const std::array<double, 3>& end) const;
  double foot_clearance(const State& s, int side) const;

  const RobotSpec& spec_;
  const WorldSpec& scene_;
  const TrialConfig& tc_;
  double tilt_limit_, fall_tilt_;
  double torso_clearance0_;              // torso height above the terrain at the start, m
  long lunge_window_;                    // control periods examined for progress by falling
  std::array<double, 3> com0_, com_end_, com_fall_;
  bool body_contact_ = false, obstacle_contact_ = false;
  bool fell_ = false, diverged_ = false;
  double fall_time_ = 0.0;
  // Gait bookkeeping, per control period.
  bool down_[2] = {true, true};
  double off_since_[2] = {0, 0};
  int steps_of_[2] = {0, 0};
  double swing_peak_[2] = {0, 0};  // m: the swinging foot's highest clearance so far
  double clearance_sum_ = 0.0;     // m: sum of the completed steps' swing peaks
  long samples_ = 0, both_down_ = 0, none_down_ = 0;
  double upright_sum_ = 0, max_tilt_ = 0, excess_sum_ = 0;
  double energy_ = 0.0;    // J
  double weight_ = 0.0;    // N
  std::vector<std::array<double, 2>> com_history_;  // horizontal CoM per control period
};

}  // namespace gaitevo
