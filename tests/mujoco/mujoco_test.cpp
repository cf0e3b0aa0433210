// The MuJoCo world is the ODE model in another engine: the compiled MJCF has ODE's masses,
// inertias, joint axes and ranges; its joint readers give what ODE's joints read at the same
// pose (ODE's AMotor reads a hip's flexion and abduction rates as cos(rotation) x the Euler
// rates that MuJoCo's hinges give).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include <mujoco/mujoco.h>

#include "course.hpp"
#include "mjcf.hpp"
#include "robot.hpp"
#include "perturb.hpp"
#include "terrain.hpp"
#include "world.hpp"
#include "world_mujoco.hpp"
#include "test_util.hpp"

#include <nlohmann/json.hpp>

using namespace gaitevo;

namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};

std::unique_ptr<mjModel, ModelDeleter> compile_file(const std::string& xml) {
  const std::string path = ::testing::TempDir() + "gaitevo_mujoco_test.xml";
  std::ofstream(path) << xml;
  char error[1000] = "";
  std::unique_ptr<mjModel, ModelDeleter> m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  EXPECT_TRUE(m) << error;
  std::remove(path.c_str());
  return m;
}

Config mujoco_config() {
  Config cfg;
  cfg.trial.engine = "mujoco";
  return cfg;
}

}  // namespace

// Against ODE's own bodies and joints (ode_readback), not the values the writer was given.
TEST(MujocoModel, HasOdesMassesInertiasAxesAndRanges) {
  const Config cfg = mujoco_config();
  const RobotSpec spec = make_robot_spec(cfg);
  const WorldSpec scene = make_world_spec(cfg, course_of(cfg.world));
  auto m = compile_file(mjcf_text(spec, scene, cfg));
  ASSERT_TRUE(m);
  const OdeReadback ode = ode_readback(spec, cfg);  // ODE's own bodies and joints
  EXPECT_EQ(m->nbody, int(spec.bodies.size()) + 1);  // + MuJoCo's world body
  for (std::size_t i = 0; i < spec.bodies.size(); ++i) {
    const BodySpec& b = spec.bodies[i];
    const int id = mj_name2id(m.get(), mjOBJ_BODY, b.name.c_str());
    ASSERT_GE(id, 0) << b.name;
    EXPECT_NEAR(m->body_mass[id], ode.mass[i], 1e-9) << b.name;
    EXPECT_EQ(ode.inertia_offdiag[i], 0.0) << b.name << ": principal axes are the body's";
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(m->body_inertia[3 * id + k], ode.inertia[i][std::size_t(k)], 1e-9) << b.name << " " << k;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(m->body_ipos[3 * id + k], 0.0, 1e-12) << b.name;
  }
  ASSERT_EQ(m->nu, int(spec.axes.size()));
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    const AxisSpec& a = spec.axes[i];
    const int j = mj_name2id(m.get(), mjOBJ_JOINT, a.name.c_str());
    ASSERT_GE(j, 0) << a.name;
    EXPECT_EQ(mj_id2name(m.get(), mjOBJ_ACTUATOR, int(i)), a.name) << "actuators in network-output order";
    // Link frames are parallel to the world at the reference pose: the local axis is the
    // world axis, minus ODE's joint's (so that qpos is ODE's angle).
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(m->jnt_axis[3 * j + k], -ode.axis[i][std::size_t(k)], 1e-9) << a.name;
    EXPECT_TRUE(m->jnt_limited[j]) << a.name;
    EXPECT_NEAR(m->jnt_range[2 * j], ode.range[i][0], 1e-9) << a.name << ": ODE's lo stop";
    EXPECT_NEAR(m->jnt_range[2 * j + 1], ode.range[i][1], 1e-9) << a.name << ": ODE's hi stop";
    EXPECT_NEAR(m->actuator_forcerange[2 * i + 1], a.max_torque, 1e-9) << a.name;
  }
  EXPECT_EQ(m->nkey, 1);
}

// Checked against ODE's joints themselves, not the writer's constants: at the reference pose
// every MuJoCo hinge's world axis is minus the axis ODE's joint holds (so qpos = ODE's angle).
TEST(MujocoModel, JointAxesAreMinusOdesInTheWorldFrame) {
  const Config cfg = mujoco_config();
  const RobotSpec spec = make_robot_spec(cfg);
  auto m = compile_file(mjcf_text(spec, WorldSpec{}, cfg));
  ASSERT_TRUE(m);
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m.get()), mj_deleteData);
  mj_kinematics(m.get(), d.get());
  const auto ode = ode_readback(spec, cfg).axis;
  ASSERT_EQ(ode.size(), spec.axes.size());
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    const int j = mj_name2id(m.get(), mjOBJ_JOINT, spec.axes[i].name.c_str());
    ASSERT_GE(j, 0) << spec.axes[i].name;
    const double norm = std::hypot(ode[i][0], ode[i][1], ode[i][2]);
    EXPECT_NEAR(norm, 1.0, 1e-9) << spec.axes[i].name;
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_NEAR(d->xaxis[3 * j + int(k)], -ode[i][k], 1e-9) << spec.axes[i].name << " " << k;
  }
}

