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
};

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // results[i] is the trial of tasks[i] (run_task of its genome), whatever order they ran in.
  virtual std::vector<TrialResult> run(const std::vector<Genes>& genomes, const std::vector<Task>& tasks) = 0;
  // The plain evaluation of every genome: results[i] belongs to genomes[i].
  std::vector<TrialResult> evaluate(const std::vector<Genes>& genomes);
  // Trials each rank ran during the last evaluate() (rank 0 first); for timing.csv.
  virtual std::vector<long> last_counts() const { return {}; }
  // Ranks (processes) that evaluate.
  virtual int ranks() const { return 1; }
};

// Returns true once the run should stop (signals.hpp provides the usual one).
using StopPredicate = std::function<bool()>;

// Runs every trial in this process, one after the other (ODE's random seed is process-wide,
// so a process never runs two trials at once). Checks `stop` before each trial.
class InProcessEvaluator : public Evaluator {
 public:
  explicit InProcessEvaluator(Config cfg, StopPredicate stop = {}, TaskFunction trial = {});
  std::vector<TrialResult> run(const std::vector<Genes>& genomes, const std::vector<Task>& tasks) override;
  std::vector<long> last_counts() const override { return {last_count_}; }

 private:
  Config cfg_;
  StopPredicate stop_;
  TaskFunction trial_;
  long last_count_ = 0;
};

}  // namespace gaitevo
