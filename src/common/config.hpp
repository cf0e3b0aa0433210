#pragma once
// The configuration of an experiment: robot, controller, trial, fitness, GA and run
// settings. Defaults are the reference configuration of docs/MODEL.md. Every field is a
// TOML key `section.name`; `gaitevo config --defaults` lists them with unit and range.
// Adding a key: its field in a section struct below and its row in that struct's keys(),
// nothing else (parsing, checks, listing, TOML and the model text follow from the row); a key
// added to a trial takes kModelLater or kConditionLater and a default that changes no trial.
#include <cstdint>
#include <string>
#include <vector>

namespace gaitevo {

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

// Every key names its rule as the first argument of its row in its section's keys().
struct KeyRule {
  Fingerprint fingerprint;
  KeyRole role;
};

// The model as the text of kModelVersion fixed it (robot, controller, trial, fitness).
inline constexpr KeyRule kModel{Fingerprint::Always, KeyRole::Model};
// A model key added later: in the fingerprint only away from its default, a default that must
// leave every trial as it was (the balance reflex, fitness.hold_s).
inline constexpr KeyRule kModelLater{Fingerprint::OmitAtDefault, KeyRole::Model};
// A trial condition that was in the model text from the start (trial.duration,
// robot.friction): stays in the fingerprint, but eval does not call a change of it a
// different model.
inline constexpr KeyRule kCondition{Fingerprint::Always, KeyRole::Condition};
// A trial condition added later (world.slope_deg, perturb.*): in the fingerprint only away
// from its default, and not a model difference.
inline constexpr KeyRule kConditionLater{Fingerprint::OmitAtDefault, KeyRole::Condition};
// The GA and run settings: never in the fingerprint.
inline constexpr KeyRule kSearch{Fingerprint::Never, KeyRole::Search};

struct Config;
struct ConfigKey;

// Whether this build has the MuJoCo engine (world_select.cpp).
bool mujoco_built();  // a key bound to its field of Config (config.cpp)

// world.course's resolver (course.cpp): "none" and "random" as they are, an embedded course
// checked and made canonical, a path read (relative to the configuration file's folder
// first) and replaced by the course's canonical text.
std::string resolve_course(const std::string& value, const std::string& origin);

// Joint range in degrees; the servo and the joint stops keep the angle inside it.
struct JointRange {
  double min_deg;  // degrees
  double max_deg;  // degrees
};

// The key rows of one section, S its struct: each row names a key "section.name" (its TOML
// name), its rule, unit, valid range (inclusive) and one line of help, and the field of S it
// sets. The rows' order is that of the TOML files and of the model text: never move a row.
template <class S>
class KeyTable {
 public:
  KeyTable(std::vector<ConfigKey>& keys, std::string section, S Config::*of);
  void real(KeyRule rule, std::string key, std::string unit, double lo, double hi,
            std::string help, double S::*field);
  void integer(KeyRule rule, std::string key, std::string unit, double lo, double hi,
               std::string help, int S::*field);
  void boolean(KeyRule rule, std::string key, std::string help, bool S::*field);
  void choice(KeyRule rule, std::string key, std::vector<std::string> choices, std::string help,
              std::string S::*field);
  // Two keys, section.NAME_min_deg and section.NAME_max_deg, in degrees in [lo, hi].
  void joint(KeyRule rule, std::string name, double lo, double hi, std::string what,
             JointRange S::*field);
  // A free text whose valid values `range` describes; `resolve` checks a value and returns what
  // is stored (a path may become the content it names), or throws ConfigError; `origin` is
  // where the value came from (a file path, "--set").
  using Resolver = std::string (*)(const std::string& value, const std::string& origin);
  void text(KeyRule rule, std::string key, std::string range, std::string help, Resolver resolve,
            std::string S::*field);
  // A seed: any integer in [0, 2^63).
  void seed(KeyRule rule, std::string key, std::string help, std::uint64_t S::*field);

 private:
  void add(ConfigKey key);
  std::vector<ConfigKey>& keys_;
  std::string section_;  // "robot": every key of the table starts with "robot."
  S Config::*of_;        // where the section's struct sits in a Config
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

