// The world stage in ODE: bodies, joints and motors from the RobotSpec, static geoms from the
// WorldSpec, contacts through dSpaceCollide2, and the engine-neutral State read back.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>

#include <ode/ode.h>

#include "world.hpp"

namespace gaitevo {
namespace {

// RAII owners of ODE handles: bodies and joints belong to the world, geoms to their space.
struct WorldDeleter {
  void operator()(dxWorld* w) const { dWorldDestroy(w); }
};
struct SpaceDeleter {
  void operator()(dxSpace* s) const { dSpaceDestroy(s); }
};
struct JointGroupDeleter {
  void operator()(dxJointGroup* g) const { dJointGroupDestroy(g); }
};
using WorldHandle = std::unique_ptr<dxWorld, WorldDeleter>;
using SpaceHandle = std::unique_ptr<dxSpace, SpaceDeleter>;
using JointGroupHandle = std::unique_ptr<dxJointGroup, JointGroupDeleter>;

// Solver settings of the whole world (contacts have their own, per surface).
constexpr double kWorldErp = 0.2;            // joint error reduction
constexpr double kWorldCfm = 1e-5;           // joint constraint force mixing
constexpr double kContactLayerM = 0.001;     // m of penetration allowed before contacts push
constexpr int kMaxContactsPerPair = 4;
constexpr double kJointSeparationM = 0.05;   // m between a joint's anchors: the solver has failed

using Vec3 = std::array<double, 3>;

// Rotation about z by yaw applied to a vector.
Vec3 yawed(const Vec3& v, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]};
}

class OdeWorld final : public World {
 public:
  OdeWorld(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg, const StartPose& start)
      : spec_(spec), scene_(scene) {
    world_.reset(dWorldCreate());
    static_space_.reset(dSimpleSpaceCreate(nullptr));
    robot_space_.reset(dSimpleSpaceCreate(nullptr));
    contacts_.reset(dJointGroupCreate(0));
    dWorldID w = world_.get();
    dWorldSetGravity(w, 0, 0, -cfg.trial.gravity);
    dWorldSetQuickStepNumIterations(w, cfg.trial.solver_iterations);
    dWorldSetERP(w, kWorldErp);
    dWorldSetCFM(w, kWorldCfm);
    dWorldSetContactSurfaceLayer(w, kContactLayerM);
    damping_ = cfg.robot.joint_damping;
    double m_total = 0;
    for (const BodySpec& b : spec.bodies) m_total += b.mass;
    inv_mass_ = 1.0 / m_total;
    build_scene();
    build_bodies(start.yaw_rad);
    build_joints(start.yaw_rad);
    if (start.joint_power) watch_power();
    place(start);
    set_limits();
    for (dBodyID b : bodies_) dBodySetLinearVel(b, start.velocity[0], start.velocity[1], start.velocity[2]);
  }

  void collide(Contacts& touch) override {
    touch = Contacts{};
    touch_ = &touch;
    // Robot bodies in RobotSpec order, each against every static geom: the contact order
    // (which QuickStep's constraint order follows) is fixed by the two lists, and robot-robot
    // pairs are never tested.
    for (current_ = 0; current_ < robot_geoms_.size(); ++current_)
      dSpaceCollide2(robot_geoms_[current_], reinterpret_cast<dGeomID>(static_space_.get()), this, &OdeWorld::near);
    touch_ = nullptr;
  }

  void actuate(std::span<const double> speed) override {
    for (std::size_t i = 0; i < spec_.axes.size(); ++i) {
      const AxisSpec& a = spec_.axes[i];
      set_param(a, dParamVel, a.sign * speed[i]);
    }
    apply_damping();
  }

  void add_force(int body, const std::array<double, 3>& f) override {
    dBodyAddForce(bodies_[std::size_t(body)], f[0], f[1], f[2]);
  }

  void step(double dt) override {
    dWorldQuickStep(world_.get(), dt);
    dJointGroupEmpty(contacts_.get());
  }

