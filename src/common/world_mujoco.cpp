// The world stage in MuJoCo 2.2 (issue 15): the robot and scene of mjcf.cpp compiled once per
// thread and document, one mjData per trial reset to the reference pose, and the same
// engine-neutral State as ODE's, read the way ODE's joints read (docs/MODEL.md, "MuJoCo").
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

#include "errors.hpp"
#include "mjcf.hpp"
#include "world.hpp"
#include "world_mujoco.hpp"

namespace gaitevo {
namespace {


// MuJoCo reports errors through a handler that must not return into the engine.
struct MujocoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
void on_mujoco_error(const char* msg) { throw MujocoError(std::string("MuJoCo: ") + msg); }
void on_mujoco_warning(const char*) {}  // warnings are counted in mjData::warning and checked per step

void install_handlers() {
  static const bool done = [] {
    mju_user_error = on_mujoco_error;
    mju_user_warning = on_mujoco_warning;
    return true;
  }();
  (void)done;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelHandle = std::unique_ptr<mjModel, ModelDeleter>;
using DataHandle = std::unique_ptr<mjData, DataDeleter>;
struct VfsDeleter {
  void operator()(mjVFS* v) const {
    mj_deleteVFS(v);
    delete v;
  }
};

ModelHandle compile(const std::string& xml) {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const char* name = "gaitevo.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, int(xml.size())) != 0) throw std::runtime_error("MuJoCo: VFS is full");
  const int i = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  char error[1000] = "";
  ModelHandle m(mj_loadXML(name, vfs.get(), error, sizeof error));
  if (!m) throw std::runtime_error(std::string("MuJoCo refused the generated MJCF: ") + error);
  return m;
}

// A compiled model and a data block per thread, kept while trials use the same document (a
// run's trials differ only in what the data holds, unless a condition changes the scene).
// One world at a time per thread uses them (a trial has one world): a second would reset the
// first's data, so it is refused.
struct Compiled {
  std::string xml;
  ModelHandle model;
  DataHandle data;
  bool in_use = false;
};
Compiled& compiled(const std::string& xml) {
  thread_local Compiled c;
  if (c.in_use) throw std::logic_error("MuJoCo world: a second world on one thread would share the first's data");
  if (!c.model || c.xml != xml) {
    ModelHandle model = compile(xml);  // a refusal leaves the cache as it was
    DataHandle data(mj_makeData(model.get()));
    if (!data) throw std::runtime_error("MuJoCo: mj_makeData failed");
    c.data = std::move(data);
    c.model = std::move(model);
    c.xml = xml;
  }
  mj_resetData(c.model.get(), c.data.get());
  c.in_use = true;
  return c;
}

// Holds the thread's compiled model for one world and gives it back when the world goes,
// also when the world's constructor throws after taking it (a member is destroyed then).
struct Lease {
  Compiled* held = nullptr;
  Lease() = default;
  Lease(const Lease&) = delete;
  Lease& operator=(const Lease&) = delete;
  ~Lease() {
    if (held) held->in_use = false;
  }
};

using Vec3 = std::array<double, 3>;

class MujocoWorld final : public World {
 public:
  MujocoWorld(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg, const StartPose& start)
      : spec_(spec), substeps_(cfg.trial.mujoco_substeps), mass_(total_mass(spec)), joint_power_(start.joint_power),
        target_(spec.axes.size(), 0.0), hip_limit_(spec.axes.size(), 0.0) {
    install_handlers();
    Compiled& c = compiled(mjcf_text(spec, scene, cfg));
    lease_.held = &c;
    m_ = c.model.get();
    d_ = c.data.get();
    map_names(scene);
    // MuJoCo raises a time constant below two of its steps to that (mjDSBL_REFSAFE off).
    servo_b_ = 2.0 / (kServoImpedance * std::max(cfg.trial.mujoco_servo_timeconst, 2.0 * m_->opt.timestep));
    place(start);
    mj_forward(m_, d_);
  }

  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;

  void collide(Contacts& touch) override {
    touch = Contacts{};
    guarded([&] { mj_step1(m_, d_); });
    for (int i = 0; i < d_->ncon; ++i) {
      const mjContact& c = d_->contact[i];
      const int b = std::max(robot_body_[std::size_t(c.geom1)], robot_body_[std::size_t(c.geom2)]);
      const int g = std::max(static_geom_[std::size_t(c.geom1)], static_geom_[std::size_t(c.geom2)]);
      if (b < 0 || g < 0) continue;
      if (b == spec_.left_foot) touch.left = true;
      else if (b == spec_.right_foot) touch.right = true;
      else if (static_role_[std::size_t(g)] == "ground") touch.other = true;
      else touch.obstacle = true;
    }
  }

  void actuate(std::span<const double> speed) override {
    for (std::size_t i = 0; i < spec_.axes.size(); ++i) target_[i] = spec_.axes[i].sign * speed[i];
    // ODE's hip motors drive what its readers read (observe): cos(rotation) x the flexion and
    // abduction Euler rates, the rotation rate itself; MuJoCo's hinges get the Euler rates.
    for (const Hip& h : hips_) {
      const double c = hip_rotation_cos(h);
      for (std::size_t k : {h.axis[0], h.axis[2]}) target_[k] /= c;
    }
  }

  void add_force(int body, const std::array<double, 3>& f) override {
    double* x = d_->xfrc_applied + 6 * body_id_[std::size_t(body)];
    for (int k = 0; k < 3; ++k) x[k] += f[std::size_t(k)];
  }

  void step(double) override {
    guarded([&] {
      for (int k = 0; k < substeps_; ++k) {
        if (k > 0) mj_step1(m_, d_);
        drive_servos();
        mj_step2(m_, d_);
      }
      // Poses and velocities of the new state, for observe (the next step1 redoes them).
      mj_kinematics(m_, d_);
      mj_comPos(m_, d_);
      mj_comVel(m_, d_);
    });
    std::fill(d_->xfrc_applied, d_->xfrc_applied + 6 * m_->nbody, 0.0);
    for (int w : {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC, mjWARN_CONTACTFULL, mjWARN_CNSTRFULL})
      if (d_->warning[w].number > 0) failed_ = true;
  }

  void observe(State& s) const override;
  bool diverged(const State& s, double max_speed) const override;

  void set_joints(std::span<const double> qpos_axes, std::span<const double> qvel_axes) {
    for (std::size_t i = 0; i < spec_.axes.size(); ++i) {
      d_->qpos[m_->jnt_qposadr[axis_joint_[i]]] = qpos_axes[i];
      d_->qvel[m_->jnt_dofadr[axis_joint_[i]]] = qvel_axes[i];
    }
    mj_forward(m_, d_);
  }

 private:
  struct Hip {
    std::array<std::size_t, 3> axis;  // RobotSpec axes of dof 0, 1, 2
  };

  // ODE's motors are constraints, solved with the contacts: each axis reaches its commanded
  // speed within its torque limit. MuJoCo's dof-friction rows are such constraints towards
  // speed 0 (|force| <= frictionloss = the torque limit, mjcf.cpp); after mj_step1 each row's
  // reference acceleration, aref = -B x efc_vel, is moved to -B x (efc_vel - target), so that
  // MuJoCo's solver drives the hinge to the commanded speed together with the contacts. B is
  // MuJoCo's damping of a friction row, 2 / (dmax x timeconst) (solreffriction,
  // solimpfriction of mjcf.cpp).
  // A hip's flexion and abduction rows act, in ODE, along ax1 x ax2 and ax0 x ax1: at most
  // FMax x cos(rotation) reaches the Euler coordinate, so their bound here is that.
  void drive_servos() {
    for (const Hip& h : hips_) {
      const double c = std::fabs(hip_rotation_cos(h));
      for (std::size_t k : {h.axis[0], h.axis[2]}) hip_limit_[k] = spec_.axes[k].max_torque * c;
    }
    for (int r = 0; r < d_->nefc; ++r) {
      if (d_->efc_type[r] != mjCNSTR_FRICTION_DOF) continue;
      const int axis = dof_axis_[std::size_t(d_->efc_id[r])];
      if (axis < 0) continue;
      d_->efc_aref[r] += servo_b_ * target_[std::size_t(axis)];
      if (hip_limit_[std::size_t(axis)] > 0) d_->efc_frictionloss[r] = hip_limit_[std::size_t(axis)];
    }
  }

  double hip_rotation_cos(const Hip& h) const { return std::cos(d_->qpos[m_->jnt_qposadr[axis_joint_[h.axis[1]]]]); }

  template <class F>
  void guarded(F&& f) {
    if (failed_) return;
    try {
      f();
    } catch (const MujocoError&) {
      failed_ = true;
    }
  }

  void map_names(const WorldSpec& scene) {
    robot_body_.assign(std::size_t(m_->ngeom), -1);
    static_geom_.assign(std::size_t(m_->ngeom), -1);
    for (std::size_t i = 0; i < spec_.bodies.size(); ++i) {
      const int id = mj_name2id(m_, mjOBJ_BODY, spec_.bodies[i].name.c_str());
      const int g = mj_name2id(m_, mjOBJ_GEOM, spec_.bodies[i].name.c_str());
      if (id < 0 || g < 0) throw std::logic_error("MJCF lacks body " + spec_.bodies[i].name);
      body_id_.push_back(id);
      robot_body_[std::size_t(g)] = int(i);
    }
    for (std::size_t i = 0; i < scene.geoms.size(); ++i) {
      const int g = mj_name2id(m_, mjOBJ_GEOM, mjcf_static_name(i).c_str());
      if (g < 0) throw std::logic_error("MJCF lacks geom " + mjcf_static_name(i));
      static_geom_[std::size_t(g)] = int(i);
      static_role_.push_back(scene.geoms[i].role);
    }
    for (std::size_t i = 0; i < spec_.axes.size(); ++i) {
      const int j = mj_name2id(m_, mjOBJ_JOINT, spec_.axes[i].name.c_str());
      if (j < 0) throw std::logic_error("MJCF lacks joint " + spec_.axes[i].name);
      axis_joint_.push_back(j);
    }
    dof_axis_.assign(std::size_t(m_->nv), -1);
    for (std::size_t i = 0; i < axis_joint_.size(); ++i) dof_axis_[std::size_t(m_->jnt_dofadr[axis_joint_[i]])] = int(i);
    for (std::size_t j = 0; j < spec_.joints.size(); ++j) {
      if (spec_.joints[j].type != JointType::Ball) continue;
      Hip h{};
      for (std::size_t i = 0; i < spec_.axes.size(); ++i)
        if (std::size_t(spec_.axes[i].joint) == j) h.axis[std::size_t(spec_.axes[i].dof)] = i;
      hips_.push_back(h);
    }
    root_qpos_ = m_->jnt_qposadr[mj_name2id(m_, mjOBJ_JOINT, "root")];
    root_dof_ = m_->jnt_dofadr[mj_name2id(m_, mjOBJ_JOINT, "root")];
  }

  // The start pose: the root turned by yaw about the origin, moved and raised; feet turned
  // about their ankles; every body given the start velocity.
  void place(const StartPose& start) {
    const Vec3 p = spec_.bodies[std::size_t(spec_.torso)].pos;
    const double c = std::cos(start.yaw_rad), s = std::sin(start.yaw_rad);
    double* q = d_->qpos + root_qpos_;
    q[0] = c * p[0] - s * p[1] + start.offset[0];
    q[1] = s * p[0] + c * p[1] + start.offset[1];
    q[2] = p[2] + start.lift_m;
    q[3] = std::cos(start.yaw_rad / 2);
    q[4] = q[5] = 0.0;
    q[6] = std::sin(start.yaw_rad / 2);
    if (start.pitch_rad != 0.0) {  // the same rigid tilt as ODE's place (tilt_pose)
      std::array<double, 3> pos{q[0] - start.offset[0], q[1] - start.offset[1], q[2] - start.lift_m};
      std::array<double, 9> rot{};
      mju_quat2Mat(rot.data(), q + 3);
      tilt_pose(start, pos, rot);
      q[0] = pos[0] + start.offset[0];
      q[1] = pos[1] + start.offset[1];
      q[2] = pos[2] + start.lift_m;
      mju_mat2Quat(q + 3, rot.data());
    }
    for (std::size_t i = 0; i < spec_.axes.size(); ++i) {
      const AxisSpec& a = spec_.axes[i];
      const int child = spec_.joints[std::size_t(a.joint)].child;
      // Toes up by foot_pitch is +foot_pitch on the ankle's anatomical axis.
      if (a.role == AxisRole::Ankle && (child == spec_.left_foot || child == spec_.right_foot))
        d_->qpos[m_->jnt_qposadr[axis_joint_[i]]] = a.sign * start.foot_pitch_rad;
    }
    for (int k = 0; k < 3; ++k) d_->qvel[root_dof_ + k] = start.velocity[std::size_t(k)];
  }

  const RobotSpec& spec_;
  const int substeps_;
  const double mass_;               // kg, the robot's total
  const bool joint_power_;
  Lease lease_;  // the thread's cache, which owns m_ and d_, held while this world lives
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::vector<int> body_id_;        // per RobotSpec body
  std::vector<int> robot_body_;     // per MuJoCo geom: RobotSpec body or -1
  std::vector<int> static_geom_;    // per MuJoCo geom: WorldSpec geom or -1
  std::vector<std::string> static_role_;
  std::vector<int> axis_joint_;     // per RobotSpec axis: MuJoCo joint
  std::vector<Hip> hips_;
  std::vector<double> target_;      // per axis: the commanded MuJoCo joint speed, rad/s
  std::vector<double> hip_limit_;   // per axis: a hip flexion/abduction row's bound (0: its own)
  std::vector<int> dof_axis_;       // per MuJoCo dof: the RobotSpec axis, or -1
  double servo_b_ = 0.0;            // 1/s: MuJoCo's damping of a friction row
  int root_qpos_ = 0, root_dof_ = 0;
  bool failed_ = false;             // an error or a bad-number warning: the trial has diverged
};

void MujocoWorld::observe(State& s) const {
  const std::size_t nb = spec_.bodies.size();
  s.bodies.resize(nb);
  s.com = {0, 0, 0};
  s.com_vel = {0, 0, 0};
  for (std::size_t i = 0; i < nb; ++i) {
    BodyState& b = s.bodies[i];
    const int id = body_id_[i];
    double v[6];
    mj_objectVelocity(m_, d_, mjOBJ_BODY, id, v, 0);
    for (std::size_t k = 0; k < 3; ++k) {
      b.pos[k] = d_->xipos[3 * id + int(k)];
      b.omega[k] = v[k];
      b.vel[k] = v[3 + k];
    }
    for (std::size_t k = 0; k < 4; ++k) b.quat[k] = d_->xquat[4 * id + int(k)];
    for (std::size_t k = 0; k < 9; ++k) b.rot[k] = d_->xmat[9 * id + int(k)];
    const double mi = spec_.bodies[i].mass;
    for (std::size_t k = 0; k < 3; ++k) {
      s.com[k] += mi * b.pos[k];
      s.com_vel[k] += mi * b.vel[k];
    }
  }
  for (std::size_t k = 0; k < 3; ++k) {
    s.com[k] /= mass_;
    s.com_vel[k] /= mass_;
  }
  const std::size_t na = spec_.axes.size();
  s.angle.resize(na);
  s.rate.resize(na);
  for (std::size_t i = 0; i < na; ++i) {
    s.angle[i] = spec_.axes[i].sign * d_->qpos[m_->jnt_qposadr[axis_joint_[i]]];
    s.rate[i] = spec_.axes[i].sign * d_->qvel[m_->jnt_dofadr[axis_joint_[i]]];
  }
  // ODE reads a hip's flexion and abduction rates as the Euler rates times cos(rotation)
  // (the relative angular velocity on ax1 x ax2 and ax0 x ax1), its rotation rate as the
  // Euler rate: docs/MODEL.md, "MuJoCo"; tests/mujoco checks it against ODE at a bent pose.
  for (const Hip& h : hips_) {
    const double c = hip_rotation_cos(h);
    for (std::size_t k : {h.axis[0], h.axis[2]}) s.rate[k] *= c;
  }
  s.joint_power = 0.0;
  if (joint_power_) {
    // Per joint: |sum over its hinges of (servo + limit force) x hinge rate|, as ODE's joint
    // feedback holds its motor and limit rows. The servo forces are the dof-friction rows'
    // (drive_servos), the limits the joint-limit rows' (efc_id: a joint, one dof per hinge).
    std::vector<double> p(spec_.joints.size(), 0.0);
    for (int r = 0; r < d_->nefc; ++r) {
      int dof = -1;
      if (d_->efc_type[r] == mjCNSTR_FRICTION_DOF) dof = d_->efc_id[r];
      else if (d_->efc_type[r] == mjCNSTR_LIMIT_JOINT) dof = m_->jnt_dofadr[d_->efc_id[r]];
      else continue;
      const int axis = dof_axis_[std::size_t(dof)];
      if (axis >= 0) p[std::size_t(spec_.axes[std::size_t(axis)].joint)] += d_->efc_force[r] * d_->qvel[dof];
    }
    for (double x : p) s.joint_power += std::fabs(x);
  }
}

bool MujocoWorld::diverged(const State& s, double max_speed) const {
  return failed_ || bodies_diverged(s, max_speed);
}

}  // namespace

std::unique_ptr<World> make_mujoco_world(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg,
                                         const StartPose& start) {
  return std::make_unique<MujocoWorld>(spec, scene, cfg, start);
}

void mujoco_set_joints(World& world, std::span<const double> qpos_axes, std::span<const double> qvel_axes) {
  dynamic_cast<MujocoWorld&>(world).set_joints(qpos_axes, qvel_axes);
}

}  // namespace gaitevo
