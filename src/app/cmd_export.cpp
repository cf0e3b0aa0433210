// gaitevo export: the robot, its scene and its controller for another engine (issue 15).
// --mjcf FILE writes MuJoCo's MJCF (mjcf.hpp: the mapping, the actuators in network-output
// order, a "stand" keyframe), for a configuration (--config, --set) or a genome's own
// (--genome); --controller FILE the genome's controller as named JSON (weights, mirroring,
// low-pass, mapping, balance and steering reflexes, servo law, time steps), with --trace-s a
// recorded trace.
#include <iostream>

#include "cli_common.hpp"
#include "controller.hpp"
#include "course.hpp"
#include "errors.hpp"
#include "fsutil.hpp"
#include "elman.hpp"
#include "genome.hpp"
#include "trial.hpp"
#include "urdf.hpp"
#include "mjcf.hpp"
#include "robot.hpp"
#include "terrain.hpp"

namespace gaitevo::cli {
namespace {

struct ExportOptions {
  ConfigOptions config;
  std::string genome_path;
  std::string mjcf_path;
  std::string controller_path;
  std::string urdf_path;
  double trace_s = 0.0;
};

nlohmann::ordered_json matrix(const Eigen::MatrixXd& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}
const char* role_name(AxisRole r) {
  switch (r) {
    case AxisRole::HipFlexion: return "hip_flexion";
    case AxisRole::HipRotation: return "hip_rotation";
    case AxisRole::HipAbduction: return "hip_abduction";
    case AxisRole::Knee: return "knee";
    case AxisRole::Ankle: return "ankle";
    case AxisRole::Shoulder: return "shoulder";
    case AxisRole::Elbow: return "elbow";
  }
  return "?";
}

nlohmann::ordered_json vector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// The recorded trace of the genome's nominal trial, trace_s long, per control step: what
// scripts/controller_reference.py checks its controller on.
nlohmann::ordered_json trace_json(const RobotSpec& spec, const GenomeFile& genome, const Config& cfg, double trace_s) {
  Config traced = cfg;
  traced.trial.duration = trace_s;
  traced.randomize.trials = 0;
  traced.fitness.hold_s = 0.0;
  traced.trial.stop_on_fall = false;  // the whole trace, a fall included
  traced.perturb = PerturbConfig{};  // the speeds follow from the targets by the servo law alone
  TrialRecording rec;
  rec.want_io = true;
  run_trial(spec, genome.genes, traced, &rec);
  const auto column = [&](auto field) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const TrialRecording::ControlStep& c : rec.io) a.push_back(field(c));
    return a;
  };
  using Step = TrialRecording::ControlStep;
  return {
      {"what", "per control step of the genome's nominal trial (no perturbations): the inputs the controller "
               "read; its outputs (after the low-pass, before the mapping and the reflexes); what the balance "
               "reflex read (the torso's row-major rotation and angular velocity, the CoM velocity, world frame; "
               "the feet's contacts, left and right); the time; the joint angles and rates the sensors "
               "and the servo law read; the targets "
               "after the mapping and both reflexes; the servo speeds commanded"},
      {"inputs", column([](const Step& c) { return c.inputs; })},
      {"outputs", column([](const Step& c) { return c.outputs; })},
      {"torso_rot", column([](const Step& c) { return c.torso_rot; })},
      {"torso_omega", column([](const Step& c) { return c.torso_omega; })},
      {"com_vel", column([](const Step& c) { return c.com_vel; })},
      {"touch", column([](const Step& c) { return std::array<int, 2>{c.touch[0], c.touch[1]}; })},
      {"time", column([](const Step& c) { return c.time; })},
      {"angles", column([](const Step& c) { return c.angles; })},
      {"rates", column([](const Step& c) { return c.rates; })},
      {"targets", column([](const Step& c) { return c.targets; })},
      {"speeds", column([](const Step& c) { return c.speeds; })}};
}

