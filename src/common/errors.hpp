#pragma once
// Exceptions for user input and I/O, caught once at the top of main and turned into a
// message and one of the documented exit codes (README, "Exit codes").
#include <exception>
#include <stdexcept>
#include <string>

namespace gaitevo {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,      // anything else
  kExitUsage = 2,        // usage or configuration error
  kExitBadData = 3,      // bad genome, checkpoint or stats file
  kExitInterrupted = 75, // stopped by a signal after writing a checkpoint; resumable
  kExitHungRank = 76     // evolve ended (its files final) with a worker rank hung: the job is
                         // ended without MPI_Finalize, which would wait for that rank; not requeued
};

// A bad command line or configuration value (exit 2).
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A data file that cannot be used: genome, checkpoint, stats (exit 3).
struct DataError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The exit code main gives an exception (2, 3 or 1), for code that must record it first.
inline int exit_code_for(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const ConfigError&) {
    return kExitUsage;
  } catch (const DataError&) {
    return kExitBadData;
  } catch (...) {
    return kExitFailure;
  }
}

}  // namespace gaitevo
