#pragma once
// Helpers shared by subcommands: building a Config from --config/--set, JSON of results.
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "config.hpp"
#include "trial.hpp"

namespace gaitevo::cli {

// Defaults, then the --config file, then every --set, checked.
Config build_config(const ConfigOptions& opts);
// A TrialResult as the documented compact JSON object (booleans as booleans).
nlohmann::ordered_json result_json(const TrialResult& r);

}  // namespace gaitevo::cli
