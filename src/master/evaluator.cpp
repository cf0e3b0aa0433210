#include "evaluator.hpp"

#include <utility>

namespace gaitevo {

std::vector<TrialResult> Evaluator::evaluate(const std::vector<Genes>& genomes) {
  std::vector<Task> tasks(genomes.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) tasks[i].genome = int(i);
  return run(genomes, tasks);
}

InProcessEvaluator::InProcessEvaluator(Config cfg, StopPredicate stop, TaskFunction trial)
    : cfg_(std::move(cfg)), stop_(std::move(stop)), trial_(std::move(trial)) {
  if (!trial_) trial_ = &run_task;
}

std::vector<TrialResult> InProcessEvaluator::run(const std::vector<Genes>& genomes, const std::vector<Task>& tasks) {
  std::vector<TrialResult> results;
  results.reserve(tasks.size());
  for (const Task& t : tasks) {
    if (stop_ && stop_()) throw EvaluationInterrupted();
    results.push_back(trial_(cfg_, t.spec, genomes[std::size_t(t.genome)]));
  }
  last_count_ = static_cast<long>(tasks.size());
  return results;
}

}  // namespace gaitevo