  void observe(State& s) const override;
  bool diverged(const State& s, double max_speed) const override;

  void free_motors() {
    for (const AxisSpec& a : spec_.axes) set_param(a, dParamFMax, 0.0);
  }

  // What ODE's bodies and joints hold now (OdeReadback).
  OdeReadback readback() const {
    OdeReadback r;
    for (dBodyID b : bodies_) {
      dMass m;
      dBodyGetMass(b, &m);
      r.mass.push_back(m.mass);
      r.inertia.push_back({m.I[0], m.I[5], m.I[10]});
      r.inertia_offdiag.push_back(std::max({std::fabs(m.I[1]), std::fabs(m.I[2]), std::fabs(m.I[6])}));
    }
    r.axis = joint_axes();
    for (const AxisSpec& a : spec_.axes) r.range.push_back({get_param(a, dParamLoStop), get_param(a, dParamHiStop)});
    return r;
  }

  // World-frame axis of every robot axis (spec_.axes order) as ODE's joints hold it now: a
  // hinge's axis; a hip AMotor's axes 0 and 2, and axis 1 = axis 2 x axis 0 (ODE's Euler mode).
  std::vector<std::array<double, 3>> joint_axes() const {
    std::vector<std::array<double, 3>> out;
    for (const AxisSpec& a : spec_.axes) {
      const std::size_t j = std::size_t(a.joint);
      dVector3 v{0, 0, 0, 0};
      if (spec_.joints[j].type == JointType::Hinge) {
        dJointGetHingeAxis(joints_[j], v);
      } else if (a.dof != 1) {
        dJointGetAMotorAxis(motors_[j], a.dof, v);
      } else {
        dVector3 a0, a2;
        dJointGetAMotorAxis(motors_[j], 0, a0);
        dJointGetAMotorAxis(motors_[j], 2, a2);
        v[0] = a2[1] * a0[2] - a2[2] * a0[1];
        v[1] = a2[2] * a0[0] - a2[0] * a0[2];
        v[2] = a2[0] * a0[1] - a2[1] * a0[0];
      }
      out.push_back({v[0], v[1], v[2]});
    }
    return out;
  }

  void set_bodies(const std::vector<BodyState>& bodies) {
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      const BodyState& b = bodies[i];
      const dQuaternion q = {b.quat[0], b.quat[1], b.quat[2], b.quat[3]};
      dBodySetPosition(bodies_[i], b.pos[0], b.pos[1], b.pos[2]);
      dBodySetQuaternion(bodies_[i], q);
      dBodySetLinearVel(bodies_[i], b.vel[0], b.vel[1], b.vel[2]);
      dBodySetAngularVel(bodies_[i], b.omega[0], b.omega[1], b.omega[2]);
    }
  }

 private:
  static void near(void* data, dGeomID o1, dGeomID o2) {
    auto* self = static_cast<OdeWorld*>(data);
    const dGeomID robot = self->robot_geoms_[self->current_];
    self->contact(robot, o1 == robot ? o2 : o1);
  }
  void contact(dGeomID robot, dGeomID other);
  void build_scene();
  void build_bodies(double yaw);
  void build_joints(double yaw);
  void place(const StartPose& start);
  void watch_power();
  void set_limits();
  void apply_damping();
  double get_param(const AxisSpec& a, int param) const {
    if (spec_.joints[std::size_t(a.joint)].type == JointType::Hinge)
      return dJointGetHingeParam(joints_[std::size_t(a.joint)], param);
    return dJointGetAMotorParam(motors_[std::size_t(a.joint)], param + dParamGroup * a.dof);
  }
  void set_param(const AxisSpec& a, int param, double value) {
    if (spec_.joints[std::size_t(a.joint)].type == JointType::Hinge) {
      dJointSetHingeParam(joints_[std::size_t(a.joint)], param, value);
    } else {
      // dParamX, dParamX2, dParamX3 address AMotor axes 0, 1, 2.
      dJointSetAMotorParam(motors_[std::size_t(a.joint)], param + dParamGroup * a.dof, value);
    }
  }

  const RobotSpec& spec_;
  const WorldSpec& scene_;
  WorldHandle world_;
  SpaceHandle static_space_, robot_space_;
  JointGroupHandle contacts_;
  std::vector<dBodyID> bodies_;
  std::vector<dGeomID> robot_geoms_;   // per body
  std::vector<dJointID> joints_;       // per JointSpec
  std::vector<dJointID> motors_;       // AMotor per ball JointSpec
  // Constraint forces of the actuated joints (hinges, AMotors) in the last step, for the
  // joint power; reading them back does not change the simulation.
  struct Powered {
    dJointID joint;
    dBodyID body1, body2;
    std::unique_ptr<dJointFeedback> feedback;
  };
  std::vector<Powered> powered_;
  double damping_ = 0.0;
  double inv_mass_ = 1.0;              // 1 / total mass, 1/kg
  std::size_t current_ = 0;            // robot geom being collided
  Contacts* touch_ = nullptr;
};

