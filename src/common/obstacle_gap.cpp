#include "obstacle_gap.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gaitevo {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// Points sampled along a capsule's axis (its ends included): the gap is the smallest over
// them. A box edge across the axis between two points h apart is overstated by at most
// sqrt(r^2 + (h/2)^2) - r, about h^2 / (8 r): 1 mm on the robot's limbs (h 2-3 cm, r 4-10 cm).
constexpr int kAxisPoints = 17;

// m: the largest extent of a body: a box's diagonal, a capsule's length with both caps, a
// sphere's diameter.
double body_extent(const BodySpec& b) {
  switch (b.shape) {
    case Shape::Box: return std::hypot(b.size[0], b.size[1], b.size[2]);
    case Shape::Capsule: return b.size[1] + 2 * b.size[0];
    case Shape::Sphere: return 2 * b.size[0];
  }
  return 0.0;
}

// m: a bound on how far any point of the robot can be from its CoM, in any pose: the robot is
// one connected chain of bodies and the CoM lies within their hull, so no two of its points
// are farther apart than the sum of the bodies' extents.
double robot_reach(const RobotSpec& spec) {
  double sum = 0;
  for (const BodySpec& b : spec.bodies) sum += body_extent(b);
  return sum;
}
}  // namespace

double box_distance(const CourseObstacle& o, const std::array<double, 3>& p) {
  const double c = std::cos(o.yaw_deg * kDeg), s = std::sin(o.yaw_deg * kDeg);
  const double dx = p[0] - o.x, dy = p[1] - o.y;
  const double along = c * dx + s * dy, across = -s * dx + c * dy;
  const double out[3] = {std::max(0.0, std::fabs(along) - o.length / 2), std::max(0.0, std::fabs(across) - o.width / 2),
                         std::max(0.0, std::fabs(p[2] - o.height / 2) - o.height / 2)};
  return std::hypot(out[0], out[1], out[2]);
}

ObstacleGap::ObstacleGap(const RobotSpec& spec, const Course& course) : spec_(spec) {
  const double extent = robot_reach(spec);
  for (const CourseObstacle& o : course.obstacles) {
    if (o.height < kGapObstacleMinHeightM) continue;
    boxes_.push_back(o);
    reach_.push_back(std::hypot(o.length, o.width) / 2 + extent + kObstacleGapCapM);
  }
  for (std::size_t i = 0; i < spec.bodies.size(); ++i)
    if (!spec.bodies[i].is_foot && spec.bodies[i].shape != Shape::Box) limbs_.push_back(int(i));
}

double ObstacleGap::gap_to(const CourseObstacle& o, const State& s) const {
  double gap = kObstacleGapCapM;
  for (int i : limbs_) {
    const BodySpec& b = spec_.bodies[std::size_t(i)];
    const BodyState& at = s.bodies[std::size_t(i)];
    const double radius = b.size[0];
    const double length = b.shape == Shape::Capsule ? b.size[1] : 0.0;
    const std::array<double, 3> axis{at.rot[2], at.rot[5], at.rot[8]};  // the body's z in the world
    const int points = length > 0 ? kAxisPoints : 1;
    for (int k = 0; k < points; ++k) {
      const double u = points == 1 ? 0.0 : length * (double(k) / (points - 1) - 0.5);
      const std::array<double, 3> p{at.pos[0] + u * axis[0], at.pos[1] + u * axis[1], at.pos[2] + u * axis[2]};
      gap = std::min(gap, box_distance(o, p) - radius);
    }
  }
  return std::max(0.0, gap);
}

void ObstacleGap::sample(const State& s) {
  for (std::size_t k = 0; k < boxes_.size(); ++k)
    if (std::hypot(s.com[0] - boxes_[k].x, s.com[1] - boxes_[k].y) < reach_[k]) gap_ = std::min(gap_, gap_to(boxes_[k], s));
}

}  // namespace gaitevo
