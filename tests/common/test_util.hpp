#pragma once
// Helpers for the core tests: genomes with chosen output biases, running the CLI.
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <cstdlib>

#include "config.hpp"
#include "elman.hpp"
#include "errors.hpp"
#include "genome.hpp"
#include "result.hpp"
#include "robot.hpp"
#include "state.hpp"

namespace gaitevo::test {

// A state of the 12-body robot with the CoM at (x, y, 1) and every body (the torso among them)
// at (x, y, 2), heading yaw (rad, + left), at `time` s.
inline State state_at(double x, double y, double time, double yaw = 0) {
  State s;
  s.time = time;
  s.com = {x, y, 1};
  BodyState b;
  b.pos = {x, y, 2};
  b.rot = {std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1};
  s.bodies.assign(12, b);
  return s;
}

// What validate() says of a configuration ("" when it is accepted).
inline std::string error_of(const Config& c) {
  try {
    validate(c);
  } catch (const ConfigError& e) {
    return std::string(e.what());
  }
  return std::string();
}

// The physics engines this build has (trial.engine values): "ode", and "mujoco" when built in.
inline std::vector<std::string> engines() {
  std::vector<std::string> e{"ode"};
  if (mujoco_built()) e.push_back("mujoco");
  return e;
}

// Genes that give zero weights (gene 0.5) and output biases chosen per axis, so the
// network's outputs are constant: s(bias).
inline Genes constant_output_genes(const RobotSpec& spec, const std::vector<double>& bias_genes) {
  const ElmanTopology t = topology_for(spec);
  Genes g(static_cast<std::size_t>(t.gene_count()), 0.5);
  for (std::size_t i = 0; i < bias_genes.size(); ++i) g[g.size() - std::size_t(t.outputs) + i] = bias_genes[i];
  return g;
}

// A genome file of random genes (drawn from `seed`) as a run with cfg writes it: topology,
// model fingerprint and the configuration embedded.
inline GenomeFile genome_written_with(const Config& cfg, std::uint64_t seed) {
  const ElmanTopology t = topology_for(make_robot_spec(cfg));
  GenomeFile g;
  g.genes = random_genes(t.gene_count(), seed);
  g.topology = t.fingerprint();
  g.model_fingerprint = model_fingerprint(cfg);
  g.config_toml = to_toml(cfg);
  return g;
}

// A course trial of 20 s without a fall that made `progress_m` along a 3-waypoint course,
// for the course fitness terms' tests.
inline TrialResult course_trial(double progress_m) {
  TrialResult r;
  r.time_s = 20.0;
  r.course.waypoints = 3;
  r.course.progress_m = progress_m;
  return r;
}

// A trial result with every field away from its default (and exactly representable).
inline TrialResult result_with_every_field() {
  TrialResult r;
  r.distance_m = 3.25;
  r.forward_m = -1.5;
  r.speed_mps = 0.325;
  r.fell = true;
  r.fall_time_s = 4.5;
  r.time_s = 4.75;
  r.steps = 900;
  r.diverged = true;
  r.fitness = 3.125;
  r.upright = 0.75;
  r.excess_tilt = 0.0625;
  r.gait.gait_class = "hop";
  r.gait.steps_left = 5;
  r.gait.steps_right = 6;
  r.gait.double_support = 0.125;
  r.gait.flight = 0.25;
  r.gait.max_tilt_deg = 33.0;
  r.course.obstacle_gap_m = 0.375;
  r.energy_j = 812.5;
  r.cost_of_transport = 0.375;
  return r;
}

struct CommandResult {
  int exit_code;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs the built gaitevo with arguments (a shell string); captures stdout and stderr.
inline CommandResult run_gaitevo(const std::string& args) {
  char err_path[] = "/tmp/gaitevo-test-err-XXXXXX";
  int fd = mkstemp(err_path);
  if (fd >= 0) close(fd);
  std::string cmd = std::string(GAITEVO_BIN) + " " + args + " 2>" + err_path;
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  int status = pclose(p);
  std::string err;
  if (FILE* e = fopen(err_path, "r")) {
    while ((n = fread(buf, 1, sizeof buf, e)) > 0) err.append(buf, n);
    fclose(e);
  }
  std::remove(err_path);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, err};
}

inline std::string temp_dir() {
  char tmpl[] = "/tmp/gaitevo-test-XXXXXX";
  return mkdtemp(tmpl);
}

}  // namespace gaitevo::test
