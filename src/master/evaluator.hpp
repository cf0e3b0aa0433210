#pragma once
// What the GA asks for fitness: a batch evaluator (pagmo's bfe). The GA does not know
// whether results come from this process or from MPI workers.
#include <functional>
#include <span>
#include <stdexcept>
#include <vector>

#include "config.hpp"
#include "genome.hpp"
#include "trial.hpp"

namespace gaitevo {

// Thrown by an evaluator that stopped because a stop was requested (a signal). The
// generation being evaluated is abandoned; the last complete one stands.
struct EvaluationInterrupted : std::runtime_error {
  EvaluationInterrupted() : std::runtime_error("evaluation interrupted by a stop request") {}
};

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // results[i] is the trial of genomes[i], whatever order the trials ran in.
  virtual std::vector<TrialResult> evaluate(const std::vector<Genes>& genomes) = 0;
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
  using Trial = std::function<TrialResult(const Config&, std::span<const double>)>;
  explicit InProcessEvaluator(Config cfg, StopPredicate stop = {}, Trial trial = {});
  std::vector<TrialResult> evaluate(const std::vector<Genes>& genomes) override;
  std::vector<long> last_counts() const override { return {last_count_}; }

 private:
  Config cfg_;
  StopPredicate stop_;
  Trial trial_;
  long last_count_ = 0;
};

}  // namespace gaitevo
