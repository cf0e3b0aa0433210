#pragma once
// The 10-second trial: a pure function of robot, genome and trial configuration. The trial
// is a short loop over named stages (docs/ARCHITECTURE.md): world (world.hpp), sensors
// (sensors.hpp), controller (controller.hpp), metrics (metrics.hpp), fitness (fitness.hpp)
// and, when asked, the recorder (recorder.hpp).
#include <array>
#include <span>
#include <string>
#include <vector>

#include "config.hpp"
#include "result.hpp"
#include "robot.hpp"
#include "world_spec.hpp"

namespace gaitevo {

// What a trial may record besides its result; each part only when asked for.
struct TrialRecording {
  bool want_trace = false;        // one row per control step (the data of Fig. 7)
  bool want_frames = false;       // body poses per control step (3-D replay)
  bool want_commands = false;     // motor commands per physics step (bench floor)
  bool want_io = false;           // the controller's inputs and outputs per control step
                                  // (gaitevo export --controller --trace-s: the numpy reference's check)
  std::vector<std::string> trace_columns;
  std::vector<std::vector<double>> trace;    // rows of trace_columns
  // frames[k] = time, then per body: x y z qw qx qy qz (robot body order)
  std::vector<std::vector<double>> frames;
  // commands[step] = per actuated axis: velocity, max force
  std::vector<std::vector<double>> commands;
  // io[k]: control step k as the controller and the servos saw it (the numpy reference's check).
  struct ControlStep {
    std::vector<double> inputs;    // what the controller read (after sensor noise)
    std::vector<double> outputs;   // controller.outputs(): after the low-pass, before mapping and reflex
    std::array<double, 9> torso_rot{};    // the torso's rotation (row-major), what the reflex reads
    std::array<double, 3> torso_omega{};  // rad/s, world frame
    std::array<double, 3> com_vel{};      // m/s, world frame
    std::array<bool, 2> touch{};          // feet on the ground: left, right
    double time = 0.0;             // s since the start
    std::vector<double> angles;    // rad, per axis: what the servo law reads
    std::vector<double> rates;     // rad/s, per axis: what the rate inputs read
    std::vector<double> targets;   // rad, per axis: after the mapping and both reflexes
    std::vector<double> speeds;    // rad/s, per axis: the servo command of this step
  };
  std::vector<ControlStep> io;
  // The static scene the trial ran in (filled whenever a recording is asked for).
  WorldSpec world;
};

struct TrialOptions {
  // Replays recorded motor commands instead of running sensors and the controller
  // (`gaitevo bench`'s physics floor). Must hold one entry per physics step.
  const std::vector<std::vector<double>>* replay_commands = nullptr;
  // Linear velocity given to every body at the start, m/s (a push; tests of the fall check).
  std::array<double, 3> push_velocity{0, 0, 0};
  // Measure the joints' work (TrialResult::energy_j, cost_of_transport): about 2% of the
  // trial's cost, so only where a gait is judged (evaluate, eval), not in evolution's trials.
  // The simulation is the same bits either way.
  bool measure_energy = false;
};

class Controller;

// Runs one trial in a fresh ODE world with the configured controller for `genes`. The same
// arguments give the same bits, in any order, in any process. Never throws for a bad genome:
// divergence is a result. pose_hash: FNV-1a of every body pose after every step.
TrialResult run_trial(const RobotSpec& spec, std::span<const double> genes, const Config& cfg,
                      TrialRecording* recording = nullptr, const TrialOptions& options = {},
                      std::uint64_t* pose_hash = nullptr);
// The same with any controller (reset at the start).
TrialResult run_trial(const RobotSpec& spec, Controller& controller, const Config& cfg,
                      TrialRecording* recording = nullptr, const TrialOptions& options = {},
                      std::uint64_t* pose_hash = nullptr);

// The configuration's plain evaluation: the trial (recorded when asked), then
// fitness.robust_trials - 1 pushed trials (every body starts at robust_push m/s: left,
// right, forward, back, ...). The result is the plain trial's, with the smallest fitness of
// all. With robust_trials = 1 it is run_trial.
TrialResult evaluate_plain(const RobotSpec& spec, std::span<const double> genes, const Config& cfg,
                           TrialRecording* recording = nullptr, bool measure_energy = false);

// How a genome is judged, as its genome file records it: the plain evaluation, or with
// randomize.trials > 0 the validation set (conditions.hpp; its first, plain trial is the one
// recorded and whose metrics the result carries, with the set's aggregate fitness). The plain
// trial measures the energy. `trials`, when given, receives the set's trials in index order
// (one, the plain evaluation, without randomisation).
TrialResult evaluate(const RobotSpec& spec, std::span<const double> genes, const Config& cfg,
                     TrialRecording* recording = nullptr, std::vector<TrialResult>* trials = nullptr);

// The plain evaluation for evaluators: builds the spec from cfg.
TrialResult evaluate_genes(const Config& cfg, std::span<const double> genes);

}  // namespace gaitevo
