#include "battery.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "fsutil.hpp"
#include "hash.hpp"
#include "text.hpp"

namespace gaitevo {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string signed_num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+g", v);
  return buf;
}

void add(std::vector<BatteryCondition>& out, std::string name, std::string group, double duration,
         std::vector<std::string> overrides) {
  out.push_back({std::move(name), std::move(group), duration, std::move(overrides)});
}

}  // namespace

std::vector<BatteryCondition> robustness_battery(const Config& cfg) {
  std::vector<BatteryCondition> b;
  add(b, "nominal-60s", "nominal", 60.0, {});
  for (double f : {0.6, 0.8, 1.25, 1.5})
    add(b, "friction-x" + num(f), "friction", 30.0, {"robot.friction=" + num(cfg.robot.friction * f)});
  for (double s : {-5.0, -3.0, 3.0, 5.0}) add(b, "slope" + signed_num(s) + "deg", "slope", 30.0, {"world.slope_deg=" + num(s)});
  // Pushes at 8 times spread over one stride after 5 s, in 4 directions.
  const double stride = cfg.controller.clock_inputs ? 1.0 / cfg.controller.clock_hz : 1.0;
  for (int dir : {0, 90, 180, 270})
    for (int k = 0; k < 8; ++k) {
      char name[48];
      std::snprintf(name, sizeof name, "push-%03d-%d", dir, k);
      add(b, name, "push", 30.0,
          {"perturb.push_impulse=" + num(cfg.battery.push_impulse), "perturb.push_time=" + num(5.0 + stride * k / 8.0),
           "perturb.push_dir_deg=" + num(dir)});
    }
  for (int seed : {1, 2, 3}) {
    add(b, "motor-noise-5pc-" + num(seed), "noise", 30.0, {"perturb.motor_noise=0.05", "perturb.seed=" + num(seed)});
    add(b, "sensor-noise-2pc-" + num(seed), "noise", 30.0, {"perturb.sensor_noise=0.02", "perturb.seed=" + num(seed)});
  }
  for (double m : {0.9, 1.1}) add(b, "torso-mass-x" + num(m), "mass", 30.0, {"perturb.torso_mass_scale=" + num(m)});
  for (double y : {-5.0, 5.0}) add(b, "start-yaw" + signed_num(y) + "deg", "start", 30.0, {"perturb.start_yaw_deg=" + num(y)});
  for (int dir : {0, 90, 180, 270})
    add(b, "start-push-" + num(dir), "start", 30.0, {"perturb.start_speed=0.2", "perturb.start_dir_deg=" + num(dir)});
  add(b, "dt-2.5ms", "integrator", 30.0, {"trial.dt=" + num(cfg.trial.dt / 2)});
  // The integrator conditions are each engine's own settings.
  if (cfg.trial.engine == "mujoco") {
    const TrialConfig& t = cfg.trial;
    add(b, "solver-iterations-x2", "integrator", 30.0,
        {"trial.mujoco_iterations=" + std::to_string(2 * t.mujoco_iterations)});
    add(b, "contact-timeconst-x2", "integrator", 30.0,
        {"trial.mujoco_contact_timeconst=" + num(2 * t.mujoco_contact_timeconst)});
    add(b, "contact-dampratio-x0.5", "integrator", 30.0,
        {"trial.mujoco_contact_dampratio=" + num(t.mujoco_contact_dampratio / 2)});
    return b;
  }
  add(b, "solver-iterations-x2", "integrator", 30.0,
      {"trial.solver_iterations=" + std::to_string(2 * cfg.trial.solver_iterations)});
  add(b, "contact-erp-x0.5", "integrator", 30.0, {"robot.contact_erp=" + num(cfg.robot.contact_erp / 2)});
  add(b, "contact-cfm-x10", "integrator", 30.0, {"robot.contact_cfm=" + num(cfg.robot.contact_cfm * 10)});
  return b;
}

Config battery_config(const Config& cfg, const BatteryCondition& condition) {
  Config c = cfg;
  c.randomize.trials = 0;
  c.fitness.hold_s = 0.0;
  c.fitness.robust_trials = 1;
  c.trial.duration = condition.duration;
  for (const std::string& o : condition.overrides) apply_override(c, o);
  validate(c);
  return c;
}

bool battery_passed(const TrialResult& r, double duration) {
  return !r.fell && !r.diverged && r.forward_m / duration >= kBatteryMinSpeed;
}

nlohmann::ordered_json battery_json(const Config& cfg, const std::vector<BatteryCondition>& conditions,
                                    const std::vector<TrialResult>& results) {
  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  std::map<std::string, std::pair<int, int>> groups;  // passed, total
  std::vector<std::string> group_order;
  int passed = 0;
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    const BatteryCondition& c = conditions[i];
    const TrialResult& r = results[i];
    const bool ok = battery_passed(r, c.duration);
    passed += ok;
    if (!groups.count(c.group)) group_order.push_back(c.group);
    auto& g = groups[c.group];
    g.first += ok;
    ++g.second;
    entries.push_back({{"name", c.name},
                       {"group", c.group},
                       {"duration_s", c.duration},
                       {"overrides", c.overrides},
                       {"passed", ok},
                       {"forward_m", r.forward_m},
                       {"distance_m", r.distance_m},
                       {"speed_mps", r.forward_m / c.duration},
                       {"fell", r.fell},
                       {"fall_time_s", r.fall_time_s},
                       {"status", r.status()},
                       {"gait_class", r.gait.gait_class}});
  }
  nlohmann::ordered_json by_group = nlohmann::ordered_json::object();
  for (const std::string& name : group_order) {
    const auto& [p, n] = groups[name];
    by_group[name] = {{"conditions", n}, {"passed", p}, {"pass_rate", double(p) / double(n)}};
  }
  nlohmann::ordered_json j;
  j["battery_version"] = kBatteryVersion;
  j["push_impulse"] = cfg.battery.push_impulse;
  j["min_speed_mps"] = kBatteryMinSpeed;
  j["conditions"] = int(conditions.size());
  j["passed"] = passed;
  j["pass_rate"] = conditions.empty() ? 0.0 : double(passed) / double(conditions.size());
  j["groups"] = by_group;
  j["entries"] = entries;
  return j;
}

