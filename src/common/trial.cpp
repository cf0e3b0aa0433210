#include "trial.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <stdexcept>

#include <ode/ode.h>

#include "elman.hpp"

// Always-on check of an internal invariant (cannot happen for specs made by make_robot_spec).
#define GAITEVO_CHECK(cond, msg) \
  do {                           \
    if (!(cond)) throw std::logic_error(msg); \
  } while (0)

namespace gaitevo {
namespace {

// RAII owners of ODE handles: bodies and joints belong to the world, geoms to the space.
struct WorldDeleter {
  void operator()(dxWorld* w) const { dWorldDestroy(w); }
};
struct SpaceDeleter {
  void operator()(dxSpace* s) const { dSpaceDestroy(s); }
};
struct JointGroupDeleter {
  void operator()(dxJointGroup* g) const { dJointGroupDestroy(g); }
};
using World = std::unique_ptr<dxWorld, WorldDeleter>;
using Space = std::unique_ptr<dxSpace, SpaceDeleter>;
using JointGroup = std::unique_ptr<dxJointGroup, JointGroupDeleter>;

void ode_init_once() {
  static const bool done = [] {
    dInitODE2(0);
    return true;
  }();
  (void)done;
  // Per-thread collision data; a no-op when this thread already has it.
  dAllocateODEDataForThread(dAllocateMaskAll);
}

constexpr int kMaxContactsPerGeom = 4;
constexpr double kMinSwingS = 0.05;      // s off the ground before a touch-down counts as a step
constexpr double kLungeWindowS = 1.0;    // s before the fall examined for "progress by falling"
constexpr double kJointSeparationM = 0.05;  // m between a joint's anchors: the solver has failed

// The robot in an ODE world, built from a RobotSpec.
class Sim {
 public:
  Sim(const RobotSpec& spec, const Config& cfg) : spec_(spec) {
    world_.reset(dWorldCreate());
    space_.reset(dSimpleSpaceCreate(nullptr));
    contacts_.reset(dJointGroupCreate(0));
    dWorldID w = world_.get();
    dWorldSetGravity(w, 0, 0, -cfg.trial.gravity);
    dWorldSetQuickStepNumIterations(w, cfg.trial.solver_iterations);
    dWorldSetERP(w, 0.2);
    dWorldSetCFM(w, 1e-5);
    dWorldSetContactSurfaceLayer(w, 0.001);
    ground_ = dCreatePlane(space_.get(), 0, 0, 1, 0);
    const RobotConfig& r = cfg.robot;
    friction_ = r.friction;
    erp_ = r.contact_erp;
    cfm_ = r.contact_cfm;

    for (const BodySpec& b : spec.bodies) {
      dBodyID body = dBodyCreate(w);
      dMass m;
      dGeomID g = nullptr;
      switch (b.shape) {
        case Shape::Box:
          dMassSetBoxTotal(&m, b.mass, b.size[0], b.size[1], b.size[2]);
          g = dCreateBox(space_.get(), b.size[0], b.size[1], b.size[2]);
          break;
        case Shape::Capsule:
          dMassSetCapsuleTotal(&m, b.mass, 3, b.size[0], b.size[1]);
          g = dCreateCapsule(space_.get(), b.size[0], b.size[1]);
          break;
        case Shape::Sphere:
          dMassSetSphereTotal(&m, b.mass, b.size[0]);
          g = dCreateSphere(space_.get(), b.size[0]);
          break;
      }
      dBodySetMass(body, &m);
      dBodySetPosition(body, b.pos[0], b.pos[1], b.pos[2]);
      dGeomSetBody(g, body);
      bodies_.push_back(body);
      geoms_.push_back(g);
    }
    joints_.assign(spec.joints.size(), nullptr);
    motors_.assign(spec.joints.size(), nullptr);
    for (std::size_t j = 0; j < spec.joints.size(); ++j) {
      const JointSpec& js = spec.joints[j];
      dBodyID p = bodies_[std::size_t(js.parent)], c = bodies_[std::size_t(js.child)];
      switch (js.type) {
        case JointType::Fixed:
          joints_[j] = dJointCreateFixed(w, nullptr);
          dJointAttach(joints_[j], p, c);
          dJointSetFixed(joints_[j]);
          break;
        case JointType::Hinge:
          joints_[j] = dJointCreateHinge(w, nullptr);
          dJointAttach(joints_[j], p, c);
          dJointSetHingeAnchor(joints_[j], js.anchor[0], js.anchor[1], js.anchor[2]);
          dJointSetHingeAxis(joints_[j], js.axis[0], js.axis[1], js.axis[2]);
          break;
        case JointType::Ball: {
          joints_[j] = dJointCreateBall(w, nullptr);
          dJointAttach(joints_[j], p, c);
          dJointSetBallAnchor(joints_[j], js.anchor[0], js.anchor[1], js.anchor[2]);
          // Euler AMotor: axis 0 (flexion, lateral) fixed to the torso, axis 2 (abduction,
          // forward) fixed to the thigh; ODE derives axis 1 (rotation) between them.
          dJointID m = dJointCreateAMotor(w, nullptr);
          dJointAttach(m, p, c);
          dJointSetAMotorMode(m, dAMotorEuler);
          dJointSetAMotorNumAxes(m, 3);
          dJointSetAMotorAxis(m, 0, 1, 0, 1, 0);
          dJointSetAMotorAxis(m, 2, 2, 1, 0, 0);
          motors_[j] = m;
          break;
        }
      }
    }
    // Stops and force limits, in ODE's sign: ode angle = sign x anatomical angle.
    for (const AxisSpec& a : spec.axes) {
      double lo = a.sign > 0 ? a.min_rad : -a.max_rad;
      double hi = a.sign > 0 ? a.max_rad : -a.min_rad;
      set_param(a, dParamLoStop, lo);
      set_param(a, dParamHiStop, hi);
      set_param(a, dParamFMax, a.max_torque);
      set_param(a, dParamVel, 0.0);
    }
    damping_ = r.joint_damping;
    double m_total = 0;
    for (auto& b : spec.bodies) m_total += b.mass;
    inv_mass_ = 1.0 / m_total;
  }

