#include "conditions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/random/mersenne_twister.hpp>

#include "battery.hpp"
#include "course.hpp"
#include "seeds.hpp"
#include "trial.hpp"

namespace gaitevo {
namespace {

enum Stream : std::uint64_t { kTrainingStream = 11, kValidationStream = 12 };
constexpr std::uint64_t kSeedMask = (1ULL << 63) - 1;  // perturb.seed's range

// Draws from one engine, exactly one engine word per value (so a zero-width range, which
// Boost's uniform_real_distribution cannot take, still consumes its word).
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [lo, hi): the top 53 bits of a word as a fraction.
  double uniform(double lo, double hi) {
    const double u = double(engine_() >> 11) * 0x1.0p-53;
    return lo + u * (hi - lo);
  }
  std::uint64_t word() { return engine_(); }

 private:
  boost::random::mt19937_64 engine_;
};

// The ranges at a fraction `scale` of their width (the curriculum of randomize.ramp_generations).
RandomizeConfig scaled(RandomizeConfig rz, double scale) {
  if (scale >= 1.0) return rz;
  rz.duration_max = rz.duration_min + scale * (rz.duration_max - rz.duration_min);
  rz.friction_min = 1.0 + scale * (rz.friction_min - 1.0);
  rz.friction_max = 1.0 + scale * (rz.friction_max - 1.0);
  for (double* r : {&rz.slope_deg, &rz.push_impulse, &rz.motor_noise, &rz.sensor_noise, &rz.torso_mass,
                    &rz.start_yaw_deg, &rz.start_speed})
    *r *= scale;
  return rz;
}

// A generated course's difficulty at a fraction of the curriculum: the largest turn and the
// number of obstacles grow with the ranges, the smallest turn with them (the leg lengths and
// the draw do not change).
void scale_course(WorldConfig& w, double scale) {
  if (w.course != "random" || scale >= 1.0) return;
  w.course_turn_deg *= scale;
  w.course_turn_min_deg *= scale;
  w.course_obstacles = int(std::lround(double(w.course_obstacles) * scale));
}

// A horizon of h seconds as whole control periods (at least one).
double whole_periods(double h, const TrialConfig& t) {
  return std::max(1.0, std::round(h / t.control_dt)) * t.control_dt;
}

// A push's start at the fraction `at` of the horizon's span from 1 s to 1 s before its end.
double push_time_at(double at, double duration) { return 1.0 + at * std::max(0.0, duration - 2.0); }

// Every field is drawn in a fixed order whatever the ranges, so a range set to zero changes
// no other field's draw.
void draw_condition(Config& c, const RandomizeConfig& rz, Draw& d, bool full_horizon) {
  const double horizon = d.uniform(rz.duration_min, rz.duration_max);
  const double friction = d.uniform(std::min(rz.friction_min, rz.friction_max), rz.friction_max);
  const double slope = d.uniform(-rz.slope_deg, rz.slope_deg);
  const double push = d.uniform(0.0, rz.push_impulse);
  const double push_at = d.uniform(0.0, 1.0);
  const double push_dir = d.uniform(-180.0, 180.0);
  const double motor = d.uniform(0.0, rz.motor_noise);
  const double sensor = d.uniform(0.0, rz.sensor_noise);
  const double mass = d.uniform(1.0 - rz.torso_mass, 1.0 + rz.torso_mass);
  const double yaw = d.uniform(-rz.start_yaw_deg, rz.start_yaw_deg);
  const double start = d.uniform(0.0, rz.start_speed);
  const double start_dir = d.uniform(-180.0, 180.0);
  const std::uint64_t noise_seed = d.word() & kSeedMask;
  // Drawn last, so that the fields above draw as they did before courses existed.
  const std::uint64_t course_seed = d.word() % kHeldOutCourseSeed;
  const double engine = d.uniform(0.0, 1.0);  // after the course: earlier draws unchanged

  c.trial.duration = whole_periods(full_horizon ? rz.duration_max : horizon, c.trial);
  c.robot.friction *= friction;
  c.world.slope_deg = slope;
  PerturbConfig& p = c.perturb;
  p.push_impulse = push;
  p.push_time = push_time_at(push_at, c.trial.duration);
  p.push_dir_deg = push_dir;
  p.motor_noise = motor;
  p.sensor_noise = sensor;
  p.torso_mass_scale = mass;
  p.start_yaw_deg = yaw;
  p.start_speed = start;
  p.start_dir_deg = start_dir;
  p.seed = noise_seed;
  if (c.world.course == "random") c.world.course_seed = course_seed;
  if (engine < rz.mujoco_share) c.trial.engine = "mujoco";
}

// The single-condition validation set (randomize.validation_set = "single"). A condition of
// it: whether the ranges give it a width, and how it perturbs a configuration by its size
// u in [0.5, 1) of the range (the outer half), a time `at` in [0, 1) of the horizon and a
// direction `dir` in [-180, 180) degrees.
struct SingleCondition {
  bool (*on)(const RandomizeConfig& rz);
  void (*apply)(Config& c, const RandomizeConfig& rz, double u, double at, double dir);
};

// Friction's two sides, each only where the range reaches past the nominal factor 1 (down:
// [friction_min, min(1, friction_max)], up: [max(1, friction_min), friction_max]), each drawn
// from its nominal end outwards.
double friction_down_top(const RandomizeConfig& rz) { return std::min(1.0, rz.friction_max); }
double friction_up_bottom(const RandomizeConfig& rz) { return std::max(1.0, rz.friction_min); }

constexpr SingleCondition kSingleConditions[] = {
    {[](const RandomizeConfig& rz) { return rz.friction_min < friction_down_top(rz); },
     [](Config& c, const RandomizeConfig& rz, double u, double, double) {
       c.robot.friction *= friction_down_top(rz) + u * (rz.friction_min - friction_down_top(rz));
     }},
    {[](const RandomizeConfig& rz) { return rz.friction_max > friction_up_bottom(rz); },
     [](Config& c, const RandomizeConfig& rz, double u, double, double) {
       c.robot.friction *= friction_up_bottom(rz) + u * (rz.friction_max - friction_up_bottom(rz));
     }},
    {[](const RandomizeConfig& rz) { return rz.slope_deg > 0.0; },
     [](Config& c, const RandomizeConfig& rz, double u, double, double) { c.world.slope_deg = -u * rz.slope_deg; }},
    {[](const RandomizeConfig& rz) { return rz.slope_deg > 0.0; },
     [](Config& c, const RandomizeConfig& rz, double u, double, double) { c.world.slope_deg = u * rz.slope_deg; }},
    {[](const RandomizeConfig& rz) { return rz.push_impulse > 0.0; },
     [](Config& c, const RandomizeConfig& rz, double u, double at, double dir) {
       c.perturb.push_impulse = u * rz.push_impulse;
       c.perturb.push_time = push_time_at(at, c.trial.duration);
       c.perturb.push_dir_deg = dir;
     }},
    {[](const RandomizeConfig& rz) { return rz.motor_noise > 0.0; },
     [](Config& c, const RandomizeConfig& rz, double u, double, double) { c.perturb.motor_noise = u * rz.motor_noise; }},
    {[](const RandomizeConfig& rz) { return rz.sensor_noise > 0.0; },
     [](Config& c, const RandomizeConfig& rz, double u, double, double) {
       c.perturb.sensor_noise = u * rz.sensor_noise;
     }},
    {[](const RandomizeConfig& rz) { return rz.torso_mass > 0.0; },
     [](Config& c, const RandomizeConfig& rz, double u, double, double) {
       c.perturb.torso_mass_scale = 1.0 - u * rz.torso_mass;
     }},
    {[](const RandomizeConfig& rz) { return rz.torso_mass > 0.0; },
     [](Config& c, const RandomizeConfig& rz, double u, double, double) {
       c.perturb.torso_mass_scale = 1.0 + u * rz.torso_mass;
     }},
    // The start: a yaw turned to the side the start velocity points to (dir's sign), and the speed.
    {[](const RandomizeConfig& rz) { return rz.start_yaw_deg > 0.0 || rz.start_speed > 0.0; },
     [](Config& c, const RandomizeConfig& rz, double u, double, double dir) {
       c.perturb.start_yaw_deg = (dir < 0.0 ? -u : u) * rz.start_yaw_deg;
       c.perturb.start_speed = u * rz.start_speed;
       c.perturb.start_dir_deg = dir;
     }},
};

// Validation trial v > 0 of the single set: the (v - 1)-th, cycling, of the conditions the
// ranges give a width (friction down and up, slope down and up, a push, motor noise, sensor
// noise, a lighter and a heavier torso, the start), on the full horizon; the other conditions
// stay nominal. As in draw_condition, the noise seed, the course (world.course = "random") and
// the engine (randomize.mujoco_share) are drawn too. Every value is drawn in a fixed order
// whatever the condition.
void draw_single(Config& c, const RandomizeConfig& rz, int trial, Draw& d) {
  const double u = d.uniform(0.5, 1.0);
  const double at = d.uniform(0.0, 1.0);
  const double dir = d.uniform(-180.0, 180.0);
  const std::uint64_t noise_seed = d.word() & kSeedMask;
  const std::uint64_t course_seed = d.word() % kHeldOutCourseSeed;
  const double engine = d.uniform(0.0, 1.0);
  c.trial.duration = whole_periods(rz.duration_max, c.trial);
  c.perturb.seed = noise_seed;
  if (c.world.course == "random") c.world.course_seed = course_seed;
  if (engine < rz.mujoco_share) c.trial.engine = "mujoco";
  std::vector<const SingleCondition*> on;
  for (const SingleCondition& k : kSingleConditions)
    if (k.on(rz)) on.push_back(&k);
  if (!on.empty()) on[std::size_t(trial - 1) % on.size()]->apply(c, rz, u, at, dir);
}

}  // namespace

