#include "robustness.hpp"

#include <iostream>

namespace gaitevo {

nlohmann::ordered_json run_battery(Evaluator& evaluator, const Config& cfg, const Genes& genes) {
  const std::vector<BatteryCondition> battery = robustness_battery(cfg);
  std::vector<Task> tasks;
  for (int k = 0; k < int(battery.size()); ++k) tasks.push_back({0, {TrialKind::Battery, 0, k}});
  const std::vector<TrialResult> results = evaluator.run({genes}, tasks);
  nlohmann::ordered_json j;
  j["key"] = battery_key(cfg, genes, cfg.trial.engine);
  const nlohmann::ordered_json b = battery_json(cfg, battery, results);
  for (auto& [k, v] : b.items()) j[k] = v;
  return j;
}

nlohmann::ordered_json cached_battery(Evaluator& evaluator, const Config& cfg, const Genes& genes,
                                      const std::string& genome_path, bool* from_cache) {
  if (auto cached = cached_battery_of(genome_path, cfg, genes)) {
    if (from_cache) *from_cache = true;
    return *cached;
  }
  if (from_cache) *from_cache = false;
  nlohmann::ordered_json j = run_battery(evaluator, cfg, genes);
  try {
    write_battery_cache(genome_path, cfg, j);
  } catch (const std::exception& e) {
    std::cerr << "gaitevo: warning: cannot cache the battery in " << battery_cache_path(genome_path, cfg.trial.engine)
              << ": " << e.what() << "\n";
  }
  return j;
}

}  // namespace gaitevo