  // The keys of [robot], in the order of the TOML files.
  static void keys(KeyTable<RobotConfig>& t) {
    t.real(kModel, "robot.torso_mass", "kg", 0.1, 1000, "torso mass", &RobotConfig::torso_mass);
    t.real(kModel, "robot.head_mass", "kg", 0.1, 1000, "head mass", &RobotConfig::head_mass);
    t.real(kModel, "robot.upper_arm_mass", "kg", 0.01, 1000, "upper arm mass, each",
           &RobotConfig::upper_arm_mass);
    t.real(kModel, "robot.lower_arm_mass", "kg", 0.01, 1000, "lower arm mass, each",
           &RobotConfig::lower_arm_mass);
    t.real(kModel, "robot.thigh_mass", "kg", 0.01, 1000, "thigh mass, each",
           &RobotConfig::thigh_mass);
    t.real(kModel, "robot.shank_mass", "kg", 0.01, 1000, "shank mass, each",
           &RobotConfig::shank_mass);
    t.real(kModel, "robot.foot_mass", "kg", 0.01, 1000, "foot mass, each", &RobotConfig::foot_mass);
    t.real(kModel, "robot.head_radius", "m", 0.01, 2, "head sphere radius (Table 1)",
           &RobotConfig::head_radius);
    t.real(kModel, "robot.torso_depth", "m", 0.01, 3, "torso box depth, along x (Table 1)",
           &RobotConfig::torso_depth);
    t.real(kModel, "robot.torso_width", "m", 0.01, 3, "torso box width, along y (Table 1)",
           &RobotConfig::torso_width);
    t.real(kModel, "robot.torso_height", "m", 0.01, 3, "torso box height (Table 1)",
           &RobotConfig::torso_height);
    t.real(kModel, "robot.arm_radius", "m", 0.005, 1, "arm capsule radius (Table 1)",
           &RobotConfig::arm_radius);
    t.real(kModel, "robot.arm_length", "m", 0.02, 3, "upper and lower arm length, joint to joint",
           &RobotConfig::arm_length);
    t.real(kModel, "robot.leg_radius", "m", 0.005, 1, "thigh and shank capsule radius (Table 1)",
           &RobotConfig::leg_radius);
    t.real(kModel, "robot.thigh_length", "m", 0.02, 3, "thigh length, hip to knee (Table 1)",
           &RobotConfig::thigh_length);
    t.real(kModel, "robot.shank_length", "m", 0.02, 3, "shank length, knee to ankle (Table 1)",
           &RobotConfig::shank_length);
    t.real(kModel, "robot.foot_length", "m", 0.02, 3, "foot box length, along x (Table 1)",
           &RobotConfig::foot_length);
    t.real(kModel, "robot.foot_width", "m", 0.02, 3, "foot box width, along y (Table 1)",
           &RobotConfig::foot_width);
    t.real(kModel, "robot.foot_height", "m", 0.01, 1, "foot box height (Table 1)",
           &RobotConfig::foot_height);
    t.real(kModel, "robot.hip_spacing", "m", 0.02, 3, "lateral distance between the hip joints",
           &RobotConfig::hip_spacing);
    t.real(kModel, "robot.ankle_forward", "m", -1, 1, "foot centre ahead of the ankle",
           &RobotConfig::ankle_forward);
    t.joint(kModel, "hip_flexion", -120, 120, "hip flexion (+ leg forward)",
            &RobotConfig::hip_flexion);
    t.joint(kModel, "hip_abduction", -60, 60, "hip abduction (+ leg outward)",
            &RobotConfig::hip_abduction);
    t.joint(kModel, "hip_rotation", -60, 60, "hip rotation (+ toes outward)",
            &RobotConfig::hip_rotation);
    t.joint(kModel, "knee", -10, 160, "knee flexion (+ foot back)", &RobotConfig::knee);
    t.joint(kModel, "ankle", -80, 80, "ankle (+ toes up)", &RobotConfig::ankle);
    t.joint(kModel, "shoulder", -180, 180, "shoulder (+ arm forward)", &RobotConfig::shoulder);
    t.joint(kModel, "elbow", -10, 160, "elbow (+ forearm forward)", &RobotConfig::elbow);
    t.real(kModel, "robot.servo_gain", "1/s", 0.01, 1000,
           "servo: commanded speed = gain x angle error", &RobotConfig::servo_gain);
    t.real(kModel, "robot.max_joint_speed", "rad/s", 0.01, 100, "cap on commanded joint speed",
           &RobotConfig::max_joint_speed);
    t.real(kModel, "robot.hip_torque", "N m", 0, 10000, "torque limit per hip axis",
           &RobotConfig::hip_torque);
    t.real(kModel, "robot.knee_torque", "N m", 0, 10000, "knee torque limit",
           &RobotConfig::knee_torque);
    t.real(kModel, "robot.ankle_torque", "N m", 0, 10000, "ankle torque limit",
           &RobotConfig::ankle_torque);
    t.real(kModel, "robot.shoulder_torque", "N m", 0, 10000, "shoulder torque limit",
           &RobotConfig::shoulder_torque);
    t.real(kModel, "robot.elbow_torque", "N m", 0, 10000, "elbow torque limit",
           &RobotConfig::elbow_torque);
    t.real(kModel, "robot.joint_damping", "N m s/rad", 0, 1000,
           "passive viscous damping per joint axis", &RobotConfig::joint_damping);
    t.real(kCondition, "robot.friction", "", 0, 10, "Coulomb friction, feet on ground",
           &RobotConfig::friction);
    t.real(kModel, "robot.contact_erp", "", 0, 1, "ODE contact error reduction",
           &RobotConfig::contact_erp);
    t.real(kModel, "robot.contact_cfm", "", 0, 1, "ODE contact constraint force mixing",
           &RobotConfig::contact_cfm);
  }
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
  // Reflex gains among the genes (0 = off): the genome carries three more genes, after the
  // network's, that scale posture_kp, posture_kd and step_kv by 2^(reflex_gain_octaves (2 g - 1)),
  // so each from 2^-octaves to 2^octaves times its configured value (gene 0.5: the value itself).
  double reflex_gain_octaves = 0.0;  // octaves either way of the configured gains
  // Course sensors (issue 12), off by default so that existing genomes keep their topology.
  bool foot_angle_inputs = false;   // pitch and roll of each foot (the paper's two angles per foot),
                                    // scaled by tilt_scale_deg
  bool heading_inputs = false;      // sin and cos of the heading error to the next waypoint
  double heading_lookahead_m = 0.0; // m: the heading inputs point at the course path this far ahead of
                                    // the CoM's projection on the current leg (pure pursuit; 0: the waypoint)
  std::string heading_reference = "torso";  // what the heading inputs measure the goal's bearing from: "torso"
                                    // (its heading) or "walk" (the CoM's direction over the last second)
  int range_rays = 0;               // range sensors from the torso (0 = off), spread over range_fov_deg
  double range_fov_deg = 120.0;     // deg: the rays' horizontal spread, centred on the heading
  double range_m = 4.0;             // m: a ray reaches the ground this far ahead (input -1 = nothing)
  double range_height_m = 0.0;      // m: 0 = rays from the torso's centre pitched down to the ground
                                    // range_m ahead; > 0 = level rays this high above the ground, range_m long
  bool heading_frame = false;       // tilt inputs and the balance reflex measure lean and CoM velocity
                                    // along and across the torso's heading (false: the world's x, y)
  // Steering reflex (issue 12; 0 = off): turns the robot toward the next waypoint and away from
  // what the range rays see, by the hips' rotation (docs/MODEL.md "Steering reflex"). The turn
  // asked for is steer_gain x the heading error + avoid_gain x the rays' weighted proximity,
  // clamped to steer_max_deg and, with steer_rate_deg_s, reached at that rate; the swing hip
  // turns the foot by it, the stance hip the body.
  double steer_gain = 0.0;          // rad of hip rotation per rad of heading error (needs heading_inputs)
  double avoid_gain = 0.0;          // rad of hip rotation per unit of ray proximity (needs range_rays)
  double steer_max_deg = 10.0;      // deg: the largest hip-rotation offset the reflex adds (the joint's
                                    // range, robot.hip_rotation, clamps the sum)
  double steer_rate_deg_s = 0.0;    // deg/s: the turn changes by at most this per second (0: at once)
  double steer_yield_s = 0.0;       // s: the heading term does not turn toward a side where a ray saw an
                                    // obstacle: scaled by 1 - that side's proximity, remembered with this
                                    // time constant (0: off)
  // Detour planner (issue 12; 0 = off; docs/MODEL.md "Detour planner"): its own fan of level
  // rays (at range_height_m, range_m long) remembers where they hit; when a remembered point
  // stands within detour_margin_m of the straight line to what the heading inputs read (over at
  // most detour_reach_m), that point turns aside, 5 deg at a time up to 90 deg, to the first
  // clear bearing of the side detour_choice picks; detour_low_height_m adds a fan near the
  // ground with its own margin. It moves what the heading inputs and the steering reflex read;
  // the network sees no new input.
  int detour_rays = 0;              // rays of the planner's fan (0: no planner; needs heading_inputs, range_height_m > 0)
  double detour_fov_deg = 180.0;    // deg: the planner fan's spread, centred on the torso's heading
  double detour_margin_m = 0.5;     // m: the clearance asked between the line walked and any point seen
  double detour_reach_m = 2.0;      // m: how far along the line the clearance is checked
  double detour_low_height_m = 0.0;  // m above the ground: a second fan that maps the low obstacles too (0: off)
  double detour_low_margin_m = 0.65;  // m: the clearance asked from what the low fan saw
  std::string detour_choice = "fewer_steps";  // the side a blocked line turns to: "fewer_steps" (the one clear
                                    // after fewer 5-deg steps from the goal's bearing) or "least_turn" (the
                                    // one whose first clear bearing needs the smaller turn from the torso's
                                    // heading)

