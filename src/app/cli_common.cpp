#include "cli_common.hpp"

#include <algorithm>

#include "controller.hpp"
#include "errors.hpp"
#include "robot.hpp"

namespace gaitevo::cli {

void add_config_options(CLI::App& cmd, ConfigOptions& opts) {
  cmd.add_option("--config", opts.config_path, "TOML configuration file (defaults: gaitevo config --defaults)");
  cmd.add_option("--set", opts.overrides, "override one key: --set section.key=value (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  cmd.add_option("--engine", opts.engine, "physics engine: ode or mujoco (--set trial.engine=E)");
}

void apply_overrides(Config& cfg, const ConfigOptions& opts) {
  for (const std::string& s : opts.overrides) apply_override(cfg, s);
  if (!opts.engine.empty()) apply_override(cfg, "trial.engine=" + opts.engine);
}

Config build_config(const ConfigOptions& opts) {
  Config cfg = opts.config_path.empty() ? Config{} : load_config(opts.config_path);
  apply_overrides(cfg, opts);
  validate(cfg);
  return cfg;
}

std::pair<GenomeFile, Config> genome_and_config(const std::string& genome_path, const ConfigOptions& opts) {
  GenomeFile genome = read_genome_file(genome_path);
  Config cfg;
  if (!opts.config_path.empty()) {
    cfg = load_config(opts.config_path);
  } else if (genome.config_toml) {
    try {
      cfg = parse_config(*genome.config_toml, genome_path + " (embedded config)");
    } catch (const ConfigError& e) {
      throw DataError(e.what());
    }
  }
  apply_overrides(cfg, opts);
  validate(cfg);
  check_genome_fits(genome, controller_layout(make_robot_spec(cfg)), genome_path);
  return {genome, cfg};
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace gaitevo::cli
