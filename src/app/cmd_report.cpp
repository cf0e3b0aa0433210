// gaitevo report RUN_DIR [--out FILE.html]: the run's self-contained HTML report.
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "errors.hpp"
#include "report.hpp"
#include "report_hook.hpp"

namespace gaitevo::cli {

void register_report(CLI::App& app, int& exit_code) {
  // `gaitevo evolve` refreshes OUT/report.html through this hook (every run.report_every
  // generations and at the end); a failure there is a warning, not the end of the run.
  set_report_hook([](const std::string& run_dir) {
    write_run_report(run_dir, (std::filesystem::path(run_dir) / "report.html").string());
  });
  struct Options {
    std::string run_dir;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write a run's HTML report: fitness curve, joint traces and a 3-D replay of the champion");
  cmd->add_option("RUN_DIR", o->run_dir,
                  "run folder of `gaitevo evolve` (stats.csv, champion.genome)")
      ->required();
  cmd->add_option("--out", o->out, "the HTML file to write (default RUN_DIR/report.html)");
  cmd->callback([o, &exit_code] {
    namespace fs = std::filesystem;
    if (!fs::is_directory(o->run_dir))
      throw ConfigError("RUN_DIR '" + o->run_dir + "' is not a folder");
    const std::string out =
        o->out.empty() ? (fs::path(o->run_dir) / "report.html").string() : o->out;
    write_run_report(o->run_dir, out);
    std::cerr << "gaitevo report: wrote " << out << " (" << fs::file_size(out) << " bytes)\n";
    exit_code = kExitOk;
  });
}

}  // namespace gaitevo::cli