  // The keys of [controller], in the order of the TOML files.
  static void keys(KeyTable<ControllerConfig>& t) {
    t.integer(kModel, "controller.hidden", "neurons", 1, 500, "hidden (= context) neurons",
              &ControllerConfig::hidden);
    t.real(kModel, "controller.weight_range", "", 0.001, 1000,
           "genes map to weights in [-range, range]", &ControllerConfig::weight_range);
    t.real(kModel, "controller.sigmoid_alpha", "", 0.001, 100, "slope a of the bipolar sigmoid",
           &ControllerConfig::sigmoid_alpha);
    t.real(kModel, "controller.angular_velocity_scale", "rad/s", 0.001, 1000,
           "angular speed that maps to input 1", &ControllerConfig::angular_velocity_scale);
    t.boolean(kModel, "controller.tilt_inputs", "torso pitch and roll as inputs",
              &ControllerConfig::tilt_inputs);
    t.real(kModel, "controller.tilt_scale_deg", "deg", 1, 180, "torso tilt that maps to input 1",
           &ControllerConfig::tilt_scale_deg);
    t.boolean(kModel, "controller.gyro_inputs", "torso pitch and roll rates as inputs",
              &ControllerConfig::gyro_inputs);
    t.boolean(kModel, "controller.clock_inputs", "sin and cos of a clock phase as inputs",
              &ControllerConfig::clock_inputs);
    t.real(kModel, "controller.clock_hz", "Hz", 0.01, 100, "frequency of the clock inputs",
           &ControllerConfig::clock_hz);
    t.boolean(kModel, "controller.mirrored",
              "one network per side, shared weights, mirrored inputs", &ControllerConfig::mirrored);
    t.real(kModel, "controller.output_tau", "s", 0, 10,
           "low-pass time constant on the outputs (0: none)", &ControllerConfig::output_tau);
    t.choice(kModel, "controller.output_mapping", {"range", "rest"},
             "how outputs map to target angles", &ControllerConfig::output_mapping);
    t.real(kModelLater, "controller.posture_kp", "rad/rad", 0, 10,
           "balance reflex: stance hips counter torso tilt (0: off)",
           &ControllerConfig::posture_kp);
    t.real(kModelLater, "controller.posture_kd", "s", 0, 10,
           "balance reflex: stance hips counter torso tilt rate (0: off)",
           &ControllerConfig::posture_kd);
    t.real(kModelLater, "controller.step_kv", "rad s/m", 0, 10,
           "balance reflex: swing hips step along the CoM velocity (0: off)",
           &ControllerConfig::step_kv);
    t.real(kModelLater, "controller.reflex_gain_octaves", "octaves", 0, 10,
           "three genes scale the balance reflex's gains by 2^-octaves to 2^octaves (0: off, fixed gains)",
           &ControllerConfig::reflex_gain_octaves);
    t.boolean(kModelLater, "controller.foot_angle_inputs", "pitch and roll of each foot as inputs",
              &ControllerConfig::foot_angle_inputs);
    t.boolean(kModelLater, "controller.heading_inputs",
              "sin and cos of the heading error to the next waypoint as inputs", &ControllerConfig::heading_inputs);
    t.real(kModelLater, "controller.heading_lookahead_m", "m", 0, 10,
           "the heading inputs point at the course path this far ahead, not at the next waypoint (0: the waypoint)",
           &ControllerConfig::heading_lookahead_m);
    t.choice(kModelLater, "controller.heading_reference", {"torso", "walk"},
             "the heading inputs' bearing is measured from the torso's heading or the direction walked in the last second",
             &ControllerConfig::heading_reference);
    t.integer(kModelLater, "controller.range_rays", "rays", 0, 32, "range sensors from the torso (0: off)",
              &ControllerConfig::range_rays);
    t.real(kModelLater, "controller.range_fov_deg", "deg", 0, 180, "horizontal spread of the range rays",
           &ControllerConfig::range_fov_deg);
    t.real(kModelLater, "controller.range_m", "m", 0.5, 50,
           "how far ahead a pitched range ray meets the ground (level rays: their length)",
           &ControllerConfig::range_m);
    t.real(kModelLater, "controller.range_height_m", "m", 0, 5,
           "level range rays this high above the ground (0: from the torso, pitched to the ground)",
           &ControllerConfig::range_height_m);
    t.boolean(kModelLater, "controller.heading_frame",
              "tilt inputs and reflex in the torso's heading frame, not the world's (for courses)",
              &ControllerConfig::heading_frame);
    t.real(kModelLater, "controller.steer_gain", "rad/rad", 0, 10,
           "steering reflex: hip rotation toward the next waypoint per rad of heading error (0: off)",
           &ControllerConfig::steer_gain);
    t.real(kModelLater, "controller.avoid_gain", "rad", 0, 10,
           "steering reflex: hip rotation away from what the range rays see (0: off)", &ControllerConfig::avoid_gain);
    t.real(kModelLater, "controller.steer_max_deg", "deg", 0.1, 60,
           "steering reflex: largest hip-rotation offset it adds at a control step (the joint's range still clamps)",
           &ControllerConfig::steer_max_deg);
    t.real(kModelLater, "controller.steer_rate_deg_s", "deg/s", 0, 10000,
           "steering reflex: the turn it adds changes by at most this per second (0: no limit)",
           &ControllerConfig::steer_rate_deg_s);
    t.real(kModelLater, "controller.steer_yield_s", "s", 0, 60,
           "steering reflex: the turn toward the waypoint yields to the side where the rays saw an obstacle, "
           "remembered this long (0: off)",
           &ControllerConfig::steer_yield_s);
    t.integer(kModelLater, "controller.detour_rays", "rays", 0, 361,
              "detour planner: level rays that map obstacles; the heading inputs then point past them (0: off)",
              &ControllerConfig::detour_rays);
    t.real(kModelLater, "controller.detour_fov_deg", "deg", 0, 350, "detour planner: the spread of its rays",
           &ControllerConfig::detour_fov_deg);
    t.real(kModelLater, "controller.detour_margin_m", "m", 0.01, 5,
           "detour planner: clearance between the line to the goal and any obstacle point seen",
           &ControllerConfig::detour_margin_m);
    t.real(kModelLater, "controller.detour_reach_m", "m", 0.1, 20,
           "detour planner: how far ahead along the line to the goal the clearance is checked",
           &ControllerConfig::detour_reach_m);
    t.real(kModelLater, "controller.detour_low_height_m", "m", 0, 0.5,
           "detour planner: a second fan at this height above the ground maps the low obstacles too, to be walked "
           "around (0: off)",
           &ControllerConfig::detour_low_height_m);
    t.real(kModelLater, "controller.detour_low_margin_m", "m", 0.01, 5,
           "detour planner: clearance between the line to the goal and any point the low fan saw",
           &ControllerConfig::detour_low_margin_m);
    t.choice(kModelLater, "controller.detour_choice", {"fewer_steps", "least_turn"},
             "detour planner: a blocked line turns to the side clear after fewer steps, or to the side whose first "
             "clear bearing needs the smaller turn from the torso's heading",
             &ControllerConfig::detour_choice);
  }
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
  // The physics engine (issue 15): the same robot, scene, servo law and stages in ODE 0.16 or
  // in MuJoCo 2.2 (docs/MODEL.md, "MuJoCo"). The mujoco_* keys matter only to MuJoCo.
  std::string engine = "ode";
  std::string mujoco_integrator = "euler";  // MuJoCo's integrator: implicit in velocity, or Euler
  int mujoco_substeps = 1;              // MuJoCo steps per trial.dt
  int mujoco_iterations = 50;           // MuJoCo's constraint solver iterations
  int mujoco_noslip_iterations = 0;     // MuJoCo's no-slip solver iterations (0: off; ODE's friction does not creep)
  double mujoco_servo_timeconst = 0.01;  // s: solreffriction of the servo rows (2 x dt: about dead-beat)
  double mujoco_contact_timeconst = 0.02;  // s: solref[0] of every contact (MuJoCo raises it to 2 of its steps)
  double mujoco_contact_dampratio = 1.0;   // solref[1]: damping ratio of every contact
  double mujoco_contact_width = 0.001;     // m: solimp width, the penetration over which impedance grows

