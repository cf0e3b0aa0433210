// gaitevo summary RUN_DIR...: the multi-seed table of docs/RESULTS.md, one row per run.
// Each champion is evaluated again (10 s as configured, and 30 s for stability).
#include <cmath>
#include <cstdio>
#include <iostream>

#include "battery.hpp"
#include "cli_common.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "genome.hpp"
#include "robot.hpp"

namespace gaitevo::cli {
namespace {

struct SummaryOptions {
  std::vector<std::string> runs;
  double target_speed = 0.94;
  double long_duration = 30.0;
  bool json = false;
};

// A field as a number; DataError naming the file otherwise.
double num(const std::string& field, const std::string& where) {
  const std::optional<double> v = parse_number(field);
  if (!v) throw DataError(where + ": '" + field + "' is not a number");
  return *v;
}

// A cell that must be a count: a whole number in [0, 1e9] (casting another to int is undefined).
int count_cell(const std::string& field, const std::string& where) {
  const double v = num(field, where);
  if (!(v >= 0 && v <= 1e9 && v == std::floor(v))) throw DataError(where + ": '" + field + "' is not a whole number in [0, 1e9]");
  return static_cast<int>(v);
}

// A run file's table; DataError when it is empty.
CsvTable read_run_csv(const std::string& path) {
  CsvTable t = read_csv(path);
  if (!t.header) throw DataError(path + " is empty");
  return t;
}

// What a run cost, from timing.csv (informative only: zeros when it is missing or unreadable).
struct RunCost {
  double wall_s = 0, simulated_s = 0;
  long long trials = 0;
  int ranks = 0;
};

RunCost run_cost(const std::string& dir) {
  RunCost c;
  const std::string where = dir + "/timing.csv";
  try {
    const CsvTable timing = read_run_csv(where);
    const int c_wall = timing.column("wall_s"), c_ranks = timing.column("ranks");
    const int c_trials = timing.column("evaluations"), c_sim = timing.column("simulated_s");
    const auto cell = [](const CsvRow& line, int col) -> const std::string* {
      return col >= 0 && col < int(line.fields.size()) && !line.fields[std::size_t(col)].empty()
                 ? &line.fields[std::size_t(col)] : nullptr;
    };
    for (const CsvRow& line : timing.rows) {
      if (auto v = cell(line, c_wall)) c.wall_s += num(*v, where);
      if (auto v = cell(line, c_sim)) c.simulated_s += num(*v, where);
      if (auto v = cell(line, c_trials)) c.trials += count_cell(*v, where);
      if (auto v = cell(line, c_ranks)) c.ranks = std::max(c.ranks, count_cell(*v, where));
    }
  } catch (const DataError&) {
    return RunCost{};
  }
  return c;
}

// The champion's cached robustness battery (run.battery, or `gaitevo robustness` on it):
// passed, conditions and pass rate; null when there is none for this genome and configuration.
nlohmann::ordered_json battery_counts(const std::string& dir, const Config& cfg, const GenomeFile& champ) {
  const auto b = cached_battery_of(dir + "/champion.genome", cfg, champ.genes);
  if (!b) return nullptr;
  return {{"passed", (*b)["passed"]}, {"conditions", (*b)["conditions"]}, {"pass_rate", (*b)["pass_rate"]}};
}

nlohmann::ordered_json summarise(const std::string& dir, const SummaryOptions& o) {
  const GenomeFile champ = read_genome_file(dir + "/champion.genome");
  if (!champ.config_toml) throw DataError(dir + "/champion.genome carries no configuration");
  Config cfg = parse_config(*champ.config_toml, dir + "/champion.genome");
  const RobotSpec spec = make_robot_spec(cfg);
  const TrialResult r = evaluate(spec, champ.genes, cfg);
  Config long_cfg = cfg;
  long_cfg.trial.duration = o.long_duration;
  const TrialResult r30 = run_trial(spec, champ.genes, long_cfg);

  const CsvTable stats = read_run_csv(dir + "/stats.csv");
  const int c_gen = stats.column("generation"), c_speed = stats.column("best_speed_mps");
  if (c_gen < 0 || c_speed < 0) throw DataError(dir + "/stats.csv lacks generation or best_speed_mps");
  int first = -1, generations = 0;
  for (const CsvRow& line : stats.rows) {
    const std::vector<std::string>& row = line.fields;
    if (int(row.size()) <= std::max(c_gen, c_speed)) throw DataError(dir + "/stats.csv: short row");
    generations = count_cell(row[std::size_t(c_gen)], dir + "/stats.csv");
    if (first < 0 && num(row[std::size_t(c_speed)], dir + "/stats.csv") >= o.target_speed) first = generations;
  }
  const RunCost cost = run_cost(dir);
  nlohmann::ordered_json j;
  j["run"] = dir;
  j["seed"] = cfg.ga.seed;
  j["generations"] = generations;
  j["best_fitness"] = r.fitness;
  j["champion_generation"] = champ.generation.value_or(-1);
  j["distance_m"] = r.distance_m;
  j["speed_mps"] = r.speed_mps;
  j["fell"] = r.fell;
  j["fall_time_s"] = r.fall_time_s;
  j["first_generation_at_target"] = first;
  j["gait"] = result_json(r)["gait"];
  j["walks"] = walks(r, WalkCriterion{.target_speed_mps = o.target_speed});
  j["distance_30s_m"] = r30.distance_m;
  j["fell_30s"] = r30.fell;
  j["fall_time_30s"] = r30.fall_time_s;
  j["wall_s"] = cost.wall_s;
  j["ranks"] = cost.ranks;
  j["trials"] = cost.trials;
  j["simulated_s"] = cost.simulated_s;
  j["battery"] = battery_counts(dir, cfg, champ);
  return j;
}

}  // namespace

void register_summary(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SummaryOptions>();
  CLI::App* cmd = app.add_subcommand("summary", "One row per run: champion speed, gait, 30-s stability, wall time (docs/RESULTS.md)");
  cmd->add_option("runs", o->runs, "run folders")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--target", o->target_speed, "target speed, m/s (the paper's 0.94)");
  cmd->add_option("--long", o->long_duration, "duration of the stability trial, s");
  cmd->add_flag("--json", o->json, "one JSON object per line instead of a Markdown table");
  cmd->callback([o, &exit_code] {
    std::vector<nlohmann::ordered_json> rows;
    for (auto& d : o->runs) rows.push_back(summarise(d, *o));
    if (o->json) {
      for (auto& r : rows) std::cout << r.dump() << "\n";
    } else {
      std::printf("| run | seed | gens | best fitness | speed m/s | fell | first gen >= %.2f m/s | gait | steps L/R | "
                  "max tilt deg | walks | %g s: distance m | %g s: fell at s | battery | trials | simulated s | "
                  "wall s | ranks |\n",
                  o->target_speed, o->long_duration, o->long_duration);
      std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
      int walking = 0;
      for (auto& r : rows) {
        walking += r["walks"].get<bool>();
        const std::string first = r["first_generation_at_target"].get<int>() < 0
                                      ? "-" : std::to_string(r["first_generation_at_target"].get<int>());
        const std::string fell30 = r["fell_30s"].get<bool>() ? std::to_string(r["fall_time_30s"].get<double>()).substr(0, 5) : "no fall";
        const nlohmann::ordered_json& b = r["battery"];
        const std::string battery = b.is_null() ? "-" : std::to_string(b["passed"].get<int>()) + "/" +
                                                            std::to_string(b["conditions"].get<int>());
        std::printf("| %s | %llu | %d | %.3f | %.3f | %s | %s | %s | %d/%d | %.1f | %s | %.2f | %s | %s | %lld | %.0f | "
                    "%.0f | %d |\n",
                    r["run"].get<std::string>().c_str(), (unsigned long long)r["seed"].get<std::uint64_t>(),
                    r["generations"].get<int>(), r["best_fitness"].get<double>(), r["speed_mps"].get<double>(),
                    r["fell"].get<bool>() ? "yes" : "no", first.c_str(),
                    r["gait"]["class"].get<std::string>().c_str(), r["gait"]["steps_left"].get<int>(),
                    r["gait"]["steps_right"].get<int>(), r["gait"]["max_tilt_deg"].get<double>(),
                    r["walks"].get<bool>() ? "yes" : "no", r["distance_30s_m"].get<double>(), fell30.c_str(),
                    battery.c_str(), r["trials"].get<long long>(), r["simulated_s"].get<double>(),
                    r["wall_s"].get<double>(), r["ranks"].get<int>());
      }
      std::printf("\n%d of %zu runs walk (%s, in the configured trial)\n", walking, rows.size(),
                  describe(WalkCriterion{.target_speed_mps = o->target_speed}).c_str());
    }
    exit_code = kExitOk;
  });
}

}  // namespace gaitevo::cli