TEST(MujocoModel, ReadsJointsAsOdeDoesAtABentPose) {
  Config cfg = mujoco_config();
  cfg.trial.gravity = 0;
  const RobotSpec spec = make_robot_spec(cfg);
  const WorldSpec scene = make_world_spec(cfg, course_of(cfg.world));
  auto world = make_world(spec, scene, cfg, StartPose{});
  // Engine-sign angles and rates: hips bent on all three axes (20 deg of rotation), knees,
  // ankles, arms.
  std::vector<double> q(spec.axes.size()), qd(spec.axes.size());
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    const auto [lo, hi] = engine_range(spec.axes[i]);
    q[i] = lo + (hi - lo) * (0.2 + 0.6 * double((i * 7) % 11) / 10.0);
    qd[i] = 0.7 - 0.3 * double(i % 5);
  }
  for (std::size_t i = 0; i < spec.axes.size(); ++i)
    if (spec.axes[i].role == AxisRole::HipRotation) q[i] = (i % 2 ? -1 : 1) * 20.0 * M_PI / 180.0;
  mujoco_set_joints(*world, q, qd);
  State mj;
  world->observe(mj);
  State ode = mj;
  ode_read_joints(spec, cfg, ode);
  double largest_euler_gap = 0;
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    EXPECT_NEAR(mj.angle[i], ode.angle[i], 1e-9) << spec.axes[i].name;
    EXPECT_NEAR(mj.rate[i], ode.rate[i], 1e-9) << spec.axes[i].name;
    largest_euler_gap = std::max(largest_euler_gap, std::fabs(spec.axes[i].sign * qd[i] - ode.rate[i]));
  }
  // The pose is bent enough that reading qvel as ODE's rate would be wrong (by 1 - cos 20 deg
  // of the hips' flexion and abduction rates).
  EXPECT_GT(largest_euler_gap, 0.04);
}

// ODE's motor reaches the commanded speed within its torque limit, step by step: the MuJoCo
// servo (dof-friction rows driven to the target) follows the same response, within 5%.
TEST(MujocoServo, KneeStepResponseFollowsOdes) {
  std::vector<std::vector<double>> response;
  for (std::string engine : {"ode", "mujoco"}) {
    Config cfg;
    cfg.trial.engine = engine;
    cfg.trial.gravity = 0;
    const RobotSpec spec = make_robot_spec(cfg);
    const WorldSpec scene;
    auto world = make_world(spec, scene, cfg, StartPose{});
    State s;
    world->observe(s);
    std::vector<double> speed(spec.axes.size(), 0.0);
    const std::size_t knee = std::size_t(find_axis(spec, AxisRole::Knee, 1));
    speed[knee] = 2.0;
    response.emplace_back();
    for (int k = 0; k < 10; ++k) {
      world->collide(s.touch);
      world->actuate(speed);
      world->step(cfg.trial.dt);
      world->observe(s);
      response.back().push_back(s.rate[knee]);
    }
  }
  EXPECT_LT(response[0][0], 1.0) << "torque-limited: ODE needs several steps";
  for (std::size_t k = 0; k < 10; ++k) EXPECT_NEAR(response[1][k], response[0][k], 0.05 * response[0][k]) << "step " << k;
}

// The champions that walk in MuJoCo (docs/RESULTS.md) are judged under their own
// configuration there: the engine is a condition (named in the JSON), no "model differs"
// warning, and they walk 30 s by the walking criterion: robust-seed1 unchanged, and the
// remedy run's champion (results/mujoco/remedy-seed2.genome, robust-seed2 evolved 13
// generations with half its trials in MuJoCo) also at dt 2.5 ms, which training never saw.
class MujocoWalker : public ::testing::TestWithParam<std::string> {};