  // The keys of [trial], in the order of the TOML files.
  static void keys(KeyTable<TrialConfig>& t) {
    t.real(kCondition, "trial.duration", "s", 0.01, 3600, "simulated time of a trial",
           &TrialConfig::duration);
    t.real(kModel, "trial.dt", "s", 1e-5, 0.05, "physics time step", &TrialConfig::dt);
    t.real(kModel, "trial.control_dt", "s", 1e-5, 1, "controller period (a multiple of dt)",
           &TrialConfig::control_dt);
    t.integer(kModel, "trial.solver_iterations", "", 1, 1000, "ODE QuickStep iterations",
              &TrialConfig::solver_iterations);
    t.real(kModel, "trial.gravity", "m/s^2", 0, 100, "gravitational acceleration",
           &TrialConfig::gravity);
    t.boolean(kModel, "trial.stop_on_fall", "end the trial when the robot falls",
              &TrialConfig::stop_on_fall);
    t.real(kModel, "trial.fall_height_fraction", "", 0, 1,
           "fallen: torso below this fraction of its start height",
           &TrialConfig::fall_height_fraction);
    t.boolean(kModel, "trial.fall_on_body_contact",
              "fallen: a body other than the feet touches the ground",
              &TrialConfig::fall_on_body_contact);
    t.real(kModel, "trial.fall_tilt_deg", "deg", 1, 180, "fallen: torso tilted further than this",
           &TrialConfig::fall_tilt_deg);
    t.real(kModel, "trial.diverge_speed", "m/s", 1, 1e6, "diverged: a body moves faster than this",
           &TrialConfig::diverge_speed);
    t.choice(kConditionLater, "trial.engine", {"ode", "mujoco"}, "physics engine", &TrialConfig::engine);
    t.choice(kConditionLater, "trial.mujoco_integrator", {"euler", "implicit"}, "MuJoCo's integrator",
             &TrialConfig::mujoco_integrator);
    t.integer(kConditionLater, "trial.mujoco_substeps", "", 1, 100, "MuJoCo steps per trial.dt",
              &TrialConfig::mujoco_substeps);
    t.integer(kConditionLater, "trial.mujoco_iterations", "", 1, 1000, "MuJoCo's solver iterations",
              &TrialConfig::mujoco_iterations);
    t.integer(kConditionLater, "trial.mujoco_noslip_iterations", "", 0, 1000, "MuJoCo's no-slip solver iterations",
              &TrialConfig::mujoco_noslip_iterations);
    t.real(kConditionLater, "trial.mujoco_servo_timeconst", "s", 1e-4, 1,
           "MuJoCo servo: time constant of the servo rows (MuJoCo raises it to 2 of its steps)", &TrialConfig::mujoco_servo_timeconst);
    t.real(kConditionLater, "trial.mujoco_contact_timeconst", "s", 1e-4, 1, "MuJoCo contact solref time constant (raised to 2 MuJoCo steps)",
           &TrialConfig::mujoco_contact_timeconst);
    t.real(kConditionLater, "trial.mujoco_contact_dampratio", "", 0.01, 100, "MuJoCo contact solref damping ratio",
           &TrialConfig::mujoco_contact_dampratio);
    t.real(kConditionLater, "trial.mujoco_contact_width", "m", 1e-6, 1, "MuJoCo contact solimp width",
           &TrialConfig::mujoco_contact_width);
  }
};

struct FitnessConfig {
  // "euclidean": the paper's horizontal distance of the centre of mass from its start to
  // the fall or the end; "forward": only the progress along +x counts (never below 0);
  // "course": the progress along the course's path (world.course, course.hpp).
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
  double heading_weight = 0.0;      // 1/rad: course fitness x exp(-weight x the trial's mean heading
                                    // error, course.heading_error_deg in rad) (0 = off; measure "course")
  double heading_free_deg = 0.0;    // deg: the heading term weighs only the error above this
                                    // (0 = the whole error, as before): a hinge at the target
  double clearance_m = 0.0;         // m: fitness x min(1, the trial's mean swing-foot clearance / this)
                                    // (0 = off): a gait that shuffles its feet trips at the first bump
  double clearance_floor = 0.0;     // 0..1: the share of the fitness the clearance term keeps at zero
                                    // clearance (no step): f x (floor + (1 - floor) x min(1, c / target))
  double obstacle_gap_m = 0.0;      // m: fitness x min(1, the smallest gap kept to a tall obstacle / this)
                                    // (0 = off; courses): a leg that brushes a box falls, a near miss
                                    // would otherwise score as a clear pass
  double obstacle_gap_floor = 0.0;  // 0..1: the share the gap term keeps at a gap of 0 (a touch)
  double speed_target_mps = 0.0;    // m/s: fitness x min(1, pace / this), pace = the measured distance
                                    // / max(1 s, the time it took: the time up within the trial, or a
                                    // completed course's finish) (0 = off): below the target the
                                    // fitness grows with the square of the pace, not linearly

