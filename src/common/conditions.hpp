#pragma once
// Trial conditions: the tasks a genome is evaluated on. A condition is a configuration (the
// run's, with trial.duration, robot.friction, world.* and perturb.* replaced), so that every
// trial of a run can be re-run with `gaitevo eval --set ...`. Training conditions are drawn
// from randomize.* with a stream named by (ga.seed, generation, trial index); the validation
// set from (randomize.validation_seed, index). docs/MODEL.md, "Randomised trials".
#include <functional>
#include <span>
#include <vector>

#include "config.hpp"
#include "result.hpp"

namespace gaitevo {

enum class TrialKind : int {
  Plain = 0,       // the configuration's own evaluation (evaluate_genes)
  Training = 1,    // randomised condition `trial` of generation `generation`
  Validation = 2,  // validation condition `trial` (0: the plain trial)
  Battery = 3,     // condition `trial` of the robustness battery (battery.hpp)
};

// One trial to run, as it travels to a worker.
struct TaskSpec {
  TrialKind kind = TrialKind::Plain;
  int generation = 0;  // 1-based; Training only
  int trial = 0;       // index within the generation's draws or the validation set
  int level = -1;      // Training: the ranges at level / randomize.ramp_generations of their
                       // width (the adaptive schedule's step); -1: by the generation (the ramp)
};

// The width of the ranges, 0..1, of a Training task.
double range_scale(const RandomizeConfig& rz, const TaskSpec& task);

// Whether generation `generation` (1-based) evaluates on randomised conditions.
bool randomised_generation(const RandomizeConfig& rz, int generation);

// The configuration of a Training, Validation or Battery task (Plain: cfg itself).
Config task_config(const Config& cfg, const TaskSpec& task);

// Runs one task: Plain is evaluate_genes; the others are one trial of task_config, whose
// fitness (Training and Validation) is scaled by trial.duration / its horizon (distance per
// trial.duration seconds).
TrialResult run_task(const Config& cfg, const TaskSpec& task, std::span<const double> genes);
// That scaling: r (a trial of `task`, a task_config of cfg) in metres per cfg's trial.duration.
void scale_to_nominal(TrialResult& r, const Config& cfg, const Config& task);

// What a rank does with one task; run_task unless a test substitutes another.
using TaskFunction = std::function<TrialResult(const Config&, const TaskSpec&, std::span<const double>)>;

// The fitness of several trials, in trial-index order, by randomize.aggregate.
double aggregate_fitness(std::span<const double> fitness, const RandomizeConfig& rz);
// A genome's result over its trials: the first trial's metrics (its distance, fall and gait;
// for the validation set the plain trial's) with the aggregate fitness.
TrialResult aggregate_result(std::span<const TrialResult> trials, const RandomizeConfig& rz);

}  // namespace gaitevo
