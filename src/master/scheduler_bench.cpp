#include "scheduler_bench.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <sys/resource.h>
#include <unistd.h>

#include "checkpoint.hpp"
#include "controller.hpp"
#include "errors.hpp"
#include "fsutil.hpp"
#include "ga.hpp"
#include "mpi_session.hpp"
#include "protocol.hpp"
#include "robot.hpp"
#include "scheduler.hpp"
#include "signals.hpp"
#include "worker.hpp"

namespace gaitevo {
namespace {

using Clock = std::chrono::steady_clock;

// A field of /proc/self/status in kB (VmRSS, VmHWM); -1 when unknown.
long proc_status_kb(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field + ":", 0) == 0) return std::atol(line.c_str() + field.size() + 1);
  }
  return -1;
}

// CPU seconds (user + system) of this process so far, every thread included.
double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

nlohmann::ordered_json bench_master(const Config& base, int generations, Evaluator& evaluator) {
  Config cfg = base;
  cfg.trial.stop_on_fall = false;
  const ControllerLayout layout = controller_layout(make_robot_spec(cfg));
  GeneticAlgorithm ga(cfg.ga, layout.gene_count, cfg.randomize);
  // Checkpoints go to a scratch folder that is removed afterwards.
  char tmpl[] = "/tmp/gaitevo-bench-XXXXXX";
  const char* scratch = ::mkdtemp(tmpl);
  if (!scratch) throw std::runtime_error("cannot create a scratch folder in /tmp");
  double eval_s = 0.0;
  double ckpt_s = 0.0;
  std::size_t ckpt_bytes = 0;
  long evaluations = 0;
  std::vector<long> per_rank(static_cast<std::size_t>(evaluator.ranks()), 0);
  const std::string cfg_toml = to_toml(cfg);
  for (int g = 0; g < generations; ++g) {
    const auto t0 = Clock::now();
    const GenerationStats& s = ga.step(evaluator);
    eval_s += std::chrono::duration<double>(Clock::now() - t0).count();
    evaluations += s.evaluations;
    const auto counts = evaluator.take_usage().per_rank;
    for (std::size_t r = 0; r < counts.size() && r < per_rank.size(); ++r) per_rank[r] += counts[r];
    Checkpoint ck;
    ck.config_toml = cfg_toml;
    ck.model_fingerprint = model_fingerprint(cfg);
    ck.topology = layout.topology;
    ck.gene_count = layout.gene_count;
    ck.state = ga.state();
    const auto t1 = Clock::now();
    save_checkpoint(scratch, ck, 1);
    ckpt_s += std::chrono::duration<double>(Clock::now() - t1).count();
    ckpt_bytes = encode_checkpoint(ck).size();
  }
  std::error_code ec;
  std::filesystem::remove_all(scratch, ec);
  nlohmann::ordered_json j;
  j["bench"] = "scheduler";
  j["ranks"] = evaluator.ranks();
  j["population"] = cfg.ga.population;
  j["generations"] = generations;
  j["trial_duration_s"] = cfg.trial.duration;
  j["evaluations"] = evaluations;
  j["wall_s"] = eval_s;
  j["evals_per_s"] = eval_s > 0 ? evaluations / eval_s : 0.0;
  j["per_rank"] = per_rank;
  j["checkpoint_write_ms"] = generations > 0 ? 1000.0 * ckpt_s / generations : 0.0;
  j["checkpoint_bytes"] = ckpt_bytes;
  j["master_rss_kb"] = proc_status_kb("VmRSS");
  j["master_hwm_kb"] = proc_status_kb("VmHWM");
  j["best_fitness"] = ga.state().champion.result.fitness;
  return j;
}

}  // namespace

int scheduler_bench(const Config& base, int generations) {
  Config cfg = base;
  cfg.trial.stop_on_fall = false;
  if (!mpi::launched_by_mpi()) {
    InProcessEvaluator ev(cfg);
    nlohmann::ordered_json j = bench_master(cfg, generations, ev);
    j["cpu_s_per_rank"] = std::vector<double>{cpu_seconds()};
    std::cout << j.dump() << std::endl;
    return kExitOk;
  }
  mpi::Session session;
  const int tag = static_cast<int>(mpi::Tag::Usage);
  if (session.rank() != 0) {
    try {
      double wait_s = 0.0;
      run_worker(session.comm(), {}, &wait_s);
      double usage[2] = {cpu_seconds(), wait_s};
      MPI_Send(usage, 2, MPI_DOUBLE, mpi::kMasterRank, tag, session.comm());
      return kExitOk;
    } catch (const std::exception& e) {
      std::cerr << "gaitevo: worker rank " << session.rank() << ": " << e.what() << "\n";
      session.abort(kExitFailure);
    }
  }
  ignore_forwarded_signals();
  nlohmann::ordered_json j;
  try {
    MpiEvaluator ev(session.comm(), cfg);
    j = bench_master(cfg, generations, ev);
  } catch (...) {
    stop_workers(session.comm());
    throw;
  }
  stop_workers(session.comm());
  // Where the time went: CPU seconds of every rank (rank 0: both threads) and the seconds
  // each worker waited for a genome. Under CPU contention from other processes the
  // throughput drops while the wait stays small: the scheduler is not the bottleneck.
  std::vector<double> cpu{cpu_seconds()};
  std::vector<double> wait;
  for (int w = 1; w < session.size(); ++w) {
    double usage[2] = {0, 0};
    MPI_Recv(usage, 2, MPI_DOUBLE, w, tag, session.comm(), MPI_STATUS_IGNORE);
    cpu.push_back(usage[0]);
    wait.push_back(usage[1]);
  }
  j["cpu_s_per_rank"] = cpu;
  j["worker_wait_s"] = wait;
  std::cout << j.dump() << std::endl;
  return kExitOk;
}

}  // namespace gaitevo
