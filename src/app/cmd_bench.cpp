// gaitevo bench: the controller's cost over the physics floor, and (--scheduler) the
// master/worker loop's throughput.
#include <algorithm>
#include <chrono>
#include <iostream>

#include "scheduler_bench.hpp"
#include "cli_common.hpp"
#include "controller.hpp"
#include "errors.hpp"
#include "genome.hpp"
#include "robot.hpp"

namespace gaitevo::cli {
namespace {

struct BenchOptions {
  ConfigOptions config;
  int trials = 8;
  int rounds = 5;
  bool scheduler = false;
  int generations = 3;
  double synthetic_ms = -1.0;
  double synthetic_spread = 1.0;
  bool no_local = false;
};

int trial_bench(const BenchOptions& o) {
  Config cfg = build_config(o.config);
  cfg.trial.stop_on_fall = false;  // full-length trials: the figure is the cost per step
  const RobotSpec spec = make_robot_spec(cfg);
  const int genes = controller_layout(spec).gene_count;
  std::vector<Genes> genomes;
  std::vector<std::vector<std::vector<double>>> commands;
  bool identical = true;
  long steps = 0;
  // 1 - Record every motor command, and check that replaying them gives the same bits.
  for (int i = 0; i < o.trials; ++i) {
    genomes.push_back(random_genes(genes, std::uint64_t(1000 + i)));
    TrialRecording rec;
    rec.want_commands = true;
    std::uint64_t h_ctrl = 0, h_floor = 0;
    const TrialResult r = run_trial(spec, genomes.back(), cfg, &rec, {}, &h_ctrl);
    TrialOptions replay;
    replay.replay_commands = &rec.commands;
    const TrialResult f = run_trial(spec, {}, cfg, nullptr, replay, &h_floor);
    identical &= h_ctrl == h_floor && r.steps == f.steps;
    steps += r.steps;
    commands.push_back(std::move(rec.commands));
  }
  if (!identical) std::cerr << "gaitevo bench: replayed physics differs from the controlled trials\n";
  // 2 - Timed rounds, controller and floor interleaved trial by trial.
  using clock = std::chrono::steady_clock;
  std::vector<double> ctrl_rate, floor_rate, ratio;
  for (int round = 0; round < o.rounds; ++round) {
    double t_ctrl = 0, t_floor = 0;
    for (int i = 0; i < o.trials; ++i) {
      TrialOptions replay;
      replay.replay_commands = &commands[std::size_t(i)];
      auto run_ctrl = [&] {
        auto t0 = clock::now();
        run_trial(spec, genomes[std::size_t(i)], cfg);
        t_ctrl += std::chrono::duration<double>(clock::now() - t0).count();
      };
      auto run_floor = [&] {
        auto t0 = clock::now();
        run_trial(spec, {}, cfg, nullptr, replay);
        t_floor += std::chrono::duration<double>(clock::now() - t0).count();
      };
      if ((round + i) % 2) {
        run_ctrl();
        run_floor();
      } else {
        run_floor();
        run_ctrl();
      }
    }
    ctrl_rate.push_back(o.trials / t_ctrl);
    floor_rate.push_back(o.trials / t_floor);
    ratio.push_back(t_floor / t_ctrl);
  }
  nlohmann::ordered_json j;
  j["trials"] = o.trials;
  j["rounds"] = o.rounds;
  j["trials_per_s"] = median(ctrl_rate);
  j["floor_trials_per_s"] = median(floor_rate);
  j["ratio"] = median(ratio);
  j["dt"] = cfg.trial.dt;
  j["control_dt"] = cfg.trial.control_dt;
  j["steps_per_trial"] = double(steps) / o.trials;
  j["sim_s_per_wall_s"] = median(ctrl_rate) * cfg.trial.duration;
  j["bit_identical"] = identical;
  std::cout << j.dump() << std::endl;
  return identical ? kExitOk : kExitFailure;
}

}  // namespace

void register_bench(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Benchmarks: controller cost over the physics floor, or --scheduler throughput");
  add_config_options(*cmd, o->config);
  cmd->add_option("--trials", o->trials, "random genomes per round")->check(CLI::Range(1, 100000));
  cmd->add_option("--rounds", o->rounds, "timed rounds; the medians are reported")->check(CLI::Range(1, 1000));
  cmd->add_flag("--scheduler", o->scheduler, "benchmark the MPI master/worker loop (run under mpirun)");
  cmd->add_option("--generations", o->generations, "generations for --scheduler")->check(CLI::Range(1, 100000));
  cmd->add_option("--synthetic-ms", o->synthetic_ms,
                  "--scheduler: ranks sleep instead of simulating, a task's median time in ms (0: the master's ceiling)")
      ->check(CLI::Range(0.0, 60000.0));
  cmd->add_option("--synthetic-spread", o->synthetic_spread,
                  "--synthetic-ms: sigma of the log task time in a random population (docs/SCALING.md)")
      ->check(CLI::Range(0.0, 3.0));
  cmd->add_flag("--no-local", o->no_local, "--scheduler: rank 0 only dispatches, its own thread runs no task");
  cmd->callback([o, &exit_code] {
    SchedulerBenchOptions so;
    so.generations = o->generations;
    so.synthetic_ms = o->synthetic_ms;
    so.synthetic_spread = o->synthetic_spread;
    so.local = !o->no_local;
    exit_code = o->scheduler ? run_scheduler_bench(build_config(o->config), so) : trial_bench(*o);
  });
}

}  // namespace gaitevo::cli
