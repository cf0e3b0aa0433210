// gaitevo: evolves walking for a simulated humanoid. main only parses the command line
// and maps errors to the exit codes documented in README.md.
#include <iostream>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "config.hpp"
#include "errors.hpp"

int main(int argc, char** argv) {
  using namespace gaitevo;
  CLI::App app{"gaitevo: evolve a walking gait for a simulated humanoid (ODE + Elman network + GA)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", kGaitevoVersion);
  int exit_code = kExitOk;
  cli::register_eval(app, exit_code);
  cli::register_info(app, exit_code);
  cli::register_config(app, exit_code);
  cli::register_bench(app, exit_code);
  cli::register_evolve(app, exit_code);
  cli::register_report(app, exit_code);
  cli::register_summary(app, exit_code);
  cli::register_robustness(app, exit_code);
  cli::register_courses(app, exit_code);
  cli::register_export(app, exit_code);
  cli::register_preflight(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  } catch (const ConfigError& e) {
    std::cerr << "gaitevo: configuration error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const DataError& e) {
    std::cerr << "gaitevo: bad data file: " << e.what() << "\n";
    return kExitBadData;
  } catch (const std::exception& e) {
    std::cerr << "gaitevo: error: " << e.what() << "\n";
    return kExitFailure;
  }
  return exit_code;
}
