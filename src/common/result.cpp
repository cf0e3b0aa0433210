#include "result.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "errors.hpp"
#include "text.hpp"

namespace gaitevo {
namespace {

// The slots are 0 .. kPackedResultSize - 1, each once: pack() fills every double.
consteval bool slots_are_a_permutation() {
  bool seen[std::size(kResultFields)] = {};
  for (const ResultField& f : kResultFields) {
    if (f.slot < 0 || f.slot >= kPackedResultSize || seen[f.slot]) return false;
    seen[f.slot] = true;
  }
  return true;
}
static_assert(slots_are_a_permutation(), "kResultFields: every slot 0 .. N-1 exactly once");
static_assert(kPackedResultSize >= kPackedResultSizeV1, "fields are never removed");

constexpr std::string_view kGaitPrefix = "gait.";
constexpr std::string_view kCoursePrefix = "course.";

double encode(const ResultField& f, TrialResult& r) {
  const ResultRef ref = f.ref(r);
  if (auto* d = std::get_if<double*>(&ref)) return **d;
  if (auto* i = std::get_if<int*>(&ref)) return static_cast<double>(**i);
  if (auto* b = std::get_if<bool*>(&ref)) return **b ? 1.0 : 0.0;
  const std::string& s = *std::get<std::string*>(ref);
  for (std::size_t i = 0; i < f.labels.size(); ++i)
    if (f.labels[i] == s) return static_cast<double>(i);
  return 0.0;
}

// v as an int when it is a whole number in int's range (every value pack() writes), else 0
// (packed_result_problem refuses such values first; the cast alone would be undefined).
int whole_int(double v) {
  const bool ok = std::isfinite(v) && v == std::trunc(v) && v >= std::numeric_limits<int>::min() &&
                  v <= std::numeric_limits<int>::max();
  return ok ? static_cast<int>(v) : 0;
}

void decode(const ResultField& f, TrialResult& r, double v) {
  const ResultRef ref = f.ref(r);
  if (auto* d = std::get_if<double*>(&ref)) {
    **d = v;
  } else if (auto* i = std::get_if<int*>(&ref)) {
    **i = whole_int(v);
  } else if (auto* b = std::get_if<bool*>(&ref)) {
    **b = v != 0.0;
  } else {
    const int at = whole_int(v);
    const bool known = at >= 0 && at < static_cast<int>(f.labels.size());
    *std::get<std::string*>(ref) = known ? f.labels[std::size_t(at)] : f.labels.empty() ? "" : f.labels[0];
  }
}

nlohmann::ordered_json json_value(const ResultField& f, TrialResult& r) {
  const ResultRef ref = f.ref(r);
  if (auto* d = std::get_if<double*>(&ref)) return **d;
  if (auto* i = std::get_if<int*>(&ref)) return **i;
  if (auto* b = std::get_if<bool*>(&ref)) {
    if (f.labels.size() == 2) return std::string(f.labels[**b ? 1 : 0]);
    return **b;
  }
  return *std::get<std::string*>(ref);
}

}  // namespace

std::array<double, kPackedResultSize> pack(const TrialResult& r_in) {
  TrialResult r = r_in;  // the accessors take a mutable result; pack only reads
  std::array<double, kPackedResultSize> a{};
  for (const ResultField& f : kResultFields) a[std::size_t(f.slot)] = encode(f, r);
  return a;
}

TrialResult unpack(std::span<const double> packed) {
  TrialResult r;
  for (const ResultField& f : kResultFields)
    if (std::size_t(f.slot) < packed.size()) decode(f, r, packed[std::size_t(f.slot)]);
  return r;
}

namespace {
// The problem of one field's packed value v, "" when there is none.
std::string field_problem(const ResultField& f, double v, bool require_finite, bool diverged) {
  TrialResult probe;
  const ResultRef ref = f.ref(probe);
  const std::string name(f.name);
  const bool whole = std::isfinite(v) && v == std::trunc(v);
  if (std::holds_alternative<int*>(ref) && !(whole && whole_int(v) == v))
    return name + " = " + format_shortest(v) + " is not a whole number in int's range";
  if (std::holds_alternative<bool*>(ref) && v != 0.0 && v != 1.0) return name + " = " + format_shortest(v) + " is not 0 or 1";
  if (std::holds_alternative<std::string*>(ref) && !(whole && v >= 0 && v < double(f.labels.size())))
    return name + " = " + format_shortest(v) + " is no index of its " + std::to_string(f.labels.size()) + " labels";
  const bool must_be_finite = require_finite && (f.name == "fitness" || !diverged);
  if (must_be_finite && !std::isfinite(v))
    return name + " is " + format_shortest(v) + (f.name == "fitness" ? "" : " in a trial that did not diverge");
  return "";
}
}  // namespace

std::string packed_result_problem(std::span<const double> packed, bool require_finite) {
  const auto slot_of = [](std::string_view name) {
    for (const ResultField& f : kResultFields)
      if (f.name == name) return std::size_t(f.slot);
    return std::size_t(0);
  };
  const std::size_t d = slot_of("diverged");
  const bool diverged = d < packed.size() && packed[d] == 1.0;
  for (const ResultField& f : kResultFields) {
    if (std::size_t(f.slot) >= packed.size()) continue;
    const std::string p = field_problem(f, packed[std::size_t(f.slot)], require_finite, diverged);
    if (!p.empty()) return p;
  }
  return "";
}

TrialResult unpack_stored(std::span<const double> stored) {
  const std::size_t n = stored.size();
  if (n < std::size_t(kPackedResultSizeV1) || n > std::size_t(kPackedResultSize))
    throw DataError("a trial result has " + std::to_string(n) + " fields; this gaitevo reads " +
                    std::to_string(kPackedResultSizeV1) + " to " + std::to_string(kPackedResultSize) +
                    (n > std::size_t(kPackedResultSize) ? " (written by a newer gaitevo)" : ""));
  if (const std::string p = packed_result_problem(stored, false); !p.empty())
    throw DataError("a trial result is malformed: " + p);
  return unpack(stored);
}

nlohmann::ordered_json result_json(const TrialResult& r_in) {
  TrialResult r = r_in;
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const ResultField& f : kResultFields) {
    if (f.json_key.empty()) continue;
    const std::string key(f.json_key);
    if (f.name.starts_with(kGaitPrefix)) {
      j["gait"][key] = json_value(f, r);
    } else if (f.name.starts_with(kCoursePrefix)) {
      if (r.course.waypoints > 0) j["course"][key] = json_value(f, r);
    } else {
      j[key] = json_value(f, r);
    }
  }
  return j;
}

bool survived(const TrialResult& r) { return !r.fell && !r.diverged; }

std::size_t survivors(std::span<const TrialResult> trials, double min_speed_mps) {
  return std::size_t(std::count_if(trials.begin(), trials.end(),
                                   [&](const TrialResult& r) { return survived(r) && r.speed_mps >= min_speed_mps; }));
}

bool walks(const TrialResult& r, const WalkCriterion& c) {
  return r.gait.gait_class == "walk" && r.gait.steps_left >= c.min_steps_per_foot &&
         r.gait.steps_right >= c.min_steps_per_foot && r.gait.max_tilt_deg <= c.max_tilt_deg && !r.fell &&
         r.speed_mps >= c.target_speed_mps;
}

std::string describe(const WalkCriterion& c) {
  return "class walk, >= " + std::to_string(c.min_steps_per_foot) + " steps per foot, tilt <= " +
         format_shortest(c.max_tilt_deg) + " deg, no fall, >= " + format_shortest(c.target_speed_mps) + " m/s";
}

}  // namespace gaitevo