  // The keys of [fitness], in the order of the TOML files.
  static void keys(KeyTable<FitnessConfig>& t) {
    t.choice(kModel, "fitness.measure", {"euclidean", "forward", "course"}, "distance measure",
             &FitnessConfig::measure);
    t.real(kModel, "fitness.survival_weight", "m/s", 0, 100,
           "metres of fitness per second survived", &FitnessConfig::survival_weight);
    t.real(kModel, "fitness.survival_power", "", 0, 10,
           "distance x (time survived / duration)^power", &FitnessConfig::survival_power);
    t.real(kModel, "fitness.fallen_factor", "", 0, 1, "multiplies the fitness of a fallen robot",
           &FitnessConfig::fallen_factor);
    t.real(kModel, "fitness.upright_weight", "", 0, 1,
           "share of fitness scaled by mean uprightness", &FitnessConfig::upright_weight);
    t.real(kModel, "fitness.tilt_limit_deg", "deg", 0, 180,
           "torso tilt tolerated by the tilt penalty", &FitnessConfig::tilt_limit_deg);
    t.real(kModel, "fitness.tilt_weight", "1/rad", 0, 1000,
           "fitness x exp(-weight x mean tilt beyond the limit)", &FitnessConfig::tilt_weight);
    t.integer(kModel, "fitness.robust_trials", "", 1, 9,
              "trials per evaluation (plain + pushed); fitness = the smallest",
              &FitnessConfig::robust_trials);
    t.real(kModel, "fitness.robust_push", "m/s", 0, 10,
           "start velocity of the pushed trials (lateral, then forward/back)",
           &FitnessConfig::robust_push);
    t.real(kModelLater, "fitness.hold_s", "s", 0, 3600,
           "simulated after the trial; a fall in it lowers the survival fraction (0: off)",
           &FitnessConfig::hold_s);
    t.real(kModelLater, "fitness.heading_weight", "1/rad", 0, 100,
           "course fitness x exp(-weight x mean heading error) (0: off)", &FitnessConfig::heading_weight);
    t.real(kModelLater, "fitness.heading_free_deg", "deg", 0, 90,
           "the heading term weighs only the mean heading error above this (0: all of it)",
           &FitnessConfig::heading_free_deg);
    t.real(kModelLater, "fitness.clearance_m", "m", 0, 1,
           "fitness x min(1, mean swing-foot clearance / this) (0: off)", &FitnessConfig::clearance_m);
    t.real(kModelLater, "fitness.clearance_floor", "", 0, 1,
           "share of the fitness the clearance term keeps at zero clearance (0: none)",
           &FitnessConfig::clearance_floor);
    t.real(kModelLater, "fitness.obstacle_gap_m", "m", 0, 1,
           "fitness x min(1, smallest gap of a limb or the head to a tall obstacle / this) (0: off)",
           &FitnessConfig::obstacle_gap_m);
    t.real(kModelLater, "fitness.obstacle_gap_floor", "", 0, 1,
           "share of the fitness the obstacle-gap term keeps at a gap of 0 (0: none)",
           &FitnessConfig::obstacle_gap_floor);
    t.real(kModelLater, "fitness.speed_target", "m/s", 0, 10,
           "fitness x min(1, distance / max(1 s, the time it took) / this) (0: off)",
           &FitnessConfig::speed_target_mps);
  }
};

// The terrain of a trial (a trial condition: genomes are not bound to it).
struct WorldConfig {
  double slope_deg = 0.0;           // deg: the ground inclined about the lateral axis, + uphill
                                    // along +x (the walking direction); 0 = the flat plane
  // A course of waypoints and obstacles (course.hpp, docs/MODEL.md "Courses"): "none", "random"
  // (generated from the keys below) or a course file's path, which the configuration replaces
  // by the course's canonical text ("course-1; ...") so that it travels with the run.
  std::string course = "none";
  std::uint64_t course_seed = 0;    // seed of a generated course (>= 1000000: held-out only)
  int course_waypoints = 3;         // waypoints of a generated course
  double course_turn_deg = 60.0;    // deg: largest turn between consecutive legs
  double course_turn_min_deg = 0.0; // deg: smallest turn (in magnitude) between legs; 0 = the
                                    // turns fill +-course_turn_deg (> 0: sharp turns only)
  int course_obstacles = 5;         // obstacles of a generated course, each across a leg's line
  double course_leg_min_m = 4.0;    // m: shortest leg
  double course_leg_max_m = 8.0;    // m: longest leg
  double course_tall_share = 0.5;   // probability that an obstacle is tall (0.5-1.2 m; else 2-6 cm)