std::string battery_cache_path(const std::string& genome_path, const std::string& engine) {
  std::filesystem::path p(genome_path);
  p.replace_extension(engine == "ode" ? ".robustness.json" : ".robustness." + engine + ".json");
  return p.string();
}

nlohmann::ordered_json battery_key(const Config& cfg, const std::vector<double>& genes, const std::string& engine) {
  nlohmann::ordered_json g = genes;
  return {{"genes_fnv1a", hex64(fnv1a64(g.dump()))},
          {"config_fnv1a", hex64(fnv1a64(model_toml(cfg) + "battery.push_impulse = " + format_g17(cfg.battery.push_impulse)))},
          {"battery_version", kBatteryVersion},
          {"engine", engine}};
}

std::optional<nlohmann::ordered_json> load_battery_cache(const std::string& path, const nlohmann::ordered_json& key) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  try {
    return battery_cache_from_text(read_file(path), key);
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

std::optional<nlohmann::ordered_json> cached_battery_of(const std::string& genome_path, const Config& cfg,
                                                        const std::vector<double>& genes) {
  const std::string& engine = cfg.trial.engine;
  return load_battery_cache(battery_cache_path(genome_path, engine), battery_key(cfg, genes, engine));
}

std::string write_battery_cache(const std::string& genome_path, const Config& cfg,
                                const nlohmann::ordered_json& battery) {
  std::string path = battery_cache_path(genome_path, cfg.trial.engine);
  write_file_atomic(path, battery.dump(1) + "\n");
  return path;
}

namespace {
using Json = nlohmann::ordered_json;

bool has(const Json& o, const char* name, bool (Json::*is)() const noexcept) {
  return o.contains(name) && (o.at(name).*is)();
}

// passed <= conditions, both whole numbers >= 0 (what a count read as int needs).
bool counts_ok(const Json& o) {
  if (!has(o, "passed", &Json::is_number_unsigned) || !has(o, "conditions", &Json::is_number_unsigned)) return false;
  const auto passed = o.at("passed").get<std::uint64_t>(), conditions = o.at("conditions").get<std::uint64_t>();
  return conditions <= 1'000'000 && passed <= conditions;
}

// Every field battery_table and the report read, with its type: a cache edited by hand or
// damaged is stale, not a crash (found by the battery_cache fuzzer, docs/RELIABILITY.md).
bool well_formed(const Json& b) {
  if (!counts_ok(b) || !has(b, "pass_rate", &Json::is_number) || !has(b, "entries", &Json::is_array) ||
      !has(b, "groups", &Json::is_object))
    return false;
  for (const Json& e : b.at("entries")) {
    if (!e.is_object() || !has(e, "name", &Json::is_string) || !has(e, "group", &Json::is_string) ||
        !has(e, "fell", &Json::is_boolean) || !has(e, "passed", &Json::is_boolean) ||
        !has(e, "fall_time_s", &Json::is_number) || !has(e, "forward_m", &Json::is_number) ||
        !has(e, "speed_mps", &Json::is_number))
      return false;
  }
  for (const auto& [name, g] : b.at("groups").items()) {
    if (!g.is_object() || !counts_ok(g)) return false;
  }
  return true;
}
}  // namespace

std::optional<nlohmann::ordered_json> battery_cache_from_text(const std::string& text, const nlohmann::ordered_json& key) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(text, nullptr, false);
  if (j.is_object() && j.contains("key") && j["key"] == key && well_formed(j)) return j;
  return std::nullopt;
}

std::string battery_table(const nlohmann::ordered_json& b) {
  std::string out;
  char line[160];
  std::snprintf(line, sizeof line, "%-24s %-10s %9s %9s %8s  %s\n", "condition", "group", "forward_m", "speed", "fell_at", "result");
  out += line;
  for (const auto& e : b["entries"]) {
    const std::string fell = e["fell"].get<bool>() ? num(e["fall_time_s"].get<double>()) : "-";
    std::snprintf(line, sizeof line, "%-24s %-10s %9.2f %9.3f %8s  %s\n", e["name"].get<std::string>().c_str(),
                  e["group"].get<std::string>().c_str(), e["forward_m"].get<double>(), e["speed_mps"].get<double>(),
                  fell.c_str(), e["passed"].get<bool>() ? "pass" : "FAIL");
    out += line;
  }
  out += "\n";
  for (const auto& [name, g] : b["groups"].items()) {
    std::snprintf(line, sizeof line, "%-10s %3d/%-3d passed\n", name.c_str(), g["passed"].get<int>(), g["conditions"].get<int>());
    out += line;
  }
  std::snprintf(line, sizeof line, "all        %3d/%-3d passed (%.1f%%)\n", b["passed"].get<int>(), b["conditions"].get<int>(),
                100.0 * b["pass_rate"].get<double>());
  out += line;
  return out;
}

}  // namespace gaitevo