  // Anatomical angle of an actuated axis, radians.
  double angle(const AxisSpec& a) const {
    const JointSpec& js = spec_.joints[std::size_t(a.joint)];
    double ode = js.type == JointType::Hinge ? dJointGetHingeAngle(joints_[std::size_t(a.joint)])
                                             : dJointGetAMotorAngle(motors_[std::size_t(a.joint)], a.dof);
    return a.sign * ode;
  }
  double angle_rate(const AxisSpec& a) const {
    const JointSpec& js = spec_.joints[std::size_t(a.joint)];
    double ode = js.type == JointType::Hinge ? dJointGetHingeAngleRate(joints_[std::size_t(a.joint)])
                                             : dJointGetAMotorAngleRate(motors_[std::size_t(a.joint)], a.dof);
    return a.sign * ode;
  }
  // Commands the axis' motor speed in anatomical sign, rad/s.
  void set_speed(const AxisSpec& a, double v) { set_param(a, dParamVel, a.sign * v); }

  void apply_damping() {
    if (damping_ <= 0) return;
    for (std::size_t j = 0; j < spec_.joints.size(); ++j) {
      const JointSpec& js = spec_.joints[j];
      if (js.type == JointType::Hinge) {
        dJointAddHingeTorque(joints_[j], -damping_ * dJointGetHingeAngleRate(joints_[j]));
      } else if (js.type == JointType::Ball) {
        dJointID m = motors_[j];
        dJointAddAMotorTorques(m, -damping_ * dJointGetAMotorAngleRate(m, 0),
                               -damping_ * dJointGetAMotorAngleRate(m, 1),
                               -damping_ * dJointGetAMotorAngleRate(m, 2));
      }
    }
  }

