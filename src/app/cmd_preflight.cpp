// gaitevo preflight: checks that the launcher made one MPI world of the expected size (the
// job script runs it before choosing srun over mpirun; docs/SLURM.md, "Launchers").
#include <iostream>

#include "cli_common.hpp"
#include "errors.hpp"
#include "mpi_session.hpp"

namespace gaitevo::cli {
namespace {

struct PreflightOptions {
  int ranks = 0;
};

int preflight(const PreflightOptions& o) {
  if (!mpi::launched_by_mpi()) {
    mpi::check_world_size(1, o.ranks);
    std::cout << "gaitevo preflight: 1 rank, no MPI launcher\n";
    return kExitOk;
  }
  mpi::Session session;
  // Every rank sees the same size, so every rank refuses alike and MPI ends cleanly.
  mpi::check_world_size(session.size(), o.ranks);
  const std::vector<std::string> hosts = mpi::gather_host_names(session.comm());
  if (session.rank() == 0) {
    std::cout << "gaitevo preflight: " << session.size() << " ranks in one MPI world on "
              << mpi::summarize_hosts(hosts) << "\n";
  }
  return kExitOk;
}

}  // namespace

void register_preflight(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<PreflightOptions>();
  CLI::App* cmd = app.add_subcommand(
      "preflight", "Check the MPI launch: one world of --ranks ranks (exit 0), or a refusal naming the sizes (exit 2)");
  cmd->add_option("--ranks", o->ranks, "the world size the launcher should have made")
      ->required()
      ->check(CLI::Range(1, 1000000));
  cmd->callback([o, &exit_code] { exit_code = preflight(*o); });
}

}  // namespace gaitevo::cli