bool randomised_generation(const RandomizeConfig& rz, int generation) {
  return rz.trials > 0 && generation >= rz.start_generation;
}

double range_scale(const RandomizeConfig& rz, const TaskSpec& task) {
  if (rz.ramp_generations <= 0) return 1.0;
  const int step = task.level >= 0 ? task.level : task.generation - rz.start_generation + 1;
  return std::clamp(double(step) / double(rz.ramp_generations), 0.0, 1.0);
}

Config task_config(const Config& cfg, const TaskSpec& task) {
  Config c = cfg;
  const RandomizeConfig& rz = cfg.randomize;
  const double scale = task.kind == TrialKind::Training ? range_scale(rz, task) : 1.0;  // the ranges' width
  if (task.kind == TrialKind::Training && !(rz.include_plain && task.trial == 0)) {
    Draw d(derive_seed({cfg.ga.seed, std::uint64_t(task.generation), std::uint64_t(task.trial), kTrainingStream}));
    draw_condition(c, scaled(rz, scale), d, false);
    scale_course(c.world, scale);
  } else if (task.kind == TrialKind::Validation && task.trial > 0) {
    Draw d(derive_seed({rz.validation_seed, std::uint64_t(task.trial), kValidationStream}));
    if (rz.validation_set == "single")
      draw_single(c, rz, task.trial, d);
    else
      draw_condition(c, rz, d, true);
  } else if (task.kind == TrialKind::Validation && rz.plain_validation_s > 0) {
    c.trial.duration = whole_periods(rz.plain_validation_s, c.trial);  // the plain one, longer
  } else if (task.kind == TrialKind::Battery) {
    const std::vector<BatteryCondition> battery = robustness_battery(cfg);
    if (task.trial < 0 || task.trial >= int(battery.size()))
      throw std::invalid_argument("no battery condition " + std::to_string(task.trial));
    c = battery_config(cfg, battery[std::size_t(task.trial)]);
  }
  // The swing-clearance target of the randomised phase (the plain phase keeps the fitness's own).
  if ((task.kind == TrialKind::Training || task.kind == TrialKind::Validation) && rz.clearance_m > 0)
    c.fitness.clearance_m = rz.clearance_m;
  // The pace asked of the wider levels and of the validation set (the rest keeps the fitness's).
  if (((task.kind == TrialKind::Training && scale >= rz.speed_scale) || task.kind == TrialKind::Validation) &&
      rz.speed_target > 0)
    c.fitness.speed_target_mps = rz.speed_target;
  return c;
}

