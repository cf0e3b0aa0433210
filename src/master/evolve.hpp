#pragma once
// `gaitevo evolve` on rank 0: the run folder, resume decisions, the generation loop and its
// outputs (docs/EVOLVE.md). Transport-free: the evaluator brings the trials.
#include <memory>
#include <optional>
#include <string>

#include "checkpoint.hpp"
#include "evaluator.hpp"
#include "ga.hpp"
#include "run_folder.hpp"

namespace gaitevo {

struct EvolveRequest {
  std::string out_dir;              // --out DIR
  bool resume = false;              // --resume
  Config config;                    // defaults, --config, --set, then the flags below; validated
  bool config_given = false;        // any of --config, --set, --population, --seed was given
  std::optional<int> generations;   // --generations N (already applied to `config`)
  std::optional<double> max_simulated_s;  // --max-simulated-s S (already applied to `config`)
  std::string init_genome;          // --init-genome FILE: the first generation descends from it
};

class EvolveRun {
 public:
  // Looks at DIR and decides: a fresh run, a resumed one, or nothing to do (a finished run
  // resumed without a larger --generations or --max-simulated-s). Takes DIR's lock. Refusals throw ConfigError
  // (exit 2) or DataError (exit 3) before anything in DIR is written.
  explicit EvolveRun(const EvolveRequest& request);
  ~EvolveRun();

  const Config& config() const { return cfg_; }
  bool nothing_to_do() const { return nothing_to_do_; }
  // A finished run whose report.html was lost (a failed or killed write at its end): writes
  // it again. `evolve --resume` of a finished run calls it.
  void restore_report() const;
  // With run.battery: whether the champion's robustness battery is not yet cached beside it
  // (DIR/champion.robustness.json); then champion_battery runs it on the evaluator's ranks,
  // caches it and refreshes the report. kExitInterrupted when `stop` asked in the middle (the
  // generations are complete; `evolve --resume` of the finished run runs it again).
  bool battery_due() const;
  int champion_battery(Evaluator& evaluator);
  int start_generation() const { return start_ ? start_->generation : 0; }

  // Writes run.toml, then runs generations up to ga.generations, or until the trials' simulated
  // time reaches ga.max_simulated_s, writing every output after each. Returns kExitOk when
  // the limit or the budget is reached, kExitInterrupted when `stop` asked
  // (the newest checkpoint then holds the last complete generation).
  int run(Evaluator& evaluator, const StopPredicate& stop);

 private:
  void prepare_files();
  // --init-genome FILE (fresh runs only), or the init.genome a fresh run left in DIR.
  void find_ancestor(const EvolveRequest& req);
  void write_generation(const GaState& st, double wall_s, const Evaluator::Usage& usage);
  GenomeFile genome_file(const Genes& genes, const TrialResult& r, int generation) const;

  std::string dir_;
  Config cfg_;
  std::string cfg_toml_;
  int gene_count_ = 0;
  std::string topology_;
  std::vector<std::string> inputs_;  // the network's input names, recorded in genome files
  std::string model_fp_;
  std::optional<GaState> start_;
  std::optional<Genes> ancestor_;   // a fresh run's first generation descends from it (init.genome)
  bool nothing_to_do_ = false;
  std::string timing_;  // timing.csv text
  std::unique_ptr<RunLock> lock_;
};

}  // namespace gaitevo
