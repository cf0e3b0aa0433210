#pragma once
// What a trial reports: TrialResult and its gait summary, and their transport form.
#include <array>
#include <string>

namespace gaitevo {

// Gait summary over the trial (issue 5): how the robot moved, not only how far.
struct GaitSummary {
  std::string gait_class = "none";  // walk, skate, hop, lunge, shuffle, stand, none
  int steps_left = 0;               // touch-downs of the left foot
  int steps_right = 0;              // touch-downs of the right foot
  double double_support = 0.0;      // fraction of control steps with both feet down
  double flight = 0.0;              // fraction of control steps with no foot down
  double max_tilt_deg = 0.0;        // largest torso tilt from upright, degrees
};

struct TrialResult {
  double distance_m = 0.0;    // horizontal distance of the centre of mass, start to end/fall
  double forward_m = 0.0;     // progress of the centre of mass along +x
  double speed_mps = 0.0;     // distance_m / duration
  bool fell = false;          // the fall criterion fired
  double fall_time_s = 0.0;   // simulated time of the fall (0 when it did not fall)
  double time_s = 0.0;        // simulated time the trial ran, the hold (fitness.hold_s) included
  int steps = 0;              // physics steps taken
  bool diverged = false;      // status "diverged": NaN or an exploding body
  double fitness = 0.0;       // what the GA maximises (0 when diverged)
  double upright = 0.0;       // mean of cos(torso tilt) over the trial, 0..1
  double excess_tilt = 0.0;   // mean tilt beyond fitness.tilt_limit_deg over the trial, rad
  GaitSummary gait;

  std::string status() const { return diverged ? "diverged" : "ok"; }
};

// TrialResult as a fixed array of doubles for MPI transport (gait class as its index).
inline constexpr int kPackedResultSize = 17;
std::array<double, kPackedResultSize> pack(const TrialResult& r);
TrialResult unpack(const std::array<double, kPackedResultSize>& a);

}  // namespace gaitevo
