#include "cli_common.hpp"

namespace gaitevo::cli {

void add_config_options(CLI::App& cmd, ConfigOptions& opts) {
  cmd.add_option("--config", opts.config_path, "TOML configuration file (defaults: gaitevo config --defaults)");
  cmd.add_option("--set", opts.overrides, "override one key: --set section.key=value (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
}

Config build_config(const ConfigOptions& opts) {
  Config cfg = opts.config_path.empty() ? Config{} : load_config(opts.config_path);
  for (auto& s : opts.overrides) apply_override(cfg, s);
  validate(cfg);
  return cfg;
}

}  // namespace gaitevo::cli
