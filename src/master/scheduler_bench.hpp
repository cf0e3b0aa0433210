#pragma once
// `gaitevo bench --scheduler`: the real GA and master/worker loop over the configured
// population (the paper's 100) for a few generations, with full-length trials (fall
// termination off, so the figure measures the scheduler rather than how soon random robots
// fall). Rank 0 prints one line of JSON: ranks, evaluations, evals_per_s, per-rank counts,
// the mean cost of a checkpoint write and the master's resident memory at the end.
#include "config.hpp"

namespace gaitevo {

// Decides the role itself (MPI when started by mpirun, in-process otherwise); every rank
// calls it. Returns the exit code.
int scheduler_bench(const Config& cfg, int generations);

}  // namespace gaitevo
