#include "result.hpp"

#include <iterator>

namespace gaitevo {
namespace {

const char* const kGaitClasses[] = {"none", "stand", "walk", "skate", "hop", "lunge", "shuffle"};

int gait_class_index(const std::string& c) {
  for (int i = 0; i < int(std::size(kGaitClasses)); ++i)
    if (c == kGaitClasses[i]) return i;
  return 0;
}

}  // namespace

std::array<double, kPackedResultSize> pack(const TrialResult& r) {
  return {r.distance_m,
          r.forward_m,
          r.speed_mps,
          r.fell ? 1.0 : 0.0,
          r.fall_time_s,
          r.time_s,
          double(r.steps),
          r.diverged ? 1.0 : 0.0,
          r.fitness,
          r.upright,
          double(gait_class_index(r.gait.gait_class)),
          double(r.gait.steps_left),
          double(r.gait.steps_right),
          r.gait.double_support,
          r.gait.flight,
          r.gait.max_tilt_deg,
          r.excess_tilt};
}

TrialResult unpack(const std::array<double, kPackedResultSize>& a) {
  TrialResult r;
  r.distance_m = a[0];
  r.forward_m = a[1];
  r.speed_mps = a[2];
  r.fell = a[3] != 0.0;
  r.fall_time_s = a[4];
  r.time_s = a[5];
  r.steps = int(a[6]);
  r.diverged = a[7] != 0.0;
  r.fitness = a[8];
  r.upright = a[9];
  int c = int(a[10]);
  r.gait.gait_class = (c >= 0 && c < int(std::size(kGaitClasses))) ? kGaitClasses[c] : "none";
  r.gait.steps_left = int(a[11]);
  r.gait.steps_right = int(a[12]);
  r.gait.double_support = a[13];
  r.gait.flight = a[14];
  r.gait.max_tilt_deg = a[15];
  r.excess_tilt = a[16];
  return r;
}

}  // namespace gaitevo
