#include "worker.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>
#include <csignal>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpi_session.hpp"
#include "protocol.hpp"

namespace gaitevo {

void ignore_forwarded_signals() {
  std::signal(SIGUSR1, SIG_IGN);
  std::signal(SIGUSR2, SIG_IGN);
}

long worker_poll_max_us() {
  // Ranks on this node (OpenMPI's, else Slurm's count) over its cores: a rank that waits
  // sleeps up to 1 ms between polls, longer when ranks outnumber cores (up to 20 ms), so that
  // 256 waiting ranks on 2 cores leave the master the CPU (its next task is queued anyway).
  long local = 1;
  for (const char* var : {"OMPI_COMM_WORLD_LOCAL_SIZE", "SLURM_NTASKS_PER_NODE"}) {
    if (const char* v = std::getenv(var)) {
      local = std::max(1L, std::atol(v));
      break;
    }
  }
  const long cores = std::max(1L, static_cast<long>(std::thread::hardware_concurrency()));
  return std::clamp(1000L * ((local + cores - 1) / cores), 1000L, 20000L);
}

int finish_worker(const mpi::Session& session, const WorkerEnd& end) {
  if (!end.finalize) session.leave(end.code);
  return end.code;
}

WorkerEnd run_worker(MPI_Comm comm, const TrialFunction& trial, double* wait_s, double* busy_s) {
  using mpi::Tag;
  ignore_forwarded_signals();
  const TrialFunction run = trial ? trial : TrialFunction(&run_task);
  std::optional<Config> cfg;
  std::vector<double> genome;
  mpi::Backoff backoff(worker_poll_max_us());
  for (;;) {
    // 1 - Wait for the master's next message without spinning.
    MPI_Status status;
    int flag = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
      MPI_Iprobe(mpi::kMasterRank, MPI_ANY_TAG, comm, &flag, &status);
      if (flag) break;
      backoff.wait();
    }
    backoff.reset();
    if (wait_s) *wait_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // 2 - Handle it.
    switch (static_cast<Tag>(status.MPI_TAG)) {
      case Tag::Config: {
        int count = 0;
        MPI_Get_count(&status, MPI_CHAR, &count);
        std::string text(static_cast<std::size_t>(count), '\0');
        MPI_Recv(text.data(), count, MPI_CHAR, mpi::kMasterRank, status.MPI_TAG, comm,
                 MPI_STATUS_IGNORE);
        cfg = parse_config(text, "configuration sent by the master");
        char host[MPI_MAX_PROCESSOR_NAME] = {};
        int length = 0;
        MPI_Get_processor_name(host, &length);
        MPI_Send(host, length, MPI_CHAR, mpi::kMasterRank, static_cast<int>(Tag::Host), comm);
        break;
      }
      case Tag::Genome: {
        int count = 0;
        MPI_Get_count(&status, MPI_DOUBLE, &count);
        genome.resize(static_cast<std::size_t>(count));
        MPI_Recv(genome.data(), count, MPI_DOUBLE, mpi::kMasterRank, status.MPI_TAG, comm,
                 MPI_STATUS_IGNORE);
        if (!cfg) throw std::runtime_error("worker: genome received before any configuration");
        const TaskSpec task = mpi::task_of_message(genome);
        const double job = genome[0];  // the task id, echoed
        const auto t1 = std::chrono::steady_clock::now();
        const TrialResult r = run(*cfg, task, std::span<const double>(genome).subspan(mpi::kGenomeHeaderSize));
        if (busy_s) *busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
        auto msg = mpi::result_message(job, r);
        MPI_Send(msg.data(), mpi::kResultMessageSize, MPI_DOUBLE, mpi::kMasterRank,
                 static_cast<int>(Tag::Result), comm);
        break;
      }
      case Tag::Stop: {
        int count = 0;
        MPI_Get_count(&status, MPI_INT, &count);
        if (count != 0 && count != 1) throw std::runtime_error("worker: a stop message of " + std::to_string(count) + " values (0 or 1 expected)");
        int code = 0;
        MPI_Recv(&code, count, MPI_INT, mpi::kMasterRank, status.MPI_TAG, comm, MPI_STATUS_IGNORE);
        return WorkerEnd{code, count == 0};
      }
      default:
        throw std::runtime_error("worker: unexpected message tag " + std::to_string(status.MPI_TAG));
    }
  }
}

}  // namespace gaitevo
