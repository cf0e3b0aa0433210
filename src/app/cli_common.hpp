#pragma once
// Helpers shared by subcommands: building a Config from --config/--set.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "config.hpp"
#include "genome.hpp"
#include "trial.hpp"

namespace gaitevo::cli {

// Defaults, then the --config file, then every --set, checked.
Config build_config(const ConfigOptions& opts);

// A genome file and the configuration to judge it under: its embedded one (or --config), then
// every --set, checked; the genome must fit the configured controller (DataError otherwise).
std::pair<GenomeFile, Config> genome_and_config(const std::string& genome_path, const ConfigOptions& opts);

// The median of v (the mean of the middle two for an even count; 0 for none).
double median(std::vector<double> v);

}  // namespace gaitevo::cli
