#pragma once
// What the robot can touch and what a viewer draws: the static scene of a trial, engine-
// neutral (no ODE types). The world stage builds it into a physics engine; the trajectory
// JSON carries it to the replay (docs/REPORT.md, "world").
#include <array>
#include <string>
#include <vector>

namespace gaitevo {

// Contact parameters of one surface (the robot's feet and bodies against it).
struct Surface {
  double friction = 1.0;   // Coulomb coefficient
  double erp = 0.2;        // contact error reduction, 0..1
  double cfm = 1e-5;       // contact constraint force mixing
};

enum class StaticShape { Plane, Box, Sphere };

// One static geom. Planes: points p with normal . p = offset (normal unit length).
// Boxes: centre pos, orientation quat (w, x, y, z), full extents size. Spheres: centre pos,
// radius size[0].
struct StaticGeom {
  StaticShape shape = StaticShape::Plane;
  std::array<double, 3> normal{0, 0, 1};
  double offset = 0.0;                       // m
  std::array<double, 3> pos{0, 0, 0};        // m
  std::array<double, 4> quat{1, 0, 0, 0};    // w x y z
  std::array<double, 3> size{0, 0, 0};       // m
  std::string role = "ground";               // "ground", "obstacle", ... (drawing and contact rules)
  int surface = 0;                           // index into WorldSpec::surfaces
};

// A point of interest (a waypoint), drawn as a marker.
struct Marker {
  std::array<double, 3> pos{0, 0, 0};  // m
  double radius = 0.2;                 // m, drawn size
  std::string label;
};

// A line through points (a course's legs, a planned path).
struct Polyline {
  std::vector<std::array<double, 3>> points;  // m
  std::string role = "course";
};

struct WorldSpec {
  std::vector<Surface> surfaces = std::vector<Surface>(1);  // one default surface (not {Surface{}}:
                                                            // GCC 12 warns on that falsely)
  std::vector<StaticGeom> geoms;      // in the order the world creates them
  std::vector<Marker> markers;
  std::vector<Polyline> polylines;
};

}  // namespace gaitevo
