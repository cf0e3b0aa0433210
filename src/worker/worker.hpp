#pragma once
// The worker rank's loop: receive a configuration, then tasks (a genome and its trial
// condition); run each trial; send the
// result back; leave on Tag::Stop. It knows nothing of the GA.
#include <functional>
#include <span>

#include <mpi.h>

#include "conditions.hpp"
#include "config.hpp"
#include "mpi_session.hpp"
#include "trial.hpp"

namespace gaitevo {

// What a rank does with one task (conditions.hpp).
using TrialFunction = TaskFunction;

// How a worker's loop ended: `finalize` false when the master ends the job without
// MPI_Finalize (a rank is hung, whose fence would never complete): the rank then exits with
// `code` at once (mpi::Session::leave), the code the master exits with.
struct WorkerEnd {
  int code = 0;
  bool finalize = true;
};

// Runs until the master sends Tag::Stop, then returns how to end. SIGUSR1 and SIGUSR2 (which
// OpenMPI's mpirun forwards to every rank) are ignored here: the master decides when the
// run stops and tells the worker. Throws std::runtime_error on a protocol violation.
// `wait_s`, when given, receives the wall seconds spent waiting for the master's messages;
// `busy_s` the wall seconds spent in trials.
WorkerEnd run_worker(MPI_Comm comm, const TrialFunction& trial = {}, double* wait_s = nullptr, double* busy_s = nullptr);

// Ends a worker as its loop ended: at once with end.code when the master ends the job without
// MPI_Finalize, else returns end.code (the session then finalizes).
int finish_worker(const mpi::Session& session, const WorkerEnd& end);

// The longest sleep, in us, of a waiting worker between polls: 1 ms, times the ranks per core
// of this node when they outnumber its cores, at most 20 ms.
long worker_poll_max_us();

// Makes this process ignore the signals mpirun forwards (SIGUSR1, SIGUSR2).
void ignore_forwarded_signals();

}  // namespace gaitevo
