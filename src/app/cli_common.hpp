#pragma once
// Helpers shared by subcommands: building a Config from --config/--set.
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "config.hpp"
#include "trial.hpp"

namespace gaitevo::cli {

// Defaults, then the --config file, then every --set, checked.
Config build_config(const ConfigOptions& opts);

}  // namespace gaitevo::cli
