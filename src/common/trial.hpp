#pragma once
// The 10-second trial: a pure function of robot, genome and trial configuration.
#include <array>
#include <span>
#include <string>
#include <vector>

#include "config.hpp"
#include "robot.hpp"

namespace gaitevo {

// Gait summary over the trial (issue 5): how the robot moved, not only how far.
struct GaitSummary {
  std::string gait_class = "none";  // walk, skate, hop, lunge, shuffle, stand, none
  int steps_left = 0;               // touch-downs of the left foot
  int steps_right = 0;              // touch-downs of the right foot
  double double_support = 0.0;      // fraction of control steps with both feet down
  double flight = 0.0;              // fraction of control steps with no foot down
  double max_tilt_deg = 0.0;        // largest torso tilt from upright, degrees
};

struct TrialResult {
  double distance_m = 0.0;    // horizontal distance of the centre of mass, start to end/fall
  double forward_m = 0.0;     // progress of the centre of mass along +x
  double speed_mps = 0.0;     // distance_m / duration
  bool fell = false;          // the fall criterion fired
  double fall_time_s = 0.0;   // simulated time of the fall (0 when it did not fall)
  double time_s = 0.0;        // simulated time the trial ran, the hold (fitness.hold_s) included
  int steps = 0;              // physics steps taken
  bool diverged = false;      // status "diverged": NaN or an exploding body
  double fitness = 0.0;       // what the GA maximises (0 when diverged)
  double upright = 0.0;       // mean of cos(torso tilt) over the trial, 0..1
  double excess_tilt = 0.0;   // mean tilt beyond fitness.tilt_limit_deg over the trial, rad
  GaitSummary gait;

  std::string status() const { return diverged ? "diverged" : "ok"; }
};

// TrialResult as a fixed array of doubles for MPI transport (gait class as its index).
inline constexpr int kPackedResultSize = 17;
std::array<double, kPackedResultSize> pack(const TrialResult& r);
TrialResult unpack(const std::array<double, kPackedResultSize>& a);

// What a trial may record besides its result; each part only when asked for.
struct TrialRecording {
  bool want_trace = false;        // one row per control step (the data of Fig. 7)
  bool want_frames = false;       // body poses per control step (3-D replay)
  bool want_commands = false;     // motor commands per physics step (bench floor)
  std::vector<std::string> trace_columns;
  std::vector<std::vector<double>> trace;    // rows of trace_columns
  // frames[k] = time, then per body: x y z qw qx qy qz (robot body order)
  std::vector<std::vector<double>> frames;
  // commands[step] = per actuated axis: velocity, max force
  std::vector<std::vector<double>> commands;
};

struct TrialOptions {
  // Replays recorded motor commands instead of running sensors and the controller
  // (`gaitevo bench`'s physics floor). Must hold one entry per physics step.
  const std::vector<std::vector<double>>* replay_commands = nullptr;
  // Hash of every body pose after every step (golden-hash determinism tests).
  bool hash_poses = false;
  // Linear velocity given to every body at the start, m/s (a push; tests of the fall check).
  std::array<double, 3> push_velocity{0, 0, 0};
};

// Runs one trial in a fresh ODE world. The same arguments give the same bits, in any
// order, in any process. Never throws for a bad genome: divergence is a result.
TrialResult run_trial(const RobotSpec& spec, std::span<const double> genes, const Config& cfg,
                      TrialRecording* recording = nullptr, const TrialOptions& options = {},
                      std::uint64_t* pose_hash = nullptr);

// One evaluation as the GA sees it: the plain trial (recorded when asked), then
// fitness.robust_trials - 1 pushed trials (every body starts at robust_push m/s: left,
// right, forward, back, ...). The result is the plain trial's, with the smallest fitness of
// all. With robust_trials = 1 it is run_trial.
TrialResult evaluate(const RobotSpec& spec, std::span<const double> genes, const Config& cfg,
                     TrialRecording* recording = nullptr);

// The convenience form for evaluators: builds the spec from cfg.
TrialResult evaluate_genes(const Config& cfg, std::span<const double> genes);

}  // namespace gaitevo
