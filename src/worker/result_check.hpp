#pragma once
// The master's check of a worker's result message (protocol.hpp, Tag::Result) before it is
// used: a NaN or garbage ends the run with a message naming the rank; a diverged trial is
// data and passes.
#include <array>
#include <span>
#include <string>

#include <mpi.h>

#include "protocol.hpp"

namespace gaitevo::mpi {

// Why a result message cannot be accepted, "" when it can: `count` doubles where
// kResultMessageSize are due; a task id that is not a whole number in [0, ids) (every id sent
// so far); a packed result with a packed_result_problem (finite values required unless the
// trial diverged).
std::string result_message_problem(std::span<const double> msg, int count, long long ids);

// Receives the result message that `probed` (an MPI_Iprobe status) announced into msg and
// returns its task id. Throws std::runtime_error naming the sending rank when the message is
// refused (a wrong size is refused before receiving).
long long receive_result(MPI_Comm comm, const MPI_Status& probed, long long ids,
                         std::array<double, kResultMessageSize>& msg);

}  // namespace gaitevo::mpi
