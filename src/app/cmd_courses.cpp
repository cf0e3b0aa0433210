// gaitevo courses: one genome on a set of generated courses (issue 12's held-out check): by
// default the 20 courses of seeds 1000000-1000019, which training never draws, under the
// genome's own course keys (world.course_*), one plain trial each of --duration seconds.
// A table and a summary line, or one JSON object with --json.
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "controller.hpp"
#include "course.hpp"
#include "elman.hpp"
#include "errors.hpp"
#include "robot.hpp"
#include "text.hpp"

namespace gaitevo::cli {
namespace {

struct CoursesOptions {
  ConfigOptions config;
  std::string genome_path;
  std::uint64_t first_seed = kHeldOutCourseSeed;
  int count = 20;
  double duration_s = 60.0;
  bool json = false;
  std::vector<std::string> lesion;  // --lesion: inputs (or groups) the network is made to ignore
};

// The inputs a --lesion value stands for: a group (heading, rays, foot_angles) or one input's
// name, with its mirror counterpart (the mirrored network's copies share one weight column per
// input, each reading the other side's counterpart: ignoring ray_0 means ignoring ray_4 too).
// Whether input `name` is `value`: a group's member or the input itself.
bool lesion_covers(const std::string& value, const std::string& name) {
  if (value == "heading") return name == "goal_sin" || name == "goal_cos";
  if (value == "rays") return name.rfind("ray_", 0) == 0;
  if (value == "foot_angles") return name.find("_foot_") != std::string::npos;
  return name == value;
}

std::vector<std::string> lesioned_inputs(const std::vector<std::string>& values, const RobotSpec& spec) {
  std::vector<std::string> out;
  auto add = [&](const std::string& n) {
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  };
  for (const std::string& v : values) {
    std::size_t matched = 0;
    for (const SensorSpec& s : spec.sensors) {
      const std::string& n = s.name;
      if (!lesion_covers(v, n)) continue;
      ++matched;
      add(n);
      add(s.mirror_name);
    }
    if (matched == 0) {
      std::string valid;
      for (const std::string& n : spec.input_names) valid += (valid.empty() ? "" : ", ") + n;
      throw ConfigError("--lesion " + v + ": this genome has no such input; valid: heading, rays, foot_angles (each "
                        "when the genome has them) or one of " + valid);
    }
  }
  return out;
}

// The lesion reaches the steering reflex too (it reads the same inputs): without the heading
// inputs it does not steer to the waypoint, without a ray it does not avoid, and without either
// its turn toward the waypoint does not yield to what the rays saw.
void lesion_steering(ControllerConfig& cc, const std::vector<std::string>& lesioned) {
  for (const std::string& n : lesioned) {
    const bool heading = lesion_covers("heading", n), rays = lesion_covers("rays", n);
    if (heading) cc.steer_gain = 0.0;
    if (rays) cc.avoid_gain = 0.0;
    if (heading || rays) cc.steer_yield_s = 0.0;
  }
}

nlohmann::ordered_json row(std::uint64_t seed, const TrialResult& r) {
  const double time = course_check_time_s(r);
  return {{"course_seed", seed},
          {"waypoints", r.course.waypoints},
          {"reached", r.course.reached},
          {"completed", r.course.completed},
          {"progress_m", r.course.progress_m},
          {"length_m", r.course.length_m},
          {"heading_error_deg", r.course.heading_error_deg},
          {"obstacle_gap_m", r.course.obstacle_gap_m},
          {"time_s", time},
          {"speed_mps", time > 0 ? r.course.progress_m / time : 0.0},
          {"fell", r.fell},
          {"gait", r.gait.gait_class}};
}

std::string table(const nlohmann::ordered_json& j) {
  std::string out = "course_seed  reached  completed  progress_m  length_m  heading_err  gap_m  speed  fell_at\n";
  char line[200];
  for (const auto& c : j["courses"]) {
    std::snprintf(line, sizeof line, "%-11s  %3d/%-3d  %-9s  %10.2f  %8.2f  %11.1f  %5.2f  %5.2f  %s\n",
                  std::to_string(c["course_seed"].get<std::uint64_t>()).c_str(), c["reached"].get<int>(),
                  c["waypoints"].get<int>(), c["completed"].get<bool>() ? "yes" : "no", c["progress_m"].get<double>(),
                  c["length_m"].get<double>(), c["heading_error_deg"].get<double>(), c["obstacle_gap_m"].get<double>(),
                  c["speed_mps"].get<double>(), c["fell"].get<bool>() ? format_g(c["time_s"].get<double>(), 4).c_str() : "-");
    out += line;
  }
  std::snprintf(line, sizeof line, "completed %d/%d (%.1f%%) within %s s, fell %d; heading error %.1f deg, speed %.2f m/s (medians)",
                j["completed"].get<int>(), j["count"].get<int>(), 100.0 * j["completed_share"].get<double>(),
                format_shortest(j["duration_s"].get<double>()).c_str(), j["fell"].get<int>(),
                j["median_heading_error_deg"].get<double>(), j["median_speed_mps"].get<double>());
  out += line;
  if (j.contains("heading_step_passed")) {
    std::snprintf(line, sizeof line, "; heading step (every waypoint, no fall, <= 10 deg, >= 0.5 m/s) %d/%d",
                  j["heading_step_passed"].get<int>(), j["count"].get<int>());
    out += line;
  }
  return out + "\n";
}

// Issue 12's heading step on one course: every waypoint reached, no fall, heading error at
// most 10 deg, at least 0.5 m/s of progress.
bool passes_heading_step(const TrialResult& r, double speed_mps) {
  return r.course.completed && !r.fell && r.course.heading_error_deg <= 10.0 && speed_mps >= 0.5;
}

// Whether the courses are the heading step's: generated, without obstacles.
bool heading_courses(const Config& c) {
  return !course_from_file(c.world) && c.world.course_obstacles == 0;
}

int run_courses(const CoursesOptions& o) {
  auto [genome, cfg] = genome_and_config(o.genome_path, o.config);
  // Every row would be the same file course under another seed's label.
  if (course_from_file(cfg.world))
    throw ConfigError("gaitevo courses walks generated courses, but world.course holds a course read from a file (" +
                      cfg.world.course.substr(0, 60) + "...): walk it with `gaitevo eval`, or add --set world.course=random");
  const RobotSpec spec = make_robot_spec(cfg);
  const std::vector<std::string> lesioned = lesioned_inputs(o.lesion, spec);
  if (!lesioned.empty()) genome.genes = lesion_network_inputs(genome.genes, spec, lesioned);
  lesion_steering(cfg.controller, lesioned);
  nlohmann::ordered_json j;
  j["genome"] = o.genome_path;
  j["lesioned_inputs"] = lesioned;
  j["first_seed"] = o.first_seed;
  j["count"] = o.count;
  j["duration_s"] = o.duration_s;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  int completed = 0, fell = 0, heading_step = 0;
  std::vector<double> heading, speed;
  for (int k = 0; k < o.count; ++k) {
    const std::uint64_t seed = o.first_seed + std::uint64_t(k);
    const Config c = course_check_config(cfg, seed, o.duration_s);
    const TrialResult r = run_trial(make_robot_spec(c), genome.genes, c);
    rows.push_back(row(seed, r));
    completed += r.course.completed ? 1 : 0;
    fell += r.fell ? 1 : 0;
    heading.push_back(r.course.heading_error_deg);
    speed.push_back(rows.back()["speed_mps"].get<double>());
    heading_step += passes_heading_step(r, speed.back()) ? 1 : 0;
  }
  j["courses"] = std::move(rows);
  j["completed"] = completed;
  j["completed_share"] = o.count > 0 ? double(completed) / double(o.count) : 0.0;
  j["fell"] = fell;
  if (heading_courses(cfg)) j["heading_step_passed"] = heading_step;
  j["median_heading_error_deg"] = median(heading);
  j["median_speed_mps"] = median(speed);
  if (o.json) std::cout << j.dump() << std::endl;
  else std::cout << table(j);
  return kExitOk;
}

}  // namespace

void register_courses(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<CoursesOptions>();
  CLI::App* cmd = app.add_subcommand(
      "courses", "Walk one genome over generated courses (default: the 20 held-out seeds from 1000000); a table or --json");
  cmd->add_option("--genome", o->genome_path, "genome file (its embedded configuration unless --config)")->required();
  add_config_options(*cmd, o->config);
  cmd->add_option("--first-seed", o->first_seed, "first course seed (world.course_seed)")->capture_default_str();
  cmd->add_option("--count", o->count, "courses, seeds first-seed .. first-seed + count - 1")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "s of each trial (trial.duration)")
      ->check(CLI::Range(0.01, 3600.0))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print one JSON object instead of the table");
  cmd->add_option("--lesion", o->lesion,
                  "make the network ignore an input (its input weights 0): heading, rays, foot_angles or an input's "
                  "name (repeatable; the sensor ablation)");
  cmd->callback([o, &exit_code] { exit_code = run_courses(*o); });
}

}  // namespace gaitevo::cli
