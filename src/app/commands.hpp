#pragma once
// Each subcommand registers itself on the root CLI11 app. A callback returns its exit
// code through the reference; errors are thrown (errors.hpp) and mapped in main.
#include <CLI/CLI.hpp>

namespace gaitevo { struct Config; }

namespace gaitevo::cli {

// Common options every subcommand that builds a configuration takes.
struct ConfigOptions {
  std::string config_path;                 // --config FILE
  std::vector<std::string> overrides;      // --set section.key=value (repeatable)
  std::string engine;                      // --engine E: trial.engine after the --set overrides
};
void add_config_options(CLI::App& cmd, ConfigOptions& opts);
// The --set overrides, then --engine, applied to cfg.
void apply_overrides(Config& cfg, const ConfigOptions& opts);

void register_eval(CLI::App& app, int& exit_code);     // cmd_eval.cpp
void register_info(CLI::App& app, int& exit_code);     // cmd_info.cpp
void register_config(CLI::App& app, int& exit_code);   // cmd_info.cpp
void register_bench(CLI::App& app, int& exit_code);    // cmd_bench.cpp
void register_evolve(CLI::App& app, int& exit_code);   // cmd_evolve.cpp (master/worker)
void register_report(CLI::App& app, int& exit_code);   // cmd_report.cpp
void register_summary(CLI::App& app, int& exit_code);  // cmd_summary.cpp
void register_robustness(CLI::App& app, int& exit_code);  // cmd_robustness.cpp
void register_preflight(CLI::App& app, int& exit_code);   // cmd_preflight.cpp
void register_courses(CLI::App& app, int& exit_code);     // cmd_courses.cpp
void register_export(CLI::App& app, int& exit_code);      // cmd_export.cpp

// `gaitevo bench --scheduler`: the master/worker loop over the configured population with
// full-length trials; prints one line of JSON. Defined with the master (cmd_evolve.cpp).
}  // namespace gaitevo::cli
namespace gaitevo { struct Config; struct SchedulerBenchOptions; }
namespace gaitevo::cli {
int run_scheduler_bench(const gaitevo::Config& cfg, const gaitevo::SchedulerBenchOptions& options);

}  // namespace gaitevo::cli