// The controller as named JSON (docs/FORMATS.md, "Controller files"): what
// scripts/controller_reference.py runs, and, with trace_s > 0, a recorded trace to check it on.
nlohmann::ordered_json controller_json(const GenomeFile& genome, const Config& cfg, double trace_s) {
  const RobotSpec spec = make_robot_spec(cfg);
  // With controller.reflex_gain_octaves the genome's last genes set the reflex's gains: the file
  // holds the gains they give.
  const ControllerConfig cc = genome_reflex_gains(cfg.controller, genome.genes);
  const ElmanTopology topo = topology_for(spec);
  const ElmanNet net(topo, network_genes(cc, genome.genes), cc.weight_range, cc.sigmoid_alpha);
  nlohmann::ordered_json j;
  j["format"] = "gaitevo-controller";
  j["format_version"] = 1;
  j["topology"] = topo.fingerprint();
  j["model_fingerprint"] = model_fingerprint(cfg);
  nlohmann::ordered_json inputs = nlohmann::ordered_json::array();
  for (const SensorSpec& s : spec.sensors)
    inputs.push_back({{"name", s.name}, {"mirror", s.mirror}, {"mirror_sign", s.mirror_sign}, {"kind", s.def.kind},
                      {"index", s.def.index}, {"scale", s.def.scale}});
  j["inputs"] = inputs;
  j["input_normalisation"] =
      "every input in [-1, 1] (docs/MODEL.md, \"Sensors\"; docs/FORMATS.md, \"Controller files\"): contact +1 "
      "touching, -1 not (index: 0 left, 1 right); hinge_angle clamp(2 (angle - min) / (max - min) - 1) of axis "
      "`index` (outputs.axes ranges); hip_rate clamp(scale x rate) of axis `index` (scale = 1 / "
      "controller.angular_velocity_scale; a hip's flexion and abduction rates are ODE's AMotor rates, "
      "cos(rotation) x the Euler rates); heading_sin/cos sin/cos(yaw), yaw = atan2(R[3], R[0]) of the torso; "
      "torso_pitch/roll clamp(scale x pitch/roll) with the reflex's formulas (scale = 180 / (pi "
      "controller.tilt_scale_deg) per rad; heading frame when reflex.heading_frame); torso_pitch_rate/roll_rate "
      "clamp(scale x pitch_rate/roll_rate); clock_sin/cos sin/cos(scale x time), scale = 2 pi controller.clock_hz; "
      "foot_pitch/roll, goal_sin/cos and ray: docs/MODEL.md";
  j["input_settings"] = {{"angular_velocity_scale_rad_s", cc.angular_velocity_scale},
                         {"tilt_scale_deg", cc.tilt_scale_deg},
                         {"clock_hz", cc.clock_hz},
                         {"heading_frame", cc.heading_frame}};
  // goal_sin/cos: the path this far ahead of the CoM's projection on the leg (docs/MODEL.md, "Lookahead")
  if (cc.heading_lookahead_m > 0)
    j["input_settings"]["heading_lookahead_m"] = cc.heading_lookahead_m;
  // goal_sin/cos measured from the direction walked in the last second (docs/MODEL.md, "Reference")
  if (cc.heading_reference != "torso") j["input_settings"]["heading_reference"] = cc.heading_reference;
  // goal_sin/cos turned past what the detour planner's rays saw (docs/MODEL.md, "Detour planner"): the trace's
  // goal inputs are the planner's; the planner itself is not exported
  if (cc.detour_rays > 0) j["input_settings"]["detour_rays"] = cc.detour_rays;
  j["network"] = {{"hidden", topo.hidden},
                  {"sigmoid", "s(c) = 2 / (1 + exp(-alpha c)) - 1"},
                  {"alpha", cc.sigmoid_alpha},
                  {"step", "hidden = s(w_in x + w_ctx context + b_h); context = hidden; out = s(w_out hidden + b_o)"},
                  {"mirrored", topo.mirrored},
                  {"w_in", matrix(net.w_in())},
                  {"w_ctx", matrix(net.w_ctx())},
                  {"b_h", vector(net.b_h())},
                  {"w_out", matrix(net.w_out())},
                  {"b_o", vector(net.b_o())}};
  nlohmann::ordered_json axes = nlohmann::ordered_json::array();
  for (const AxisSpec& a : spec.axes)
    axes.push_back({{"name", a.name}, {"role", role_name(a.role)}, {"side", a.side}, {"mirror", a.mirror}, {"min_rad", a.min_rad},
                    {"max_rad", a.max_rad}, {"rest_rad", a.rest_rad}, {"max_torque_nm", a.max_torque}});
  j["outputs"] = {{"axes", axes},
                  {"mirroring", "mirrored: the network's output k drives the k-th left axis; a second copy with "
                                "the same weights reads input i = mirror_sign[i] x input[mirror[i]] and drives "
                                "each left axis's mirror"},
                  {"low_pass_tau_s", cc.output_tau},
                  {"low_pass", "out += (1 - exp(-control_dt / tau)) (raw - out) when tau > 0, else out = raw"},
                  {"mapping", cc.output_mapping},
                  {"mapping_rule", cc.output_mapping == "range" ? "target = min + (out + 1) / 2 (max - min)"
                                                                : "target = rest + out (max - rest) if out >= 0, else rest + out (rest - min)"}};
  j["reflex"] = {{"posture_kp", cc.posture_kp}, {"posture_kd", cc.posture_kd}, {"step_kv", cc.step_kv},
                 {"heading_frame", cc.heading_frame},
                 {"active", reflex_active(cc)},
                 {"rule", "each side's hip flexion and abduction targets nudged, then clamped to the axis's range: "
                          "foot on the ground df = -(kp pitch + kd pitch_rate), da = away (kp roll + kd roll_rate); "
                          "in the air df = kv v_forward, da = away kv v_left; away = +1 left, -1 right; pitch = "
                          "atan2(R[2], R[8]), roll = atan2(-R[5], R[8]), pitch_rate = R[1] w0 + R[4] w1 + R[7] w2, "
                          "roll_rate = R[0] w0 + R[3] w1 + R[6] w2, v = CoM velocity x, y; heading_frame: pitch, "
                          "roll and v along and across the torso's yaw atan2(R[3], R[0]) (controller_reflex.cpp, "
                          "state.hpp; docs/MODEL.md)"}};
  nlohmann::ordered_json rays = nlohmann::ordered_json::array();
  for (double a : range_ray_angles(cc)) rays.push_back(a);
  j["steering"] = {{"steer_gain", cc.steer_gain}, {"avoid_gain", cc.avoid_gain},
                   {"steer_max_deg", cc.steer_max_deg}, {"steer_rate_deg_s", cc.steer_rate_deg_s},
                   {"steer_yield_s", cc.steer_yield_s}, {"ray_angles_rad", rays},
                   {"active", steering_active(cc)},
                   {"rule", "after the balance reflex: turn = clamp(y steer_gain e + avoid_gain sum_k p_k side_k "
                            "cos(a_k), -max, max), e = atan2(goal_sin, goal_cos) (0 without the goal inputs), "
                            "y = 1 - m_L if steer_gain e > 0 else 1 - m_R with steer_yield_s > 0 (else 1), where each "
                            "step first m_S = max(m_S exp(-control_dt_s / steer_yield_s), max of p_k over the side's "
                            "rays: a_k > 0 left, a_k < 0 right), m_S = 0 at the start; "
                            "p_k = (ray_k + 1) / 2, side_k = +1 for a_k < 0, -1 for a_k > 0, sign(e) (+1 at 0) "
                            "for a_k = 0, a_k = ray_angles_rad[k], max = steer_max_deg in rad; with steer_rate_deg_s > 0 the turn applied "
                            "moves from the last step's (0 at the start) toward this one by at most steer_rate_deg_s x "
                            "the control period control_dt_s (in rad); each side's hip rotation target += s (foot on "
                            "the ground ? -turn : turn), s = +1 left, -1 right, clamped to the axis's range "
                            "(controller_steer.cpp; docs/MODEL.md)"}};
  j["servo"] = {{"gain_per_s", cfg.robot.servo_gain}, {"max_joint_speed_rad_s", cfg.robot.max_joint_speed},
                {"law", "speed = clamp(gain (target - angle), -max_joint_speed, max_joint_speed), reached within the "
                        "axis's torque limit (ODE's motor; MuJoCo: docs/MODEL.md)"}};
  j["time_steps"] = {{"control_dt_s", cfg.trial.control_dt}, {"physics_dt_s", cfg.trial.dt}};
  if (trace_s > 0) j["trace"] = trace_json(spec, genome, cfg, trace_s);
  return j;
}

