#include "evaluator.hpp"

#include <chrono>
#include <utility>

namespace gaitevo {

std::vector<TrialResult> Evaluator::evaluate(const std::vector<Genes>& genomes, const std::vector<double>& expected_s) {
  std::vector<Task> tasks(genomes.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    tasks[i].genome = int(i);
    if (i < expected_s.size()) tasks[i].expected_s = expected_s[i];
  }
  return run(genomes, tasks);
}

Evaluator::Usage Evaluator::take_usage() {
  Usage u = std::move(usage_);
  usage_ = Usage{};
  return u;
}

void Evaluator::account(const std::vector<long>& per_rank, const std::vector<double>& busy_s,
                        const std::vector<TrialResult>& results) {
  if (usage_.per_rank.size() < per_rank.size()) usage_.per_rank.resize(per_rank.size(), 0);
  if (usage_.busy_s.size() < per_rank.size()) usage_.busy_s.resize(per_rank.size(), 0.0);
  for (std::size_t r = 0; r < per_rank.size(); ++r) usage_.per_rank[r] += per_rank[r];
  for (std::size_t r = 0; r < busy_s.size() && r < usage_.busy_s.size(); ++r) usage_.busy_s[r] += busy_s[r];
  for (const TrialResult& t : results) usage_.simulated_s += t.time_s;
}

InProcessEvaluator::InProcessEvaluator(Config cfg, StopPredicate stop, TaskFunction trial)
    : cfg_(std::move(cfg)), stop_(std::move(stop)), trial_(std::move(trial)) {
  if (!trial_) trial_ = &run_task;
}

std::vector<TrialResult> InProcessEvaluator::run(const std::vector<Genes>& genomes, const std::vector<Task>& tasks) {
  std::vector<TrialResult> results;
  results.reserve(tasks.size());
  const auto t0 = std::chrono::steady_clock::now();
  for (const Task& t : tasks) {
    if (stop_ && stop_()) throw EvaluationInterrupted();
    results.push_back(trial_(cfg_, t.spec, genomes[std::size_t(t.genome)]));
  }
  account({static_cast<long>(tasks.size())}, {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()},
          results);
  return results;
}

}  // namespace gaitevo
