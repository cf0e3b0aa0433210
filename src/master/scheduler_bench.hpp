#pragma once
// `gaitevo bench --scheduler`: the real GA and master/worker loop over the configured
// population (the paper's 100) for a few generations, with full-length trials (fall
// termination off, so the figure measures the scheduler rather than how soon random robots
// fall). Rank 0 prints one line of JSON: ranks, evaluations, evals_per_s, per-rank counts,
// the mean cost of a checkpoint write and the master's resident memory at the end.
#include "config.hpp"
#include "worker.hpp"

namespace gaitevo {

struct SchedulerBenchOptions {
  int generations = 3;
  // A synthetic trial (--synthetic-ms): ranks sleep instead of simulating, to measure the
  // scheduler at more ranks than cores. < 0: real trials.
  double synthetic_ms = -1.0;
  double synthetic_spread = 1.0;  // sigma of the log task time in a random population
  bool local = true;              // false: rank 0's own thread runs no task (--no-local)
};

// The synthetic trial: a genome's task takes ms x f milliseconds (asleep), f = exp(spread x z)
// kept within [1/20, 20], z = (mean of its first 8 genes - 1/2) / sqrt(1/96), about N(0, 1)
// in a random population; and f ends at the trial's horizon, its trial.duration (a
// randomised trial's drawn one) over kSyntheticMedianFallS, as a real trial ends at its
// horizon. Its fitness is f, so selection breeds longer tasks, as a real run breeds genomes
// that fall later, until they reach the horizons; a child's time follows from its parents'
// genes. Deterministic: a function of the genes and the task.
TrialFunction synthetic_trial(double ms, double spread);
// The median trial length of a random population, s: jobs/robust.toml's plain 10-s trial
// (balance reflex on) on 60 random genomes: median 1.5 s, mean 2.17 s, 90th percentile 4.41 s,
// one of 60 up for the whole 10 s (docs/SCALING.md). ms is this median.
inline constexpr double kSyntheticMedianFallS = 1.5;

// Decides the role itself (MPI when started by mpirun, in-process otherwise); every rank
// calls it. Returns the exit code.
int scheduler_bench(const Config& cfg, const SchedulerBenchOptions& options);

}  // namespace gaitevo