  // Collides every body with the ground; creates contact joints. Returns flags for
  // this step: which foot touches, and whether any other body does.
  struct Touch {
    bool left = false, right = false, other = false;
  };
  Touch collide() {
    Touch t;
    dContactGeom cg[kMaxContactsPerGeom];
    for (std::size_t i = 0; i < geoms_.size(); ++i) {
      int n = dCollide(geoms_[i], ground_, kMaxContactsPerGeom, cg, sizeof(dContactGeom));
      if (n <= 0) continue;
      int bi = int(i);
      if (bi == spec_.left_foot) t.left = true;
      else if (bi == spec_.right_foot) t.right = true;
      else t.other = true;
      for (int k = 0; k < n; ++k) {
        dContact c;
        std::memset(&c, 0, sizeof c);
        c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
        c.surface.mu = friction_;
        c.surface.soft_erp = erp_;
        c.surface.soft_cfm = cfm_;
        c.geom = cg[k];
        dJointID cj = dJointCreateContact(world_.get(), contacts_.get(), &c);
        dJointAttach(cj, bodies_[i], nullptr);
      }
    }
    return t;
  }

  void step(double dt) {
    dWorldQuickStep(world_.get(), dt);
    dJointGroupEmpty(contacts_.get());
  }

  // Mass-weighted mean over the bodies of a per-body vector (position, velocity).
  std::array<double, 3> mass_mean(const dReal* (*of)(dBodyID)) const {
    std::array<double, 3> c{0, 0, 0};
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      const dReal* p = of(bodies_[i]);
      for (int k = 0; k < 3; ++k) c[std::size_t(k)] += spec_.bodies[i].mass * p[k];
    }
    for (auto& v : c) v *= inv_mass_;
    return c;
  }
  std::array<double, 3> com() const { return mass_mean(dBodyGetPosition); }
  std::array<double, 3> com_velocity() const { return mass_mean(dBodyGetLinearVel); }
  const dReal* torso_rotation() const { return dBodyGetRotation(bodies_[std::size_t(spec_.torso)]); }
  const dReal* torso_angular_velocity() const { return dBodyGetAngularVel(bodies_[std::size_t(spec_.torso)]); }
  double torso_height() const { return dBodyGetPosition(bodies_[std::size_t(spec_.torso)])[2]; }

  // NaN, a body flying off, or a joint coming apart.
  bool diverged(double max_speed) const {
    for (dBodyID b : bodies_) {
      const dReal* p = dBodyGetPosition(b);
      const dReal* v = dBodyGetLinearVel(b);
      const dReal* w = dBodyGetAngularVel(b);
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(p[k]) || !std::isfinite(v[k]) || !std::isfinite(w[k]) || std::fabs(p[k]) > 1e4)
          return true;
      if (v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > max_speed * max_speed) return true;
      if (w[0] * w[0] + w[1] * w[1] + w[2] * w[2] > 1e4) return true;  // > 100 rad/s
    }
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      dVector3 a1, a2;
      const JointSpec& js = spec_.joints[j];
      if (js.type == JointType::Hinge) {
        dJointGetHingeAnchor(joints_[j], a1);
        dJointGetHingeAnchor2(joints_[j], a2);
      } else if (js.type == JointType::Ball) {
        dJointGetBallAnchor(joints_[j], a1);
        dJointGetBallAnchor2(joints_[j], a2);
      } else {
        continue;
      }
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += (a1[k] - a2[k]) * (a1[k] - a2[k]);
      if (!(d2 < kJointSeparationM * kJointSeparationM)) return true;
    }
    return false;
  }

  void push(const std::array<double, 3>& v) {
    for (dBodyID b : bodies_) dBodySetLinearVel(b, v[0], v[1], v[2]);
  }

  void append_frame(double t, std::vector<double>& row) const {
    row.clear();
    row.push_back(t);
    for (dBodyID b : bodies_) {
      const dReal* p = dBodyGetPosition(b);
      const dReal* q = dBodyGetQuaternion(b);
      row.insert(row.end(), {p[0], p[1], p[2], q[0], q[1], q[2], q[3]});
    }
  }

  void hash_into(std::uint64_t& h) const {
    for (dBodyID b : bodies_) {
      const dReal* p = dBodyGetPosition(b);
      const dReal* q = dBodyGetQuaternion(b);
      double v[7] = {p[0], p[1], p[2], q[0], q[1], q[2], q[3]};
      const unsigned char* bytes = reinterpret_cast<const unsigned char*>(v);
      for (std::size_t i = 0; i < sizeof v; ++i) {
        h ^= bytes[i];
        h *= 1099511628211ull;
      }
    }
  }

 private:
  void set_param(const AxisSpec& a, int param, double value) {
    const JointSpec& js = spec_.joints[std::size_t(a.joint)];
    if (js.type == JointType::Hinge) {
      dJointSetHingeParam(joints_[std::size_t(a.joint)], param, value);
    } else {
      // dParamX, dParamX2, dParamX3 address AMotor axes 0, 1, 2.
      dJointSetAMotorParam(motors_[std::size_t(a.joint)], param + dParamGroup * a.dof, value);
    }
  }

  const RobotSpec& spec_;
  World world_;
  Space space_;
  JointGroup contacts_;
  dGeomID ground_ = nullptr;
  std::vector<dBodyID> bodies_;
  std::vector<dGeomID> geoms_;
  std::vector<dJointID> joints_;  // per JointSpec
  std::vector<dJointID> motors_;  // AMotor per ball JointSpec
  double friction_, erp_, cfm_, damping_ = 0, inv_mass_ = 1;
};

