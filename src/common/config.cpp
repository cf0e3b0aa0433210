#include "config.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <variant>

#include <toml++/toml.h>

#include "errors.hpp"
#include "hash.hpp"
#include "text.hpp"

namespace gaitevo {
namespace {

// A key bound to one field of Config. Access goes through a function so that nested
// fields (JointRange) fit the same table.
struct Key {
  KeyInfo info;
  using Ref = std::variant<double*, int*, bool*, std::string*, std::uint64_t*>;
  std::function<Ref(Config&)> ref;
  double lo = 0, hi = 0;                 // numeric range (inclusive)
  std::vector<std::string> choices;      // for strings
};

std::string range_text(const Key& k) {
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

// Every key names its rule (KeyRule, config.hpp) as the first argument of its row below:
//   kModel           the model as the text of kModelVersion fixed it (robot, controller,
//                    trial, fitness)
//   kModelLater      a model key added later: in the fingerprint only away from its default,
//                    a default that must leave every trial as it was (the balance reflex,
//                    fitness.hold_s)
//   kCondition       a trial condition that was in the model text from the start
//                    (trial.duration, robot.friction): stays in the fingerprint, but eval
//                    does not call a change of it a different model
//   kConditionLater  a trial condition added later (world.slope_deg, perturb.*): in the
//                    fingerprint only away from its default, and not a model difference
//   kSearch          the GA and run settings: never in the fingerprint
constexpr KeyRule kModel{Fingerprint::Always, KeyRole::Model};
constexpr KeyRule kModelLater{Fingerprint::OmitAtDefault, KeyRole::Model};
constexpr KeyRule kCondition{Fingerprint::Always, KeyRole::Condition};
constexpr KeyRule kConditionLater{Fingerprint::OmitAtDefault, KeyRole::Condition};
constexpr KeyRule kSearch{Fingerprint::Never, KeyRole::Search};

std::vector<Key> build_keys() {
  std::vector<Key> keys;
  auto add = [&](KeyRule rule, std::string key, std::string type, std::string unit, std::string help,
                 std::function<Key::Ref(Config&)> ref, double lo, double hi, std::vector<std::string> choices) {
    Key k{{key, type, unit, help, "", rule}, std::move(ref), lo, hi, std::move(choices)};
    k.info.range = range_text(k);
    keys.push_back(k);
  };
  auto real = [&](KeyRule rule, std::string key, std::string unit, double lo, double hi, std::string help,
                  std::function<double&(Config&)> f) {
    add(rule, key, "float", unit, help, [f](Config& c) { return Key::Ref{&f(c)}; }, lo, hi, {});
  };
  auto integer = [&](KeyRule rule, std::string key, std::string unit, double lo, double hi, std::string help,
                     std::function<int&(Config&)> f) {
    add(rule, key, "int", unit, help, [f](Config& c) { return Key::Ref{&f(c)}; }, lo, hi, {});
  };
  auto boolean = [&](KeyRule rule, std::string key, std::string help, std::function<bool&(Config&)> f) {
    add(rule, key, "bool", "", help, [f](Config& c) { return Key::Ref{&f(c)}; }, 0, 1, {});
  };
  auto choice = [&](KeyRule rule, std::string key, std::vector<std::string> choices, std::string help,
                    std::function<std::string&(Config&)> f) {
    add(rule, key, "string", "", help, [f](Config& c) { return Key::Ref{&f(c)}; }, 0, 0, choices);
  };
  auto joint = [&](KeyRule rule, std::string name, double lo, double hi, std::string what,
                   std::function<JointRange&(Config&)> f) {
    real(rule, "robot." + name + "_min_deg", "deg", lo, hi, "lower limit of " + what,
         [f](Config& c) -> double& { return f(c).min_deg; });
    real(rule, "robot." + name + "_max_deg", "deg", lo, hi, "upper limit of " + what,
         [f](Config& c) -> double& { return f(c).max_deg; });
  };
#define R(field) [](Config& c) -> auto& { return c.field; }
  // robot
  real(kModel, "robot.torso_mass", "kg", 0.1, 1000, "torso mass", R(robot.torso_mass));
  real(kModel, "robot.head_mass", "kg", 0.1, 1000, "head mass", R(robot.head_mass));
  real(kModel, "robot.upper_arm_mass", "kg", 0.01, 1000, "upper arm mass, each", R(robot.upper_arm_mass));
  real(kModel, "robot.lower_arm_mass", "kg", 0.01, 1000, "lower arm mass, each", R(robot.lower_arm_mass));
  real(kModel, "robot.thigh_mass", "kg", 0.01, 1000, "thigh mass, each", R(robot.thigh_mass));
  real(kModel, "robot.shank_mass", "kg", 0.01, 1000, "shank mass, each", R(robot.shank_mass));
  real(kModel, "robot.foot_mass", "kg", 0.01, 1000, "foot mass, each", R(robot.foot_mass));
  real(kModel, "robot.head_radius", "m", 0.01, 2, "head sphere radius (Table 1)", R(robot.head_radius));
  real(kModel, "robot.torso_depth", "m", 0.01, 3, "torso box depth, along x (Table 1)", R(robot.torso_depth));
  real(kModel, "robot.torso_width", "m", 0.01, 3, "torso box width, along y (Table 1)", R(robot.torso_width));
  real(kModel, "robot.torso_height", "m", 0.01, 3, "torso box height (Table 1)", R(robot.torso_height));
  real(kModel, "robot.arm_radius", "m", 0.005, 1, "arm capsule radius (Table 1)", R(robot.arm_radius));
  real(kModel, "robot.arm_length", "m", 0.02, 3, "upper and lower arm length, joint to joint", R(robot.arm_length));
  real(kModel, "robot.leg_radius", "m", 0.005, 1, "thigh and shank capsule radius (Table 1)", R(robot.leg_radius));
  real(kModel, "robot.thigh_length", "m", 0.02, 3, "thigh length, hip to knee (Table 1)", R(robot.thigh_length));
  real(kModel, "robot.shank_length", "m", 0.02, 3, "shank length, knee to ankle (Table 1)", R(robot.shank_length));
  real(kModel, "robot.foot_length", "m", 0.02, 3, "foot box length, along x (Table 1)", R(robot.foot_length));
  real(kModel, "robot.foot_width", "m", 0.02, 3, "foot box width, along y (Table 1)", R(robot.foot_width));
  real(kModel, "robot.foot_height", "m", 0.01, 1, "foot box height (Table 1)", R(robot.foot_height));
  real(kModel, "robot.hip_spacing", "m", 0.02, 3, "lateral distance between the hip joints", R(robot.hip_spacing));
  real(kModel, "robot.ankle_forward", "m", -1, 1, "foot centre ahead of the ankle", R(robot.ankle_forward));
  joint(kModel, "hip_flexion", -120, 120, "hip flexion (+ leg forward)", R(robot.hip_flexion));
  joint(kModel, "hip_abduction", -60, 60, "hip abduction (+ leg outward)", R(robot.hip_abduction));
  joint(kModel, "hip_rotation", -60, 60, "hip rotation (+ toes outward)", R(robot.hip_rotation));
  joint(kModel, "knee", -10, 160, "knee flexion (+ foot back)", R(robot.knee));
  joint(kModel, "ankle", -80, 80, "ankle (+ toes up)", R(robot.ankle));
  joint(kModel, "shoulder", -180, 180, "shoulder (+ arm forward)", R(robot.shoulder));
  joint(kModel, "elbow", -10, 160, "elbow (+ forearm forward)", R(robot.elbow));
  real(kModel, "robot.servo_gain", "1/s", 0.01, 1000, "servo: commanded speed = gain x angle error", R(robot.servo_gain));
  real(kModel, "robot.max_joint_speed", "rad/s", 0.01, 100, "cap on commanded joint speed", R(robot.max_joint_speed));
  real(kModel, "robot.hip_torque", "N m", 0, 10000, "torque limit per hip axis", R(robot.hip_torque));
  real(kModel, "robot.knee_torque", "N m", 0, 10000, "knee torque limit", R(robot.knee_torque));
  real(kModel, "robot.ankle_torque", "N m", 0, 10000, "ankle torque limit", R(robot.ankle_torque));
  real(kModel, "robot.shoulder_torque", "N m", 0, 10000, "shoulder torque limit", R(robot.shoulder_torque));
  real(kModel, "robot.elbow_torque", "N m", 0, 10000, "elbow torque limit", R(robot.elbow_torque));
  real(kModel, "robot.joint_damping", "N m s/rad", 0, 1000, "passive viscous damping per joint axis", R(robot.joint_damping));
  real(kCondition, "robot.friction", "", 0, 10, "Coulomb friction, feet on ground", R(robot.friction));
  real(kModel, "robot.contact_erp", "", 0, 1, "ODE contact error reduction", R(robot.contact_erp));
  real(kModel, "robot.contact_cfm", "", 0, 1, "ODE contact constraint force mixing", R(robot.contact_cfm));
  // controller
  integer(kModel, "controller.hidden", "neurons", 1, 500, "hidden (= context) neurons", R(controller.hidden));
  real(kModel, "controller.weight_range", "", 0.001, 1000, "genes map to weights in [-range, range]", R(controller.weight_range));
  real(kModel, "controller.sigmoid_alpha", "", 0.001, 100, "slope a of the bipolar sigmoid", R(controller.sigmoid_alpha));
  real(kModel, "controller.angular_velocity_scale", "rad/s", 0.001, 1000, "angular speed that maps to input 1", R(controller.angular_velocity_scale));
  boolean(kModel, "controller.tilt_inputs", "torso pitch and roll as inputs", R(controller.tilt_inputs));
  real(kModel, "controller.tilt_scale_deg", "deg", 1, 180, "torso tilt that maps to input 1", R(controller.tilt_scale_deg));
  boolean(kModel, "controller.gyro_inputs", "torso pitch and roll rates as inputs", R(controller.gyro_inputs));
  boolean(kModel, "controller.clock_inputs", "sin and cos of a clock phase as inputs", R(controller.clock_inputs));
  real(kModel, "controller.clock_hz", "Hz", 0.01, 100, "frequency of the clock inputs", R(controller.clock_hz));
  boolean(kModel, "controller.mirrored", "one network per side, shared weights, mirrored inputs", R(controller.mirrored));
  real(kModel, "controller.output_tau", "s", 0, 10, "low-pass time constant on the outputs (0: none)", R(controller.output_tau));
  choice(kModel, "controller.output_mapping", {"range", "rest"}, "how outputs map to target angles", R(controller.output_mapping));
  real(kModelLater, "controller.posture_kp", "rad/rad", 0, 10, "balance reflex: stance hips counter torso tilt (0: off)", R(controller.posture_kp));
  real(kModelLater, "controller.posture_kd", "s", 0, 10, "balance reflex: stance hips counter torso tilt rate (0: off)", R(controller.posture_kd));
  real(kModelLater, "controller.step_kv", "rad s/m", 0, 10, "balance reflex: swing hips step along the CoM velocity (0: off)", R(controller.step_kv));
  // trial
  real(kCondition, "trial.duration", "s", 0.01, 3600, "simulated time of a trial", R(trial.duration));
  real(kModel, "trial.dt", "s", 1e-5, 0.05, "physics time step", R(trial.dt));
  real(kModel, "trial.control_dt", "s", 1e-5, 1, "controller period (a multiple of dt)", R(trial.control_dt));
  integer(kModel, "trial.solver_iterations", "", 1, 1000, "ODE QuickStep iterations", R(trial.solver_iterations));
  real(kModel, "trial.gravity", "m/s^2", 0, 100, "gravitational acceleration", R(trial.gravity));
  boolean(kModel, "trial.stop_on_fall", "end the trial when the robot falls", R(trial.stop_on_fall));
  real(kModel, "trial.fall_height_fraction", "", 0, 1, "fallen: torso below this fraction of its start height", R(trial.fall_height_fraction));
  boolean(kModel, "trial.fall_on_body_contact", "fallen: a body other than the feet touches the ground", R(trial.fall_on_body_contact));
  real(kModel, "trial.fall_tilt_deg", "deg", 1, 180, "fallen: torso tilted further than this", R(trial.fall_tilt_deg));
  real(kModel, "trial.diverge_speed", "m/s", 1, 1e6, "diverged: a body moves faster than this", R(trial.diverge_speed));
  // fitness
  choice(kModel, "fitness.measure", {"euclidean", "forward"}, "distance measure", R(fitness.measure));
  real(kModel, "fitness.survival_weight", "m/s", 0, 100, "metres of fitness per second survived", R(fitness.survival_weight));
  real(kModel, "fitness.survival_power", "", 0, 10, "distance x (time survived / duration)^power", R(fitness.survival_power));
  real(kModel, "fitness.fallen_factor", "", 0, 1, "multiplies the fitness of a fallen robot", R(fitness.fallen_factor));
  real(kModel, "fitness.upright_weight", "", 0, 1, "share of fitness scaled by mean uprightness", R(fitness.upright_weight));
  real(kModel, "fitness.tilt_limit_deg", "deg", 0, 180, "torso tilt tolerated by the tilt penalty", R(fitness.tilt_limit_deg));
  real(kModel, "fitness.tilt_weight", "1/rad", 0, 1000, "fitness x exp(-weight x mean tilt beyond the limit)", R(fitness.tilt_weight));
  integer(kModel, "fitness.robust_trials", "", 1, 9, "trials per evaluation (plain + pushed); fitness = the smallest", R(fitness.robust_trials));
  real(kModel, "fitness.robust_push", "m/s", 0, 10, "start velocity of the pushed trials (lateral, then forward/back)", R(fitness.robust_push));
  real(kModelLater, "fitness.hold_s", "s", 0, 3600, "simulated after the trial; a fall in it lowers the survival fraction (0: off)", R(fitness.hold_s));
  // world
  real(kConditionLater, "world.slope_deg", "deg", -20, 20, "ground inclined about the lateral axis, + uphill along +x", R(world.slope_deg));
  // perturb
  real(kConditionLater, "perturb.push_impulse", "N s", 0, 1000, "horizontal push on the torso's centre of mass (0: none)", R(perturb.push_impulse));
  real(kConditionLater, "perturb.push_time", "s", 0, 3600, "when the push starts", R(perturb.push_time));
  real(kConditionLater, "perturb.push_duration", "s", 1e-4, 10, "how long the push lasts (force = impulse / duration)", R(perturb.push_duration));
  real(kConditionLater, "perturb.push_dir_deg", "deg", -360, 360, "push direction, world frame: 0 = +x (forward), 90 = +y (left)", R(perturb.push_dir_deg));
  real(kConditionLater, "perturb.motor_noise", "", 0, 1, "Gaussian noise on each target, std as a fraction of the axis range, per control step", R(perturb.motor_noise));
  real(kConditionLater, "perturb.sensor_noise", "", 0, 10, "Gaussian noise on each input, std in input units, per control step", R(perturb.sensor_noise));
  {
    Key k{{"perturb.seed", "int", "", "seed of the noise streams", "", kConditionLater},
          [](Config& c) { return Key::Ref{&c.perturb.seed}; }, 0, 9.2e18, {}};
    k.info.range = "[0, 2^63)";
    keys.push_back(k);
  }
  real(kConditionLater, "perturb.torso_mass_scale", "", 0.1, 10, "the torso's mass x this", R(perturb.torso_mass_scale));
  real(kConditionLater, "perturb.motor_delay_s", "s", 0, 1, "targets reach the servos this late (whole control periods)", R(perturb.motor_delay_s));
  real(kConditionLater, "perturb.start_yaw_deg", "deg", -180, 180, "the robot's heading at the start (+ turns left)", R(perturb.start_yaw_deg));
  real(kConditionLater, "perturb.start_speed", "m/s", 0, 10, "every body's velocity at the start (a push at t = 0)", R(perturb.start_speed));
  real(kConditionLater, "perturb.start_dir_deg", "deg", -360, 360, "direction of start_speed, world frame (0 = +x, 90 = +y)", R(perturb.start_dir_deg));
  // randomize
  integer(kConditionLater, "randomize.trials", "", 0, 64, "trials per genome under randomised conditions (0: the plain trial)", R(randomize.trials));
  integer(kConditionLater, "randomize.start_generation", "", 1, 1000000, "first generation with randomised trials", R(randomize.start_generation));
  boolean(kConditionLater, "randomize.include_plain", "trial 0 of every generation is the plain trial", R(randomize.include_plain));
  integer(kConditionLater, "randomize.ramp_generations", "", 0, 1000000, "generations over which the ranges grow to full (0: at once)", R(randomize.ramp_generations));
  choice(kConditionLater, "randomize.aggregate", {"mean", "min", "quantile"}, "how a genome's trials make its fitness", R(randomize.aggregate));
  real(kConditionLater, "randomize.quantile", "", 0, 1, "for aggregate = quantile: the fraction q", R(randomize.quantile));
  real(kConditionLater, "randomize.duration_min", "s", 0.01, 3600, "shortest horizon of a randomised trial", R(randomize.duration_min));
  real(kConditionLater, "randomize.duration_max", "s", 0.01, 3600, "longest horizon of a randomised trial", R(randomize.duration_max));
  real(kConditionLater, "randomize.friction_min", "", 0.01, 100, "smallest factor on robot.friction", R(randomize.friction_min));
  real(kConditionLater, "randomize.friction_max", "", 0.01, 100, "largest factor on robot.friction", R(randomize.friction_max));
  real(kConditionLater, "randomize.slope_deg", "deg", 0, 20, "world.slope_deg drawn in [-this, this]", R(randomize.slope_deg));
  real(kConditionLater, "randomize.push_impulse", "N s", 0, 1000, "one push per trial, impulse in [0, this]", R(randomize.push_impulse));
  real(kConditionLater, "randomize.motor_noise", "", 0, 1, "perturb.motor_noise drawn in [0, this]", R(randomize.motor_noise));
  real(kConditionLater, "randomize.sensor_noise", "", 0, 10, "perturb.sensor_noise drawn in [0, this]", R(randomize.sensor_noise));
  real(kConditionLater, "randomize.torso_mass", "", 0, 0.9, "perturb.torso_mass_scale drawn in [1 - this, 1 + this]", R(randomize.torso_mass));
  real(kConditionLater, "randomize.start_yaw_deg", "deg", 0, 180, "perturb.start_yaw_deg drawn in [-this, this]", R(randomize.start_yaw_deg));
  real(kConditionLater, "randomize.start_speed", "m/s", 0, 10, "perturb.start_speed drawn in [0, this], any direction", R(randomize.start_speed));
  integer(kConditionLater, "randomize.validation_trials", "", 1, 256, "conditions of the validation set that judges the champion", R(randomize.validation_trials));
  {
    Key k{{"randomize.validation_seed", "int", "", "seed of the validation set's draws", "", kConditionLater},
          [](Config& c) { return Key::Ref{&c.randomize.validation_seed}; }, 0, 9.2e18, {}};
    k.info.range = "[0, 2^63)";
    keys.push_back(k);
  }
  integer(kConditionLater, "randomize.validate_top", "", 1, 1000, "best genomes of each generation judged on the validation set", R(randomize.validate_top));
  boolean(kConditionLater, "randomize.champion_must_walk", "a champion that walks (plain validation trial) beats one that does not", R(randomize.champion_must_walk));
  // battery
  real(kSearch, "battery.push_impulse", "N s", 0, 1000, "impulse of the robustness battery's pushes", R(battery.push_impulse));
  // ga
  integer(kSearch, "ga.population", "genomes", 2, 100000, "population size (Table 2: 100)", R(ga.population));
  integer(kSearch, "ga.generations", "", 1, 1000000, "generation limit (Table 2: up to 200)", R(ga.generations));
  real(kSearch, "ga.elitism", "", 0, 1, "fraction passed on unchanged (Table 2: 0.2)", R(ga.elitism));
  real(kSearch, "ga.crossover_rate", "", 0, 1, "single-point crossover probability (Table 2: 0.7)", R(ga.crossover_rate));
  real(kSearch, "ga.mutation_rate", "", 0, 1, "per-gene mutation probability (Table 2: 0.01)", R(ga.mutation_rate));
  real(kSearch, "ga.mutation_sigma", "", 0, 10, "Gaussian mutation standard deviation, gene units", R(ga.mutation_sigma));
  choice(kSearch, "ga.mutation_bounds", {"clamp", "reflect"}, "how a mutated gene is kept in [0,1]", R(ga.mutation_bounds));
  real(kSearch, "ga.scaling_c", "", 1, 100, "linear fitness scaling: best gets c x the mean weight", R(ga.scaling_c));
  {
    Key k{{"ga.seed", "int", "", "seed of every random stream of the run", "", kSearch},
          [](Config& c) { return Key::Ref{&c.ga.seed}; }, 0, 9.2e18, {}};
    k.info.range = "[0, 2^63)";
    keys.push_back(k);
  }
  // run
  integer(kSearch, "run.checkpoint_keep", "", 1, 1000, "newest checkpoints kept", R(run.checkpoint_keep));
  integer(kSearch, "run.report_every", "generations", 0, 1000000, "report.html refresh period (0: only at the end)", R(run.report_every));
#undef R
  return keys;
}

const std::vector<Key>& keys() {
  static const std::vector<Key> k = build_keys();
  return k;
}

const Key* find_key(const std::string& name) {
  for (auto& k : keys())
    if (k.info.key == name) return &k;
  return nullptr;
}

[[noreturn]] void bad_value(const Key& k, const std::string& value, const std::string& origin,
                            const std::string& why = "") {
  throw ConfigError(origin + ": " + k.info.key + " = " + value + (why.empty() ? "" : " (" + why + ")") +
                    " is invalid; valid: " + k.info.range +
                    (k.info.unit.empty() ? "" : " " + k.info.unit));
}

void check_range(const Key& k, double v, const std::string& text, const std::string& origin) {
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
void set_from_node(const Key& k, Config& cfg, const toml::node& node, const std::string& origin) {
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

std::string value_text(const Key& k, Config& cfg, Floats floats = Floats::Shortest) {
  auto ref = k.ref(cfg);
  if (auto* d = std::get_if<double*>(&ref))
    return as_toml_float(floats == Floats::G17 ? format_g17(**d) : format_shortest(**d));
  if (auto* i = std::get_if<int*>(&ref)) return std::to_string(**i);
  if (auto* u = std::get_if<std::uint64_t*>(&ref)) return std::to_string(**u);
  if (auto* b = std::get_if<bool*>(&ref)) return **b ? "true" : "false";
  return "\"" + *std::get<std::string*>(ref) + "\"";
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
    auto dot = k.info.key.find('.');
    std::string sec = k.info.key.substr(0, dot);
    if (sec != section) {
      out += (section.empty() ? "" : "\n") + ("[" + sec + "]\n");
      section = sec;
    }
    out += k.info.key.substr(dot + 1) + " = " + value_text(k, cfg, floats) + "\n";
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
  const Key* k = find_key(key);
  if (!k) throw ConfigError("unknown key '" + key + "' (gaitevo config --defaults lists every key)");
  return k->info;
}

std::string config_value_text(const Config& cfg_in, const std::string& key) {
  config_key(key);  // throws for an unknown key
  Config cfg = cfg_in;
  return value_text(*find_key(key), cfg);
}

Config parse_config(const std::string& text, const std::string& origin, const Config& base) {
  toml::table tbl;
  try {
    tbl = toml::parse(std::string_view(text), std::string_view(origin));
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << origin << ": TOML syntax error at line " << e.source().begin.line << ": " << e.description();
    throw ConfigError(o.str());
  }
  Config cfg = base;
  for (auto&& [sec, node] : tbl) {
    auto* t = node.as_table();
    if (!t) throw ConfigError(origin + ": top-level key '" + std::string(sec.str()) +
                              "' is not a section; sections are robot, controller, trial, fitness, world, perturb, randomize, battery, ga, run");
    for (auto&& [name, value] : *t) {
      std::string full = std::string(sec.str()) + "." + std::string(name.str());
      const Key* k = find_key(full);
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
  const Key* k = find_key(key);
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

void validate(const Config& c) {
  auto fail = [](const std::string& key, const std::string& msg) {
    throw ConfigError(key + ": " + msg);
  };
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
  double ratio = c.trial.control_dt / c.trial.dt;
  if (std::fabs(ratio - std::round(ratio)) > 1e-9 || std::round(ratio) < 1)
    fail("trial.control_dt", format_shortest(c.trial.control_dt) + " s must be a whole multiple of trial.dt = " +
                                 format_shortest(c.trial.dt) + " s");
  const double hold_ratio = c.fitness.hold_s / c.trial.control_dt;
  if (std::fabs(hold_ratio - std::round(hold_ratio)) > 1e-9)
    fail("fitness.hold_s", format_shortest(c.fitness.hold_s) + " s must be a whole multiple of trial.control_dt = " +
                               format_shortest(c.trial.control_dt) + " s");
  const double delay_ratio = c.perturb.motor_delay_s / c.trial.control_dt;
  if (std::fabs(delay_ratio - std::round(delay_ratio)) > 1e-9)
    fail("perturb.motor_delay_s", format_shortest(c.perturb.motor_delay_s) + " s must be a whole multiple of trial.control_dt = " +
                                      format_shortest(c.trial.control_dt) + " s");
  if (c.perturb.push_impulse > 0 && c.perturb.push_duration < c.trial.dt)
    fail("perturb.push_duration", format_shortest(c.perturb.push_duration) + " s is shorter than one step (trial.dt = " +
                                      format_shortest(c.trial.dt) + " s)");
  const RandomizeConfig& rz = c.randomize;
  if (rz.duration_min > rz.duration_max)
    fail("randomize.duration_min", format_shortest(rz.duration_min) + " s is above randomize.duration_max = " + format_shortest(rz.duration_max) + " s");
  if (rz.friction_min > rz.friction_max)
    fail("randomize.friction_min", format_shortest(rz.friction_min) + " is above randomize.friction_max = " + format_shortest(rz.friction_max));
  if (rz.trials > 0 && c.fitness.robust_trials > 1)
    fail("fitness.robust_trials", std::to_string(c.fitness.robust_trials) +
                                      " cannot be combined with randomize.trials > 0 (randomize.push_impulse and start_speed replace the pushed trials); set one of them");
  if (rz.trials > 0 && rz.push_impulse > 0 && rz.duration_min < 2.0)
    fail("randomize.duration_min", format_shortest(rz.duration_min) + " s leaves no time for a push (at least 2 s when randomize.push_impulse > 0)");
  if (c.trial.duration < c.trial.dt)
    fail("trial.duration", format_shortest(c.trial.duration) + " s is shorter than one step (trial.dt)");
  if (c.robot.leg_radius * 2 >= std::min(c.robot.thigh_length, c.robot.shank_length))
    fail("robot.leg_radius", format_shortest(c.robot.leg_radius) + " m must be below half the thigh and shank length");
  if (c.robot.arm_radius * 2 >= c.robot.arm_length)
    fail("robot.arm_radius", format_shortest(c.robot.arm_radius) + " m must be below half robot.arm_length");
  int elite = int(std::floor(c.ga.elitism * c.ga.population + 1e-9));
  if (elite >= c.ga.population)
    fail("ga.elitism", format_shortest(c.ga.elitism) + " keeps the whole population; valid: below 1 - 1/population");
}

std::string to_toml(const Config& cfg) { return emit(cfg, false); }
std::string model_toml(const Config& cfg) { return emit(cfg, true); }

std::string describe_defaults() {
  Config def;
  std::string out = "# gaitevo configuration keys: default, unit, valid range, meaning\n";
  std::string section;
  for (auto& k : keys()) {
    auto dot = k.info.key.find('.');
    std::string sec = k.info.key.substr(0, dot);
    if (sec != section) {
      out += (section.empty() ? "" : "\n") + ("[" + sec + "]\n");
      section = sec;
    }
    std::string line = k.info.key.substr(dot + 1) + " = " + value_text(k, def);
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
