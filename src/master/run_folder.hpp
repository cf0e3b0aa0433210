#pragma once
// The run folder OUT of `gaitevo evolve` (docs/EVOLVE.md, "Run folder"): its lock, and the
// text of its deterministic files.
#include <string>
#include <vector>

#include "ga.hpp"

namespace gaitevo {

// An exclusive lock on OUT/evolve.lock (a POSIX record lock, released by the kernel when
// the process ends, kill -9 included). The file itself is left in place.
class RunLock {
 public:
  // Throws ConfigError when the folder is not writable or another process holds the lock
  // (naming its pid).
  explicit RunLock(const std::string& dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  std::string key_;  // canonical folder path
  int fd_ = -1;
};

inline constexpr const char* kLockFile = "evolve.lock";

// True when dir holds files of an evolve run (run.toml, stats.csv, champion.genome,
// checkpoints/ or best/).
bool holds_run(const std::string& dir);

// stats.csv: a header and one row per generation; doubles as %.17g, no timing, no hosts.
std::string stats_csv_header();
// curriculum.csv of a randomised run: each randomised generation's level (range_scale = level /
// randomize.ramp_generations; under the "generation" schedule the ramp's step) and the share
// of the elite's training trials survived (docs/MODEL.md, "Randomised trials").
// restarts (restarts_on: ga.restart_after > 0 under the adaptive schedule): a fourth column,
// each generation's attempt_start.
std::string curriculum_csv(const std::vector<GenerationStats>& history, bool restarts = false);
std::string stats_csv_row(const GenerationStats& s);
std::string stats_csv(const std::vector<GenerationStats>& history);

// timing.csv (informational, not compared between runs).
std::string timing_csv_header();
// per_rank_busy_s: each rank's wall seconds in trials (Evaluator::Usage::busy_s); a rank's
// idle time in the generation is wall_s minus it.
std::string timing_csv_row(int generation, double wall_s, int evaluations, double checkpoint_s,
                           const std::vector<long>& per_rank, double simulated_s,
                           const std::vector<double>& busy_s);
// Keeps the header and the rows of generations <= last of an existing timing.csv text.
std::string timing_csv_truncate(const std::string& text, int last);

// best/gen-NNNN.genome
std::string best_file_name(int generation);

}  // namespace gaitevo