double clamp1(double x) { return std::clamp(x, -1.0, 1.0); }

// Torso tilt from upright (radians), from its rotation matrix (row-major 3x4).
double tilt_of(const dReal* R) { return std::acos(std::clamp(double(R[10]), -1.0, 1.0)); }

// Torso pitch (+ leaning forward) and roll (+ leaning right), radians, from its up axis.
double pitch_of(const dReal* R) { return std::atan2(R[2], R[10]); }
double roll_of(const dReal* R) { return std::atan2(-R[6], R[10]); }
// The torso's angular velocity w (world frame) about its own lateral (pitch) and forward
// (roll) axes, rad/s.
double pitch_rate_of(const dReal* R, const dReal* w) { return R[1] * w[0] + R[5] * w[1] + R[9] * w[2]; }
double roll_rate_of(const dReal* R, const dReal* w) { return R[0] * w[0] + R[4] * w[1] + R[8] * w[2]; }

}  // namespace

TrialResult run_trial(const RobotSpec& spec, std::span<const double> genes, const Config& cfg,
                      TrialRecording* rec, const TrialOptions& options, std::uint64_t* pose_hash) {
  ode_init_once();
  dRandSetSeed(0);  // QuickStep reorders constraints with ODE's process-wide generator

  const TrialConfig& tc = cfg.trial;
  const ElmanTopology topo = topology_for(spec);
  const bool replay = options.replay_commands != nullptr;
  std::unique_ptr<ElmanNet> net, net_right;
  if (!replay) {
    net = std::make_unique<ElmanNet>(topo, genes, cfg.controller.weight_range, cfg.controller.sigmoid_alpha);
    if (topo.mirrored)
      net_right = std::make_unique<ElmanNet>(topo, genes, cfg.controller.weight_range, cfg.controller.sigmoid_alpha);
  }
  // Mirrored control: which axis each network output drives, and how the right side's
  // copy sees the inputs (left and right swapped; lateral quantities and the clock negated).
  std::vector<std::size_t> axis_of_left, axis_of_right, mirror_src;
  std::vector<double> mirror_sign;
  if (topo.mirrored) {
    auto index_of = [](const std::vector<std::string>& names, const std::string& n) {
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == n) return i;
      throw std::logic_error("mirrored controller: no counterpart named " + n);
    };
    std::vector<std::string> axis_names;
    for (auto& a : spec.axes) axis_names.push_back(a.name);
    for (auto& n : axis_names)
      if (n.rfind("l_", 0) == 0) {
        axis_of_left.push_back(index_of(axis_names, n));
        axis_of_right.push_back(index_of(axis_names, "r_" + n.substr(2)));
      }
    for (auto& n : spec.input_names) {
      std::string other = n;
      if (n.rfind("l_", 0) == 0) other = "r_" + n.substr(2);
      else if (n.rfind("r_", 0) == 0) other = "l_" + n.substr(2);
      mirror_src.push_back(index_of(spec.input_names, other));
      const bool flip = n == "heading_sin" || n == "torso_roll" || n == "torso_roll_rate" ||
                        n == "clock_sin" || n == "clock_cos";
      mirror_sign.push_back(flip ? -1.0 : 1.0);
    }
  }
  Eigen::VectorXd input_right(topo.inputs);

  Sim sim(spec, cfg);
  sim.push(options.push_velocity);
  const std::size_t n_axes = spec.axes.size();
  const long trial_steps = std::lround(tc.duration / tc.dt);
  // fitness.hold_s: the trial goes on unrecorded; only a fall (or divergence) in it counts.
  const long total_steps = trial_steps + std::lround(cfg.fitness.hold_s / tc.dt);
  const long ctrl_every = std::max(1L, std::lround(tc.control_dt / tc.dt));
  const bool range_mapping = cfg.controller.output_mapping == "range";
  const double two_pi_f = 2 * std::numbers::pi * cfg.controller.clock_hz;
  const double vel_scale = 1.0 / cfg.controller.angular_velocity_scale;
  const double tilt_gain = 180.0 / (std::numbers::pi * cfg.controller.tilt_scale_deg);
  const double gain = cfg.robot.servo_gain, vmax = cfg.robot.max_joint_speed;
  const double fall_tilt = tc.fall_tilt_deg * std::numbers::pi / 180.0;
  // Output low-pass (equation 1's time constant), exact for a constant input over a step.
  const double tau = cfg.controller.output_tau;
  const double smooth = tau > 0 ? 1.0 - std::exp(-tc.dt * double(ctrl_every) / tau) : 1.0;

  // Balance reflex (controller.posture_*, step_kv): the hip axes it acts on, per side.
  const ControllerConfig& cc = cfg.controller;
  const bool reflex = cc.posture_kp != 0 || cc.posture_kd != 0 || cc.step_kv != 0;
  std::array<std::size_t, 2> hip_flex{n_axes, n_axes}, hip_abd{n_axes, n_axes};
  for (std::size_t i = 0; i < n_axes; ++i) {
    const std::string& n = spec.axes[i].name;
    const std::size_t side = n.rfind("l_", 0) == 0 ? 0 : 1;
    if (n.ends_with("hip_flexion")) hip_flex[side] = i;
    if (n.ends_with("hip_abduction")) hip_abd[side] = i;
  }
  GAITEVO_CHECK(!reflex || (hip_flex[0] < n_axes && hip_flex[1] < n_axes && hip_abd[0] < n_axes && hip_abd[1] < n_axes),
                "run_trial: the balance reflex needs both hips' flexion and abduction axes");

  Eigen::VectorXd input(topo.inputs);
  std::vector<double> target(n_axes), output(n_axes, 0.0), speed(n_axes, 0.0), raw(n_axes, 0.0);
  for (std::size_t i = 0; i < n_axes; ++i) target[i] = spec.axes[i].rest_rad;

  if (rec) {
    rec->world = WorldSpec{};
    rec->world.surfaces[0] = Surface{cfg.robot.friction, cfg.robot.contact_erp, cfg.robot.contact_cfm};
    rec->world.geoms.push_back(StaticGeom{});  // the ground plane z = 0
    rec->trace.clear();
    rec->frames.clear();
    rec->commands.clear();
    rec->trace_columns = {"time_s"};
    for (auto& a : spec.axes) rec->trace_columns.push_back(a.name + "_angle_rad");
    for (auto& a : spec.axes) rec->trace_columns.push_back(a.name + "_output");
    for (const char* c : {"com_x_m", "com_y_m", "com_z_m", "l_contact", "r_contact"})
      rec->trace_columns.push_back(c);
  }

  TrialResult res;
  const auto com0 = sim.com();
  const double torso_z0 = sim.torso_height();
  std::array<double, 3> com_end = com0, com_fall = com0;
  std::uint64_t hash = 1469598103934665603ull;

  // Gait bookkeeping, per control step.
  bool down[2] = {true, true};
  double off_since[2] = {0, 0};
  int steps_of[2] = {0, 0};
  long ctrl_samples = 0, both_down = 0, none_down = 0;
  double upright_sum = 0, max_tilt = 0, excess_sum = 0;
  const double tilt_limit = cfg.fitness.tilt_limit_deg * std::numbers::pi / 180.0;
  std::vector<std::array<double, 2>> com_history;  // horizontal CoM per control step
  bool other_contact = false;
  // The fall criterion (docs/MODEL.md), for the trial and the hold alike.
  auto fallen = [&](double tilt) {
    return sim.torso_height() < tc.fall_height_fraction * torso_z0 || tilt > fall_tilt ||
           (tc.fall_on_body_contact && other_contact);
  };

  double t = 0;
  long step = 0;
  const long last_step = replay ? std::min<long>(total_steps, long(options.replay_commands->size())) : total_steps;
  for (; step < last_step; ++step) {
    // 1 - Contacts of this step, computed fresh: nothing carries over from a previous trial.
    Sim::Touch touch = sim.collide();
    other_contact |= touch.other;
    const bool control = step % ctrl_every == 0;

    // 2 - Sensors and network, at the control rate.
    if (control && !replay) {
      int k = 0;
      input(k++) = touch.left ? 1.0 : -1.0;
      input(k++) = touch.right ? 1.0 : -1.0;
      for (auto& a : spec.axes)
        if (spec.joints[std::size_t(a.joint)].type == JointType::Hinge)
          input(k++) = clamp1(2 * (sim.angle(a) - a.min_rad) / (a.max_rad - a.min_rad) - 1);
      for (auto& a : spec.axes)
        if (spec.joints[std::size_t(a.joint)].type == JointType::Ball) input(k++) = clamp1(sim.angle_rate(a) * vel_scale);
      const dReal* R = sim.torso_rotation();
      const double yaw = std::atan2(R[4], R[0]);
      input(k++) = std::sin(yaw);
      input(k++) = std::cos(yaw);
      if (cfg.controller.tilt_inputs) {
        input(k++) = clamp1(pitch_of(R) * tilt_gain);
        input(k++) = clamp1(roll_of(R) * tilt_gain);
      }
      if (cfg.controller.gyro_inputs) {
        // torso angular velocity about its own lateral (pitch) and forward (roll) axes
        const dReal* w = sim.torso_angular_velocity();
        input(k++) = clamp1(pitch_rate_of(R, w) * vel_scale);
        input(k++) = clamp1(roll_rate_of(R, w) * vel_scale);
      }
      if (cfg.controller.clock_inputs) {
        input(k++) = std::sin(two_pi_f * t);
        input(k++) = std::cos(two_pi_f * t);
      }
      GAITEVO_CHECK(k == topo.inputs, "run_trial: the RobotSpec's inputs do not match cfg.controller");
      const Eigen::VectorXd& out = net->step(input);
      if (topo.mirrored) {
        for (Eigen::Index i = 0; i < topo.inputs; ++i)
          input_right(i) = mirror_sign[std::size_t(i)] * input(Eigen::Index(mirror_src[std::size_t(i)]));
        const Eigen::VectorXd& out_r = net_right->step(input_right);
        for (std::size_t j = 0; j < axis_of_left.size(); ++j) {
          raw[axis_of_left[j]] = out(Eigen::Index(j));
          raw[axis_of_right[j]] = out_r(Eigen::Index(j));
        }
      } else {
        for (std::size_t i = 0; i < n_axes; ++i) raw[i] = out(Eigen::Index(i));
      }
      for (std::size_t i = 0; i < n_axes; ++i) {
        const AxisSpec& a = spec.axes[i];
        if (tau > 0) output[i] += smooth * (raw[i] - output[i]);
        else output[i] = raw[i];
        const double o = output[i];
        if (range_mapping) target[i] = a.min_rad + 0.5 * (o + 1) * (a.max_rad - a.min_rad);
        else target[i] = a.rest_rad + (o >= 0 ? o * (a.max_rad - a.rest_rad) : o * (a.rest_rad - a.min_rad));
      }
      if (reflex) {
        // The torso's lean and its rates (as the tilt and gyro inputs); the CoM velocity in
        // the world frame.
        const dReal* R = sim.torso_rotation();
        const dReal* w = sim.torso_angular_velocity();
        const double pitch = pitch_of(R), roll = roll_of(R);
        const double pitch_rate = pitch_rate_of(R, w), roll_rate = roll_rate_of(R, w);
        const auto v = sim.com_velocity();
        const bool on_ground[2] = {touch.left, touch.right};
        for (std::size_t side = 0; side < 2; ++side) {
          // A leaning torso turns about the stance hip: less flexion brings it back, and more
          // abduction on the side it leans away from (left: +roll; right: -roll).
          const double away = side == 0 ? 1.0 : -1.0;
          double df, da;
          if (on_ground[side]) {
            df = -(cc.posture_kp * pitch + cc.posture_kd * pitch_rate);
            da = away * (cc.posture_kp * roll + cc.posture_kd * roll_rate);
          } else {
            // The swing foot lands further along the CoM's motion: forward with v_x, outward
            // (left: +y, right: -y) with v_y.
            df = cc.step_kv * v[0];
            da = away * cc.step_kv * v[1];
          }
          for (auto [i, d] : {std::pair{hip_flex[side], df}, std::pair{hip_abd[side], da}}) {
            const AxisSpec& a = spec.axes[i];
            target[i] = std::clamp(target[i] + d, a.min_rad, a.max_rad);
          }
        }
      }
    }

    // 3 - Servos: joint speed towards the target (or the recorded command).
    if (replay) {
      const auto& cmd = (*options.replay_commands)[std::size_t(step)];
      for (std::size_t i = 0; i < n_axes; ++i) sim.set_speed(spec.axes[i], cmd[i]);
    } else {
      for (std::size_t i = 0; i < n_axes; ++i) {
        const AxisSpec& a = spec.axes[i];
        speed[i] = std::clamp(gain * (target[i] - sim.angle(a)), -vmax, vmax);
        sim.set_speed(a, speed[i]);
      }
      if (rec && rec->want_commands) rec->commands.push_back(speed);
    }
    sim.apply_damping();

    // 4 - Physics.
    sim.step(tc.dt);
    t = double(step + 1) * tc.dt;
    if (options.hash_poses || pose_hash) sim.hash_into(hash);
    if (replay) continue;

    // 5 - Bookkeeping at the control rate: divergence, fall, gait, recording.
    // (at the end of each control period, so a trial of T seconds has T / control_dt rows)
    const bool last = step + 1 == trial_steps || step + 1 == total_steps;
    if ((step + 1) % ctrl_every != 0 && !last) continue;
    if (step + 1 > trial_steps) {  // the hold
      const bool down = sim.diverged(tc.diverge_speed) || fallen(tilt_of(sim.torso_rotation()));
      other_contact = false;
      if (down) {
        ++step;
        break;
      }
      continue;
    }
    if (sim.diverged(tc.diverge_speed)) {
      res.diverged = true;
      ++step;  // this step was taken
      break;
    }
    const dReal* R = sim.torso_rotation();
    const double tilt = tilt_of(R);
    const auto c = sim.com();
    com_end = c;
    ++ctrl_samples;
    upright_sum += std::cos(tilt);
    excess_sum += std::max(0.0, tilt - tilt_limit);
    max_tilt = std::max(max_tilt, tilt);
    com_history.push_back({c[0], c[1]});
    const bool feet[2] = {touch.left, touch.right};
    for (int f = 0; f < 2; ++f) {
      if (feet[f] && !down[f] && t - off_since[f] >= kMinSwingS) ++steps_of[f];
      if (!feet[f] && down[f]) off_since[f] = t;
      down[f] = feet[f];
    }
    both_down += (touch.left && touch.right) ? 1 : 0;
    none_down += (!touch.left && !touch.right) ? 1 : 0;
    if (rec && rec->want_trace) {
      std::vector<double> row{t};
      for (auto& a : spec.axes) row.push_back(sim.angle(a));
      row.insert(row.end(), output.begin(), output.end());
      row.insert(row.end(), {c[0], c[1], c[2], touch.left ? 1.0 : 0.0, touch.right ? 1.0 : 0.0});
      rec->trace.push_back(std::move(row));
    }
    if (rec && rec->want_frames) {
      std::vector<double> row;
      sim.append_frame(t, row);
      rec->frames.push_back(std::move(row));
    }
    const bool fallen_now = fallen(tilt);
    other_contact = false;
    if (fallen_now && !res.fell) {
      res.fell = true;
      res.fall_time_s = t;
      com_fall = c;
      if (tc.stop_on_fall) {
        ++step;
        break;
      }
    }
  }
  if (pose_hash) *pose_hash = hash;
  res.steps = int(step);
  res.time_s = double(step) * tc.dt;
  if (replay) return res;

  const auto& c_end = (res.fell && tc.stop_on_fall) ? com_fall : com_end;
  const double dx = c_end[0] - com0[0], dy = c_end[1] - com0[1];
  res.distance_m = std::sqrt(dx * dx + dy * dy);
  res.forward_m = dx;
  res.speed_mps = res.distance_m / tc.duration;
  res.upright = ctrl_samples > 0 ? upright_sum / double(ctrl_samples) : 0.0;
  res.excess_tilt = ctrl_samples > 0 ? excess_sum / double(ctrl_samples) : 0.0;

  GaitSummary& g = res.gait;
  g.steps_left = steps_of[0];
  g.steps_right = steps_of[1];
  g.double_support = ctrl_samples > 0 ? double(both_down) / double(ctrl_samples) : 0.0;
  g.flight = ctrl_samples > 0 ? double(none_down) / double(ctrl_samples) : 0.0;
  g.max_tilt_deg = max_tilt * 180.0 / std::numbers::pi;
  const int total_touch = g.steps_left + g.steps_right;
  if (res.diverged) {
    g.gait_class = "none";
  } else if (res.distance_m < 0.5) {
    g.gait_class = res.fell ? "none" : "stand";
  } else {
    // Progress by falling: most of the distance covered in the last second before the fall.
    double late = 0;
    if (res.fell && !com_history.empty()) {
      const std::size_t window = std::size_t(kLungeWindowS / (tc.dt * double(ctrl_every)));
      const auto& a = com_history[com_history.size() > window ? com_history.size() - 1 - window : 0];
      late = std::hypot(c_end[0] - a[0], c_end[1] - a[1]);
    }
    if (res.fell && late > 0.5 * res.distance_m) g.gait_class = "lunge";
    else if (g.flight > 0.2) g.gait_class = "hop";
    else if (std::min(g.steps_left, g.steps_right) < 2 && total_touch >= 2) g.gait_class = "skate";
    else if (total_touch < 2 || res.distance_m / double(std::max(1, total_touch)) < 0.15) g.gait_class = "shuffle";
    else g.gait_class = "walk";
  }
  res.fitness = 0.0;
  if (!res.diverged) {
    const FitnessConfig& fc = cfg.fitness;
    double f = fc.measure == "forward" ? std::max(0.0, res.forward_m) : res.distance_m;
    // Survived: to the fall, else to where the simulation ended (a fall in the hold ends it).
    const double span = tc.duration + fc.hold_s;
    const double alive = res.fell ? res.fall_time_s : res.time_s;
    if (fc.survival_power > 0) f *= std::pow(std::clamp(alive / span, 0.0, 1.0), fc.survival_power);
    f += fc.survival_weight * alive;
    f *= 1.0 - fc.upright_weight + fc.upright_weight * res.upright;
    if (fc.tilt_weight > 0) f *= std::exp(-fc.tilt_weight * res.excess_tilt);
    if (res.fell) f *= fc.fallen_factor;
    res.fitness = std::isfinite(f) ? f : 0.0;
  } else {
    res.distance_m = res.forward_m = res.speed_mps = 0.0;
  }
  return res;
}

TrialResult evaluate(const RobotSpec& spec, std::span<const double> genes, const Config& cfg,
                     TrialRecording* recording) {
  TrialResult r = run_trial(spec, genes, cfg, recording);
  const double p = cfg.fitness.robust_push;
  const std::array<std::array<double, 3>, 8> pushes{{{0, p, 0}, {0, -p, 0}, {p, 0, 0}, {-p, 0, 0},
                                                      {p, p, 0}, {p, -p, 0}, {-p, p, 0}, {-p, -p, 0}}};
  for (int k = 1; k < cfg.fitness.robust_trials; ++k) {
    TrialOptions push;
    push.push_velocity = pushes[std::size_t(k - 1)];
    r.fitness = std::min(r.fitness, run_trial(spec, genes, cfg, nullptr, push).fitness);
  }
  return r;
}

TrialResult evaluate_genes(const Config& cfg, std::span<const double> genes) {
  const RobotSpec spec = make_robot_spec(cfg);
  return evaluate(spec, genes, cfg);
}

}  // namespace gaitevo