  // The keys of [world], in the order of the TOML files.
  static void keys(KeyTable<WorldConfig>& t) {
    t.real(kConditionLater, "world.slope_deg", "deg", -20, 20,
           "ground inclined about the lateral axis, + uphill along +x", &WorldConfig::slope_deg);
    t.text(kConditionLater, "world.course", "\"none\", \"random\", a course file's path or an embedded course",
           "waypoints and obstacles (docs/FORMATS.md, \"Course files\")", resolve_course, &WorldConfig::course);
    t.seed(kConditionLater, "world.course_seed", "seed of a generated course (>= 1000000: held out)",
           &WorldConfig::course_seed);
    t.integer(kConditionLater, "world.course_waypoints", "", 1, 50, "waypoints of a generated course",
              &WorldConfig::course_waypoints);
    t.real(kConditionLater, "world.course_turn_deg", "deg", 0, 180,
           "largest turn between legs of a generated course", &WorldConfig::course_turn_deg);
    t.real(kConditionLater, "world.course_turn_min_deg", "deg", 0, 180,
           "smallest turn (in magnitude) between legs of a generated course", &WorldConfig::course_turn_min_deg);
    t.integer(kConditionLater, "world.course_obstacles", "", 0, 200,
              "obstacles of a generated course (each across a leg)", &WorldConfig::course_obstacles);
    t.real(kConditionLater, "world.course_leg_min_m", "m", 3.5, 100,
           "shortest leg of a generated course", &WorldConfig::course_leg_min_m);
    t.real(kConditionLater, "world.course_leg_max_m", "m", 3.5, 100,
           "longest leg of a generated course", &WorldConfig::course_leg_max_m);
    t.real(kConditionLater, "world.course_tall_share", "", 0, 1,
           "share of tall obstacles (0.5-1.2 m high; the others 2-6 cm)", &WorldConfig::course_tall_share);
  }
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
  double start_pitch_deg = 0.0;     // deg: the whole robot tipped forward (+) or back about its
                                    // feet's front (back) edge at the start (a passive-fall check)

  // The keys of [perturb], in the order of the TOML files.
  static void keys(KeyTable<PerturbConfig>& t) {
    t.real(kConditionLater, "perturb.push_impulse", "N s", 0, 1000,
           "horizontal push on the torso's centre of mass (0: none)", &PerturbConfig::push_impulse);
    t.real(kConditionLater, "perturb.push_time", "s", 0, 3600, "when the push starts",
           &PerturbConfig::push_time);
    t.real(kConditionLater, "perturb.push_duration", "s", 1e-4, 10,
           "how long the push lasts (force = impulse / duration)", &PerturbConfig::push_duration);
    t.real(kConditionLater, "perturb.push_dir_deg", "deg", -360, 360,
           "push direction, world frame: 0 = +x (forward), 90 = +y (left)",
           &PerturbConfig::push_dir_deg);
    t.real(kConditionLater, "perturb.motor_noise", "", 0, 1,
           "Gaussian noise on each target, std as a fraction of the axis range, per control step",
           &PerturbConfig::motor_noise);
    t.real(kConditionLater, "perturb.sensor_noise", "", 0, 10,
           "Gaussian noise on each input, std in input units, per control step",
           &PerturbConfig::sensor_noise);
    t.seed(kConditionLater, "perturb.seed", "seed of the noise streams", &PerturbConfig::seed);
    t.real(kConditionLater, "perturb.torso_mass_scale", "", 0.1, 10, "the torso's mass x this",
           &PerturbConfig::torso_mass_scale);
    t.real(kConditionLater, "perturb.motor_delay_s", "s", 0, 1,
           "targets reach the servos this late (whole control periods)",
           &PerturbConfig::motor_delay_s);
    t.real(kConditionLater, "perturb.start_yaw_deg", "deg", -180, 180,
           "the robot's heading at the start (+ turns left)", &PerturbConfig::start_yaw_deg);
    t.real(kConditionLater, "perturb.start_speed", "m/s", 0, 10,
           "every body's velocity at the start (a push at t = 0)", &PerturbConfig::start_speed);
    t.real(kConditionLater, "perturb.start_dir_deg", "deg", -360, 360,
           "direction of start_speed, world frame (0 = +x, 90 = +y)",
           &PerturbConfig::start_dir_deg);
    t.real(kConditionLater, "perturb.start_pitch_deg", "deg", -45, 45,
           "the robot tipped forward (+) about its feet's edge at the start", &PerturbConfig::start_pitch_deg);
  }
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
  std::string validation_set = "combined";  // its conditions: "combined" (every range drawn at
                                    // once, as training does) or "single" (one range per trial,
                                    // in its outer half; docs/MODEL.md)
  int validate_top = 3;             // best genomes of each generation judged on the validation set
  double plain_validation_s = 0.0;  // s: the plain validation trial's horizon (0: trial.duration), so
                                    // that champion_must_walk asks for a walk this long; its fitness
                                    // is scaled to trial.duration like a drawn horizon's
  bool champion_must_walk = false;  // a champion whose plain validation trial walks (result.hpp,
                                    // walks()) beats any that does not, whatever their fitness
  double champion_survival = 0.0;   // a champion that survives at least this share of its
                                    // validation trials beats any that does not (0: off); after
                                    // champion_must_walk, before fitness
  std::string champion_order = "walk_first";  // which of the two gates ranks first when they
                                    // disagree: "walk_first" (champion_must_walk, then
                                    // champion_survival) or "survival_first"
  std::string schedule = "generation";  // how the ranges widen: "generation" (linearly over
                                    // ramp_generations) or "adaptive" (one of ramp_generations
                                    // steps up or down per generation, by the elite's survival)
  double advance_survival = 0.75;   // adaptive: the elite survived at least this share of its
                                    // trials: one step wider
  double retreat_survival = 0.25;   // adaptive: below this share: one step narrower
  double advance_speed = 0.0;       // m/s: adaptive: a training trial counts as survived only
                                    // at this speed or more (0: any speed; a stand is no walk)
  double mujoco_share = 0.0;        // chance that a drawn trial runs in MuJoCo (issue 15: the
                                    // engine as a randomised condition; 0: all in trial.engine)
  double clearance_m = 0.0;         // m: fitness.clearance_m of the training trials of randomised
                                    // generations and of the validation trials; the plain phase
                                    // keeps fitness.clearance_m (0: fitness.clearance_m throughout)
  double speed_target = 0.0;        // m/s: fitness.speed_target of the training trials whose range
                                    // scale is at least speed_scale and of the validation trials
                                    // (0: fitness.speed_target throughout)
  double speed_scale = 0.0;         // 0..1: the range scale (level / ramp_generations) from which
                                    // training trials get speed_target (0: every randomised one)

