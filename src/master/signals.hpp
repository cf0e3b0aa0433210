#pragma once
// Graceful stop of `gaitevo evolve`: the first signal asks the run to stop after writing
// the checkpoint of the last complete generation (exit 75); a second one ends the process
// at once (exit 128 + signal number). The last checkpoint stays valid either way.
namespace gaitevo {

// Installs the handlers for SIGUSR1 and SIGUSR2 (which OpenMPI's mpirun forwards to its
// ranks), and for SIGTERM and SIGINT too when `terminal_signals` (runs without mpirun:
// under mpirun those make mpirun kill the ranks within a second anyway).
void install_stop_handlers(bool terminal_signals);
// True once a stop was asked for. Async-signal-safe to set, cheap to poll.
bool stop_requested();
// The signal that asked for the stop (0 when none).
int stop_signal();
// Forgets a stop request (tests).
void clear_stop_request();
// Asks for a stop as a signal would (tests, the scheduler bench).
void request_stop(int signo);

}  // namespace gaitevo
