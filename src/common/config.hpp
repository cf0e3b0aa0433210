#pragma once
// The configuration of an experiment: robot, controller, trial, fitness, GA and run
// settings. Defaults are the reference configuration of docs/MODEL.md. Every field is a
// TOML key `section.name`; `gaitevo config --defaults` lists them with unit and range.
#include <cstdint>
#include <string>
#include <vector>

namespace gaitevo {

// Joint range in degrees; the servo and the joint stops keep the angle inside it.
struct JointRange {
  double min_deg;  // degrees
  double max_deg;  // degrees
};

struct RobotConfig {
  // Masses of Table 1's bodies (the paper gives none; 71 kg in all).
  double torso_mass = 30.0;      // kg
  double head_mass = 5.0;        // kg
  double upper_arm_mass = 2.5;   // kg, each
  double lower_arm_mass = 1.5;   // kg, each
  double thigh_mass = 8.0;       // kg, each
  double shank_mass = 4.0;       // kg, each
  double foot_mass = 2.0;        // kg, each
  // Dimensions of Table 1.
  double head_radius = 0.188;    // m
  double torso_depth = 0.25;     // m, along the walking direction (x)
  double torso_width = 0.90;     // m, lateral (y)
  double torso_height = 1.00;    // m
  double arm_radius = 0.07;      // m, capsule radius of upper and lower arm
  double arm_length = 0.44;      // m, joint to joint, upper and lower arm each
  double leg_radius = 0.10;      // m, capsule radius of thigh and shank
  double thigh_length = 0.70;    // m, hip to knee
  double shank_length = 0.70;    // m, knee to ankle
  double foot_length = 0.50;     // m, along x
  double foot_width = 0.40;      // m, along y
  double foot_height = 0.10;     // m
  double hip_spacing = 0.45;     // m, lateral distance between the hip joints
  double ankle_forward = 0.10;   // m, how far the foot centre lies ahead of the ankle
  // Joint ranges: hip (ball: flexion, abduction, rotation) and hinges.
  JointRange hip_flexion{-30.0, 60.0};    // degrees, + swings the leg forward
  JointRange hip_abduction{-15.0, 25.0};  // degrees, + moves the leg outward
  JointRange hip_rotation{-20.0, 20.0};   // degrees, + turns the toes outward
  JointRange knee{0.0, 100.0};            // degrees, + bends the knee (foot back)
  JointRange ankle{-35.0, 35.0};          // degrees, + lifts the toes
  JointRange shoulder{-60.0, 60.0};       // degrees, + swings the arm forward
  JointRange elbow{0.0, 90.0};            // degrees, + bends the elbow forward
  // Actuators: velocity servos towards the network's target angle.
  double servo_gain = 8.0;          // 1/s: commanded joint speed = gain x angle error
  double max_joint_speed = 8.0;     // rad/s, cap on the commanded joint speed
  double hip_torque = 250.0;        // N m, per hip axis
  double knee_torque = 150.0;       // N m
  double ankle_torque = 150.0;      // N m
  double shoulder_torque = 40.0;    // N m
  double elbow_torque = 20.0;       // N m
  double joint_damping = 0.0;       // N m s/rad, passive viscous damping on every joint axis
  // Contact with the ground.
  double friction = 1.0;            // Coulomb friction coefficient, feet and ground
  double contact_erp = 0.2;         // ODE error reduction of the contact, 0..1
  double contact_cfm = 1e-5;        // ODE constraint force mixing of the contact
};

struct ControllerConfig {
  int hidden = 20;                  // hidden (and context) neurons
  double weight_range = 4.0;        // genes in [0,1] map to weights in [-range, +range]
  double sigmoid_alpha = 1.0;       // slope a of s(c) = 2/(1+exp(-a c)) - 1
  double angular_velocity_scale = 5.0;  // rad/s that maps to input 1 (clamped to [-1,1])
  bool tilt_inputs = false;         // add torso pitch and roll as inputs
  double tilt_scale_deg = 90.0;     // degrees of torso tilt that map to input 1 (clamped)
  bool gyro_inputs = false;         // add torso pitch and roll rates as inputs
  bool clock_inputs = false;        // add sin and cos of a clock phase as inputs
  double clock_hz = 1.0;            // Hz, frequency of the clock inputs
  bool mirrored = false;            // one network per side with shared weights: the right side's
                                    // copy reads mirrored inputs and a clock half a period later
  double output_tau = 0.0;          // s: time constant of a first-order low-pass on the outputs
                                    // (the neuron time constant of equation 1; 0 = plain Elman)
  std::string output_mapping = "range";  // "range": -1..1 -> joint min..max; "rest":
                                         // 0 -> standing pose, +-1 -> the joint's limits
  // Balance reflex added to the network's hip targets (a fixed low-level controller under the
  // evolved one; 0 = off, the paper's set-up; docs/MODEL.md has the signs per side). A hip
  // whose foot is on the ground counters torso tilt in proportion to posture_kp x tilt +
  // posture_kd x tilt rate (pitch on flexion, roll on abduction). A hip whose foot is in the
  // air places the step in proportion to step_kv x CoM velocity (forward on flexion, sideways
  // on abduction).
  double posture_kp = 0.0;          // rad of hip target per rad of torso tilt
  double posture_kd = 0.0;          // rad of hip target per rad/s of torso tilt rate (s)
  double step_kv = 0.0;             // rad of swing-hip target per m/s of CoM velocity (rad s/m)
};

struct TrialConfig {
  double duration = 10.0;           // s of simulated time
  double dt = 0.005;                // s per physics step
  double control_dt = 0.01;         // s between controller updates (a multiple of dt)
  int solver_iterations = 30;       // ODE QuickStep iterations
  double gravity = 9.81;            // m/s^2
  bool stop_on_fall = true;         // end the trial at the fall (the paper's fitness)
  double fall_height_fraction = 0.6;  // fallen when the torso centre is below this
                                      // fraction of its start height
  bool fall_on_body_contact = true;   // fallen when any body but the feet touches the ground
  double fall_tilt_deg = 60.0;      // degrees: fallen when the torso tilts further
  double diverge_speed = 100.0;     // m/s: any body faster than this has diverged
};

struct FitnessConfig {
  // "euclidean": the paper's horizontal distance of the centre of mass from its start to
  // the fall or the end; "forward": only the progress along +x counts (never below 0).
  std::string measure = "euclidean";
  double survival_weight = 0.0;     // m per s survived, added to the distance (0 = paper)
  double survival_power = 0.0;      // distance x (time survived / duration)^power (0 = paper)
  double fallen_factor = 1.0;       // multiplies the fitness of a robot that fell (1 = paper)
  double upright_weight = 0.0;      // 0..1: share of the fitness scaled by mean uprightness
  double tilt_limit_deg = 30.0;     // degrees of torso tilt tolerated by the tilt penalty
  double tilt_weight = 0.0;         // fitness x exp(-weight x mean excess tilt in rad) (0 = off)
  int robust_trials = 1;            // trials per evaluation: the plain one, then pushed ones;
                                    // the fitness is the smallest (1 = the paper's one trial)
  double robust_push = 0.3;         // m/s given to every body at the start of a pushed trial
  double hold_s = 0.0;              // s simulated after the trial: distance, gait and the fall
                                    // are the trial's, but the survival fraction counts a fall
                                    // in the hold too (0 = the paper's trial only)
};

// The terrain of a trial (a trial condition: genomes are not bound to it).
struct WorldConfig {
  double slope_deg = 0.0;           // deg: the ground inclined about the lateral axis, + uphill
                                    // along +x (the walking direction); 0 = the flat plane
};

// Disturbances during a trial (trial conditions; all off by default). docs/MODEL.md,
// "Perturbations", gives the exact definitions.
struct PerturbConfig {
  double push_impulse = 0.0;        // N s: a horizontal push on the torso's centre of mass (0 = none)
  double push_time = 5.0;           // s: when the push starts
  double push_duration = 0.2;       // s: how long it lasts (force = impulse / duration)
  double push_dir_deg = 0.0;        // deg, world frame: 0 = +x (forward), 90 = +y (left)
  double motor_noise = 0.0;         // Gaussian noise on each commanded target, standard deviation
                                    // as a fraction of the axis's range, drawn per control step
  double sensor_noise = 0.0;        // Gaussian noise on each input, standard deviation in input
                                    // units, drawn per control step
  std::uint64_t seed = 0;           // seed of the noise streams
  double torso_mass_scale = 1.0;    // the torso's mass x this (a load, or a lighter build)
  double motor_delay_s = 0.0;       // s (whole control periods): targets reach the servos this late
  double start_yaw_deg = 0.0;       // deg: the robot's heading at the start (+ turns left)
  double start_speed = 0.0;         // m/s: every body's velocity at the start (a push at t = 0)
  double start_dir_deg = 0.0;       // deg: direction of start_speed, world frame (0 = +x, 90 = +y)
};

// Robust evaluation (docs/MODEL.md, "Randomised trials"): each genome runs `trials` trials
// under conditions drawn from these ranges, the same draws for every genome of a generation
// (from ga.seed, the generation and the trial index); its fitness is their aggregate. The
// champion is judged on a fixed validation set (validation_trials conditions from
// validation_seed, the first one the plain trial). 0 trials: the plain trial, as before.
struct RandomizeConfig {
  int trials = 0;                   // trials per genome under randomised conditions (0 = off)
  int start_generation = 1;         // first generation with randomised trials (before: plain)
  bool include_plain = false;       // trial 0 of every generation is the plain trial (the
                                    // nominal condition keeps being selected for), the rest drawn
  int ramp_generations = 0;         // the ranges grow linearly from nothing to full over this
                                    // many generations from start_generation (0: full at once)
  std::string aggregate = "mean";   // "mean", "min" or "quantile" of the trials' fitness
  double quantile = 0.25;           // "quantile": the q-th of the sorted fitness (lower neighbour)
  double duration_min = 10.0;       // s: each trial's horizon uniform in [min, max], never
  double duration_max = 10.0;       //    shown to the controller; fitness per trial.duration s
  double friction_min = 1.0;        // robot.friction x a factor uniform in [min, max]
  double friction_max = 1.0;
  double slope_deg = 0.0;           // deg: world.slope_deg uniform in [-slope, slope]
  double push_impulse = 0.0;        // N s: one push per trial, impulse uniform in [0, this], at a
                                    // uniform time in [1 s, horizon - 1 s], uniform direction
  double motor_noise = 0.0;         // perturb.motor_noise uniform in [0, this]
  double sensor_noise = 0.0;        // perturb.sensor_noise uniform in [0, this]
  double torso_mass = 0.0;          // perturb.torso_mass_scale uniform in [1 - this, 1 + this]
  double start_yaw_deg = 0.0;       // deg: perturb.start_yaw_deg uniform in [-this, this]
  double start_speed = 0.0;         // m/s: perturb.start_speed uniform in [0, this], any direction
  int validation_trials = 8;        // conditions of the validation set (the first: plain)
  std::uint64_t validation_seed = 1000003;  // seed of the validation set's draws
  int validate_top = 3;             // best genomes of each generation judged on the validation set
  bool champion_must_walk = false;  // a champion whose plain validation trial walks (result.hpp,
                                    // walks()) beats any that does not, whatever their fitness
};

// The robustness battery (battery.hpp): settings of `gaitevo robustness`, not of a trial.
struct BatteryConfig {
  double push_impulse = 20.0;       // N s of the battery's push conditions
};

struct GaConfig {
  int population = 100;             // genomes per generation
  int generations = 200;            // generation limit
  double elitism = 0.20;            // fraction of the best passed on unchanged
  double crossover_rate = 0.70;     // probability of single-point crossover per child
  double mutation_rate = 0.01;      // per-gene mutation probability
  double mutation_sigma = 0.10;     // standard deviation of the Gaussian perturbation (genes)
  std::string mutation_bounds = "clamp";  // "clamp" or "reflect" a mutated gene into [0,1]
  double scaling_c = 2.0;           // linear scaling: the best gets c times the mean weight
  std::uint64_t seed = 1;           // seed of every random stream of the run
};

struct RunConfig {
  int checkpoint_keep = 3;          // newest checkpoints kept in OUT/checkpoints
  int report_every = 10;            // generations between refreshes of OUT/report.html (0: off)
};

struct Config {
  RobotConfig robot;
  ControllerConfig controller;
  TrialConfig trial;
  FitnessConfig fitness;
  WorldConfig world;
  PerturbConfig perturb;
  RandomizeConfig randomize;
  BatteryConfig battery;
  GaConfig ga;
  RunConfig run;
};

// How a key enters model_toml(), the text that model_fingerprint() hashes.
enum class Fingerprint {
  Always,         // always: the keys of the model text as kModelVersion fixed it
  OmitAtDefault,  // only when not at its default: for keys added later whose default leaves
                  // every trial as it was, so genomes and runs made before the key existed
                  // keep their fingerprint
  Never,          // never: the GA and run settings
};

// What a key is to a genome.
enum class KeyRole {
  Model,      // what the genome was evolved as and for: robot, controller, fitness
  Condition,  // what a trial runs under (trial.duration, robot.friction; slopes, pushes): a
              // genome evaluated under other conditions is the same model, and `gaitevo eval`
              // names the changed conditions without warning about the model
  Search,     // how a run searches (ga., run.): changes no trial
};

// Every key declares its rule where config.cpp declares the key (build_keys).
struct KeyRule {
  Fingerprint fingerprint;
  KeyRole role;
};

// One configuration key, for listing, parsing and checking.
struct KeyInfo {
  std::string key;         // "section.name"
  std::string type;        // "float", "int", "bool", "string"
  std::string unit;        // "kg", "m", "s", "" ...
  std::string help;        // one line
  std::string range;       // human-readable valid range
  KeyRule rule;            // fingerprint and role

