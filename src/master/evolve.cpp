#include "evolve.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "controller.hpp"
#include "course.hpp"
#include "elman.hpp"
#include "errors.hpp"
#include "fsutil.hpp"
#include "report_hook.hpp"
#include "robot.hpp"
#include "robustness.hpp"
#include "signals.hpp"
#include "text.hpp"

namespace gaitevo {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) s = 0;
  const long t = std::lround(s);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

std::string signal_name(int s) {
  switch (s) {
    case SIGUSR1: return "SIGUSR1";
    case SIGUSR2: return "SIGUSR2";
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    default: return "signal " + std::to_string(s);
  }
}

// Refuses a resume whose configuration differs from the run's, except a larger
// generation limit or another budget.
void check_same_run(const Config& run_cfg, const Config& want, const std::string& dir,
                    const std::string& origin) {
  std::vector<std::string> diffs;
  for (const std::string& k : differing_keys(want, run_cfg, false)) {
    if (k != "ga.generations" && k != "ga.max_simulated_s") diffs.push_back(k);
  }
  if (!diffs.empty()) {
    std::string msg = "cannot resume " + dir + " with a different configuration (" + origin +
                      "); only a larger ga.generations or another ga.max_simulated_s may change. Differences:";
    for (const std::string& k : diffs) {
      msg += "\n  " + k + ": the run has " + config_value_text(run_cfg, k) + ", the request has " +
             config_value_text(want, k);
    }
    msg += "\nResume with the run's own configuration (omit --config/--set/--population/--seed "
           "to use it), or start a new run in another --out folder.";
    throw ConfigError(msg);
  }
}

// stats.csv, and curriculum.csv in randomised runs, of the state's history.
void write_statistics(const fs::path& dir, const Config& cfg, const GaState& st) {
  write_file_atomic((dir / "stats.csv").string(), stats_csv(st.history));
  if (cfg.randomize.trials > 0)
    write_file_atomic((dir / "curriculum.csv").string(), curriculum_csv(st.history, restarts_on(cfg.ga, cfg.randomize)));
}

}  // namespace

