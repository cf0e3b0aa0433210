#include "mjcf.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "text.hpp"
#include "world.hpp"

namespace gaitevo {
namespace {

using Vec3 = std::array<double, 3>;

std::string num(double v) { return format_g17(v); }
std::string vec(const Vec3& v) { return num(v[0]) + " " + num(v[1]) + " " + num(v[2]); }
std::string quat(const std::array<double, 4>& q) {
  return num(q[0]) + " " + num(q[1]) + " " + num(q[2]) + " " + num(q[3]);
}
Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

// The rotation that takes +z to the unit normal n (a plane's frame).
std::array<double, 4> z_to(const Vec3& n) {
  const Vec3 axis{-n[1], n[0], 0.0};  // z x n
  const double s = std::hypot(axis[0], axis[1]);
  if (s < 1e-15) return n[2] > 0 ? std::array<double, 4>{1, 0, 0, 0} : std::array<double, 4>{0, 1, 0, 0};
  const double angle = std::atan2(s, n[2]);
  const double h = std::sin(angle / 2) / s;
  return {std::cos(angle / 2), axis[0] * h, axis[1] * h, 0.0};
}

// Contact softness shared by every geom, so MuJoCo's mixing of two geoms changes nothing.
std::string contact_attrs(const TrialConfig& t) {
  return " condim=\"3\" solref=\"" + num(t.mujoco_contact_timeconst) + " " + num(t.mujoco_contact_dampratio) +
         "\" solimp=\"0.9 0.95 " + num(t.mujoco_contact_width) + "\"";
}

class Writer {
 public:
  Writer(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg, bool with_servos)
      : spec_(spec), scene_(scene), cfg_(cfg), with_servos_(with_servos) {
    children_.resize(spec.bodies.size());
    parent_joint_.assign(spec.bodies.size(), -1);
    for (std::size_t j = 0; j < spec.joints.size(); ++j) {
      children_[std::size_t(spec.joints[j].parent)].push_back(spec.joints[j].child);
      parent_joint_[std::size_t(spec.joints[j].child)] = int(j);
    }
  }

  std::string document() {
    const TrialConfig& t = cfg_.trial;
    out_ = "<mujoco model=\"gaitevo\">\n";
    out_ += "  <!-- written by gaitevo (src/common/mjcf.cpp); the mapping is docs/MODEL.md, \"MuJoCo\" -->\n";
    out_ += "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>\n";
    out_ += "  <option timestep=\"" + num(t.dt / t.mujoco_substeps) + "\" gravity=\"0 0 " + num(-t.gravity) +
            "\" integrator=\"" + (t.mujoco_integrator == "implicit" ? "implicit" : "Euler") +
            "\" iterations=\"" + std::to_string(t.mujoco_iterations) + "\" noslip_iterations=\"" + std::to_string(t.mujoco_noslip_iterations) + "\" cone=\"pyramidal\"/>\n";
    out_ += "  <size njmax=\"2000\" nconmax=\"400\"/>\n";
    out_ += "  <worldbody>\n";
    for (std::size_t i = 0; i < scene_.geoms.size(); ++i) static_geom(i);
    body(spec_.torso, 2);
    out_ += "  </worldbody>\n";
    actuators();
    keyframe();
    out_ += "</mujoco>\n";
    return out_;
  }

 private:
  void static_geom(std::size_t i) {
    const StaticGeom& g = scene_.geoms[i];
    const Surface& surface = scene_.surfaces[std::size_t(g.surface)];
    std::string a = "    <geom name=\"" + mjcf_static_name(i) + "\" contype=\"0\" conaffinity=\"1\" friction=\"" +
                    num(surface.friction) + " 0 0\"" + contact_attrs(cfg_.trial);
    switch (g.shape) {
      case StaticShape::Plane: {
        const Vec3 p{g.normal[0] * g.offset, g.normal[1] * g.offset, g.normal[2] * g.offset};
        a += " type=\"plane\" size=\"0 0 1\" pos=\"" + vec(p) + "\" quat=\"" + quat(z_to(g.normal)) + "\"";
        break;
      }
      case StaticShape::Box:
        a += " type=\"box\" size=\"" + vec({g.size[0] / 2, g.size[1] / 2, g.size[2] / 2}) + "\" pos=\"" + vec(g.pos) +
             "\" quat=\"" + quat(g.quat) + "\"";
        break;
      case StaticShape::Sphere:
        a += " type=\"sphere\" size=\"" + num(g.size[0]) + "\" pos=\"" + vec(g.pos) + "\"";
        break;
    }
    out_ += a + "/>\n";
  }

