#include "config.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <variant>

#include <toml++/toml.h>

#include "errors.hpp"
#include "hash.hpp"
#include "text.hpp"
#include "toml_text.hpp"

namespace gaitevo {

// A key bound to one field of Config. Access goes through a function so that nested
// fields (JointRange) fit the same table.
struct ConfigKey {
  KeyInfo info;
  using Ref = std::variant<double*, int*, bool*, std::string*, std::uint64_t*>;
  std::function<Ref(Config&)> ref;
  double lo = 0, hi = 0;                 // numeric range (inclusive)
  std::vector<std::string> choices;      // for strings
  std::string (*resolve)(const std::string&, const std::string&) = nullptr;  // free texts
};

namespace {

std::string range_text(const ConfigKey& k) {
  if (!k.choices.empty()) {
    std::string s = "one of";
    for (auto& c : k.choices) s += " \"" + c + "\"";
    return s;
  }
  if (k.info.type == "bool") return "true or false";
  std::ostringstream o;
  o << "[" << k.lo << ", " << k.hi << "]";
  return o.str();
}

// The accessor of field `field` of the section struct at `of` in a Config.
template <class S, class T>
std::function<ConfigKey::Ref(Config&)> field_ref(S Config::*of, T S::*field) {
  return [of, field](Config& c) { return ConfigKey::Ref{&(c.*of.*field)}; };
}

}  // namespace

template <class S>
KeyTable<S>::KeyTable(std::vector<ConfigKey>& keys, std::string section, S Config::*of)
    : keys_(keys), section_(std::move(section)), of_(of) {}

template <class S>
void KeyTable<S>::add(ConfigKey k) {
  if (k.info.key.rfind(section_ + ".", 0) != 0)
    throw std::logic_error("keys of [" + section_ + "]: a row for " + k.info.key);
  for (const ConfigKey& other : keys_)
    if (other.info.key == k.info.key) throw std::logic_error("keys: " + k.info.key + " twice");
  if (k.info.range.empty()) k.info.range = range_text(k);
  keys_.push_back(std::move(k));
}

template <class S>
void KeyTable<S>::real(KeyRule rule, std::string key, std::string unit, double lo, double hi,
                       std::string help, double S::*field) {
  add({{key, "float", unit, help, "", rule}, field_ref(of_, field), lo, hi, {}});
}

template <class S>
void KeyTable<S>::integer(KeyRule rule, std::string key, std::string unit, double lo, double hi,
                          std::string help, int S::*field) {
  add({{key, "int", unit, help, "", rule}, field_ref(of_, field), lo, hi, {}});
}

template <class S>
void KeyTable<S>::boolean(KeyRule rule, std::string key, std::string help, bool S::*field) {
  add({{key, "bool", "", help, "", rule}, field_ref(of_, field), 0, 1, {}});
}

template <class S>
void KeyTable<S>::choice(KeyRule rule, std::string key, std::vector<std::string> choices,
                         std::string help, std::string S::*field) {
  add({{key, "string", "", help, "", rule}, field_ref(of_, field), 0, 0, std::move(choices)});
}

template <class S>
void KeyTable<S>::joint(KeyRule rule, std::string name, double lo, double hi, std::string what,
                        JointRange S::*field) {
  const std::string key = section_ + "." + name;
  auto end = [of = of_, field](double JointRange::*limit) {
    return [of, field, limit](Config& c) { return ConfigKey::Ref{&(c.*of.*field.*limit)}; };
  };
  add({{key + "_min_deg", "float", "deg", "lower limit of " + what, "", rule},
       end(&JointRange::min_deg), lo, hi, {}});
  add({{key + "_max_deg", "float", "deg", "upper limit of " + what, "", rule},
       end(&JointRange::max_deg), lo, hi, {}});
}

template <class S>
void KeyTable<S>::text(KeyRule rule, std::string key, std::string range, std::string help, Resolver resolve,
                       std::string S::*field) {
  ConfigKey k{{key, "string", "", help, std::move(range), rule}, field_ref(of_, field), 0, 0, {}};
  k.resolve = resolve;
  add(std::move(k));
}

template <class S>
void KeyTable<S>::seed(KeyRule rule, std::string key, std::string help, std::uint64_t S::*field) {
  add({{key, "int", "", help, "[0, 2^63)", rule}, field_ref(of_, field), 0, 9.2e18, {}});
}

template class KeyTable<RobotConfig>;
template class KeyTable<ControllerConfig>;
template class KeyTable<TrialConfig>;
template class KeyTable<FitnessConfig>;
template class KeyTable<WorldConfig>;
template class KeyTable<PerturbConfig>;
template class KeyTable<RandomizeConfig>;
template class KeyTable<BatteryConfig>;
template class KeyTable<GaConfig>;
template class KeyTable<RunConfig>;

namespace {

// The rows of one section: its struct's keys().
template <class S>
void add_section(std::vector<ConfigKey>& keys, const char* name, S Config::*of) {
  KeyTable<S> table(keys, name, of);
  S::keys(table);
}

// Every key, section by section in the order of the TOML files and the model text.
std::vector<ConfigKey> build_keys() {
  std::vector<ConfigKey> keys;
  add_section(keys, "robot", &Config::robot);
  add_section(keys, "controller", &Config::controller);
  add_section(keys, "trial", &Config::trial);
  add_section(keys, "fitness", &Config::fitness);
  add_section(keys, "world", &Config::world);
  add_section(keys, "perturb", &Config::perturb);
  add_section(keys, "randomize", &Config::randomize);
  add_section(keys, "battery", &Config::battery);
  add_section(keys, "ga", &Config::ga);
  add_section(keys, "run", &Config::run);
  return keys;
}

const std::vector<ConfigKey>& keys() {
  static const std::vector<ConfigKey> k = build_keys();
  return k;
}

const ConfigKey* find_key(const std::string& name) {
  for (auto& k : keys())
    if (k.info.key == name) return &k;
  return nullptr;
}

[[noreturn]] void bad_value(const ConfigKey& k, const std::string& value,
                            const std::string& origin, const std::string& why = "") {
  throw ConfigError(origin + ": " + k.info.key + " = " + value + (why.empty() ? "" : " (" + why + ")") +
                    " is invalid; valid: " + k.info.range +
                    (k.info.unit.empty() ? "" : " " + k.info.unit));
}

void check_range(const ConfigKey& k, double v, const std::string& text,
                 const std::string& origin) {
  if (!std::isfinite(v) || v < k.lo || v > k.hi) bad_value(k, text, origin);
}

// The node as the user wrote it, for messages.
std::string node_text(const toml::node& node) {
  std::ostringstream o;
  node.visit([&](auto&& v) {
    if constexpr (toml::is_string<decltype(v)>) o << '"' << v.get() << '"';
    else if constexpr (toml::is_number<decltype(v)> || toml::is_boolean<decltype(v)>) o << v.get();
    else if constexpr (toml::is_table<decltype(v)>) o << "a table";
    else if constexpr (toml::is_array<decltype(v)>) o << "an array";
    else o << "a value";
  });
  return o.str();
}

// Sets a key from a TOML node.
void set_from_node(const ConfigKey& k, Config& cfg, const toml::node& node,
                   const std::string& origin) {
  std::string text = node_text(node);
  auto ref = k.ref(cfg);
  if (auto* d = std::get_if<double*>(&ref)) {
    double v;
    if (auto f = node.value_exact<double>()) v = *f;
    else if (auto i = node.value_exact<int64_t>()) v = double(*i);
    else bad_value(k, text, origin, "expected a number");
    check_range(k, v, text, origin);
    **d = v;
  } else if (auto* i = std::get_if<int*>(&ref)) {
    auto v = node.value_exact<int64_t>();
    if (!v) bad_value(k, text, origin, "expected an integer");
    check_range(k, double(*v), text, origin);
    **i = int(*v);
  } else if (auto* u = std::get_if<std::uint64_t*>(&ref)) {
    auto v = node.value_exact<int64_t>();
    if (!v || *v < 0) bad_value(k, text, origin, "expected a non-negative integer");
    **u = std::uint64_t(*v);
  } else if (auto* b = std::get_if<bool*>(&ref)) {
    auto v = node.value_exact<bool>();
    if (!v) bad_value(k, text, origin, "expected true or false");
    **b = *v;
  } else if (auto* s = std::get_if<std::string*>(&ref)) {
    auto v = node.value_exact<std::string>();
    if (!v) bad_value(k, text, origin, "expected a string");
    if (k.resolve) {
      **s = k.resolve(*v, origin);
      return;
    }
    bool ok = false;
    for (auto& c : k.choices) ok |= c == *v;
    if (!ok) bad_value(k, "\"" + *v + "\"", origin);
    **s = *v;
  }
}

// How value_text writes floats.
enum class Floats {
  Shortest,  // the shortest text that reads back bit for bit: TOML files, listings, messages
  G17,       // %.17g: the model text, which the fingerprints of existing genomes hash
};

std::string value_text(const ConfigKey& k, Config& cfg, Floats floats = Floats::Shortest) {
  auto ref = k.ref(cfg);
  if (auto* d = std::get_if<double*>(&ref))
    return as_toml_float(floats == Floats::G17 ? format_g17(**d) : format_shortest(**d));
  if (auto* i = std::get_if<int*>(&ref)) return std::to_string(**i);
  if (auto* u = std::get_if<std::uint64_t*>(&ref)) return std::to_string(**u);
  if (auto* b = std::get_if<bool*>(&ref)) return **b ? "true" : "false";
  return "\"" + *std::get<std::string*>(ref) + "\"";
}

// Appends the header "[sec]" of `key`'s section to out when the key starts a new one (a
// blank line before all but the first); `section` is the current one. Returns the key's name
// within its section.
std::string begin_section(std::string& out, std::string& section, const std::string& key) {
  const auto dot = key.find('.');
  const std::string sec = key.substr(0, dot);
  if (sec != section) {
    if (!section.empty()) out += '\n';
    out += '[';
    out += sec;
    out += "]\n";
    section = sec;
  }
  return key.substr(dot + 1);
}

// The whole configuration (to_toml), or the model text that model_fingerprint hashes: the
// keys each key's KeyRule::fingerprint admits, floats as %.17g as they have always been.
std::string emit(const Config& cfg_in, bool model_only) {
  Config cfg = cfg_in;
  Config defaults;
  const Floats floats = model_only ? Floats::G17 : Floats::Shortest;
  std::string out, section;
  for (auto& k : keys()) {
    if (model_only && k.info.rule.fingerprint == Fingerprint::Never) continue;
    if (model_only && k.info.rule.fingerprint == Fingerprint::OmitAtDefault &&
        value_text(k, cfg) == value_text(k, defaults))
      continue;
    const std::string name = begin_section(out, section, k.info.key);
    out += name + " = " + value_text(k, cfg, floats) + "\n";
  }
  return out;
}

}  // namespace

const std::vector<KeyInfo>& config_keys() {
  static const std::vector<KeyInfo> infos = [] {
    std::vector<KeyInfo> v;
    for (auto& k : keys()) v.push_back(k.info);
    return v;
  }();
  return infos;
}

const KeyInfo& config_key(const std::string& key) {
  const ConfigKey* k = find_key(key);
  if (!k) throw ConfigError("unknown key '" + key + "' (gaitevo config --defaults lists every key)");
  return k->info;
}

std::string config_value_text(const Config& cfg_in, const std::string& key) {
  config_key(key);  // throws for an unknown key
  Config cfg = cfg_in;
  return value_text(*find_key(key), cfg);
}

toml::table parse_toml(const std::string& text, const std::string& origin) {
  try {
    return toml::parse(std::string_view(text), std::string_view(origin));
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << origin << ": TOML syntax error at line " << e.source().begin.line << ": " << e.description();
    throw ConfigError(o.str());
  }
}

Config parse_config(const std::string& text, const std::string& origin, const Config& base) {
  const toml::table tbl = parse_toml(text, origin);
  Config cfg = base;
  for (auto&& [sec, node] : tbl) {
    auto* t = node.as_table();
    if (!t) throw ConfigError(origin + ": top-level key '" + std::string(sec.str()) +
                              "' is not a section; sections are robot, controller, trial, fitness, world, perturb, randomize, battery, ga, run");
    for (auto&& [name, value] : *t) {
      std::string full = std::string(sec.str()) + "." + std::string(name.str());
      const ConfigKey* k = find_key(full);
      if (!k) throw ConfigError(origin + ": unknown key '" + full + "' (gaitevo config --defaults lists every key)");
      set_from_node(*k, cfg, value, origin);
    }
  }
  validate(cfg);
  return cfg;
}

Config load_config(const std::string& path) {
  std::ifstream probe(path);
  if (!probe) throw ConfigError("cannot read configuration file '" + path + "'");
  std::stringstream ss;
  ss << probe.rdbuf();
  return parse_config(ss.str(), path);
}

void apply_override(Config& cfg, const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set '" + assignment + "': expected section.key=value");
  std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  while (!key.empty() && key.back() == ' ') key.pop_back();
  const ConfigKey* k = find_key(key);
  if (!k) throw ConfigError("--set: unknown key '" + key + "' (gaitevo config --defaults lists every key)");
  auto sec = key.substr(0, key.find('.'));
  auto name = key.substr(key.find('.') + 1);
  std::string v = value;
  // Bare words are strings for string keys: --set fitness.measure=forward.
  if (k->info.type == "string" && (v.empty() || v.front() != '"')) v = "\"" + v + "\"";
  toml::table tbl;
  try {
    tbl = toml::parse(std::string_view("[" + sec + "]\n" + name + " = " + v + "\n"), std::string_view("--set"));
  } catch (const toml::parse_error&) {
    bad_value(*k, value, "--set", "not a valid " + k->info.type);
  }
  set_from_node(*k, cfg, *tbl[sec][name].node(), "--set");
  // Cross-field rules are checked by validate() once every override is applied, so that
  // related keys can be given in any order.
}

namespace {
[[noreturn]] void fail(const std::string& key, const std::string& msg) { throw ConfigError(key + ": " + msg); }

// Whether value is off a whole multiple (0 included) of step by more than 1e-9 of a step.
bool off_multiple(double value, double step) {
  const double ratio = value / step;
  return std::fabs(ratio - std::round(ratio)) > 1e-9;
}

// The robot's joint ranges and limbs, the trial's time steps, the engine.
void validate_robot_and_trial(const Config& c) {
  auto ranges = [&](const char* name, const JointRange& r) {
    if (!(r.min_deg < r.max_deg))
      fail(std::string("robot.") + name + "_min_deg",
           "must be below robot." + std::string(name) + "_max_deg (" + format_shortest(r.min_deg) +
               " >= " + format_shortest(r.max_deg) + ")");
  };
  ranges("hip_flexion", c.robot.hip_flexion);
  ranges("hip_abduction", c.robot.hip_abduction);
  ranges("hip_rotation", c.robot.hip_rotation);
  ranges("knee", c.robot.knee);
  ranges("ankle", c.robot.ankle);
  ranges("shoulder", c.robot.shoulder);
  ranges("elbow", c.robot.elbow);
  if (off_multiple(c.trial.control_dt, c.trial.dt) || std::round(c.trial.control_dt / c.trial.dt) < 1)
    fail("trial.control_dt", format_shortest(c.trial.control_dt) + " s must be a whole multiple of trial.dt = " +
                                 format_shortest(c.trial.dt) + " s");
  if (off_multiple(c.fitness.hold_s, c.trial.control_dt))
    fail("fitness.hold_s", format_shortest(c.fitness.hold_s) + " s must be a whole multiple of trial.control_dt = " +
                               format_shortest(c.trial.control_dt) + " s");
  if (off_multiple(c.perturb.motor_delay_s, c.trial.control_dt))
    fail("perturb.motor_delay_s", format_shortest(c.perturb.motor_delay_s) + " s must be a whole multiple of trial.control_dt = " +
                                      format_shortest(c.trial.control_dt) + " s");
  if (c.perturb.push_impulse > 0 && c.perturb.push_duration < c.trial.dt)
    fail("perturb.push_duration", format_shortest(c.perturb.push_duration) + " s is shorter than one step (trial.dt = " +
                                      format_shortest(c.trial.dt) + " s)");
  if (c.trial.duration < c.trial.dt)
    fail("trial.duration", format_shortest(c.trial.duration) + " s is shorter than one step (trial.dt)");
  if (c.robot.leg_radius * 2 >= std::min(c.robot.thigh_length, c.robot.shank_length))
    fail("robot.leg_radius", format_shortest(c.robot.leg_radius) + " m must be below half the thigh and shank length");
  if (c.robot.arm_radius * 2 >= c.robot.arm_length)
    fail("robot.arm_radius", format_shortest(c.robot.arm_radius) + " m must be below half robot.arm_length");
  if (c.perturb.start_pitch_deg != 0 && c.world.slope_deg != 0)
    fail("perturb.start_pitch_deg", "a tipped start stands on flat ground: set world.slope_deg = 0");
  if (c.randomize.mujoco_share > 0 && !mujoco_built())
    fail("randomize.mujoco_share", format_shortest(c.randomize.mujoco_share) +
                                       " needs MuJoCo: this gaitevo was built without it; valid here: 0");
  if (c.trial.engine == "mujoco" && !mujoco_built())
    fail("trial.engine", "\"mujoco\": this gaitevo was built without MuJoCo (apt-get install libmujoco-dev libgl-dev "
                         "libqhull-dev, then build with -DGAITEVO_MUJOCO=ON); valid here: \"ode\"");
}

// The randomised trials, the curriculum, restarts, the champion rule, selection and elitism.
void validate_search(const Config& c) {
  const RandomizeConfig& rz = c.randomize;
  if (rz.duration_min > rz.duration_max)
    fail("randomize.duration_min", format_shortest(rz.duration_min) + " s is above randomize.duration_max = " + format_shortest(rz.duration_max) + " s");
  if (rz.friction_min > rz.friction_max)
    fail("randomize.friction_min", format_shortest(rz.friction_min) + " is above randomize.friction_max = " + format_shortest(rz.friction_max));
  if (rz.trials > 0 && c.fitness.robust_trials > 1)
    fail("fitness.robust_trials", std::to_string(c.fitness.robust_trials) +
                                      " cannot be combined with randomize.trials > 0 (randomize.push_impulse and start_speed replace the pushed trials); set one of them");
  const bool restarts = restarts_on(c.ga, rz);
  if (restarts && c.ga.restart_after < c.ga.restart_level)
    fail("ga.restart_after", std::to_string(c.ga.restart_after) + " generations are too few to reach ga.restart_level = " +
                                 std::to_string(c.ga.restart_level) + " (the curriculum climbs one level per generation "
                                 "from 1): every attempt would restart");
  if (restarts && c.ga.restart_level > rz.ramp_generations)
    fail("ga.restart_level", std::to_string(c.ga.restart_level) + " is above randomize.ramp_generations = " +
                                 std::to_string(rz.ramp_generations) + ", the widest level: every attempt would restart");
  if (rz.speed_scale > 0 && rz.speed_target == 0)
    fail("randomize.speed_scale", format_shortest(rz.speed_scale) +
                                      " is the threshold of randomize.speed_target, which is off: set it > 0, or 0 here");
  if (rz.champion_order != "walk_first" && !(rz.champion_must_walk && rz.champion_survival > 0))
    fail("randomize.champion_order", "\"" + rz.champion_order +
                                         "\" orders two champion gates: set randomize.champion_must_walk = true and "
                                         "randomize.champion_survival > 0, or \"walk_first\" here");
  if (rz.retreat_survival > rz.advance_survival)
    fail("randomize.retreat_survival", format_shortest(rz.retreat_survival) + " is above randomize.advance_survival = " + format_shortest(rz.advance_survival));
  if ((c.ga.selection == "tournament" || c.ga.randomize_selection == "tournament") && c.ga.tournament_size > c.ga.population)
    fail("ga.tournament_size", std::to_string(c.ga.tournament_size) + " is above ga.population = " + std::to_string(c.ga.population));
  if (rz.trials > 0 && rz.push_impulse > 0 && rz.duration_min < 2.0)
    fail("randomize.duration_min", format_shortest(rz.duration_min) + " s leaves no time for a push (at least 2 s when randomize.push_impulse > 0)");
  int elite = int(std::floor(c.ga.elitism * c.ga.population + 1e-9));
  if (elite >= c.ga.population)
    fail("ga.elitism", format_shortest(c.ga.elitism) + " keeps the whole population; valid: below 1 - 1/population");
}

// Controller keys that need another key.
void validate_controller(const Config& c) {
  const ControllerConfig& cc = c.controller;
  // reflex_gain_octaves with every gain at 0 is allowed: the genes then scale nothing, which is
  // how a genome that carries them is run with the reflex off (the ablation).
  if (c.ga.reflex_gene_start != GaConfig{}.reflex_gene_start && cc.reflex_gain_octaves == 0)
    fail("ga.reflex_gene_start", "\"" + c.ga.reflex_gene_start +
                                     "\" starts the reflex gain genes, which are off: set controller.reflex_gain_octaves > 0, or \"" +
                                     GaConfig{}.reflex_gene_start + "\" here");
}

// Fitness terms that need another key (their target, a course).
void validate_fitness_terms(const Config& c) {
  const RandomizeConfig& rz = c.randomize;
  if (c.fitness.clearance_floor > 0 && c.fitness.clearance_m == 0 && rz.clearance_m == 0)
    fail("fitness.clearance_floor", format_shortest(c.fitness.clearance_floor) +
                                        " shapes the clearance term, which is off: set fitness.clearance_m or "
                                        "randomize.clearance_m > 0, or 0 here");
  if (c.fitness.obstacle_gap_floor > 0 && c.fitness.obstacle_gap_m == 0)
    fail("fitness.obstacle_gap_floor", format_shortest(c.fitness.obstacle_gap_floor) +
                                           " shapes the obstacle-gap term, which is off: set fitness.obstacle_gap_m > 0, or 0 here");
  if (c.fitness.obstacle_gap_m > 0 && c.world.course == "none")
    fail("fitness.obstacle_gap_m", format_shortest(c.fitness.obstacle_gap_m) +
                                       " m is a gap to a course's obstacles, and world.course is \"none\": set a course, or 0 here");
  if (c.fitness.measure == "course" && c.world.course == "none")
    fail("fitness.measure", "\"course\" needs a course: set world.course to \"random\" or a course file");
  if (c.fitness.heading_weight > 0 && c.fitness.measure != "course")
    fail("fitness.heading_weight", format_shortest(c.fitness.heading_weight) +
                                       " weighs the heading error on a course: set fitness.measure = \"course\", or 0 here");
  if (c.fitness.heading_free_deg > 0 && c.fitness.heading_weight == 0)
    fail("fitness.heading_free_deg", format_shortest(c.fitness.heading_free_deg) +
                                         " deg shapes the heading term, which is off: set fitness.heading_weight > 0, or 0 here");
}

// Courses, the course sensors and the steering reflex.
void validate_course_and_steering(const Config& c) {
  if (c.world.course_turn_min_deg > c.world.course_turn_deg)
    fail("world.course_turn_min_deg", format_shortest(c.world.course_turn_min_deg) +
                                          " deg is above world.course_turn_deg = " +
                                          format_shortest(c.world.course_turn_deg) + " deg");
  if (c.world.course_leg_min_m > c.world.course_leg_max_m)
    fail("world.course_leg_min_m", format_shortest(c.world.course_leg_min_m) + " m is above world.course_leg_max_m = " +
                                       format_shortest(c.world.course_leg_max_m) + " m");
  if (c.world.course != "none" && (c.world.slope_deg != 0 || (c.randomize.trials > 0 && c.randomize.slope_deg > 0)))
    fail("world.course", "courses stand on flat ground: set world.slope_deg = 0 and randomize.slope_deg = 0 with a course");
  if (c.controller.steer_gain > 0 && !c.controller.heading_inputs)
    fail("controller.steer_gain", format_shortest(c.controller.steer_gain) +
                                      " steers by the heading inputs: set controller.heading_inputs = true, or 0 for no steering");
  if (c.controller.heading_lookahead_m > 0 && !c.controller.heading_inputs)
    fail("controller.heading_lookahead_m", format_shortest(c.controller.heading_lookahead_m) +
                                               " m moves the point the heading inputs read, but there are none: set "
                                               "controller.heading_inputs = true, or 0 here");
  if (c.controller.heading_reference != "torso" && !c.controller.heading_inputs)
    fail("controller.heading_reference", "\"" + c.controller.heading_reference +
                                             "\" sets what the heading inputs measure from, but there are none: set "
                                             "controller.heading_inputs = true, or \"torso\" here");
  if (c.controller.avoid_gain > 0 && c.controller.range_rays == 0)
    fail("controller.avoid_gain", format_shortest(c.controller.avoid_gain) +
                                      " steers by the range rays: set controller.range_rays >= 1, or 0 for no avoidance");
  if (c.controller.steer_rate_deg_s > 0 && c.controller.steer_gain == 0 && c.controller.avoid_gain == 0)
    fail("controller.steer_rate_deg_s", format_shortest(c.controller.steer_rate_deg_s) +
                                            " deg/s limits the steering reflex's turn, but the reflex is off: set "
                                            "controller.steer_gain or controller.avoid_gain > 0, or 0 here");
  if (c.controller.steer_yield_s > 0 &&
      (c.controller.steer_gain == 0 || c.controller.range_rays < 2 || c.controller.range_fov_deg == 0))
    fail("controller.steer_yield_s", format_shortest(c.controller.steer_yield_s) +
                                         " s makes the turn toward the waypoint yield to what the rays on either side "
                                         "saw: it needs controller.steer_gain > 0, controller.range_rays >= 2 and "
                                         "controller.range_fov_deg > 0, or 0 here");
  if (c.controller.range_height_m > 0 && c.controller.range_rays == 0)
    fail("controller.range_height_m", format_shortest(c.controller.range_height_m) +
                                          " m sets the height of range rays, but there are none: set controller.range_rays >= 1, or 0 here");
  if (c.controller.detour_rays > 0 && (!c.controller.heading_inputs || c.controller.range_height_m <= 0))
    fail("controller.detour_rays", std::to_string(c.controller.detour_rays) +
                                       " rays move the point the heading inputs read past obstacles, at the height of "
                                       "the level rays: it needs controller.heading_inputs = true and "
                                       "controller.range_height_m > 0, or 0 here");
  // The planner's other keys change nothing without it.
  const ControllerConfig off;
  for (const auto& [key, field] : {std::pair{"controller.detour_fov_deg", &ControllerConfig::detour_fov_deg},
                                   std::pair{"controller.detour_margin_m", &ControllerConfig::detour_margin_m},
                                   std::pair{"controller.detour_reach_m", &ControllerConfig::detour_reach_m},
                                   std::pair{"controller.detour_low_height_m", &ControllerConfig::detour_low_height_m}})
    if (c.controller.detour_rays == 0 && c.controller.*field != off.*field)
      fail(key, format_shortest(c.controller.*field) + " sets the detour planner, which is off: set "
                                                       "controller.detour_rays >= 1, or " +
                    format_shortest(off.*field) + " here");
  if (c.controller.detour_low_height_m == 0 && c.controller.detour_low_margin_m != off.detour_low_margin_m)
    fail("controller.detour_low_margin_m", format_shortest(c.controller.detour_low_margin_m) +
                                               " sets the clearance from the planner's low fan, which is off: set "
                                               "controller.detour_low_height_m > 0 (with the planner on, "
                                               "controller.detour_rays >= 1), or " +
                                               format_shortest(off.detour_low_margin_m) + " here");
  // A low fan at or above the level rays maps what the main fan maps (the boxes are upright).
  if (c.controller.detour_rays > 0 && c.controller.detour_low_height_m > 0 &&
      c.controller.detour_low_height_m >= c.controller.range_height_m)
    fail("controller.detour_low_height_m", format_shortest(c.controller.detour_low_height_m) +
                                               " is not below the level rays' controller.range_height_m = " +
                                               format_shortest(c.controller.range_height_m) +
                                               ": the low fan would map what the planner's fan maps; set it lower, "
                                               "or 0 here");
  if (c.controller.detour_rays == 0 && c.controller.detour_choice != off.detour_choice)
    fail("controller.detour_choice", "\"" + c.controller.detour_choice +
                                         "\" sets the detour planner, which is off: set controller.detour_rays >= 1, "
                                         "or \"" + off.detour_choice + "\" here");
}

}  // namespace

void validate(const Config& c) {
  validate_robot_and_trial(c);
  validate_search(c);
  validate_controller(c);
  validate_fitness_terms(c);
  validate_course_and_steering(c);
}

std::string to_toml(const Config& cfg) { return emit(cfg, false); }
std::string model_toml(const Config& cfg) { return emit(cfg, true); }

std::string describe_defaults() {
  Config def;
  std::string out = "# gaitevo configuration keys: default, unit, valid range, meaning\n";
  std::string section;
  for (auto& k : keys()) {
    std::string line = begin_section(out, section, k.info.key) + " = " + value_text(k, def);
    if (line.size() < 36) line.resize(36, ' ');
    out += line + "  # " + (k.info.unit.empty() ? "" : "[" + k.info.unit + "] ") + "range " + k.info.range +
           "; " + k.info.help + (k.info.rule.role == KeyRole::Condition ? " (a trial condition)" : "") + "\n";
  }
  return out;
}

std::vector<std::string> differing_keys(const Config& a_in, const Config& b_in, bool fitness_only) {
  Config a = a_in, b = b_in;
  std::vector<std::string> out;
  for (auto& k : keys()) {
    if (fitness_only && !k.info.fitness_relevant()) continue;
    if (value_text(k, a) != value_text(k, b)) out.push_back(k.info.key);
  }
  return out;
}

std::string model_fingerprint(const Config& cfg) {
  return hex64(fnv1a64(std::string(kModelVersion) + "\n" + model_toml(cfg), kFingerprintOffset));
}

}  // namespace gaitevo
