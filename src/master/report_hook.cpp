#include "report_hook.hpp"

#include <exception>
#include <iostream>
#include <utility>

namespace gaitevo {
namespace {
ReportHook& hook() {
  static ReportHook h;
  return h;
}
}  // namespace

void set_report_hook(ReportHook h) { hook() = std::move(h); }

void call_report_hook(const std::string& run_dir) {
  if (!hook()) return;
  try {
    hook()(run_dir);
  } catch (const std::exception& e) {
    std::cerr << "gaitevo: warning: report refresh failed: " << e.what() << "\n";
  }
}

}  // namespace gaitevo