EvolveRun::EvolveRun(const EvolveRequest& req) : dir_(req.out_dir) {
  // 1 - The folder: refuse another run's folder, create it, take the lock.
  std::error_code ec;
  const bool exists = fs::exists(dir_, ec);
  if (exists && !fs::is_directory(dir_, ec)) {
    throw ConfigError("--out " + dir_ + " exists and is not a folder");
  }
  if (exists && !req.resume && holds_run(dir_)) {
    throw ConfigError("output folder " + dir_ +
                      " already holds a run; nothing was changed. Continue it with --resume, or "
                      "choose another --out folder");
  }
  fs::create_directories(dir_, ec);
  if (ec) throw ConfigError("cannot create output folder " + dir_ + ": " + ec.message());
  lock_ = std::make_unique<RunLock>(dir_);

  // 2 - What to run: the request, or the run found in DIR.
  cfg_ = req.config;
  if (req.resume) {
    const std::string ckdir = (fs::path(dir_) / "checkpoints").string();
    std::optional<LoadedCheckpoint> loaded = load_latest_checkpoint(ckdir);  // throws if all invalid
    if (loaded) {
      for (const std::string& r : loaded->rejected) {
        std::cerr << "gaitevo: warning: skipping invalid checkpoint: " << r << "\n";
      }
      Checkpoint& ck = loaded->checkpoint;
      const Config run_cfg = parse_config(ck.config_toml, loaded->path);
      if (ck.model_fingerprint != model_fingerprint(run_cfg)) {
        throw DataError(loaded->path + ": written by a gaitevo whose model differs from this one (" +
                        ck.model_fingerprint + " vs " + model_fingerprint(run_cfg) +
                        "); its genomes would not replay. Start a new run.");
      }
      Config want = run_cfg;
      if (req.config_given) {
        want = req.config;
        // Only --generations and --max-simulated-s may extend a run; a config file's own
        // limits do not.
        if (!req.generations) want.ga.generations = run_cfg.ga.generations;
        if (!req.max_simulated_s) want.ga.max_simulated_s = run_cfg.ga.max_simulated_s;
        check_same_run(run_cfg, want, dir_, "--config/--set/--population/--seed");
      } else {
        if (req.generations) want.ga.generations = *req.generations;
        if (req.max_simulated_s) want.ga.max_simulated_s = *req.max_simulated_s;
      }
      const int done = ck.state.generation;
      const int limit = run_cfg.ga.generations;
      if (done >= limit && want.ga.generations <= done) {
        nothing_to_do_ = true;
        std::cerr << "gaitevo: " << dir_ << " holds a finished run (" << done
                  << " generations); no generation to run (with run.battery: the champion's battery, if not yet"
                  << " cached). Pass a larger --generations to extend it.\n";
      } else if (want.ga.generations < limit) {
        throw ConfigError("cannot resume " + dir_ + " with a smaller generation limit (" +
                          std::to_string(want.ga.generations) + ") than the run's (" +
                          std::to_string(limit) + "); only a larger one may be given");
      } else if (budget_spent(want.ga, ck.state.simulated_s_total)) {
        nothing_to_do_ = true;
        std::cerr << "gaitevo: " << dir_ << " has spent its budget (" << format_shortest(ck.state.simulated_s_total)
                  << " simulated s of ga.max_simulated_s = " << format_shortest(want.ga.max_simulated_s)
                  << " after " << done << " generations); no generation to run (with run.battery: the champion's"
                  << " battery, if not yet cached). Pass a larger --max-simulated-s to extend it.\n";
      }
      if (!nothing_to_do_ && want.ga.max_simulated_s > 0 && ck.state.simulated_s_total == 0.0)
        std::cerr << "gaitevo: warning: " << loaded->path << " does not count simulated seconds (checkpoint format"
                  << " before 5): the budget ga.max_simulated_s = " << format_shortest(want.ga.max_simulated_s)
                  << " counts from this resume\n";
      validate(want);
      cfg_ = want;
      start_ = std::move(ck.state);
      if (!nothing_to_do_) {
        std::cerr << "gaitevo: resuming " << dir_ << " after generation " << done << " from "
                  << loaded->path << "\n";
      }
    } else {
      // No checkpoint yet: start afresh, with the configuration the folder holds if any.
      const fs::path run_toml = fs::path(dir_) / "run.toml";
      if (fs::exists(run_toml, ec)) {
        const Config run_cfg = load_config(run_toml.string());
        if (req.config_given) {
          check_same_run(run_cfg, req.config, dir_, "--config/--set/--population/--seed");
        } else {
          cfg_ = run_cfg;
          if (req.generations) cfg_.ga.generations = *req.generations;
          if (req.max_simulated_s) cfg_.ga.max_simulated_s = *req.max_simulated_s;
          validate(cfg_);
        }
      }
      std::cerr << "gaitevo: no checkpoint in " << dir_ << " yet: starting the run from generation 1\n";
    }
  }
  if (cfg_.world.course == "random" && cfg_.world.course_seed >= kHeldOutCourseSeed)
    throw ConfigError("world.course_seed = " + std::to_string(cfg_.world.course_seed) +
                      " is a held-out course (1000000 and above are never trained on); valid for evolve: [0, 999999]");
  cfg_toml_ = to_toml(cfg_);
  find_ancestor(req);
  const ControllerLayout layout = controller_layout(make_robot_spec(cfg_));
  gene_count_ = layout.gene_count;
  topology_ = layout.topology;
  inputs_ = layout.inputs;
  model_fp_ = model_fingerprint(cfg_);
}

EvolveRun::~EvolveRun() = default;

GenomeFile EvolveRun::genome_file(const Genes& genes, const TrialResult& r, int generation) const {
  GenomeFile g;
  g.genes = genes;
  g.topology = topology_;
  g.inputs = inputs_;
  g.model_fingerprint = model_fp_;
  g.fitness = r.fitness;
  g.generation = generation;
  g.seed = cfg_.ga.seed;
  g.config_toml = cfg_toml_;
  return g;
}

