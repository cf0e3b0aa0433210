#pragma once
// The detour planner (issue 12; controller.detour_rays, docs/MODEL.md "Detour planner"): a
// fixed stage between the course and the sensors. The course points the heading inputs at the
// next waypoint or a pursuit point on the path; a leg that brushes a tall box on the way is a
// fall. The planner maps what its own fan of level rays hits (the points, remembered for the
// trial) and, when one of them stands within the margin of the straight line to the goal,
// turns the goal aside to the nearest bearing whose line is clear. It reads only what the rays
// have seen, never the course's obstacle list.
#include <array>
#include <set>
#include <utility>
#include <vector>

#include "config.hpp"
#include "robot.hpp"
#include "sensors.hpp"
#include "state.hpp"
#include "world_spec.hpp"

namespace gaitevo {

// The planner's bearing step and its widest turn from the goal's bearing.
inline constexpr double kDetourStepDeg = 5.0;
inline constexpr double kDetourMaxDeg = 90.0;
// The memory's grid, m: a point is stored when no stored point lies in its cell of this size.
inline constexpr double kDetourCellM = 0.05;
// A side kept is left for the other only when the other is clear this many steps sooner.
inline constexpr int kDetourHysteresisSteps = 2;

// The side a blocked line turns to (+1 left, -1 right), from what each side costs (deg: the
// turn from the goal's bearing to its first clear bearing, with controller.detour_choice =
// "least_turn" the turn from the torso's heading to it; infinite: no clear bearing), the side of
// the detour under way (0: none) and the torso's heading relative to the goal's bearing (rad,
// + left): the cheaper side; a side under way is kept unless the other costs
// kDetourHysteresisSteps steps less or the kept one is not clear at all; a tie with no side
// under way goes to the side faced.
int detour_side(double left_deg, double right_deg, int current_side, double facing_rad);

class DetourPlanner {
 public:
  DetourPlanner(const RobotSpec& spec, const WorldSpec& scene, const ControllerConfig& cc);
  bool active() const { return rays_.active(); }
  // At each control step: scans and remembers, then sets s.goal to `goal` (what the course
  // stage points at) or, when its line is blocked, to the point as far away on the nearest
  // clear bearing. A clear line leaves `goal` bit for bit.
  void steer(State& s, const std::array<double, 2>& goal);
  // The points remembered so far (world x, y), in the order first seen.
  const std::vector<std::array<double, 2>>& seen() const { return seen_; }

 private:
  using Vec2 = std::array<double, 2>;
  void remember(const State& s);
  // Whether the line from `from` along `bearing` for `length` m keeps the margin to every point in `near`.
  bool clear(const Vec2& from, double bearing, double length, const std::vector<Vec2>& near) const;
  // The first step k (1..) at which bearing + side x k steps is clear, or a past-the-end k.
  int first_clear(const Vec2& from, double bearing, double length, int side, const std::vector<Vec2>& near) const;

  RangeFinder rays_;
  std::size_t torso_;
  double margin_, reach_;
  bool least_turn_;                        // controller.detour_choice = "least_turn"
  std::set<std::pair<long, long>> cells_;  // the kDetourCellM cells holding a remembered point
  std::vector<Vec2> seen_;
  std::vector<Vec2> scan_;                 // this step's hits (kept to reuse its storage)
  std::vector<Vec2> near_;                 // this step's points within reach (likewise)
  int side_ = 0;                           // +1 left, -1 right: the side of the current detour (0: none)
};

}  // namespace gaitevo
