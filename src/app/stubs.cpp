// Weak placeholders for subcommands whose implementation lives in another file; a strong
// definition (cmd_evolve.cpp, cmd_report.cpp, cmd_summary.cpp) replaces them at link time.
#include "commands.hpp"
#include "config.hpp"
#include "errors.hpp"

namespace gaitevo::cli {
namespace {
void placeholder(CLI::App& app, const char* name, const char* what) {
  auto* cmd = app.add_subcommand(name, what);
  cmd->allow_extras();
  cmd->callback([name] { throw std::runtime_error(std::string(name) + " is not part of this build"); });
}
}  // namespace
__attribute__((weak)) void register_evolve(CLI::App& app, int&) { placeholder(app, "evolve", "evolve (not built)"); }
__attribute__((weak)) void register_report(CLI::App& app, int&) { placeholder(app, "report", "report (not built)"); }
__attribute__((weak)) void register_summary(CLI::App& app, int&) { placeholder(app, "summary", "summary (not built)"); }
__attribute__((weak)) int run_scheduler_bench(const Config&, int) {
  throw std::runtime_error("bench --scheduler is not part of this build");
}
}  // namespace gaitevo::cli