void EvolveRun::find_ancestor(const EvolveRequest& req) {
  const std::string kept = (fs::path(dir_) / "init.genome").string();
  std::error_code ec;
  if (start_) {
    if (!req.init_genome.empty())
      throw ConfigError("--init-genome starts a run, but " + dir_ + " resumes after generation " +
                        std::to_string(start_->generation) + "; omit --init-genome");
    return;
  }
  const std::string path = !req.init_genome.empty() ? req.init_genome : fs::exists(kept, ec) ? kept : "";
  if (path.empty()) return;
  const GenomeFile g = read_genome_file(path);
  const RobotSpec to = make_robot_spec(cfg_);
  std::vector<std::string> names = g.inputs;
  try {
    if (!g.config_toml) throw DataError(path + ": no embedded configuration, so its inputs are unknown");
    const RobotSpec from = make_robot_spec(parse_config(*g.config_toml, path + " (embedded config)"));
    if (names.empty()) names = from.input_names;
    const std::string from_topology = controller_layout(from).topology;
    if (from_topology != g.topology)
      throw DataError(path + ": topology " + g.topology + " is not what its configuration gives (" + from_topology + ")");
    ancestor_ = transfer_genome(g.genes, from, names, to);
  } catch (const ConfigError& e) {
    throw DataError(e.what());
  } catch (const std::invalid_argument& e) {
    throw DataError(path + ": cannot start from it: " + e.what());
  }
  std::cerr << "gaitevo: generation 1 descends from " << path << "\n";
}

void EvolveRun::prepare_files() {
  fs::create_directories(fs::path(dir_) / "best");
  fs::create_directories(fs::path(dir_) / "checkpoints");
  // Temporary files of atomic writes that a killed run left behind (we hold the lock, so
  // nobody else is writing here).
  for (const fs::path& sub : {fs::path(dir_), fs::path(dir_) / "best", fs::path(dir_) / "checkpoints"}) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(sub, ec)) {
      const std::string name = e.path().filename().string();
      if (name.size() > 1 && name[0] == '.' && name.find(".tmp.") != std::string::npos) {
        fs::remove(e.path(), ec);
      }
    }
  }
  const std::string run_toml = (fs::path(dir_) / "run.toml").string();
  std::string old_toml;
  try {
    old_toml = read_file(run_toml);
  } catch (const std::exception&) {
  }
  write_file_atomic(run_toml, cfg_toml_);
  // The ancestor, mapped to this run's controller: a fresh start of this folder (a run killed
  // before its first checkpoint, resumed) descends from it again.
  if (ancestor_ && !start_) write_genome_file((fs::path(dir_) / "init.genome").string(), genome_file(*ancestor_, {}, 0));
  if (start_ && old_toml != cfg_toml_) {
    // An extended run (larger ga.generations): the hall of fame carries the new
    // configuration too, as in a run started with that limit.
    for (int g = 1; g <= start_->generation; ++g) {
      const std::string path = (fs::path(dir_) / "best" / best_file_name(g)).string();
      if (!fs::exists(path)) continue;
      GenomeFile gf = read_genome_file(path);
      gf.config_toml = cfg_toml_;
      write_genome_file(path, gf);
    }
  }
  const std::string timing_path = (fs::path(dir_) / "timing.csv").string();
  if (start_) {
    // Bring the folder back to the checkpoint's generation: whatever a killed run wrote
    // after it is rewritten identically when that generation runs again.
    const GaState& st = *start_;
    write_statistics(dir_, cfg_, st);
    write_genome_file((fs::path(dir_) / "champion.genome").string(),
                      genome_file(st.champion.genes, st.champion.result, st.champion.generation));
    std::string old;
    try {
      old = read_file(timing_path);
    } catch (const std::exception&) {
    }
    timing_ = timing_csv_truncate(old, st.generation);
  } else {
    write_file_atomic((fs::path(dir_) / "stats.csv").string(), stats_csv_header());
    timing_ = timing_csv_header();
  }
  write_file_atomic(timing_path, timing_);
}

