#pragma once
// Running the robustness battery (battery.hpp) of one genome on an evaluator: every condition
// is a Battery task, so under mpirun the workers run them.
#include <nlohmann/json.hpp>

#include "battery.hpp"
#include "evaluator.hpp"

namespace gaitevo {

// The battery JSON of `genes` under `cfg` (battery_json), with its cache "key" and "engine".
nlohmann::ordered_json run_battery(Evaluator& evaluator, const Config& cfg, const Genes& genes);

// The cached battery beside `genome_path` when it matches, else runs it and (when the folder
// is writable) writes the cache. `from_cache` says which.
nlohmann::ordered_json cached_battery(Evaluator& evaluator, const Config& cfg, const Genes& genes,
                                      const std::string& genome_path, bool* from_cache = nullptr);

}  // namespace gaitevo
