// gaitevo evolve: the GA on rank 0, workers on the other ranks (or everything in-process
// without mpirun). Only the role is decided here; src/master and src/worker do the work.
#include <cmath>
#include <csignal>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "config.hpp"
#include "errors.hpp"
#include "evaluator.hpp"
#include "evolve.hpp"
#include "failpoint.hpp"
#include "mpi_session.hpp"
#include "scheduler.hpp"
#include "scheduler_bench.hpp"
#include "signals.hpp"
#include "worker.hpp"

namespace gaitevo::cli {
namespace {

struct EvolveOptions {
  ConfigOptions config;
  std::string out;
  std::optional<int> generations;
  std::optional<double> max_simulated_s;
  std::optional<int> population;
  std::optional<std::uint64_t> seed;
  bool resume = false;
  int expect_ranks = 0;  // 0: any world size
  std::string status_file;  // rank 0 writes its exit code here as it ends ("" = none)
  std::string init_genome;  // --init-genome FILE
};

// Rank 0's exit code, written to --status-file as the run ends: srun reports the highest
// code over all ranks (143 when it terminates a hung rank after rank 0's exit 76), so the
// job script reads rank 0's own code from this file.
void write_status(const std::string& path, int code) {
  if (path.empty() || mpi::launched_rank() != 0) return;
  std::ofstream f(path, std::ios::trunc);
  f << code << "\n";
}

// Defaults, the --config file, every --set, then --generations/--max-simulated-s/--population/--seed; checked.
EvolveRequest make_request(const EvolveOptions& o) {
  EvolveRequest req;
  req.out_dir = o.out;
  req.resume = o.resume;
  req.generations = o.generations;
  req.max_simulated_s = o.max_simulated_s;
  req.init_genome = o.init_genome;
  req.config_given = !o.config.config_path.empty() || !o.config.overrides.empty() || !o.config.engine.empty() ||
                     o.population.has_value() || o.seed.has_value();
  Config cfg = o.config.config_path.empty() ? Config{} : load_config(o.config.config_path);
  apply_overrides(cfg, o.config);
  if (o.generations) cfg.ga.generations = *o.generations;
  if (o.max_simulated_s) cfg.ga.max_simulated_s = *o.max_simulated_s;
  if (o.population) cfg.ga.population = *o.population;
  if (o.seed) cfg.ga.seed = *o.seed;
  validate(cfg);
  req.config = cfg;
  return req;
}

// A worker's trials; with GAITEVO_FAILPOINT=result.send.nan[:N] its N-th result carries a
// NaN fitness, which the master must refuse (docs/RELIABILITY.md).
TrialFunction worker_trial() {
  return [](const Config& cfg, const TaskSpec& task, std::span<const double> genes) {
    TrialResult r = run_task(cfg, task, genes);
    if (failpoint("result", "send") == FailAction::Nan) r.fitness = std::nan("");
    return r;
  };
}

int evolve_in_process(const EvolveOptions& o) {
  mpi::check_world_size(1, o.expect_ranks);  // before the run folder is touched
  install_stop_handlers(true);
  EvolveRun run(make_request(o));
  InProcessEvaluator evaluator(run.config(), &stop_requested);
  if (run.nothing_to_do()) {
    // A finished run: its battery if a stop cut it short (run.battery), else a lost report.
    if (run.battery_due()) return run.champion_battery(evaluator);
    run.restore_report();
    return kExitOk;
  }
  return run.run(evaluator, &stop_requested);
}

int evolve_mpi(const EvolveOptions& o) {
  // A Slurm warning (USR1) that arrives during start-up must not kill a rank: ignore the
  // stop signals until each role installs its own handling.
  std::signal(SIGUSR1, SIG_IGN);
  std::signal(SIGUSR2, SIG_IGN);
  mpi::Session session;
  mpi::check_world_size(session.size(), o.expect_ranks);  // every rank alike, before any file
  if (session.rank() != 0) {
    try {
      return finish_worker(session, run_worker(session.comm(), worker_trial()));
    } catch (const std::exception& e) {
      // Never MPI_Finalize here: the master would wait for this rank forever.
      std::cerr << "gaitevo: worker rank " << session.rank() << " failed: " << e.what() << "\n";
      session.abort(kExitFailure);
    }
  }
  // SIGTERM and SIGINT make mpirun kill every rank within a second; SIGUSR1 is the
  // graceful stop it forwards.
  install_stop_handlers(false);
  int hung = 0;
  std::vector<char> hung_mask;
  try {
    int code = kExitOk;
    {
      EvolveRun run(make_request(o));
      if (!run.nothing_to_do() || run.battery_due()) {
        MpiEvaluator evaluator(session.comm(), run.config(), &stop_requested);
        try {
          code = run.nothing_to_do() ? run.champion_battery(evaluator) : run.run(evaluator, &stop_requested);
        } catch (...) {
          hung = evaluator.hung_ranks();
          hung_mask = evaluator.hung_mask();
          throw;
        }
        hung = evaluator.hung_ranks();
        hung_mask = evaluator.hung_mask();
      } else {
        run.restore_report();
      }
    }
    // A hung rank never reaches MPI_Finalize, which would wait for it: the files are final,
    // so the job ends here, every answering rank with the same code, none in MPI_Finalize
    // (mpirun kills the hung ones; docs/EVOLVE.md, "Hung workers"). The status is written
    // before the workers go: mpirun may then kill rank 0 before it exits. An interrupted run
    // keeps 75 (resumable, requeued); a finished one gets 76 (not requeued onto the same node).
    if (hung > 0) {
      const int end = code == kExitInterrupted ? kExitInterrupted : kExitHungRank;
      std::cerr << "gaitevo: warning: " << hung << " worker rank(s) stopped answering during the run; the run's "
                << "files are complete; ending the job without MPI_Finalize, exit " << end << "\n";
      write_status(o.status_file, end);
      release_workers(session.comm(), hung_mask, end);
      session.leave(end);
    }
    stop_workers(session.comm(), hung_mask);
    return code;
  } catch (...) {
    // Refusals and errors: release the workers so that every rank ends, then report.
    if (hung == 0) {
      stop_workers(session.comm(), hung_mask);
      throw;
    }
    try {
      throw;
    } catch (const std::exception& e) {
      std::cerr << "gaitevo: " << e.what() << "\n";
    } catch (...) {
    }
    write_status(o.status_file, kExitFailure);
    release_workers(session.comm(), hung_mask, kExitFailure);
    session.leave(kExitFailure);  // MPI_Finalize would wait for the hung rank
  }
}

}  // namespace

void register_evolve(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<EvolveOptions>();
  CLI::App* cmd = app.add_subcommand(
      "evolve", "Evolve a gait: the GA on rank 0, trials on every rank (mpirun -np K), or in-process");
  add_config_options(*cmd, o->config);
  cmd->add_option("--out", o->out, "run folder (created; see docs/EVOLVE.md)")->required();
  cmd->add_option("--generations", o->generations, "generation limit (ga.generations)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--max-simulated-s", o->max_simulated_s,
                  "budget, simulated s: end after the generation whose trials reach it (ga.max_simulated_s; 0: none)")
      ->check(CLI::Range(0.0, 1e12));
  cmd->add_option("--population", o->population, "genomes per generation (ga.population)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--seed", o->seed, "seed of every random stream (ga.seed)")
      ->check(CLI::Range(0.0, 9.2e18));  // ga.seed's range; CLI11 would wrap -1 to 2^64 - 1
  cmd->add_flag("--resume", o->resume,
                "continue the run in --out from its newest valid checkpoint (a fresh start when "
                "there is none yet)");
  cmd->add_option("--expect-ranks", o->expect_ranks,
                  "refuse to start (exit 2) unless the MPI world has exactly this many ranks (jobs/evolve.sbatch "
                  "passes the job's task count)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--init-genome", o->init_genome,
                  "start from this genome: generation 1 is it and mutated copies (inputs mapped by name; docs/EVOLVE.md)");
  cmd->add_option("--status-file", o->status_file,
                  "rank 0 writes its exit code to this file as it ends (the job script reads it: srun "
                  "reports the highest code over all ranks)");
  cmd->callback([o, &exit_code] {
    try {
      exit_code = mpi::launched_by_mpi() ? evolve_mpi(*o) : evolve_in_process(*o);
    } catch (...) {
      write_status(o->status_file, exit_code_for(std::current_exception()));
      throw;
    }
    write_status(o->status_file, exit_code);
  });
}

int run_scheduler_bench(const Config& cfg, const SchedulerBenchOptions& options) {
  return scheduler_bench(cfg, options);
}

}  // namespace gaitevo::cli
