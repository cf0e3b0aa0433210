#include "mpi_session.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <ctime>
#include <stdexcept>
#include <string>

namespace gaitevo::mpi {

bool launched_by_mpi() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(var) != nullptr) return true;
  }
  return false;
}

Session::Session() {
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
