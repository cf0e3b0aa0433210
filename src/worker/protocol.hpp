#pragma once
// The master/worker message protocol on MPI_COMM_WORLD. Rank 0 is the master; every other
// rank is a worker. All messages go between the master and one worker.
//
//   master -> worker  Tag::Config  char[]    the run's configuration as TOML (to_toml)
//   master -> worker  Tag::Genome  double[]  job index, task kind, generation, trial index,
//                                            level (a TaskSpec, conditions.hpp), then the genes
//   worker -> master  Tag::Result  double[]  job index, then pack(TrialResult)
//   master -> worker  Tag::Stop    (empty)   the worker leaves its loop, MPI_Finalize, exit 0
//                                  int[1]    the job ends without MPI_Finalize (a rank is
//                                            hung): the worker exits with this code
//   worker -> master  Tag::Usage   double[3] after Stop, `bench --scheduler` only: the
//                                            worker's CPU seconds, seconds spent waiting and
//                                            seconds in trials
//   worker -> master  Tag::Host    char[]    after Config: the worker's host name, for the
//                                            master's message about a rank that hangs
//
// The job index is the task's id: unique over the whole run (each batch's first id follows
// the last batch's), so a result that arrives after its task was given to another rank, or
// after its batch ended, is recognised and discarded.
//
// A worker may receive Stop at any time, also before any Config. Messages from one sender
// arrive in the order sent, so a Stop is handled after every genome sent before it.
#include <array>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "conditions.hpp"
#include "trial.hpp"

namespace gaitevo::mpi {

enum class Tag : int { Config = 1, Genome = 2, Result = 3, Stop = 4, Usage = 5, Host = 6 };

inline constexpr int kMasterRank = 0;
inline constexpr int kResultMessageSize = 1 + kPackedResultSize;  // doubles

inline constexpr int kGenomeHeaderSize = 5;  // doubles before the genes

// Job indices and task fields travel as doubles; they are exact far beyond any population.
inline std::vector<double> genome_message(long long job, const TaskSpec& task, std::span<const double> genes) {
  std::vector<double> msg;
  msg.reserve(genes.size() + kGenomeHeaderSize);
  msg.push_back(static_cast<double>(job));
  msg.push_back(static_cast<double>(static_cast<int>(task.kind)));
  msg.push_back(static_cast<double>(task.generation));
  msg.push_back(static_cast<double>(task.trial));
  msg.push_back(static_cast<double>(task.level));
  msg.insert(msg.end(), genes.begin(), genes.end());
  return msg;
}

// The task of a genome message; throws std::runtime_error for a malformed one.
inline TaskSpec task_of_message(std::span<const double> msg) {
  if (msg.size() < std::size_t(kGenomeHeaderSize)) throw std::runtime_error("worker: genome message without its task header");
  const int kind = static_cast<int>(msg[1]);
  if (kind < 0 || kind > static_cast<int>(TrialKind::Battery)) throw std::runtime_error("worker: unknown task kind " + std::to_string(kind));
  return {static_cast<TrialKind>(kind), static_cast<int>(msg[2]), static_cast<int>(msg[3]), static_cast<int>(msg[4])};
}

inline std::array<double, kResultMessageSize> result_message(double job, const TrialResult& r) {
  std::array<double, kResultMessageSize> msg{};
  msg[0] = static_cast<double>(job);
  const auto packed = pack(r);
  for (int i = 0; i < kPackedResultSize; ++i) msg[i + 1] = packed[i];
  return msg;
}

inline TrialResult result_from_message(const std::array<double, kResultMessageSize>& msg) {
  return unpack(std::span<const double>(msg).subspan(1));
}

}  // namespace gaitevo::mpi