void OdeWorld::build_scene() {
  for (std::size_t i = 0; i < scene_.geoms.size(); ++i) {
    const StaticGeom& g = scene_.geoms[i];
    dGeomID id = nullptr;
    switch (g.shape) {
      case StaticShape::Plane:
        id = dCreatePlane(static_space_.get(), g.normal[0], g.normal[1], g.normal[2], g.offset);
        break;
      case StaticShape::Box: {
        id = dCreateBox(static_space_.get(), g.size[0], g.size[1], g.size[2]);
        dGeomSetPosition(id, g.pos[0], g.pos[1], g.pos[2]);
        const dQuaternion q = {g.quat[0], g.quat[1], g.quat[2], g.quat[3]};
        dGeomSetQuaternion(id, q);
        break;
      }
      case StaticShape::Sphere:
        id = dCreateSphere(static_space_.get(), g.size[0]);
        dGeomSetPosition(id, g.pos[0], g.pos[1], g.pos[2]);
        break;
    }
    dGeomSetData(id, const_cast<StaticGeom*>(&g));
  }
}

void OdeWorld::build_bodies(double yaw) {
  dMatrix3 R;
  dRFromAxisAndAngle(R, 0, 0, 1, yaw);
  for (const BodySpec& b : spec_.bodies) {
    dBodyID body = dBodyCreate(world_.get());
    dMass m;
    dGeomID g = nullptr;
    switch (b.shape) {
      case Shape::Box:
        dMassSetBoxTotal(&m, b.mass, b.size[0], b.size[1], b.size[2]);
        g = dCreateBox(robot_space_.get(), b.size[0], b.size[1], b.size[2]);
        break;
      case Shape::Capsule:
        dMassSetCapsuleTotal(&m, b.mass, 3, b.size[0], b.size[1]);
        g = dCreateCapsule(robot_space_.get(), b.size[0], b.size[1]);
        break;
      case Shape::Sphere:
        dMassSetSphereTotal(&m, b.mass, b.size[0]);
        g = dCreateSphere(robot_space_.get(), b.size[0]);
        break;
    }
    dBodySetMass(body, &m);
    const Vec3 p = yaw == 0.0 ? b.pos : yawed(b.pos, yaw);
    dBodySetPosition(body, p[0], p[1], p[2]);
    if (yaw != 0.0) dBodySetRotation(body, R);
    dGeomSetBody(g, body);
    bodies_.push_back(body);
    robot_geoms_.push_back(g);
  }
}