int run_export(const ExportOptions& o) {
  if (o.mjcf_path.empty() && o.urdf_path.empty() && o.controller_path.empty())
    throw ConfigError("export: give --mjcf FILE, --urdf FILE and/or --controller FILE");
  if (!o.controller_path.empty() && o.genome_path.empty()) throw ConfigError("export --controller needs --genome");
  GenomeFile genome;
  Config cfg;
  if (o.genome_path.empty()) cfg = build_config(o.config);
  else std::tie(genome, cfg) = genome_and_config(o.genome_path, o.config);
  const RobotSpec spec = make_robot_spec(cfg);
  if (!o.mjcf_path.empty()) {
    const WorldSpec scene = make_world_spec(cfg, course_of(cfg.world));
    write_file_atomic(o.mjcf_path, mjcf_text(spec, scene, cfg, false));
    std::cerr << "gaitevo export: wrote " << o.mjcf_path << " (" << spec.bodies.size() << " bodies, "
              << spec.axes.size() << " actuators, " << scene.geoms.size() << " static geoms)\n";
  }
  if (!o.urdf_path.empty()) {
    write_file_atomic(o.urdf_path, urdf_text(spec, cfg.robot.max_joint_speed));
    std::cerr << "gaitevo export: wrote " << o.urdf_path << "\n";
  }
  if (!o.controller_path.empty()) {
    write_file_atomic(o.controller_path, controller_json(genome, cfg, o.trace_s).dump(1) + "\n");
    std::cerr << "gaitevo export: wrote " << o.controller_path << "\n";
  }
  return kExitOk;
}

}  // namespace

void register_export(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write the robot for another engine: MuJoCo MJCF (with its scene), URDF, the controller as JSON");
  cmd->add_option("--mjcf", o->mjcf_path, "write MuJoCo's MJCF here");
  cmd->add_option("--urdf", o->urdf_path, "write the robot as URDF here");
  cmd->add_option("--controller", o->controller_path, "write the genome's controller as named JSON here");
  cmd->add_option("--trace-s", o->trace_s, "with --controller: add a trace of this many seconds of the nominal trial (inputs, outputs, targets, servo speeds)")
      ->check(CLI::Range(0.0, 600.0));
  cmd->add_option("--genome", o->genome_path, "a genome file: export its configuration");
  add_config_options(*cmd, o->config);
  cmd->callback([o, &exit_code] { exit_code = run_export(*o); });
}

}  // namespace gaitevo::cli
