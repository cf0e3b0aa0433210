#include "fitness.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gaitevo {
namespace {
// The share a shaping term keeps of the fitness: `floor` at 0, rising linearly to 1 at the
// target and staying there.
double floored_share(double value, double target, double floor) {
  return floor + (1.0 - floor) * std::min(1.0, value / target);
}
}  // namespace

double trial_fitness(const TrialResult& r, const FitnessConfig& fc, double duration) {
  if (r.diverged) return 0.0;
  double f = fc.measure == "forward" ? std::max(0.0, r.forward_m)
             : fc.measure == "course"  ? r.course.progress_m
                                       : r.distance_m;
  // Survived: to the fall, else to where the simulation ended (a fall in the hold ends it);
  // a completed course ends the trial early and counts as surviving all of it.
  const double span = duration + fc.hold_s;
  const double alive = r.fell ? r.fall_time_s : r.course.completed ? span : r.time_s;
  const double measured = f;
  if (fc.survival_power > 0) f *= std::pow(std::clamp(alive / span, 0.0, 1.0), fc.survival_power);
  f += fc.survival_weight * alive;
  f *= 1.0 - fc.upright_weight + fc.upright_weight * r.upright;
  if (fc.tilt_weight > 0) f *= std::exp(-fc.tilt_weight * r.excess_tilt);
  if (fc.clearance_m > 0) f *= floored_share(r.swing_clearance_m, fc.clearance_m, fc.clearance_floor);
  if (fc.obstacle_gap_m > 0) f *= floored_share(r.course.obstacle_gap_m, fc.obstacle_gap_m, fc.obstacle_gap_floor);
  if (fc.speed_target_mps > 0) {
    // The time the measured distance took: a completed course's finish, else the time up
    // within the trial (a hold adds survival, not distance).
    const double paced = r.course.completed ? r.time_s : std::min(alive, duration);
    f *= std::min(1.0, measured / std::max(1.0, paced) / fc.speed_target_mps);
  }
  if (fc.heading_weight > 0) {
    const double excess_deg = std::max(0.0, r.course.heading_error_deg - fc.heading_free_deg);
    f *= std::exp(-fc.heading_weight * excess_deg * std::numbers::pi / 180.0);
  }
  if (r.fell) f *= fc.fallen_factor;
  return std::isfinite(f) ? f : 0.0;
}

}  // namespace gaitevo