void OdeWorld::build_joints(double yaw) {
  dWorldID w = world_.get();
  joints_.assign(spec_.joints.size(), nullptr);
  motors_.assign(spec_.joints.size(), nullptr);
  auto turned = [yaw](const Vec3& v) { return yaw == 0.0 ? v : yawed(v, yaw); };
  for (std::size_t j = 0; j < spec_.joints.size(); ++j) {
    const JointSpec& js = spec_.joints[j];
    dBodyID p = bodies_[std::size_t(js.parent)], c = bodies_[std::size_t(js.child)];
    const Vec3 anchor = turned(js.anchor), axis = turned(js.axis);
    switch (js.type) {
      case JointType::Fixed:
        joints_[j] = dJointCreateFixed(w, nullptr);
        dJointAttach(joints_[j], p, c);
        dJointSetFixed(joints_[j]);
        break;
      case JointType::Hinge:
        joints_[j] = dJointCreateHinge(w, nullptr);
        dJointAttach(joints_[j], p, c);
        dJointSetHingeAnchor(joints_[j], anchor[0], anchor[1], anchor[2]);
        dJointSetHingeAxis(joints_[j], axis[0], axis[1], axis[2]);
        break;
      case JointType::Ball: {
        joints_[j] = dJointCreateBall(w, nullptr);
        dJointAttach(joints_[j], p, c);
        dJointSetBallAnchor(joints_[j], anchor[0], anchor[1], anchor[2]);
        // Euler AMotor: axis 0 (flexion, lateral) fixed to the torso, axis 2 (abduction,
        // forward) fixed to the thigh; ODE derives axis 1 (rotation) between them.
        dJointID m = dJointCreateAMotor(w, nullptr);
        dJointAttach(m, p, c);
        dJointSetAMotorMode(m, dAMotorEuler);
        dJointSetAMotorNumAxes(m, 3);
        const Vec3 lateral = turned({0, 1, 0}), forward = turned({1, 0, 0});
        dJointSetAMotorAxis(m, 0, 1, lateral[0], lateral[1], lateral[2]);
        dJointSetAMotorAxis(m, 2, 2, forward[0], forward[1], forward[2]);
        motors_[j] = m;
        break;
      }
    }
  }
}

// Feedback on the actuated joints (hinges, AMotors): their forces and torques in each step.
void OdeWorld::watch_power() {
  for (std::size_t j = 0; j < spec_.joints.size(); ++j) {
    const JointSpec& js = spec_.joints[j];
    dJointID actuated = js.type == JointType::Hinge ? joints_[j] : js.type == JointType::Ball ? motors_[j] : nullptr;
    if (!actuated) continue;
    powered_.push_back({actuated, bodies_[std::size_t(js.parent)], bodies_[std::size_t(js.child)],
                        std::make_unique<dJointFeedback>()});
    dJointSetFeedback(actuated, powered_.back().feedback.get());
  }
}

// After the joints hold their reference pose: feet turned about their ankles, all raised.
void OdeWorld::place(const StartPose& start) {
  if (start.foot_pitch_rad != 0.0) {
    for (const JointSpec& js : spec_.joints) {
      if (js.child != spec_.left_foot && js.child != spec_.right_foot) continue;
      // Toes up is a rotation by -pitch about the lateral (+y) axis, through the ankle.
      const Vec3 axis = yawed({0, 1, 0}, start.yaw_rad), anchor = yawed(js.anchor, start.yaw_rad);
      dMatrix3 turn, R;
      dRFromAxisAndAngle(turn, axis[0], axis[1], axis[2], -start.foot_pitch_rad);
      dBodyID foot = bodies_[std::size_t(js.child)];
      dMultiply0_333(R, turn, dBodyGetRotation(foot));
      const dReal* p = dBodyGetPosition(foot);
      const dVector3 rel = {p[0] - anchor[0], p[1] - anchor[1], p[2] - anchor[2], 0};
      dVector3 moved;
      dMultiply0_331(moved, turn, rel);
      dBodySetRotation(foot, R);
      dBodySetPosition(foot, anchor[0] + moved[0], anchor[1] + moved[1], anchor[2] + moved[2]);
    }
  }
  if (start.pitch_rad != 0.0)
    for (dBodyID b : bodies_) {
      const dReal* p = dBodyGetPosition(b);
      const dReal* R = dBodyGetRotation(b);
      std::array<double, 3> pos{p[0], p[1], p[2]};
      std::array<double, 9> rot{R[0], R[1], R[2], R[4], R[5], R[6], R[8], R[9], R[10]};
      tilt_pose(start, pos, rot);
      const dMatrix3 M = {rot[0], rot[1], rot[2], 0, rot[3], rot[4], rot[5], 0, rot[6], rot[7], rot[8], 0};
      dBodySetRotation(b, M);
      dBodySetPosition(b, pos[0], pos[1], pos[2]);
    }
  if (start.lift_m != 0.0 || start.offset[0] != 0.0 || start.offset[1] != 0.0)
    for (dBodyID b : bodies_) {
      const dReal* p = dBodyGetPosition(b);
      dBodySetPosition(b, p[0] + start.offset[0], p[1] + start.offset[1], p[2] + start.lift_m);
    }
}

