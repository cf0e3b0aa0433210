// gaitevo eval: one trial of one genome; one line of compact JSON on stdout.
#include <iostream>

#include "battery.hpp"
#include "cli_common.hpp"
#include "controller.hpp"
#include "errors.hpp"
#include "fsutil.hpp"
#include "genome.hpp"
#include "report.hpp"
#include "robot.hpp"
#include "text.hpp"

namespace gaitevo::cli {
namespace {

struct EvalOptions {
  ConfigOptions config;
  std::string genome_path;
  std::uint64_t random_seed = 0;
  double duration = 0;
  std::string condition;  // a robustness battery condition by name
  std::string trace_path, trajectory_path, replay_path;
};

// cfg under the robustness battery's condition `name` (battery.hpp); a usage error naming the
// valid names when there is none.
Config battery_condition(const Config& cfg, const std::string& name) {
  std::string names;
  for (const BatteryCondition& c : robustness_battery(cfg)) {
    if (c.name == name) return battery_config(cfg, c);
    names += " " + c.name;
  }
  throw ConfigError("--condition " + name + " is not a condition of the robustness battery; valid:" + names);
}

std::string trace_csv(const TrialRecording& rec) {
  std::string out;
  for (std::size_t i = 0; i < rec.trace_columns.size(); ++i) out += (i ? "," : "") + rec.trace_columns[i];
  out += "\n";
  for (auto& row : rec.trace) {
    for (std::size_t i = 0; i < row.size(); ++i) out += (i ? "," : "") + format_g(row[i], 9);
    out += "\n";
  }
  return out;
}

// The validation set the fitness aggregates (randomize.trials > 0): how many of its trials the
// robot survived, the share randomize.champion_survival compares, and each trial's outcome.
nlohmann::ordered_json validation_json(const std::vector<TrialResult>& set) {
  nlohmann::ordered_json trials = nlohmann::ordered_json::array();
  const std::size_t kept = survivors(set);
  for (const TrialResult& t : set) {
    trials.push_back({{"fitness", t.fitness}, {"distance_m", t.distance_m}, {"fell", t.fell},
                      {"diverged", t.diverged}, {"fall_time_s", t.fall_time_s}, {"time_s", t.time_s}});
  }
  return {{"trials", set.size()}, {"survived", kept}, {"survival", double(kept) / double(set.size())},
          {"results", trials}};
}

int run_eval(const EvalOptions& o, CLI::App& cmd) {
  GenomeFile genome;
  Config cfg;
  const bool from_file = cmd.count("--genome") > 0;
  if (from_file) {
    genome = read_genome_file(o.genome_path);
    if (genome.config_toml) {
      try {
        cfg = parse_config(*genome.config_toml, o.genome_path + " (embedded config)");
      } catch (const ConfigError& e) {
        throw DataError(e.what());
      }
      if (!o.config.config_path.empty()) cfg = load_config(o.config.config_path);
      apply_overrides(cfg, o.config);
    } else {
      cfg = build_config(o.config);
    }
  } else {
    cfg = build_config(o.config);
  }
  // --duration is --set trial.duration=S.
  if (cmd.count("--duration")) {
    if (!(o.duration >= 0.01 && o.duration <= 3600))
      throw ConfigError("--duration " + format_shortest(o.duration) + " is invalid; valid: [0.01, 3600] s");
    cfg.trial.duration = o.duration;
  }
  validate(cfg);
  const Config judged = cfg;  // what the genome is judged under, before a battery condition
  if (!o.condition.empty()) cfg = battery_condition(cfg, o.condition);

  const RobotSpec spec = make_robot_spec(cfg);
  const ControllerLayout layout = controller_layout(spec);
  if (from_file) {
    check_genome_fits(genome, layout, o.genome_path);
    for (const std::string& w : evaluation_warnings(genome, judged, o.genome_path, !o.condition.empty()))
      std::cerr << "gaitevo eval: warning: " << w << "\n";
  } else {
    genome.genes = random_genes(layout.gene_count, o.random_seed);
    genome.topology = layout.topology;
    genome.inputs = layout.inputs;
    genome.model_fingerprint = model_fingerprint(cfg);
    genome.seed = o.random_seed;
    genome.config_toml = to_toml(cfg);
  }

  // A page needs the report template: refused (exit 2) before anything is simulated or written.
  if (!o.replay_path.empty()) report_template_path();
  TrialRecording rec;
  rec.want_trace = !o.trace_path.empty() || !o.replay_path.empty();
  rec.want_frames = !o.trajectory_path.empty() || !o.replay_path.empty();
  std::vector<TrialResult> set;
  const TrialResult r = evaluate(spec, genome.genes, cfg, rec.want_trace || rec.want_frames ? &rec : nullptr, &set);
  if (!o.trace_path.empty()) write_file_atomic(o.trace_path, trace_csv(rec));
  if (!o.trajectory_path.empty()) write_file_atomic(o.trajectory_path, trajectory_json(spec, rec, r).dump() + "\n");
  if (!o.replay_path.empty()) write_genome_report(cfg, genome, o.replay_path, from_file && o.condition.empty() ? o.genome_path : "", o.condition);
  nlohmann::ordered_json j = result_json(r);
  j["engine"] = cfg.trial.engine;  // a trial condition, named in the output (issue 15)
  if (cfg.randomize.trials > 0) j["validation"] = validation_json(set);
  std::cout << j.dump() << std::endl;
  return kExitOk;
}

}  // namespace

void register_eval(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand("eval", "Evaluate one genome in one trial; prints one line of JSON");
  auto* g = cmd->add_option("--genome", o->genome_path, "genome file (JSON, docs/FORMATS.md)");
  auto* r = cmd->add_option("--random-genome", o->random_seed, "evaluate a random genome drawn from SEED")
               ->check(CLI::NonNegativeNumber);
  g->excludes(r);
  add_config_options(*cmd, o->config);
  cmd->add_option("--duration", o->duration, "simulated seconds (overrides trial.duration)");
  cmd->add_option("--condition", o->condition,
                  "one condition of the robustness battery by name (gaitevo robustness lists them), e.g. push-090-3");
  cmd->add_option("--trace", o->trace_path, "write one CSV row per control step (joint angles, outputs, CoM, contacts)");
  cmd->add_option("--trajectory", o->trajectory_path, "write body poses per frame as JSON (docs/REPORT.md)");
  cmd->add_option("--replay", o->replay_path, "write a self-contained HTML replay of the trial");
  cmd->callback([o, cmd, &exit_code] {
    if (cmd->count("--genome") + cmd->count("--random-genome") != 1)
      throw CLI::ValidationError("eval", "give exactly one of --genome FILE or --random-genome SEED");
    exit_code = run_eval(*o, *cmd);
  });
}

}  // namespace gaitevo::cli