void EvolveRun::write_generation(const GaState& st, double wall_s, const Evaluator::Usage& usage) {
  const GenerationStats& s = st.history.back();
  const fs::path d(dir_);
  // Hall of fame, champion and statistics first, then the checkpoint: a checkpoint of
  // generation g implies those files of generation g are on disk. timing.csv comes last, as
  // its row records the checkpoint's write time; a resume rewrites it from the checkpoint.
  const TrialResult& best = st.best_judged ? *st.best_judged : st.results[static_cast<std::size_t>(s.best_index)];
  write_genome_file((d / "best" / best_file_name(s.generation)).string(),
                    genome_file(st.population[static_cast<std::size_t>(s.best_index)], best, s.generation));
  write_genome_file((d / "champion.genome").string(),
                    genome_file(st.champion.genes, st.champion.result, st.champion.generation));
  write_statistics(d, cfg_, st);
  const auto t0 = Clock::now();
  Checkpoint ck;
  ck.config_toml = cfg_toml_;
  ck.model_fingerprint = model_fp_;
  ck.topology = topology_;
  ck.gene_count = gene_count_;
  ck.state = st;
  save_checkpoint((d / "checkpoints").string(), ck, cfg_.run.checkpoint_keep);
  const double ck_s = seconds_since(t0);
  timing_ += timing_csv_row(s.generation, wall_s, s.evaluations, ck_s, usage.per_rank, usage.simulated_s, usage.busy_s);
  write_file_atomic((d / "timing.csv").string(), timing_);
}

void EvolveRun::restore_report() const {
  if (!fs::exists(fs::path(dir_) / "report.html")) call_report_hook(dir_);
}

bool EvolveRun::battery_due() const {
  const std::string genome = (fs::path(dir_) / "champion.genome").string();
  if (!cfg_.run.battery || !fs::exists(genome)) return false;
  return !cached_battery_of(genome, cfg_, read_genome_file(genome).genes);
}

int EvolveRun::champion_battery(Evaluator& evaluator) {
  const std::string genome = (fs::path(dir_) / "champion.genome").string();
  std::cerr << "gaitevo: the champion's robustness battery (run.battery)...\n";
  try {
    const nlohmann::ordered_json b = run_battery(evaluator, cfg_, read_genome_file(genome).genes);
    const std::string cache = write_battery_cache(genome, cfg_, b);  // a failure is exit 1: resume runs it again
    std::cerr << "gaitevo: battery: " << b["passed"].get<int>() << " of " << b["conditions"].get<int>()
              << " conditions passed (" << cache << ")\n";
  } catch (const EvaluationInterrupted&) {
    call_report_hook(dir_);  // the finished run's report, without the battery
    std::cerr << "gaitevo: stopped by " << signal_name(stop_signal()) << " during the champion's battery; every "
              << "generation is complete; gaitevo evolve --out " << dir_ << " --resume runs it\n";
    return kExitInterrupted;
  } catch (...) {
    call_report_hook(dir_);
    throw;
  }
  call_report_hook(dir_);
  return kExitOk;
}

