#include "evaluator.hpp"

#include <utility>

namespace gaitevo {

InProcessEvaluator::InProcessEvaluator(Config cfg, StopPredicate stop, Trial trial)
    : cfg_(std::move(cfg)), stop_(std::move(stop)), trial_(std::move(trial)) {
  if (!trial_) trial_ = &evaluate_genes;
}

std::vector<TrialResult> InProcessEvaluator::evaluate(const std::vector<Genes>& genomes) {
  std::vector<TrialResult> results;
  results.reserve(genomes.size());
  for (const Genes& g : genomes) {
    if (stop_ && stop_()) throw EvaluationInterrupted();
    results.push_back(trial_(cfg_, g));
  }
  last_count_ = static_cast<long>(genomes.size());
  return results;
}

}  // namespace gaitevo
