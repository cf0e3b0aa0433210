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

nlohmann::ordered_json result_json(const TrialResult& r) {
  nlohmann::ordered_json j;
  j["fitness"] = r.fitness;
  j["distance_m"] = r.distance_m;
  j["forward_m"] = r.forward_m;
  j["speed_mps"] = r.speed_mps;
  j["fell"] = r.fell;
  j["fall_time_s"] = r.fall_time_s;
  j["time_s"] = r.time_s;
  j["steps"] = r.steps;
  j["status"] = r.status();
  j["upright"] = r.upright;
  j["gait"] = {{"class", r.gait.gait_class},
               {"steps_left", r.gait.steps_left},
               {"steps_right", r.gait.steps_right},
               {"double_support", r.gait.double_support},
               {"flight", r.gait.flight},
               {"max_tilt_deg", r.gait.max_tilt_deg}};
  return j;
}

}  // namespace gaitevo::cli
