#pragma once
// What the GA asks for fitness: a batch evaluator (pagmo's bfe). The GA does not know
// whether results come from this process or from MPI workers.
#include <functional>
#include <span>
#include <stdexcept>
#include <vector>

#include "conditions.hpp"
#include "config.hpp"
#include "genome.hpp"
#include "trial.hpp"

namespace gaitevo {

// Thrown by an evaluator that stopped because a stop was requested (a signal). The
// generation being evaluated is abandoned; the last complete one stands.
struct EvaluationInterrupted : std::runtime_error {
  EvaluationInterrupted() : std::runtime_error("evaluation interrupted by a stop request") {}
};

// One trial of a batch: genome `genome` (an index into the batch's genomes) under `spec`.
struct Task {
  int genome = 0;
  TaskSpec spec;
  double expected_s = 0.0;  // a guess of its cost (the parent's trial time): an evaluator may
                            // start the longest first; results never depend on it
};

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // results[i] is the trial of tasks[i] (run_task of its genome), whatever order they ran in.
  virtual std::vector<TrialResult> run(const std::vector<Genes>& genomes, const std::vector<Task>& tasks) = 0;
  // The plain evaluation of every genome: results[i] belongs to genomes[i].
  // `expected_s`, when not empty: each genome's guessed cost (Task::expected_s).
  std::vector<TrialResult> evaluate(const std::vector<Genes>& genomes, const std::vector<double>& expected_s = {});
  // Ranks (processes) that evaluate.
  virtual int ranks() const { return 1; }

  // What the evaluator did since the previous call (for timing.csv): trials per rank (rank 0
  // first), the wall seconds each rank spent in them (a worker's as the master saw it: from
  // the task's send, or the rank's previous result when later, to its result), and the
  // simulated seconds of all of them.
  struct Usage {
    std::vector<long> per_rank;
    std::vector<double> busy_s;
    double simulated_s = 0.0;
  };
  Usage take_usage();

 protected:
  // Adds one run()'s trials per rank and their results to the usage.
  void account(const std::vector<long>& per_rank, const std::vector<double>& busy_s,
               const std::vector<TrialResult>& results);

 private:
  Usage usage_;
};

// Returns true once the run should stop (signals.hpp provides the usual one).
using StopPredicate = std::function<bool()>;

// Runs every trial in this process, one after the other (ODE's random seed is process-wide,
// so a process never runs two trials at once). Checks `stop` before each trial.
class InProcessEvaluator : public Evaluator {
 public:
  explicit InProcessEvaluator(Config cfg, StopPredicate stop = {}, TaskFunction trial = {});
  std::vector<TrialResult> run(const std::vector<Genes>& genomes, const std::vector<Task>& tasks) override;

 private:
  Config cfg_;
  StopPredicate stop_;
  TaskFunction trial_;
};

}  // namespace gaitevo
