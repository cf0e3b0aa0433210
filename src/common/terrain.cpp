#include "terrain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace gaitevo {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

WorldSpec make_world_spec(const Config& cfg) { return make_world_spec(cfg, course_of(cfg.world)); }

WorldSpec make_world_spec(const Config& cfg, const Course& course) {
  WorldSpec w;
  w.surfaces[0] = Surface{cfg.robot.friction, cfg.robot.contact_erp, cfg.robot.contact_cfm};
  StaticGeom ground;  // the plane z = 0, or the incline through the origin
  if (cfg.world.slope_deg != 0.0) {
    const double a = cfg.world.slope_deg * kDeg;
    ground.normal = {-std::sin(a), 0.0, std::cos(a)};
  }
  w.geoms.push_back(ground);
  add_course(w, course);
  return w;
}

StartPose at_course_start(const Course& course, const WorldSpec& scene, StartPose pose) {
  if (course.empty()) return pose;
  pose.offset = {course.start[0], course.start[1]};
  pose.yaw_rad += course.start[2] * kDeg;
  pose.lift_m += ground_height(scene, course.start[0], course.start[1]) - ground_height(scene, 0, 0);
  return pose;
}

StartPose stand_on_terrain(const RobotSpec& spec, const WorldConfig& wc, StartPose pose) {
  if (pose.pitch_rad != 0.0) {  // tipped about the feet's front edge (forward) or back edge
    const BodySpec& f = spec.bodies[std::size_t(spec.left_foot)];
    pose.pitch_pivot_x = f.pos[0] + (pose.pitch_rad > 0 ? 0.5 : -0.5) * f.size[0];
  }
  if (wc.slope_deg == 0.0) return pose;
  const double a = wc.slope_deg * kDeg;
  pose.foot_pitch_rad = a;
  // The middle of a foot's sole, relative to its ankle, after turning it toes-up by a about
  // the lateral axis; then the lift that puts that point on the plane -sin(a) x + cos(a) z = 0.
  const BodySpec& foot = spec.bodies[std::size_t(spec.left_foot)];
  const JointSpec* ankle = nullptr;
  for (const JointSpec& j : spec.joints)
    if (j.child == spec.left_foot) ankle = &j;
  const double ox = foot.pos[0] - ankle->anchor[0], oz = foot.pos[2] - foot.size[2] / 2 - ankle->anchor[2];
  const double x = ankle->anchor[0] + ox * std::cos(a) - oz * std::sin(a);
  const double z = ankle->anchor[2] + ox * std::sin(a) + oz * std::cos(a);
  pose.lift_m = x * std::tan(a) - z;
  return pose;
}

double ground_height(const WorldSpec& scene, double x, double y) {
  double h = -std::numeric_limits<double>::infinity();
  for (const StaticGeom& g : scene.geoms) {
    if (g.shape != StaticShape::Plane || g.role != "ground" || g.normal[2] <= 0) continue;
    // normal . (x, y, z) = offset
    h = std::max(h, (g.offset - g.normal[0] * x - g.normal[1] * y) / g.normal[2]);
  }
  return std::isfinite(h) ? h : 0.0;
}

}  // namespace gaitevo
