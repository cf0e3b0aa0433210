#include "result_check.hpp"

#include <cmath>
#include <stdexcept>

#include "text.hpp"

namespace gaitevo::mpi {

std::string result_message_problem(std::span<const double> msg, int count, long long jobs) {
  if (count != kResultMessageSize)
    return std::to_string(count) + " doubles where a result message has " + std::to_string(kResultMessageSize);
  const double job = msg[0];
  if (!(std::isfinite(job) && job == std::trunc(job) && job >= 0 && job < double(jobs)))
    return "task id " + format_shortest(job) + " is not one of the " + std::to_string(jobs) + " tasks sent";
  return packed_result_problem(msg.subspan(1), true);
}

long long receive_result(MPI_Comm comm, const MPI_Status& probed, long long jobs,
                         std::array<double, kResultMessageSize>& msg) {
  const int rank = probed.MPI_SOURCE;
  auto refuse = [&](const std::string& why) {
    return std::runtime_error("rank " + std::to_string(rank) + " sent a malformed result message (" + why +
                              "); the run stops, its last checkpoint is intact");
  };
  int count = 0;
  MPI_Status status = probed;
  MPI_Get_count(&status, MPI_DOUBLE, &count);
  if (count != kResultMessageSize) throw refuse(result_message_problem(msg, count, jobs));
  MPI_Recv(msg.data(), kResultMessageSize, MPI_DOUBLE, rank, static_cast<int>(Tag::Result), comm, MPI_STATUS_IGNORE);
  if (const std::string p = result_message_problem(msg, count, jobs); !p.empty()) throw refuse(p);
  return static_cast<long long>(msg[0]);
}

}  // namespace gaitevo::mpi
