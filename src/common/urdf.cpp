#include "urdf.hpp"

#include <vector>

#include "mjcf.hpp"
#include "text.hpp"
#include "world.hpp"

namespace gaitevo {
namespace {

using Vec3 = std::array<double, 3>;

std::string num(double v) { return format_g17(v); }
std::string vec(const Vec3& v) { return num(v[0]) + " " + num(v[1]) + " " + num(v[2]); }
Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

std::string inertial(const Vec3& origin, double mass, const Vec3& I) {
  return "    <inertial>\n      <origin xyz=\"" + vec(origin) + "\" rpy=\"0 0 0\"/>\n      <mass value=\"" + num(mass) +
         "\"/>\n      <inertia ixx=\"" + num(I[0]) + "\" ixy=\"0\" ixz=\"0\" iyy=\"" + num(I[1]) + "\" iyz=\"0\" izz=\"" +
         num(I[2]) + "\"/>\n    </inertial>\n";
}

// Visual and collision shapes of body b, its centre at `at` in the link frame.
std::string shapes(const BodySpec& b, const Vec3& at) {
  std::vector<std::pair<Vec3, std::string>> parts;
  switch (b.shape) {
    case Shape::Box: parts.push_back({at, "<box size=\"" + vec(b.size) + "\"/>"}); break;
    case Shape::Sphere: parts.push_back({at, "<sphere radius=\"" + num(b.size[0]) + "\"/>"}); break;
    case Shape::Capsule: {
      const double r = b.size[0], h = b.size[1] / 2;
      parts.push_back({at, "<cylinder radius=\"" + num(r) + "\" length=\"" + num(b.size[1]) + "\"/>"});
      parts.push_back({{at[0], at[1], at[2] + h}, "<sphere radius=\"" + num(r) + "\"/>"});
      parts.push_back({{at[0], at[1], at[2] - h}, "<sphere radius=\"" + num(r) + "\"/>"});
      break;
    }
  }
  std::string out;
  for (const char* tag : {"visual", "collision"})
    for (const auto& [p, g] : parts)
      out += std::string("    <") + tag + ">\n      <origin xyz=\"" + vec(p) + "\" rpy=\"0 0 0\"/>\n      <geometry>" + g +
             "</geometry>\n    </" + tag + ">\n";
  return out;
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const Vec3& origin, const Vec3* axis, const AxisSpec* a, double max_speed) {
  std::string out = "  <joint name=\"" + name + "\" type=\"" + type + "\">\n    <parent link=\"" + parent +
                    "\"/>\n    <child link=\"" + child + "\"/>\n    <origin xyz=\"" + vec(origin) + "\" rpy=\"0 0 0\"/>\n";
  if (axis) out += "    <axis xyz=\"" + vec(*axis) + "\"/>\n";
  if (a) {
    const auto [lo, hi] = engine_range(*a);
    out += "    <limit lower=\"" + num(lo) + "\" upper=\"" + num(hi) + "\" effort=\"" + num(a->max_torque) +
           "\" velocity=\"" + num(max_speed) + "\"/>\n";
  }
  return out + "  </joint>\n";
}

}  // namespace

std::string urdf_text(const RobotSpec& spec, double max_joint_speed) {
  // Link frames sit at each body's parent joint (URDF's convention), parallel to the world at
  // the reference pose; the torso's at its centre.
  std::vector<Vec3> frame(spec.bodies.size());
  frame[std::size_t(spec.torso)] = spec.bodies[std::size_t(spec.torso)].pos;
  for (const JointSpec& js : spec.joints) frame[std::size_t(js.child)] = js.anchor;
  auto axis_of = [&](std::size_t j, int dof) { return axis_of_joint(spec, j, dof); };
  std::string out = "<?xml version=\"1.0\"?>\n<!-- written by gaitevo (src/common/urdf.cpp): docs/MODEL.md, \"URDF\"."
                    " The torso is a floating base; joint angles are ODE's (minus ODE's axes); no servo law, "
                    "contacts or ground. -->\n<robot name=\"gaitevo\">\n";
  for (std::size_t i = 0; i < spec.bodies.size(); ++i) {
    const BodySpec& b = spec.bodies[i];
    const Vec3 at = minus(b.pos, frame[i]);
    out += "  <link name=\"" + b.name + "\">\n" + inertial(at, b.mass, body_inertia(b)) + shapes(b, at) + "  </link>\n";
  }
  for (std::size_t j = 0; j < spec.joints.size(); ++j) {
    const JointSpec& js = spec.joints[j];
    const std::string parent = spec.bodies[std::size_t(js.parent)].name, child = spec.bodies[std::size_t(js.child)].name;
    const Vec3 origin = minus(js.anchor, frame[std::size_t(js.parent)]);
    if (js.type == JointType::Fixed) {
      out += joint(js.name, "fixed", parent, child, origin, nullptr, nullptr, 0.0);
    } else if (js.type == JointType::Hinge) {
      const Vec3 axis{-js.axis[0], -js.axis[1], -js.axis[2]};
      out += joint(axis_of(j, 0)->name, "revolute", parent, child, origin, &axis, axis_of(j, 0), max_joint_speed);
    } else {
      // A hip: flexion, rotation, abduction in ODE's Euler order, through two dummy links.
      const std::string d1 = js.name + "_dummy1", d2 = js.name + "_dummy2";
      const Vec3 zero{0, 0, 0}, I{kDummyInertia, kDummyInertia, kDummyInertia};
      for (const std::string& d : {d1, d2}) out += "  <link name=\"" + d + "\">\n" + inertial(zero, kDummyMass, I) + "  </link>\n";
      out += joint(axis_of(j, 0)->name, "revolute", parent, d1, origin, &kHipHingeAxes[0], axis_of(j, 0), max_joint_speed);
      out += joint(axis_of(j, 1)->name, "revolute", d1, d2, zero, &kHipHingeAxes[1], axis_of(j, 1), max_joint_speed);
      out += joint(axis_of(j, 2)->name, "revolute", d2, child, zero, &kHipHingeAxes[2], axis_of(j, 2), max_joint_speed);
    }
  }
  return out + "</robot>\n";
}

}  // namespace gaitevo