// Stops and force limits, in ODE's sign: ode angle = sign x anatomical angle.
void OdeWorld::set_limits() {
  for (const AxisSpec& a : spec_.axes) {
    const auto [lo, hi] = engine_range(a);
    set_param(a, dParamLoStop, lo);
    set_param(a, dParamHiStop, hi);
    set_param(a, dParamFMax, a.max_torque);
    set_param(a, dParamVel, 0.0);
  }
}

void OdeWorld::apply_damping() {
  if (damping_ <= 0) return;
  for (std::size_t j = 0; j < spec_.joints.size(); ++j) {
    const JointSpec& js = spec_.joints[j];
    if (js.type == JointType::Hinge) {
      dJointAddHingeTorque(joints_[j], -damping_ * dJointGetHingeAngleRate(joints_[j]));
    } else if (js.type == JointType::Ball) {
      dJointID m = motors_[j];
      dJointAddAMotorTorques(m, -damping_ * dJointGetAMotorAngleRate(m, 0), -damping_ * dJointGetAMotorAngleRate(m, 1),
                             -damping_ * dJointGetAMotorAngleRate(m, 2));
    }
  }
}

void OdeWorld::contact(dGeomID robot, dGeomID other) {
  dContactGeom cg[kMaxContactsPerPair];
  const int n = dCollide(robot, other, kMaxContactsPerPair, cg, sizeof(dContactGeom));
  if (n <= 0) return;
  const auto* sg = static_cast<const StaticGeom*>(dGeomGetData(other));
  const int bi = int(current_);
  if (bi == spec_.left_foot) touch_->left = true;
  else if (bi == spec_.right_foot) touch_->right = true;
  else if (sg->role == "ground") touch_->other = true;
  else touch_->obstacle = true;
  const Surface& surface = scene_.surfaces[std::size_t(sg->surface)];
  for (int k = 0; k < n; ++k) {
    dContact c;
    std::memset(&c, 0, sizeof c);
    c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    c.surface.mu = surface.friction;
    c.surface.soft_erp = surface.erp;
    c.surface.soft_cfm = surface.cfm;
    c.geom = cg[k];
    dJointID cj = dJointCreateContact(world_.get(), contacts_.get(), &c);
    dJointAttach(cj, bodies_[current_], nullptr);
  }
}

