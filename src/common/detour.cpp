#include "detour.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace gaitevo {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;
constexpr int kMaxSteps = int(kDetourMaxDeg / kDetourStepDeg);

// The planner's rays: the network's level-ray geometry with the planner's count and spread.
ControllerConfig planner_rays(ControllerConfig cc) {
  cc.range_rays = cc.detour_rays;
  cc.range_fov_deg = cc.detour_fov_deg;
  return cc;
}

// The low fan: the same rays at controller.detour_low_height_m (none when it is 0).
ControllerConfig low_rays(const ControllerConfig& cc) {
  ControllerConfig low = planner_rays(cc);
  low.range_height_m = cc.detour_low_height_m;
  if (cc.detour_low_height_m <= 0) low.range_rays = 0;
  return low;
}

}  // namespace

DetourPlanner::DetourPlanner(const RobotSpec& spec, const WorldSpec& scene, const ControllerConfig& cc)
    : rays_(spec, scene, planner_rays(cc)), low_rays_(spec, scene, low_rays(cc)), torso_(std::size_t(spec.torso)),
      reach_(cc.detour_reach_m), least_turn_(cc.detour_choice == "least_turn") {
  maps_[0].margin = cc.detour_margin_m;
  maps_[1].margin = cc.detour_low_margin_m;
}

void DetourPlanner::remember(const RangeFinder& rays, const State& s, Map& map) {
  if (!rays.active()) return;
  scan_.clear();
  rays.hits(s, scan_);
  for (const Vec2& p : scan_)
    if (map.cells.insert({std::lround(p[0] / kDetourCellM), std::lround(p[1] / kDetourCellM)}).second)
      map.seen.push_back(p);
}

bool DetourPlanner::clear(const Vec2& from, double bearing, double length) const {
  const double dx = std::cos(bearing), dy = std::sin(bearing);
  for (const Map& map : maps_)
    for (const Vec2& p : map.near) {
      const double rx = p[0] - from[0], ry = p[1] - from[1];
      const double along = rx * dx + ry * dy, across = std::fabs(rx * dy - ry * dx);
      if (along <= 0) continue;  // behind: being passed or passed
      if (along <= length ? across < map.margin : std::hypot(along - length, across) < map.margin) return false;
    }
  return true;
}

int DetourPlanner::first_clear(const Vec2& from, double bearing, double length, int side) const {
  for (int k = 1; k <= kMaxSteps; ++k)
    if (clear(from, bearing + side * k * kDetourStepDeg * kRad, length)) return k;
  return kMaxSteps + 1;
}

void DetourPlanner::steer(State& s, const Vec2& goal) {
  s.goal = goal;
  remember(rays_, s, maps_[0]);
  remember(low_rays_, s, maps_[1]);
  const BodyState& torso = s.bodies[torso_];
  const Vec2 from{torso.pos[0], torso.pos[1]};
  const double distance = std::hypot(goal[0] - from[0], goal[1] - from[1]);
  if ((maps_[0].seen.empty() && maps_[1].seen.empty()) || distance < 1e-9) return;
  const double length = std::min(reach_, distance);
  // Only points that can be within the margin of a line this long matter.
  for (Map& map : maps_) {
    map.near.clear();
    for (const Vec2& p : map.seen)
      if (std::hypot(p[0] - from[0], p[1] - from[1]) < length + map.margin) map.near.push_back(p);
  }
  const double bearing = std::atan2(goal[1] - from[1], goal[0] - from[0]);
  if (clear(from, bearing, length)) {
    side_ = 0;
    return;
  }
  const int left = first_clear(from, bearing, length, +1), right = first_clear(from, bearing, length, -1);
  if (std::min(left, right) > kMaxSteps) return;  // no clear bearing within 90 deg: the goal as it is
  const double facing = std::remainder(yaw_of(torso.rot) - bearing, 2 * std::numbers::pi);
  // What turning to a side costs, deg: the steps from the goal's bearing, or the turn from the heading.
  const auto cost = [&](int steps, int side) {
    if (steps > kMaxSteps) return std::numeric_limits<double>::infinity();
    const double turn = side * steps * kDetourStepDeg;
    return least_turn_ ? std::fabs(std::remainder(turn * kRad - facing, 2 * std::numbers::pi)) / kRad : std::fabs(turn);
  };
  side_ = detour_side(cost(left, +1), cost(right, -1), side_, facing);
  const double turned = bearing + side_ * (side_ > 0 ? left : right) * kDetourStepDeg * kRad;
  s.goal = {from[0] + length * std::cos(turned), from[1] + length * std::sin(turned)};
}

int detour_side(double left, double right, int current, double facing) {
  const int cheaper = left < right ? +1 : right < left ? -1 : 0;
  // A detour under way keeps its side unless the other costs kDetourHysteresisSteps steps less
  // (a kept side with no clear bearing, infinite, always loses: the difference is infinite).
  if (current != 0 && cheaper != current && std::fabs(left - right) < kDetourHysteresisSteps * kDetourStepDeg)
    return current;
  if (cheaper != 0) return cheaper;
  // A tie with no side kept: the side the torso already faces.
  return facing >= 0 ? +1 : -1;
}

}  // namespace gaitevo
