#pragma once
// Deciding whether this process runs under an MPI launcher, and owning MPI's lifetime.
// `gaitevo evolve` started without mpirun never initialises MPI.
#include <mpi.h>

#include <string>
#include <vector>

namespace gaitevo::mpi {

// True when an MPI launcher (OpenMPI's mpirun, a PMI/PMIx launcher such as srun --mpi)
// started this process, judged by the variables those launchers set.
bool launched_by_mpi();

// This process's rank as the launcher's environment gives it (PMIX_RANK,
// OMPI_COMM_WORLD_RANK, PMI_RANK); 0 without a launcher. Usable before MPI_Init.
int launched_rank();

// Refuses (ConfigError naming both numbers) a world of `size` ranks when `expected` (> 0)
// differs: `srun` without an MPI plugin (or mpirun's -np and the job's ntasks out of step)
// starts N separate copies of one rank each, every one of which would run the whole job in
// the same folder. expected = 0 accepts any size.
void check_world_size(int size, int expected);

// The processor (host) name of every rank, gathered on rank 0 (empty on the others).
std::vector<std::string> gather_host_names(MPI_Comm comm);

// "vm x2, node7" style summary of host names, in first-seen order.
std::string summarize_hosts(const std::vector<std::string>& hosts);

// MPI_Init_thread(MPI_THREAD_FUNNELED) in the constructor, MPI_Finalize in the
// destructor: only the thread that constructed it calls MPI. Not copyable.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  MPI_Comm comm() const { return MPI_COMM_WORLD; }
  // Ends the job at once (MPI_Abort): for failures that would otherwise leave ranks waiting.
  [[noreturn]] void abort(int code) const;
  // Ends this process with `code` without MPI_Finalize, which would wait for a rank that
  // hangs: mpirun then ends the job with this exit code (MPI_Abort would make OpenMPI 4.1's
  // mpirun crash in PMIx_server_finalize while a rank is stopped).
  [[noreturn]] void leave(int code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
};

// Sleeps with a growing pause (20 us up to max_us) between MPI_Iprobe calls, so that a
// waiting rank does not keep a core busy the way a blocking MPI_Recv does in OpenMPI.
class Backoff {
 public:
  explicit Backoff(long max_us = 1000) : max_us_(max_us) {}
  void reset() { pause_us_ = 20; }
  void set_max(long max_us) { max_us_ = max_us; }
  void wait();

 private:
  long max_us_;
  long pause_us_ = 20;
};

}  // namespace gaitevo::mpi