int EvolveRun::run(Evaluator& evaluator, const StopPredicate& stop) {
  if (nothing_to_do_) return kExitOk;  // the caller restores a lost report (restore_report)
  prepare_files();
  GeneticAlgorithm ga = start_ ? GeneticAlgorithm(cfg_.ga, gene_count_, *start_, cfg_.randomize)
                               : GeneticAlgorithm(cfg_.ga, gene_count_, cfg_.randomize);
  if (ancestor_ && !start_) ga.set_ancestor(*ancestor_);
  if (cfg_.ga.reflex_gene_start == "configured") ga.set_start_tail(reflex_gene_count(cfg_.controller), 0.5);
  start_.reset();
  const int limit = cfg_.ga.generations;
  const int first = ga.generation();
  const double first_simulated_s = ga.state().simulated_s_total;
  const auto session_start = Clock::now();
  bool reported_last = false;
  auto interrupted = [&] {
    // The checkpoint of the last complete generation is written; refresh the report too.
    if (ga.generation() > 0 && !reported_last) call_report_hook(dir_);
    std::cerr << "gaitevo: stopped by " << signal_name(stop_signal()) << " after generation "
              << ga.generation() << "/" << limit;
    if (ga.generation() > 0) {
      std::cerr << " (checkpoint " << (fs::path(dir_) / "checkpoints" / checkpoint_file_name(ga.generation())).string() << ")";
    }
    std::cerr << "; continue with: gaitevo evolve --out " << dir_ << " --resume\n";
    return kExitInterrupted;
  };
  while (ga.generation() < limit && !budget_spent(cfg_.ga, ga.state().simulated_s_total)) {
    if (stop && stop()) return interrupted();
    const auto t0 = Clock::now();
    try {
      ga.step(evaluator);
    } catch (const EvaluationInterrupted&) {
      return interrupted();
    }
    const double wall = seconds_since(t0);
    const GaState& st = ga.state();
    const GenerationStats& s = st.history.back();
    write_generation(st, wall, evaluator.take_usage());
    // Progress: generation, fitness, speed, throughput, time left.
    const double elapsed = seconds_since(session_start);
    const int done_here = ga.generation() - first;
    double eta = elapsed / done_here * (limit - ga.generation());
    char budget[64] = "";
    if (cfg_.ga.max_simulated_s > 0) {
      const double spent = st.simulated_s_total, here = spent - first_simulated_s;
      if (here > 0) eta = std::min(eta, std::max(0.0, elapsed / here * (cfg_.ga.max_simulated_s - spent)));
      std::snprintf(budget, sizeof budget, "  %.0f/%.0f simulated s", spent, cfg_.ga.max_simulated_s);
    }
    char level[64] = "";
    if (s.randomize_level >= 0)
      std::snprintf(level, sizeof level, "  level %d/%d (elite survived %.0f%%)", s.randomize_level,
                    cfg_.randomize.ramp_generations, 100.0 * s.elite_survival);
    char line[320];
    std::snprintf(line, sizeof line,
                  "gaitevo: generation %d/%d  best %.4f  mean %.4f  best speed %.3f m/s%s%s  %.1f evals/s  eta %s\n",
                  s.generation, limit, s.best_fitness, s.mean_fitness, s.best_speed_mps, level, budget,
                  wall > 0 ? s.evaluations / wall : 0.0, hms(eta).c_str());
    std::cerr << line << std::flush;
    if (st.attempt_start == s.generation + 1 && s.generation < limit)
      std::cerr << "gaitevo: restart: the curriculum stayed below level " << cfg_.ga.restart_level << " for "
                << cfg_.ga.restart_after << " randomised generations; generation " << st.attempt_start
                << " starts again from random genes (ga.restart_after)\n";
    reported_last = false;
    if (cfg_.run.report_every > 0 && s.generation % cfg_.run.report_every == 0) {
      call_report_hook(dir_);
      reported_last = true;
    }
  }
  const Champion& c = ga.state().champion;
  std::cerr << "gaitevo: evolve finished: " << ga.generation() << " generations";
  if (ga.generation() < limit)
    std::cerr << " (of " << limit << "; the budget ga.max_simulated_s = " << format_shortest(cfg_.ga.max_simulated_s)
              << " is spent: " << format_shortest(ga.state().simulated_s_total) << " simulated s)";
  std::cerr << "; champion fitness "
            << format_shortest(c.result.fitness) << " (generation " << c.generation << ") in "
            << (fs::path(dir_) / "champion.genome").string() << "\n";
  if (battery_due()) return champion_battery(evaluator);  // refreshes the report
  if (!reported_last) call_report_hook(dir_);
  return kExitOk;
}

}  // namespace gaitevo
