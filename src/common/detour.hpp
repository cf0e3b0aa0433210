#pragma once
// The detour planner (issue 12; controller.detour_rays, docs/MODEL.md "Detour planner"): a
// fixed stage between the course and the sensors. The course points the heading inputs at the
// next waypoint or a pursuit point on the path; a leg that brushes a tall box on the way is a
// fall. The planner maps what its own fan of level rays hits (the points, remembered for the
// trial; with controller.detour_low_height_m a second fan near the ground maps the low boards
// too, in a map of its own) and, when a point stands within its map's margin of the straight
// line to the goal, turns the goal aside to the first clear bearing of one side (the side
// controller.detour_choice picks). It reads only what the rays have seen, never the course's
// obstacle list.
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
// A side kept is left for the other only when the other costs this many steps' worth (10 deg) less.
inline constexpr int kDetourHysteresisSteps = 2;

// The side a blocked line turns to (+1 left, -1 right), from what each side costs (deg: the
// turn from the goal's bearing to its first clear bearing, with controller.detour_choice =
// "least_turn" the turn from the torso's heading to it; infinite: no clear bearing), the side of
// the detour under way (0: none) and the torso's heading relative to the goal's bearing (rad,
// + left): the cheaper side; a side under way is kept unless the other costs
// kDetourHysteresisSteps steps less (a kept side with no clear bearing costs infinitely more);
// a tie with no side under way goes to the side faced. At least one side must be finite (the
// planner keeps the course's goal when neither is).
int detour_side(double left_deg, double right_deg, int current_side, double facing_rad);

class DetourPlanner {
 public:
  DetourPlanner(const RobotSpec& spec, const WorldSpec& scene, const ControllerConfig& cc);
  bool active() const { return rays_.active(); }
  // At each control step: scans and remembers, then sets s.goal to `goal` (what the course
  // stage points at) or, when its line is blocked, to the point as far away on the first
  // clear bearing of the side detour_side picks. A clear line leaves `goal` bit for bit.
  void steer(State& s, const std::array<double, 2>& goal);
  // The points remembered so far (world x, y), in the order first seen: by the fan at
  // range_height_m, and by the low fan (controller.detour_low_height_m; empty when off).
  const std::vector<std::array<double, 2>>& seen() const { return maps_[0].seen; }
  const std::vector<std::array<double, 2>>& seen_low() const { return maps_[1].seen; }

 private:
  using Vec2 = std::array<double, 2>;
  // What one fan remembers: the points its rays hit (the first in each kDetourCellM cell) and
  // the clearance the line keeps from them.
  struct Map {
    double margin = 0;
    std::set<std::pair<long, long>> cells;
    std::vector<Vec2> seen;
    std::vector<Vec2> near;  // this step's points within reach (kept to reuse its storage)
  };
  void remember(const RangeFinder& rays, const State& s, Map& map);
  // Whether the line from `from` along `bearing` for `length` m keeps each map's margin to its near points.
  bool clear(const Vec2& from, double bearing, double length) const;
  // The first step k (1..) at which bearing + side x k steps is clear, or a past-the-end k.
  int first_clear(const Vec2& from, double bearing, double length, int side) const;

  RangeFinder rays_;
  RangeFinder low_rays_;                   // controller.detour_low_height_m (inactive: none)
  std::size_t torso_;
  double reach_;
  bool least_turn_;                        // controller.detour_choice = "least_turn"
  std::array<Map, 2> maps_;                // the fan at range_height_m, the low fan
  std::vector<Vec2> scan_;                 // this step's hits (kept to reuse its storage)
  int side_ = 0;                           // +1 left, -1 right: the side of the current detour (0: none)
};

}  // namespace gaitevo