  // The keys of [randomize], in the order of the TOML files.
  static void keys(KeyTable<RandomizeConfig>& t) {
    t.integer(kConditionLater, "randomize.trials", "", 0, 64,
              "trials per genome under randomised conditions (0: the plain trial)",
              &RandomizeConfig::trials);
    t.integer(kConditionLater, "randomize.start_generation", "", 1, 1000000,
              "first generation with randomised trials (of each attempt: ga.restart_after)",
              &RandomizeConfig::start_generation);
    t.boolean(kConditionLater, "randomize.include_plain",
              "trial 0 of every generation is the plain trial", &RandomizeConfig::include_plain);
    t.integer(kConditionLater, "randomize.ramp_generations", "", 0, 1000000,
              "generations over which the ranges grow to full (0: at once)",
              &RandomizeConfig::ramp_generations);
    t.choice(kConditionLater, "randomize.aggregate", {"mean", "min", "quantile"},
             "how a genome's trials make its fitness", &RandomizeConfig::aggregate);
    t.real(kConditionLater, "randomize.quantile", "", 0, 1,
           "for aggregate = quantile: the fraction q", &RandomizeConfig::quantile);
    t.real(kConditionLater, "randomize.duration_min", "s", 0.01, 3600,
           "shortest horizon of a randomised trial", &RandomizeConfig::duration_min);
    t.real(kConditionLater, "randomize.duration_max", "s", 0.01, 3600,
           "longest horizon of a randomised trial", &RandomizeConfig::duration_max);
    t.real(kConditionLater, "randomize.friction_min", "", 0.01, 100,
           "smallest factor on robot.friction", &RandomizeConfig::friction_min);
    t.real(kConditionLater, "randomize.friction_max", "", 0.01, 100,
           "largest factor on robot.friction", &RandomizeConfig::friction_max);
    t.real(kConditionLater, "randomize.slope_deg", "deg", 0, 20,
           "world.slope_deg drawn in [-this, this]", &RandomizeConfig::slope_deg);
    t.real(kConditionLater, "randomize.push_impulse", "N s", 0, 1000,
           "one push per trial, impulse in [0, this]", &RandomizeConfig::push_impulse);
    t.real(kConditionLater, "randomize.motor_noise", "", 0, 1,
           "perturb.motor_noise drawn in [0, this]", &RandomizeConfig::motor_noise);
    t.real(kConditionLater, "randomize.sensor_noise", "", 0, 10,
           "perturb.sensor_noise drawn in [0, this]", &RandomizeConfig::sensor_noise);
    t.real(kConditionLater, "randomize.torso_mass", "", 0, 0.9,
           "perturb.torso_mass_scale drawn in [1 - this, 1 + this]", &RandomizeConfig::torso_mass);
    t.real(kConditionLater, "randomize.start_yaw_deg", "deg", 0, 180,
           "perturb.start_yaw_deg drawn in [-this, this]", &RandomizeConfig::start_yaw_deg);
    t.real(kConditionLater, "randomize.start_speed", "m/s", 0, 10,
           "perturb.start_speed drawn in [0, this], any direction", &RandomizeConfig::start_speed);
    t.integer(kConditionLater, "randomize.validation_trials", "", 1, 256,
              "conditions of the validation set that judges the champion",
              &RandomizeConfig::validation_trials);
    t.seed(kConditionLater, "randomize.validation_seed", "seed of the validation set's draws",
           &RandomizeConfig::validation_seed);
    t.choice(kConditionLater, "randomize.validation_set", {"combined", "single"},
             "validation conditions: every range drawn at once, or one range per trial in its outer half",
             &RandomizeConfig::validation_set);
    t.integer(kConditionLater, "randomize.validate_top", "", 1, 1000,
              "best genomes of each generation judged on the validation set",
              &RandomizeConfig::validate_top);
    t.real(kConditionLater, "randomize.plain_validation_s", "s", 0, 3600,
           "horizon of the validation set's plain trial, the one champion_must_walk judges (0: trial.duration)",
           &RandomizeConfig::plain_validation_s);
    t.boolean(kConditionLater, "randomize.champion_must_walk",
              "a champion that walks (plain validation trial) beats one that does not",
              &RandomizeConfig::champion_must_walk);
    t.real(kConditionLater, "randomize.champion_survival", "", 0, 1,
           "share of validation trials a champion must survive to beat one that does not (0: off)",
           &RandomizeConfig::champion_survival);
    t.choice(kConditionLater, "randomize.champion_order", {"walk_first", "survival_first"},
             "which champion gate ranks first: champion_must_walk or champion_survival",
             &RandomizeConfig::champion_order);
    t.choice(kConditionLater, "randomize.schedule", {"generation", "adaptive"},
             "ranges widen by generation count or by the elite's survival", &RandomizeConfig::schedule);
    t.real(kConditionLater, "randomize.advance_survival", "", 0, 1,
           "adaptive: elite survival share that widens the ranges one step",
           &RandomizeConfig::advance_survival);
    t.real(kConditionLater, "randomize.retreat_survival", "", 0, 1,
           "adaptive: elite survival share below which the ranges narrow one step",
           &RandomizeConfig::retreat_survival);
    t.real(kConditionLater, "randomize.advance_speed", "m/s", 0, 10,
           "adaptive: a training trial counts as survived only at this speed or more (0: any)",
           &RandomizeConfig::advance_speed);
    t.real(kConditionLater, "randomize.mujoco_share", "", 0, 1,
           "chance that a drawn trial runs in MuJoCo (trial.engine = mujoco)", &RandomizeConfig::mujoco_share);
    t.real(kConditionLater, "randomize.clearance_m", "m", 0, 1,
           "fitness.clearance_m of the randomised generations' training trials and of the validation trials "
           "(0: fitness.clearance_m throughout)",
           &RandomizeConfig::clearance_m);
    t.real(kConditionLater, "randomize.speed_target", "m/s", 0, 10,
           "fitness.speed_target of the training trials at range scale randomize.speed_scale or wider "
           "and of the validation trials (0: fitness.speed_target throughout)",
           &RandomizeConfig::speed_target);
    t.real(kConditionLater, "randomize.speed_scale", "", 0, 1,
           "range scale (curriculum level / ramp_generations) from which training trials get "
           "randomize.speed_target (0: every randomised one)",
           &RandomizeConfig::speed_scale);
  }
};

// The robustness battery (battery.hpp): settings of `gaitevo robustness`, not of a trial.
struct BatteryConfig {
  double push_impulse = 20.0;       // N s of the battery's push conditions

