#pragma once
// Where `gaitevo evolve` refreshes OUT/report.html: after every generation that
// run.report_every divides, and once at the end of the run. The report module installs
// the hook; without one the calls do nothing.
#include <functional>
#include <string>

namespace gaitevo {

using ReportHook = std::function<void(const std::string& run_dir)>;

// Replaces the hook (an empty function removes it).
void set_report_hook(ReportHook hook);
// Calls the hook when one is set. An exception from it is printed as a warning on stderr
// and does not stop the run.
void call_report_hook(const std::string& run_dir);

}  // namespace gaitevo