TrialResult run_task(const Config& cfg, const TaskSpec& task, std::span<const double> genes) {
  if (task.kind == TrialKind::Plain) return evaluate_genes(cfg, genes);
  const Config c = task_config(cfg, task);
  TrialResult r = run_trial(make_robot_spec(c), genes, c);
  if (task.kind != TrialKind::Battery) scale_to_nominal(r, cfg, c);
  return r;
}

void scale_to_nominal(TrialResult& r, const Config& cfg, const Config& task) {
  if (task.trial.duration != cfg.trial.duration) r.fitness *= cfg.trial.duration / task.trial.duration;
}

double aggregate_fitness(std::span<const double> f, const RandomizeConfig& rz) {
  if (f.empty()) return 0.0;
  if (rz.aggregate == "min") return *std::min_element(f.begin(), f.end());
  if (rz.aggregate == "quantile") {
    std::vector<double> sorted(f.begin(), f.end());
    std::sort(sorted.begin(), sorted.end());
    return sorted[std::size_t(std::floor(rz.quantile * double(sorted.size() - 1)))];
  }
  double sum = 0.0;
  for (double x : f) sum += x;
  return sum / double(f.size());
}

TrialResult aggregate_result(std::span<const TrialResult> trials, const RandomizeConfig& rz) {
  TrialResult r = trials.front();
  std::vector<double> f;
  for (const TrialResult& t : trials) f.push_back(t.fitness);
  r.fitness = aggregate_fitness(f, rz);
  return r;
}

TrialResult evaluate(const RobotSpec& spec, std::span<const double> genes, const Config& cfg,
                     TrialRecording* recording, std::vector<TrialResult>* trials) {
  std::vector<TrialResult> set;
  TrialResult r;
  if (cfg.randomize.trials <= 0) {
    r = evaluate_plain(spec, genes, cfg, recording, true);
    set.push_back(r);
  } else {
    // The plain validation trial, recorded: its configuration is task_config's (the randomised
    // phase's fitness terms), as the master ran it.
    const Config plain = task_config(cfg, {TrialKind::Validation, 0, 0});
    set.push_back(evaluate_plain(spec, genes, plain, recording, true));
    scale_to_nominal(set.back(), cfg, plain);
    for (int v = 1; v < cfg.randomize.validation_trials; ++v)
      set.push_back(run_task(cfg, {TrialKind::Validation, 0, v}, genes));
    r = aggregate_result(set, cfg.randomize);
  }
  if (trials) *trials = std::move(set);
  return r;
}

}  // namespace gaitevo