  // Changes what a trial computes (model and condition keys).
  bool fitness_relevant() const { return rule.role != KeyRole::Search; }
};

// Every key with its metadata, in file order.
const std::vector<KeyInfo>& config_keys();
// One key's metadata; throws ConfigError for an unknown key.
const KeyInfo& config_key(const std::string& key);
// The value of `key` in cfg as to_toml writes it ("0.9", "true", "\"rest\""), for messages.
std::string config_value_text(const Config& cfg, const std::string& key);

// Loads a TOML file over the defaults. Throws ConfigError naming key, value and range.
Config load_config(const std::string& path);
// Parses TOML text over `base`.
Config parse_config(const std::string& toml_text, const std::string& origin,
                    const Config& base = Config{});
// Applies one `section.key=value` override, with the same checks.
void apply_override(Config& cfg, const std::string& assignment);
// Checks every value against its range and cross-field rules; throws ConfigError.
void validate(const Config& cfg);

// The full configuration as TOML, floats as the shortest decimal that reads back to the
// same double; parse_config(to_toml(c)) == c, bit for bit.
std::string to_toml(const Config& cfg);
// The model text: the keys that change a trial's outcome (robot, controller, trial,
// fitness) as each key's Fingerprint rule admits them, floats as %.17g (the text that the
// fingerprints of existing genomes were computed from; never change how it is written).
std::string model_toml(const Config& cfg);
// `gaitevo config --defaults`: every key, default, unit, range and meaning.
std::string describe_defaults();
// Keys whose values differ between a and b (fitness-relevant ones only when asked).
std::vector<std::string> differing_keys(const Config& a, const Config& b,
                                        bool fitness_relevant_only);

// Fingerprint of everything that determines a trial: the model sections and the model
// code version (kModelVersion).
std::string model_fingerprint(const Config& cfg);

// Bumped whenever the simulation code changes what a trial computes.
inline constexpr const char* kModelVersion = "gaitevo-model-1";
inline constexpr const char* kGaitevoVersion = "0.1.0";

}  // namespace gaitevo
