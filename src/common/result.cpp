#include "result.hpp"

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

void decode(const ResultField& f, TrialResult& r, double v) {
  const ResultRef ref = f.ref(r);
  if (auto* d = std::get_if<double*>(&ref)) {
    **d = v;
  } else if (auto* i = std::get_if<int*>(&ref)) {
    **i = static_cast<int>(v);
  } else if (auto* b = std::get_if<bool*>(&ref)) {
    **b = v != 0.0;
  } else {
    const int at = static_cast<int>(v);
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

TrialResult unpack_stored(std::span<const double> stored) {
  const std::size_t n = stored.size();
  if (n < std::size_t(kPackedResultSizeV1) || n > std::size_t(kPackedResultSize))
    throw DataError("a trial result has " + std::to_string(n) + " fields; this gaitevo reads " +
                    std::to_string(kPackedResultSizeV1) + " to " + std::to_string(kPackedResultSize) +
                    (n > std::size_t(kPackedResultSize) ? " (written by a newer gaitevo)" : ""));
  return unpack(stored);
}

nlohmann::ordered_json result_json(const TrialResult& r_in) {
  TrialResult r = r_in;
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const ResultField& f : kResultFields) {
    if (f.json_key.empty()) continue;
    const std::string key(f.json_key);
    if (f.name.starts_with(kGaitPrefix))
      j["gait"][key] = json_value(f, r);
    else
      j[key] = json_value(f, r);
  }
  return j;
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
