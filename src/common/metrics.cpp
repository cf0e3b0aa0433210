#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "terrain.hpp"

namespace gaitevo {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMinSwingS = 0.05;    // s off the ground before a touch-down counts as a step
constexpr double kLungeWindowS = 1.0;  // s before the fall examined for "progress by falling"

double torso_clearance(const RobotSpec& spec, const WorldSpec& scene, const State& s) {
  const auto& p = s.bodies[std::size_t(spec.torso)].pos;
  return p[2] - ground_height(scene, p[0], p[1]);
}
}  // namespace

TrialMetrics::TrialMetrics(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg, const State& start)
    : spec_(spec),
      scene_(scene),
      tc_(cfg.trial),
      tilt_limit_(cfg.fitness.tilt_limit_deg * kDeg),
      fall_tilt_(cfg.trial.fall_tilt_deg * kDeg),
      torso_clearance0_(torso_clearance(spec, scene, start)),
      com0_(start.com),
      com_end_(start.com),
      com_fall_(start.com) {
  const long ctrl_every = std::max(1L, std::lround(tc_.control_dt / tc_.dt));
  lunge_window_ = long(std::size_t(kLungeWindowS / (tc_.dt * double(ctrl_every))));
  weight_ = total_mass(spec) * cfg.trial.gravity;
}

bool TrialMetrics::fallen(const State& s) {
  const double tilt = tilt_of(s.bodies[std::size_t(spec_.torso)].rot);
  const bool down = torso_clearance(spec_, scene_, s) < tc_.fall_height_fraction * torso_clearance0_ ||
                    tilt > fall_tilt_ || (tc_.fall_on_body_contact && body_contact_) || obstacle_contact_;
  body_contact_ = obstacle_contact_ = false;
  return down;
}

void TrialMetrics::sample(const State& s) {
  const double tilt = tilt_of(s.bodies[std::size_t(spec_.torso)].rot);
  com_end_ = s.com;
  ++samples_;
  upright_sum_ += std::cos(tilt);
  excess_sum_ += std::max(0.0, tilt - tilt_limit_);
  max_tilt_ = std::max(max_tilt_, tilt);
  com_history_.push_back({s.com[0], s.com[1]});
  const bool feet[2] = {s.touch.left, s.touch.right};
  for (int f = 0; f < 2; ++f) {
    if (feet[f] && !down_[f] && s.time - off_since_[f] >= kMinSwingS) {
      ++steps_of_[f];
      clearance_sum_ += swing_peak_[f];
    }
    if (!feet[f] && down_[f]) {
      off_since_[f] = s.time;
      swing_peak_[f] = 0.0;
    }
    if (!feet[f]) swing_peak_[f] = std::max(swing_peak_[f], foot_clearance(s, f));
    down_[f] = feet[f];
  }
  both_down_ += (feet[0] && feet[1]) ? 1 : 0;
  none_down_ += (!feet[0] && !feet[1]) ? 1 : 0;
}

// m: the lowest point of a foot's box above the terrain under the foot's centre (0: left, 1: right).
double TrialMetrics::foot_clearance(const State& s, int side) const {
  const int i = side == 0 ? spec_.left_foot : spec_.right_foot;
  const BodyState& b = s.bodies[std::size_t(i)];
  const auto& size = spec_.bodies[std::size_t(i)].size;
  // The world z of the box's lowest corner: the centre less half of each extent along z.
  double reach = 0.0;
  for (std::size_t k = 0; k < 3; ++k) reach += std::fabs(b.rot[6 + k]) * size[k] / 2;
  return b.pos[2] - reach - ground_height(scene_, b.pos[0], b.pos[1]);
}

bool TrialMetrics::mark_fall(const State& s) {
  if (fell_) return false;
  fell_ = true;
  fall_time_ = s.time;
  com_fall_ = s.com;
  return true;
}

TrialResult TrialMetrics::result(int steps) const {
  TrialResult r;
  r.steps = steps;
  r.time_s = double(steps) * tc_.dt;
  r.fell = fell_;
  r.fall_time_s = fall_time_;
  r.diverged = diverged_;
  const auto& end = distance_end();
  const double dx = end[0] - com0_[0], dy = end[1] - com0_[1];
  r.distance_m = std::sqrt(dx * dx + dy * dy);
  r.forward_m = dx;
  r.speed_mps = r.distance_m / tc_.duration;
  const double n = double(samples_);
  r.upright = samples_ > 0 ? upright_sum_ / n : 0.0;
  r.excess_tilt = samples_ > 0 ? excess_sum_ / n : 0.0;
  r.gait = gait(r, end);
  r.energy_j = energy_;
  r.cost_of_transport = r.distance_m >= 0.01 && weight_ > 0 ? energy_ / (weight_ * r.distance_m) : 0.0;
  const int steps_taken = steps_of_[0] + steps_of_[1];
  r.swing_clearance_m = steps_taken > 0 ? clearance_sum_ / double(steps_taken) : 0.0;
  if (r.diverged) r.distance_m = r.forward_m = r.speed_mps = r.cost_of_transport = 0.0;
  return r;
}

// Walk, skate, hop, lunge, shuffle, stand or none (docs/MODEL.md, "Gait classes").
GaitSummary TrialMetrics::gait(const TrialResult& r, const std::array<double, 3>& end) const {
  GaitSummary g;
  const double n = double(samples_);
  g.steps_left = steps_of_[0];
  g.steps_right = steps_of_[1];
  g.double_support = samples_ > 0 ? double(both_down_) / n : 0.0;
  g.flight = samples_ > 0 ? double(none_down_) / n : 0.0;
  g.max_tilt_deg = max_tilt_ * 180.0 / std::numbers::pi;
  const int touches = g.steps_left + g.steps_right;
  if (r.diverged) return g;  // "none"
  if (r.distance_m < 0.5) {
    g.gait_class = r.fell ? "none" : "stand";
    return g;
  }
  // Progress by falling: most of the distance covered in the last second before the fall.
  double late = 0;
  if (r.fell && !com_history_.empty()) {
    const std::size_t window = std::size_t(lunge_window_);
    const auto& a = com_history_[com_history_.size() > window ? com_history_.size() - 1 - window : 0];
    late = std::hypot(end[0] - a[0], end[1] - a[1]);
  }
  if (r.fell && late > 0.5 * r.distance_m) g.gait_class = "lunge";
  else if (g.flight > 0.2) g.gait_class = "hop";
  else if (std::min(g.steps_left, g.steps_right) < 2 && touches >= 2) g.gait_class = "skate";
  else if (touches < 2 || r.distance_m / double(std::max(1, touches)) < 0.15) g.gait_class = "shuffle";
  else g.gait_class = "walk";
  return g;
}

}  // namespace gaitevo