  void body(int b, int depth) {
    const BodySpec& bs = spec_.bodies[std::size_t(b)];
    const std::string pad(std::size_t(depth) * 2, ' ');
    const int pj = parent_joint_[std::size_t(b)];
    const Vec3 rel = pj < 0 ? bs.pos : minus(bs.pos, spec_.bodies[std::size_t(spec_.joints[std::size_t(pj)].parent)].pos);
    out_ += pad + "<body name=\"" + bs.name + "\" pos=\"" + vec(rel) + "\">\n";
    if (pj < 0) out_ += pad + "  <freejoint name=\"root\"/>\n";
    else joints(spec_.joints[std::size_t(pj)], bs, pad + "  ");
    const std::array<double, 3> I = body_inertia(bs);
    out_ += pad + "  <inertial pos=\"0 0 0\" mass=\"" + num(bs.mass) + "\" diaginertia=\"" + vec(I) + "\"/>\n";
    out_ += pad + "  <geom name=\"" + bs.name + "\" " + shape(bs) +
            " contype=\"1\" conaffinity=\"0\" friction=\"0 0 0\"" + contact_attrs(cfg_.trial) + "/>\n";
    for (int c : children_[std::size_t(b)]) body(c, depth + 1);
    out_ += pad + "</body>\n";
  }

  static std::string shape(const BodySpec& b) {
    switch (b.shape) {
      case Shape::Box: return "type=\"box\" size=\"" + vec({b.size[0] / 2, b.size[1] / 2, b.size[2] / 2}) + "\"";
      case Shape::Capsule: return "type=\"capsule\" size=\"" + num(b.size[0]) + " " + num(b.size[1] / 2) + "\"";
      case Shape::Sphere: return "type=\"sphere\" size=\"" + num(b.size[0]) + "\"";
    }
    return "";
  }

  // The joint that holds body `child` to its parent: nothing (welded), a hinge, or a hip's three.
  void joints(const JointSpec& js, const BodySpec& child, const std::string& pad) {
    if (js.type == JointType::Fixed) return;
    const std::size_t j = std::size_t(&js - spec_.joints.data());
    const Vec3 at = minus(js.anchor, child.pos);
    for (int dof = 0; dof < (js.type == JointType::Ball ? 3 : 1); ++dof) {
      const AxisSpec* a = axis_of_joint(spec_, j, dof);
      const Vec3 axis = js.type == JointType::Ball ? kHipHingeAxes[std::size_t(dof)]
                                                   : Vec3{-js.axis[0], -js.axis[1], -js.axis[2]};
      std::string line = pad + "<joint name=\"" + (a ? a->name : js.name + std::to_string(dof)) +
                         "\" type=\"hinge\" pos=\"" + vec(at) + "\" axis=\"" + vec(axis) + "\"";
      if (a) {
        const auto [lo, hi] = engine_range(*a);
        line += " range=\"" + num(lo) + " " + num(hi) + "\"";
        if (with_servos_)
          line += " frictionloss=\"" + num(a->max_torque) + "\" solreffriction=\"" +
                  num(cfg_.trial.mujoco_servo_timeconst) + " 1\" solimpfriction=\"" + num(kServoImpedance) + " " +
                  num(kServoImpedance) + " 0.001\"";
      }
      if (cfg_.robot.joint_damping > 0) line += " damping=\"" + num(cfg_.robot.joint_damping) + "\"";
      out_ += line + "/>\n";
    }
  }

  void actuators() {
    out_ += "  <actuator>\n";
    for (const AxisSpec& a : spec_.axes)
      out_ += "    <motor name=\"" + a.name + "\" joint=\"" + a.name + "\" gear=\"1\" ctrlrange=\"" +
              num(-a.max_torque) + " " + num(a.max_torque) + "\" forcerange=\"" + num(-a.max_torque) + " " +
              num(a.max_torque) + "\"/>\n";
    out_ += "  </actuator>\n";
  }

  // The reference pose: the torso where the RobotSpec puts it, every joint at 0.
  void keyframe() {
    std::string q = vec(spec_.bodies[std::size_t(spec_.torso)].pos) + " 1 0 0 0";
    for (const JointSpec& js : spec_.joints)
      for (int dof = 0; dof < (js.type == JointType::Ball ? 3 : js.type == JointType::Hinge ? 1 : 0); ++dof) q += " 0";
    out_ += "  <keyframe>\n    <key name=\"stand\" qpos=\"" + q + "\"/>\n  </keyframe>\n";
  }

  const RobotSpec& spec_;
  const WorldSpec& scene_;
  const Config& cfg_;
  const bool with_servos_;
  std::vector<std::vector<int>> children_;
  std::vector<int> parent_joint_;
  std::string out_;
};

}  // namespace

std::string mjcf_static_name(std::size_t i) { return "static_" + std::to_string(i); }

std::string mjcf_text(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg, bool with_servos) {
  return Writer(spec, scene, cfg, with_servos).document();
}

}  // namespace gaitevo
