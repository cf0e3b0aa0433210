#include "terrain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gaitevo {

WorldSpec make_world_spec(const Config& cfg) {
  WorldSpec w;
  w.surfaces[0] = Surface{cfg.robot.friction, cfg.robot.contact_erp, cfg.robot.contact_cfm};
  StaticGeom ground;  // the plane z = 0
  w.geoms.push_back(ground);
  return w;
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
