// gaitevo robustness: the robustness battery of one genome (battery.hpp), on every rank under
// mpirun; a table, or one JSON object with --json. Cached beside the genome file.
#include <iostream>

#include "cli_common.hpp"
#include "controller.hpp"
#include "errors.hpp"
#include "evaluator.hpp"
#include "genome.hpp"
#include "mpi_session.hpp"
#include "robot.hpp"
#include "robustness.hpp"
#include "scheduler.hpp"
#include "worker.hpp"

namespace gaitevo::cli {
namespace {

struct RobustnessOptions {
  ConfigOptions config;
  std::string genome_path;
  bool json = false;
  bool no_cache = false;
};

// Whether `cfg` is, for the battery, the configuration the genome file carries (the engine
// aside: each engine has its own cache file). The cache beside a genome holds that battery
// only, so a run under --config or --set (a 40 N s push, another friction) neither reads nor
// replaces it.
// A genome without one is evaluated from the defaults (genome_and_config), so those are its own.
bool own_configuration(const GenomeFile& genome, const Config& cfg) {
  Config own;
  try {
    if (genome.config_toml) own = parse_config(*genome.config_toml, "the genome's embedded configuration");
  } catch (const ConfigError&) {
    return false;  // under --config: the file's own cannot be read, so this is not it
  }
  own.trial.engine = cfg.trial.engine;
  return battery_key(own, genome.genes, cfg.trial.engine) == battery_key(cfg, genome.genes, cfg.trial.engine);
}

int report(const RobustnessOptions& o, Evaluator& evaluator, const GenomeFile& genome, const Config& cfg) {
  bool from_cache = false;
  nlohmann::ordered_json b;
  const std::string cache = battery_cache_path(o.genome_path, cfg.trial.engine);
  if (o.no_cache) {
    b = run_battery(evaluator, cfg, genome.genes);
  } else if (!own_configuration(genome, cfg)) {
    b = run_battery(evaluator, cfg, genome.genes);
    std::cerr << "gaitevo robustness: not cached: --config or --set changed the configuration the genome carries ("
              << cache << " holds the battery under its own)\n";
  } else {
    b = cached_battery(evaluator, cfg, genome.genes, o.genome_path, &from_cache);
  }
  if (from_cache) std::cerr << "gaitevo robustness: from the cache " << cache << "\n";
  if (o.json) std::cout << b.dump() << std::endl;
  else std::cout << battery_table(b);
  return kExitOk;
}

int run_robustness(const RobustnessOptions& o) {
  if (!mpi::launched_by_mpi()) {
    const auto [genome, cfg] = genome_and_config(o.genome_path, o.config);
    InProcessEvaluator evaluator(cfg);
    return report(o, evaluator, genome, cfg);
  }
  mpi::Session session;
  if (session.rank() != 0) {
    try {
      return finish_worker(session, run_worker(session.comm()));
    } catch (const std::exception& e) {
      std::cerr << "gaitevo: worker rank " << session.rank() << " failed: " << e.what() << "\n";
      session.abort(kExitFailure);
    }
  }
  try {
    int code = kExitOk;
    {
      const auto [genome, cfg] = genome_and_config(o.genome_path, o.config);
      MpiEvaluator evaluator(session.comm(), cfg);
      code = report(o, evaluator, genome, cfg);
    }
    stop_workers(session.comm());
    return code;
  } catch (...) {
    stop_workers(session.comm());
    throw;
  }
}

}  // namespace

void register_robustness(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<RobustnessOptions>();
  CLI::App* cmd = app.add_subcommand("robustness",
                                     "Run the robustness battery of one genome (docs/ROBUSTNESS.md); a table or --json");
  cmd->add_option("--genome", o->genome_path, "genome file (its embedded configuration unless --config)")->required();
  add_config_options(*cmd, o->config);
  cmd->add_flag("--json", o->json, "print one JSON object instead of the table");
  cmd->add_flag("--no-cache", o->no_cache, "run the battery even when FILE.robustness.json matches");
  cmd->callback([o, &exit_code] { exit_code = run_robustness(*o); });
}

}  // namespace gaitevo::cli
