#include "scheduler_bench.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>
#include <sys/resource.h>
#include <unistd.h>

#include "conditions.hpp"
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

// CPU seconds of the calling thread (the master's main thread: dispatch, breeding).
double thread_cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_THREAD, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

nlohmann::ordered_json bench_master(const Config& base, int generations, Evaluator& evaluator) {
  Config cfg = base;
  cfg.trial.stop_on_fall = false;
  cfg.ga.generations = generations;  // the last step evaluates no generation beyond (overlap_validation)
  cfg.ga.max_simulated_s = 0.0;      // a budget would cut the lookahead being measured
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
  double master_cpu_s = 0.0;
  for (int g = 0; g < generations; ++g) {
    const auto t0 = Clock::now();
    const double c0 = thread_cpu_seconds();
    const GenerationStats& s = ga.step(evaluator);
    master_cpu_s += thread_cpu_seconds() - c0;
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
  j["master_cpu_s"] = master_cpu_s;  // the main thread's, during the generations
  j["dispatch_overhead_us"] = evaluations > 0 ? 1e6 * master_cpu_s / double(evaluations) : 0.0;
  return j;
}

void add_synthetic(nlohmann::ordered_json& j, const SchedulerBenchOptions& o) {
  j["synthetic_ms"] = o.synthetic_ms >= 0 ? nlohmann::ordered_json(o.synthetic_ms) : nlohmann::ordered_json(nullptr);
  j["synthetic_spread"] = o.synthetic_ms >= 0 ? nlohmann::ordered_json(o.synthetic_spread) : nlohmann::ordered_json(nullptr);
}

}  // namespace

TrialFunction synthetic_trial(double ms, double spread) {
  return [ms, spread](const Config& cfg, const TaskSpec& task, std::span<const double> genes) {
    const std::size_t k = std::min<std::size_t>(8, genes.size());
    double mean = 0.0;
    for (std::size_t i = 0; i < k; ++i) mean += genes[i];
    mean = k > 0 ? mean / double(k) : 0.5;
    const double z = (mean - 0.5) / std::sqrt(1.0 / (12.0 * double(std::max<std::size_t>(k, 1))));
    // How long the genome stays up, in units of a random genome's median fall, ends at the
    // trial's own horizon (its trial.duration: drawn per trial in randomised generations).
    const double horizon = task_config(cfg, task).trial.duration / kSyntheticMedianFallS;
    const double factor = std::min(std::clamp(std::exp(spread * z), 1.0 / 20.0, 20.0), horizon);
    if (ms > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(ms * factor));
    TrialResult r;
    r.fitness = factor;
    r.distance_m = factor;
    r.time_s = kSyntheticMedianFallS * factor;  // the simulated time it stands for
    r.fell = factor < horizon;
    return r;
  };
}

int scheduler_bench(const Config& base, const SchedulerBenchOptions& o) {
  Config cfg = base;
  cfg.trial.stop_on_fall = false;
  const int generations = o.generations;
  const TrialFunction trial = o.synthetic_ms >= 0 ? synthetic_trial(o.synthetic_ms, o.synthetic_spread) : TrialFunction{};
  if (!mpi::launched_by_mpi()) {
    InProcessEvaluator ev(cfg, {}, trial);
    nlohmann::ordered_json j = bench_master(cfg, generations, ev);
    add_synthetic(j, o);
    j["cpu_s_per_rank"] = std::vector<double>{cpu_seconds()};
    std::cout << j.dump() << std::endl;
    return kExitOk;
  }
  mpi::Session session;
  const int tag = static_cast<int>(mpi::Tag::Usage);
  if (session.rank() != 0) {
    try {
      double wait_s = 0.0, busy_s = 0.0;
      run_worker(session.comm(), trial, &wait_s, &busy_s);
      double usage[3] = {cpu_seconds(), wait_s, busy_s};
      MPI_Send(usage, 3, MPI_DOUBLE, mpi::kMasterRank, tag, session.comm());
      return kExitOk;
    } catch (const std::exception& e) {
      std::cerr << "gaitevo: worker rank " << session.rank() << ": " << e.what() << "\n";
      session.abort(kExitFailure);
    }
  }
  ignore_forwarded_signals();
  nlohmann::ordered_json j;
  double local_busy_s = 0.0;
  long local_trials = 0;
  try {
    MpiEvaluator ev(session.comm(), cfg, {}, trial, o.local);
    j = bench_master(cfg, generations, ev);
    local_busy_s = ev.local_busy_s();
    local_trials = ev.local_trials();
  } catch (...) {
    stop_workers(session.comm());
    throw;
  }
  stop_workers(session.comm());
  add_synthetic(j, o);
  // Where the time went: CPU seconds of every rank (rank 0: both threads) and the seconds
  // each worker waited for a genome. Under CPU contention from other processes the
  // throughput drops while the wait stays small: the scheduler is not the bottleneck.
  std::vector<double> cpu{cpu_seconds()};
  std::vector<double> wait;
  double busy = local_busy_s;
  for (int w = 1; w < session.size(); ++w) {
    double usage[3] = {0, 0, 0};
    MPI_Recv(usage, 3, MPI_DOUBLE, w, tag, session.comm(), MPI_STATUS_IGNORE);
    cpu.push_back(usage[0]);
    wait.push_back(usage[1]);
    busy += usage[2];
  }
  j["cpu_s_per_rank"] = cpu;
  j["worker_wait_s"] = wait;
  // Busy time of every evaluating thread (rank 0's included) over their number x the wall
  // time of the generations (breeding and the validation set inside, checkpoint writes
  // outside); remote tasks per second.
  const double wall = j["wall_s"].get<double>();
  const int threads = session.size() - (o.local || session.size() < 2 ? 0 : 1);
  j["local_trials"] = o.local;
  j["utilisation"] = wall > 0 ? busy / (double(threads) * wall) : 0.0;
  j["tasks_per_s"] = wall > 0 ? double(j["evaluations"].get<long>() - local_trials) / wall : 0.0;
  std::cout << j.dump() << std::endl;
  return kExitOk;
}

}  // namespace gaitevo
