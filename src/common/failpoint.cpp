#include "failpoint.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

namespace gaitevo {
namespace {

// One NAME[:N] of GAITEVO_FAILPOINT.
struct Spec {
  std::string file, step;  // the site; file "any" matches every file
  FailAction action = FailAction::None;
  long fire_at = 1;        // the visit that fires, 1-based
  long visits = 0;
};

struct Failpoints {
  std::mutex mutex;
  std::vector<Spec> specs;
  bool active = false;
};

FailAction parse_action(std::string_view a) {
  if (a == "kill") return FailAction::Kill;
  if (a == "fail") return FailAction::Fail;
  if (a == "short") return FailAction::Short;
  if (a == "pause") return FailAction::Pause;
  if (a == "nan") return FailAction::Nan;
  return FailAction::None;
}

// The sites that exist: FILE.STEP for a file kind and a write step (short only for write,
// nan only for result.send); a typo would otherwise never fire and the test prove nothing.
bool known_site(const Spec& s) {
  static const std::vector<std::string> files = {"checkpoint", "stats", "timing", "champion", "best", "genome",
                                                 "run", "report", "cache", "other", "any"};
  static const std::vector<std::string> steps = {"write", "fsync", "rename", "dirsync"};
  if (s.file == "result") return s.step == "send" && s.action == FailAction::Nan;
  const bool file_ok = std::find(files.begin(), files.end(), s.file) != files.end();
  const bool step_ok = std::find(steps.begin(), steps.end(), s.step) != steps.end();
  if (!file_ok || !step_ok || s.action == FailAction::Nan) return false;
  return s.action != FailAction::Short || s.step == "write";
}

// "checkpoint.rename.fail:2" -> {checkpoint, rename, Fail, 2}; nullopt-like None when malformed.
Spec parse_spec(const std::string& item) {
  Spec s;
  std::string name = item;
  if (const auto colon = item.find(':'); colon != std::string::npos) {
    name = item.substr(0, colon);
    s.fire_at = std::strtol(item.c_str() + colon + 1, nullptr, 10);
  }
  const auto d1 = name.find('.'), d2 = name.rfind('.');
  if (d1 == std::string::npos || d2 == d1 || s.fire_at < 1) return s;
  s.file = name.substr(0, d1);
  s.step = name.substr(d1 + 1, d2 - d1 - 1);
  s.action = parse_action(std::string_view(name).substr(d2 + 1));
  if (!known_site(s)) s.action = FailAction::None;
  return s;
}

void load(Failpoints& f) {
  f.specs.clear();
  const char* env = std::getenv("GAITEVO_FAILPOINT");
  std::string text = env ? env : "";
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, end - at);
    at = end + 1;
    if (item.empty()) continue;
    Spec s = parse_spec(item);
    if (s.action == FailAction::None) {
      std::cerr << "gaitevo: warning: GAITEVO_FAILPOINT: ignoring '" << item
                << "' (expected FILE.STEP.ACTION[:N] of an existing site, docs/RELIABILITY.md)\n";
      continue;
    }
    f.specs.push_back(s);
  }
  f.active = !f.specs.empty();
}

Failpoints& failpoints() {
  static Failpoints* f = [] {
    auto* p = new Failpoints;  // never destroyed: usable until the process ends
    load(*p);
    return p;
  }();
  return *f;
}

}  // namespace

FailAction failpoint(std::string_view file, std::string_view step) {
  Failpoints& f = failpoints();
  if (!f.active) return FailAction::None;
  std::lock_guard<std::mutex> lk(f.mutex);
  for (Spec& s : f.specs) {
    if ((s.file != file && s.file != "any") || s.step != step) continue;
    if (++s.visits == s.fire_at) {
      std::cerr << "gaitevo: failpoint " << file << "." << step << " fires (visit " << s.visits << ")\n";
      return s.action;
    }
  }
  return FailAction::None;
}

void failpoint_after(FailAction action) {
  if (action == FailAction::Kill) ::kill(::getpid(), SIGKILL);
  if (action == FailAction::Pause) std::this_thread::sleep_for(std::chrono::seconds(2));
}

std::string_view failpoint_file_kind(std::string_view path) {
  const std::filesystem::path p{std::string(path)};
  const std::string name = p.filename().string();
  if (name.ends_with(".ckpt")) return "checkpoint";
  if (name == "stats.csv") return "stats";
  if (name == "timing.csv") return "timing";
  if (name == "champion.genome") return "champion";
  // FILE.robustness.json, FILE.robustness.ENGINE.json
  if (name.ends_with(".json") && name.find(".robustness.") != std::string::npos) return "cache";
  if (name.ends_with(".genome")) return p.parent_path().filename() == "best" ? "best" : "genome";
  if (name == "run.toml") return "run";
  if (name.ends_with(".html")) return "report";
  return "other";
}

void reload_failpoints() {
  Failpoints& f = failpoints();
  std::lock_guard<std::mutex> lk(f.mutex);
  load(f);
}

}  // namespace gaitevo
