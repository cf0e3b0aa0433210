#pragma once
// The robustness battery (`gaitevo robustness`, docs/ROBUSTNESS.md): a fixed, documented list
// of trial conditions a gait was not selected on, each a set of configuration overrides and a
// duration, and the rule that decides whether a condition is passed.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config.hpp"
#include "result.hpp"

namespace gaitevo {

inline constexpr int kBatteryVersion = 1;  // bumped whenever the list or the rule changes

struct BatteryCondition {
  std::string name;                    // e.g. "push-090-3" (unique)
  std::string group;                   // nominal, friction, slope, push, noise, mass, start, integrator
  double duration = 30.0;              // s simulated
  std::vector<std::string> overrides;  // "section.key=value", applied over the genome's configuration
};

// The battery for a configuration (the stride of the push times follows controller.clock_hz,
// their impulse battery.push_impulse).
std::vector<BatteryCondition> robustness_battery(const Config& cfg);
// The configuration of one condition: cfg with the overrides, trial.duration set, the hold and
// randomised evaluation off.
Config battery_config(const Config& cfg, const BatteryCondition& condition);

// Minimum average forward speed of a passed condition, m/s.
inline constexpr double kBatteryMinSpeed = 0.5;
// Passed: not fallen, not diverged, and at least kBatteryMinSpeed forward on average.
bool battery_passed(const TrialResult& r, double duration);

// The battery's JSON (`robustness --json`): conditions, passed, pass_rate, the rate per group,
// and one entry per condition.
nlohmann::ordered_json battery_json(const Config& cfg, const std::vector<BatteryCondition>& conditions,
                                    const std::vector<TrialResult>& results);
// The cache of a genome file's battery in an engine: FILE.genome -> FILE.robustness.json (ODE),
// FILE.robustness.ENGINE.json (another engine), so that one engine's battery never replaces
// another's.
std::string battery_cache_path(const std::string& genome_path, const std::string& engine);
// What a cached battery must match: the genes, the configuration as far as a trial depends on
// it (model_toml: robot, controller, trial, fitness and the conditions, keys added later only
// away from their defaults; GA and run keys left out, so a new search option leaves every
// cache valid) and battery.push_impulse, the battery version and the physics engine.
nlohmann::ordered_json battery_key(const Config& cfg, const std::vector<double>& genes, const std::string& engine);
// The cached battery at `path` when its "key" equals `key`; nullopt otherwise (missing,
// unreadable, or stale).
std::optional<nlohmann::ordered_json> load_battery_cache(const std::string& path, const nlohmann::ordered_json& key);
// The same for the cache file's text; never throws.
std::optional<nlohmann::ordered_json> battery_cache_from_text(const std::string& text, const nlohmann::ordered_json& key);
// The battery cached beside `genome_path` for `genes` under `cfg` (its engine's file and key),
// when one matches: what the report, `summary`, `robustness` and the end of a run read.
std::optional<nlohmann::ordered_json> cached_battery_of(const std::string& genome_path, const Config& cfg,
                                                        const std::vector<double>& genes);
// Writes `battery` (run_battery's JSON) as the cache beside `genome_path` for cfg's engine,
// atomically, and returns the file's path; throws what write_file_atomic throws.
std::string write_battery_cache(const std::string& genome_path, const Config& cfg,
                                const nlohmann::ordered_json& battery);

// The table `robustness` prints.
std::string battery_table(const nlohmann::ordered_json& battery);

}  // namespace gaitevo
