#pragma once
// The obstacle-gap stage (issue 12): how close the robot's limbs and head come to a course's
// tall obstacles while it is up. A leg that brushes a box ends the trial as a fall; a pass by
// 1 cm scores like a pass by 30 cm unless the fitness sees the gap (fitness.obstacle_gap_m,
// docs/MODEL.md "Obstacle gap").
#include <array>
#include <vector>

#include "course.hpp"
#include "result.hpp"
#include "robot.hpp"
#include "state.hpp"

namespace gaitevo {

// Obstacles at least this tall are measured (a generated course's tall boxes are 0.5-1.2 m,
// its low ones, stepped on or over, 2-6 cm).
inline constexpr double kGapObstacleMinHeightM = 0.25;
// The gap a trial reports when nothing came closer (and without tall obstacles), m: the
// largest fitness.obstacle_gap_m.
inline constexpr double kObstacleGapCapM = 1.0;

// Distance from point p to a box standing on the ground (0 inside), m.
double box_distance(const CourseObstacle& o, const std::array<double, 3>& p);

class ObstacleGap {
 public:
  ObstacleGap(const RobotSpec& spec, const Course& course);
  // At the end of each control period while the robot is up (no work without tall obstacles).
  void sample(const State& s);
  // The smallest gap so far, at most kObstacleGapCapM.
  double gap_m() const { return gap_; }
  void fill(TrialResult& r) const { r.course.obstacle_gap_m = gap_; }

 private:
  double gap_to(const CourseObstacle& o, const State& s) const;

  const RobotSpec& spec_;
  std::vector<CourseObstacle> boxes_;  // the tall obstacles
  std::vector<double> reach_;          // per box: the CoM's horizontal distance beyond which no limb is within the cap
  std::vector<int> limbs_;             // capsule and sphere bodies that are not feet
  double gap_ = kObstacleGapCapM;
};

}  // namespace gaitevo