TEST_P(MujocoWalker, WalksThirtySecondsInMujoco) {
  const std::string genome = std::string(GAITEVO_SOURCE_DIR) + "/results/" + GetParam();
  for (const std::string extra : {"", " --set trial.dt=0.0025"}) {
    if (!extra.empty() && GetParam().find("remedy") == std::string::npos) continue;
    const auto r = test::run_gaitevo("eval --genome " + genome + " --engine mujoco --duration 30" + extra);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["engine"], "mujoco");
    EXPECT_FALSE(j["fell"].get<bool>()) << extra;
    EXPECT_GT(j["speed_mps"].get<double>(), 0.5) << extra;
    EXPECT_EQ(j["gait"]["class"], "walk") << extra;
    EXPECT_GE(j["gait"]["steps_left"].get<int>(), 6) << extra;
    EXPECT_GE(j["gait"]["steps_right"].get<int>(), 6) << extra;
    // (trial.dt is part of the model: that run warns so, rightly.)
    if (extra.empty()) {
      EXPECT_EQ(r.err.find("model differs"), std::string::npos) << r.err;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Champions, MujocoWalker,
                         ::testing::Values("robust-seed1.genome", "mujoco/remedy-seed2.genome"),
                         [](const auto& info) { return info.param.find("remedy") != std::string::npos ? std::string("remedy_seed2") : std::string("robust_seed1"); });

// The joints' work counts what ODE's joint feedback counts, the limits included: a limp robot
// (no servo torque) folds onto its joint limits, and only the limits do work.
TEST(MujocoCli, JointWorkCountsTheLimitsAsOdesDoes) {
  const std::string limp =
      " --set robot.hip_torque=0 --set robot.knee_torque=0 --set robot.ankle_torque=0"
      " --set robot.shoulder_torque=0 --set robot.elbow_torque=0 --set trial.stop_on_fall=false"
      " --set fitness.hold_s=0 --set trial.duration=2";
  double energy[2] = {0, 0};
  for (int e = 0; e < 2; ++e) {
    const auto r = test::run_gaitevo("eval --random-genome 3 --engine " + std::string(e ? "mujoco" : "ode") + limp);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    energy[e] = nlohmann::json::parse(r.out)["energy_j"].get<double>();
  }
  EXPECT_GT(energy[0], 10.0) << "ODE: the limits stop the fold";
  EXPECT_GT(energy[1], 0.5 * energy[0]);
  EXPECT_LT(energy[1], 2.0 * energy[0]);
}

TEST(MujocoCli, AnUnknownEngineIsAConfigurationError) {
  const auto r = test::run_gaitevo("eval --random-genome 1 --engine bullet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("trial.engine"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\"mujoco\""), std::string::npos) << r.err;
}

TEST(MujocoCli, ExportWritesMjcfThatMujocoCompiles) {
  const std::string path = ::testing::TempDir() + "gaitevo_export_test.xml";
  const auto r = test::run_gaitevo("export --mjcf " + path + " --set world.course=random --set world.course_obstacles=3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  char error[1000] = "";
  std::unique_ptr<mjModel, ModelDeleter> m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  ASSERT_TRUE(m) << error;
  EXPECT_EQ(m->nu, 14);
  EXPECT_EQ(m->nkey, 1);
  EXPECT_GE(m->ngeom, 12 + 1 + 3);  // the robot, the ground, the obstacles
  for (int v = 0; v < m->nv; ++v) EXPECT_EQ(m->dof_frictionloss[v], 0.0) << "no servo rows in an export";
  std::remove(path.c_str());
}

// A tipped start (perturb.start_pitch_deg) places every body where ODE places it, with a
// start yaw too: the passive-fall cross-check starts from the same pose in both engines.
TEST(MujocoModel, TippedStartIsOdesPose) {
  Config cfg = mujoco_config();
  cfg.perturb.start_pitch_deg = 5.0;
  cfg.perturb.start_yaw_deg = 30.0;
  const RobotSpec spec = make_robot_spec(cfg);
  const WorldSpec scene = make_world_spec(cfg, course_of(cfg.world));
  const StartPose start = stand_on_terrain(spec, cfg.world, perturbed_start(cfg.perturb, {0, 0, 0}));
  State mj, ode;
  make_world(spec, scene, cfg, start)->observe(mj);
  cfg.trial.engine = "ode";
  make_world(spec, scene, cfg, start)->observe(ode);
  for (std::size_t i = 0; i < spec.bodies.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(mj.bodies[i].pos[k], ode.bodies[i].pos[k], 1e-9) << spec.bodies[i].name;
      for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(mj.bodies[i].rot[3 * k + c], ode.bodies[i].rot[3 * k + c], 1e-9);
    }
  // It leans forward: the centre of mass ahead of the ankles.
  EXPECT_GT(ode.com[0], 0.1);
}