void OdeWorld::observe(State& s) const {
  const std::size_t nb = bodies_.size();
  s.bodies.resize(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    BodyState& b = s.bodies[i];
    const dReal* p = dBodyGetPosition(bodies_[i]);
    const dReal* q = dBodyGetQuaternion(bodies_[i]);
    const dReal* R = dBodyGetRotation(bodies_[i]);
    const dReal* v = dBodyGetLinearVel(bodies_[i]);
    const dReal* w = dBodyGetAngularVel(bodies_[i]);
    b.pos = {p[0], p[1], p[2]};
    b.quat = {q[0], q[1], q[2], q[3]};
    b.rot = {R[0], R[1], R[2], R[4], R[5], R[6], R[8], R[9], R[10]};  // ODE rows are padded to 4
    b.vel = {v[0], v[1], v[2]};
    b.omega = {w[0], w[1], w[2]};
  }
  // Mechanical power of the joints: the work rate of their forces and torques on both bodies.
  s.joint_power = 0.0;
  for (const Powered& j : powered_) {
    const dJointFeedback& f = *j.feedback;
    const dReal *v1 = dBodyGetLinearVel(j.body1), *w1 = dBodyGetAngularVel(j.body1);
    const dReal *v2 = dBodyGetLinearVel(j.body2), *w2 = dBodyGetAngularVel(j.body2);
    double p = 0.0;
    for (int k = 0; k < 3; ++k) p += f.f1[k] * v1[k] + f.t1[k] * w1[k] + f.f2[k] * v2[k] + f.t2[k] * w2[k];
    s.joint_power += std::fabs(p);
  }
  // The centre of mass: the mass-weighted mean of the bodies' positions and velocities.
  s.com = {0, 0, 0};
  s.com_vel = {0, 0, 0};
  for (std::size_t i = 0; i < nb; ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      s.com[k] += spec_.bodies[i].mass * s.bodies[i].pos[k];
      s.com_vel[k] += spec_.bodies[i].mass * s.bodies[i].vel[k];
    }
  for (std::size_t k = 0; k < 3; ++k) {
    s.com[k] *= inv_mass_;
    s.com_vel[k] *= inv_mass_;
  }
  const std::size_t na = spec_.axes.size();
  s.angle.resize(na);
  s.rate.resize(na);
  for (std::size_t i = 0; i < na; ++i) {
    const AxisSpec& a = spec_.axes[i];
    const dJointID j = joints_[std::size_t(a.joint)];
    if (spec_.joints[std::size_t(a.joint)].type == JointType::Hinge) {
      s.angle[i] = a.sign * dJointGetHingeAngle(j);
      s.rate[i] = a.sign * dJointGetHingeAngleRate(j);
    } else {
      const dJointID m = motors_[std::size_t(a.joint)];
      s.angle[i] = a.sign * dJointGetAMotorAngle(m, a.dof);
      s.rate[i] = a.sign * dJointGetAMotorAngleRate(m, a.dof);
    }
  }
}

bool OdeWorld::diverged(const State& s, double max_speed) const {
  if (bodies_diverged(s, max_speed)) return true;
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

}  // namespace

std::array<double, 3> body_inertia(const BodySpec& b) {
  dMass m;
  switch (b.shape) {
    case Shape::Box: dMassSetBoxTotal(&m, b.mass, b.size[0], b.size[1], b.size[2]); break;
    case Shape::Capsule: dMassSetCapsuleTotal(&m, b.mass, 3, b.size[0], b.size[1]); break;
    case Shape::Sphere: dMassSetSphereTotal(&m, b.mass, b.size[0]); break;
  }
  return {m.I[0], m.I[5], m.I[10]};  // the diagonal of ODE's padded 3x4 matrix
}

std::unique_ptr<World> make_ode_world(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg,
                                      const StartPose& start) {
  return std::make_unique<OdeWorld>(spec, scene, cfg, start);
}

void ode_read_joints(const RobotSpec& spec, const Config& cfg, State& s) {
  ode_prepare_trial();
  const WorldSpec empty;
  OdeWorld world(spec, empty, cfg, StartPose{});
  world.set_bodies(s.bodies);
  State read;
  world.observe(read);
  s.rate = read.rate;
  // ODE computes an AMotor's Euler angles while it steps (and keeps them): a step of 1e-12 s
  // with the motors off computes them at this pose and moves nothing measurably.
  world.free_motors();
  world.step(1e-12);
  world.observe(read);
  s.angle = read.angle;
}

OdeReadback ode_readback(const RobotSpec& spec, const Config& cfg) {
  ode_prepare_trial();
  const WorldSpec empty;
  return OdeWorld(spec, empty, cfg, StartPose{}).readback();
}

void ode_prepare_trial() {
  static const bool done = [] {
    dInitODE2(0);
    return true;
  }();
  (void)done;
  // Per-thread collision data; a no-op when this thread already has it.
  dAllocateODEDataForThread(dAllocateMaskAll);
  dRandSetSeed(0);
}

}  // namespace gaitevo