  // The keys of [battery], in the order of the TOML files.
  static void keys(KeyTable<BatteryConfig>& t) {
    t.real(kSearch, "battery.push_impulse", "N s", 0, 1000,
           "impulse of the robustness battery's pushes", &BatteryConfig::push_impulse);
  }
};

struct GaConfig {
  int population = 100;             // genomes per generation
  int generations = 200;            // generation limit
  double max_simulated_s = 0.0;     // s: the run also ends after the generation that brings its
                                    // trials' simulated time to this budget (0: no budget)
  double elitism = 0.20;            // fraction of the best passed on unchanged
  double crossover_rate = 0.70;     // probability of single-point crossover per child
  double mutation_rate = 0.01;      // per-gene mutation probability
  double mutation_sigma = 0.10;     // standard deviation of the Gaussian perturbation (genes)
  std::string mutation_bounds = "clamp";  // "clamp" or "reflect" a mutated gene into [0,1]
  double scaling_c = 2.0;           // linear scaling: the best gets c times the mean weight
  std::string selection = "roulette";  // parents: "roulette" on linearly scaled fitness (the
                                    // paper's), "rank" (roulette on linear rank weights, the best
                                    // 2x the mean, the worst 0) or "tournament"
  int tournament_size = 2;          // "tournament": genomes drawn uniformly, the fittest is the parent
  std::string randomize_selection = "same";  // parents from a randomised generation (randomize.
                                    // trials > 0, from start_generation): "same" (ga.selection),
                                    // "roulette", "rank" or "tournament"
  int randomize_selection_level = 0;  // ga.randomize_selection only for a generation bred to run
                                    // at this curriculum level or higher (randomize.schedule =
                                    // "adaptive": level 0 is the plain trial); below, ga.selection
  int restart_after = 0;            // randomised generations after which an attempt whose
                                    // curriculum (randomize.schedule = "adaptive") never trained at
                                    // restart_level starts again from random genes, plain phase
                                    // first (0: never)
  int restart_level = 3;            // the curriculum level an attempt must reach to go on
  // The reflex gain genes (controller.reflex_gain_octaves) of a random first generation:
  // "configured" starts them at 0.5 (the configured gains), "random" draws them as any gene.
  std::string reflex_gene_start = "configured";
  std::uint64_t seed = 1;           // seed of every random stream of the run
  bool overlap_validation = true;   // randomised runs: a generation's validation set runs in one
                                    // batch with the next generation's trials (the same bits; one
                                    // barrier per generation instead of two)

  // The keys of [ga], in the order of the TOML files.
  static void keys(KeyTable<GaConfig>& t) {
    t.integer(kSearch, "ga.population", "genomes", 2, 100000, "population size (Table 2: 100)",
              &GaConfig::population);
    t.integer(kSearch, "ga.generations", "", 1, 1000000, "generation limit (Table 2: up to 200)",
              &GaConfig::generations);
    t.real(kSearch, "ga.max_simulated_s", "s", 0, 1e12,
           "budget: end after the generation whose trials bring the simulated time to this (0: none)",
           &GaConfig::max_simulated_s);
    t.real(kSearch, "ga.elitism", "", 0, 1, "fraction passed on unchanged (Table 2: 0.2)",
           &GaConfig::elitism);
    t.real(kSearch, "ga.crossover_rate", "", 0, 1,
           "single-point crossover probability (Table 2: 0.7)", &GaConfig::crossover_rate);
    t.real(kSearch, "ga.mutation_rate", "", 0, 1, "per-gene mutation probability (Table 2: 0.01)",
           &GaConfig::mutation_rate);
    t.real(kSearch, "ga.mutation_sigma", "", 0, 10,
           "Gaussian mutation standard deviation, gene units", &GaConfig::mutation_sigma);
    t.choice(kSearch, "ga.mutation_bounds", {"clamp", "reflect"},
             "how a mutated gene is kept in [0,1]", &GaConfig::mutation_bounds);
    t.real(kSearch, "ga.scaling_c", "", 1, 100,
           "linear fitness scaling: best gets c x the mean weight", &GaConfig::scaling_c);
    t.choice(kSearch, "ga.selection", {"roulette", "rank", "tournament"},
             "parent selection (Table 2: roulette on scaled fitness)", &GaConfig::selection);
    t.integer(kSearch, "ga.tournament_size", "genomes", 1, 1000,
              "tournament selection: genomes per tournament", &GaConfig::tournament_size);
    t.choice(kSearch, "ga.randomize_selection", {"same", "roulette", "rank", "tournament"},
             "parent selection when breeding from a randomised generation (same: ga.selection)",
             &GaConfig::randomize_selection);
    t.integer(kSearch, "ga.randomize_selection_level", "", 0, 1000000,
              "ga.randomize_selection breeds only generations at this curriculum level or higher",
              &GaConfig::randomize_selection_level);
    t.integer(kSearch, "ga.restart_after", "", 0, 1000000,
              "randomised generations after which an attempt below ga.restart_level starts again (0: never)",
              &GaConfig::restart_after);
    t.integer(kSearch, "ga.restart_level", "", 1, 1000000,
              "curriculum level an attempt must have trained at within ga.restart_after generations",
              &GaConfig::restart_level);
    t.choice(kSearch, "ga.reflex_gene_start", {"configured", "random"},
             "a random first generation's reflex gain genes: at the configured gains, or drawn like the network's",
             &GaConfig::reflex_gene_start);
    t.seed(kSearch, "ga.seed", "seed of every random stream of the run", &GaConfig::seed);
    t.boolean(kSearch, "ga.overlap_validation",
              "randomised runs: validate a generation in one batch with the next one's trials (same results)",
              &GaConfig::overlap_validation);
  }
};

// Whether ga.restart_after restarts anything: it follows the adaptive curriculum's level, so
// without one (a battery condition, a plain eval of a genome whose run restarted) it is inert.
inline bool restarts_on(const GaConfig& ga, const RandomizeConfig& rz) {
  return ga.restart_after > 0 && rz.trials > 0 && rz.schedule == "adaptive";
}

struct RunConfig {
  int checkpoint_keep = 3;          // newest checkpoints kept in OUT/checkpoints
  int report_every = 10;            // generations between refreshes of OUT/report.html (0: off)
  double task_timeout_s = 0.0;      // s: a worker holding a task longer is hung; its tasks go to
                                    // other ranks (0: max(30 s, 20 x the median task time so far))
  bool battery = false;             // at the end of the run, the champion's robustness battery
                                    // (battery.hpp), cached as OUT/champion.robustness.json

  // The keys of [run], in the order of the TOML files.
  static void keys(KeyTable<RunConfig>& t) {
    t.integer(kSearch, "run.checkpoint_keep", "", 1, 1000, "newest checkpoints kept",
              &RunConfig::checkpoint_keep);
    t.integer(kSearch, "run.report_every", "generations", 0, 1000000,
              "report.html refresh period (0: only at the end)", &RunConfig::report_every);
    t.real(kSearch, "run.task_timeout_s", "s", 0, 86400,
           "a worker holding a task longer is hung (0: max(30 s, 20 x median task time))",
           &RunConfig::task_timeout_s);
    t.boolean(kSearch, "run.battery", "the champion's robustness battery at the end of the run, for the report",
              &RunConfig::battery);
  }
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
