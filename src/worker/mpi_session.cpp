#include "mpi_session.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <ctime>
#include <stdexcept>
#include <string>
#include <utility>

#include "errors.hpp"

namespace gaitevo::mpi {

bool launched_by_mpi() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(var) != nullptr) return true;
  }
  return false;
}

int launched_rank() {
  for (const char* var : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}) {
    if (const char* v = std::getenv(var)) return std::atoi(v);
  }
  return 0;
}

void check_world_size(int size, int expected) {
  if (expected <= 0 || size == expected) return;
  throw ConfigError("the MPI world has " + std::to_string(size) + " rank(s), expected " + std::to_string(expected) +
                    (size == 1 ? ": the launcher started separate one-rank copies instead of one job (srun needs "
                                 "--mpi=pmix with Debian's OpenMPI)"
                               : ": the launcher's rank count (mpirun -np, srun -n) is not the job's task count"));
}

std::vector<std::string> gather_host_names(MPI_Comm comm) {
  int rank = 0, size = 1, len = 0;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  std::array<char, MPI_MAX_PROCESSOR_NAME> mine{};
  MPI_Get_processor_name(mine.data(), &len);
  std::vector<char> all(rank == 0 ? static_cast<std::size_t>(size) * mine.size() : 0);
  MPI_Gather(mine.data(), static_cast<int>(mine.size()), MPI_CHAR, all.data(), static_cast<int>(mine.size()),
             MPI_CHAR, 0, comm);
  std::vector<std::string> hosts;
  for (int r = 0; rank == 0 && r < size; ++r) {
    const char* name = all.data() + static_cast<std::size_t>(r) * mine.size();
    hosts.emplace_back(name, strnlen(name, mine.size()));
  }
  return hosts;
}

std::string summarize_hosts(const std::vector<std::string>& hosts) {
  std::vector<std::pair<std::string, int>> counts;
  for (const std::string& h : hosts) {
    auto it = counts.begin();
    while (it != counts.end() && it->first != h) ++it;
    if (it == counts.end()) counts.emplace_back(h, 1);
    else ++it->second;
  }
  std::string out;
  for (const auto& [host, n] : counts) {
    if (!out.empty()) out += ", ";
    out += host + (n > 1 ? " x" + std::to_string(n) : "");
  }
  return out;
}

Session::Session() {
  // Open MPI's shared-memory transport has a receiver copy a message above 4 KB (a genome is
  // 8.6 KB) out of the sender's memory (process_vm_readv). A hung rank that comes back after
  // rank 0 ended (docs/EVOLVE.md, "Hung workers") then fails that copy and aborts on its own,
  // and that second failure, racing rank 0's exit, once (in CI) hung OpenMPI 4.1's mpirun for
  // good. Messages up to 32 KB are sent eagerly instead (the send copies them into the
  // receiver's queue: about as fast, docs/SCALING.md), larger ones through the shared segment;
  // such a rank then just waits until mpirun kills it. Covers Open MPI's ob1/vader path (not
  // UCX). Values in the environment or from mpirun --mca are kept; an MCA file's are not.
  ::setenv("OMPI_MCA_btl_vader_eager_limit", "32768", 0);
  ::setenv("OMPI_MCA_btl_vader_single_copy_mechanism", "none", 0);
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    throw std::runtime_error("MPI_Init_thread failed");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("the MPI library does not provide MPI_THREAD_FUNNELED (got level " +
                             std::to_string(provided) + ")");
  }
}

Session::~Session() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

void Session::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::abort();  // MPI_Abort does not return; keeps [[noreturn]] honest
}

void Session::leave(int code) const {
  std::cout << std::flush;
  std::cerr << std::flush;
  std::fflush(nullptr);
  std::_Exit(code);
}

void Backoff::wait() {
  timespec ts{0, pause_us_ * 1000};
  nanosleep(&ts, nullptr);
  pause_us_ = pause_us_ * 2 > max_us_ ? max_us_ : pause_us_ * 2;
}

}  // namespace gaitevo::mpi
