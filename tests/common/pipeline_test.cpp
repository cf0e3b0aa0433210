// The trial pipeline's stages: sensor table, controller interface, world (slope, pushes),
// perturbations and metrics, each tested through the trial or on its own.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "controller.hpp"
#include "genome.hpp"
#include "metrics.hpp"
#include "sine_controller.hpp"
#include "terrain.hpp"
#include "test_util.hpp"
#include "trial.hpp"

using namespace gaitevo;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

Genes neutral_genes(const RobotSpec& s) { return Genes(std::size_t(topology_for(s).gene_count()), 0.5); }

std::size_t column(const TrialRecording& rec, const std::string& name) {
  for (std::size_t i = 0; i < rec.trace_columns.size(); ++i)
    if (rec.trace_columns[i] == name) return i;
  ADD_FAILURE() << "no trace column " << name;
  return 0;
}

Config standing() {
  Config c;
  c.controller.output_mapping = "rest";
  c.trial.stop_on_fall = false;
  return c;
}
}  // namespace

// Every sensor is a named row with a reader and a mirror rule; the mirror of the mirror is the
// sensor itself, with the same sign overall.
TEST(Pipeline, SensorTableRowsAreNamedAndMirrorsPairUp) {
  Config c;
  c.controller.tilt_inputs = c.controller.gyro_inputs = c.controller.clock_inputs = true;
  c.controller.foot_angle_inputs = c.controller.heading_inputs = true;
  c.controller.range_rays = 4;
  const RobotSpec s = make_robot_spec(c);
  ASSERT_EQ(s.sensors.size(), s.input_names.size());
  ASSERT_EQ(int(s.sensors.size()), topology_for(s).inputs);
  for (std::size_t i = 0; i < s.sensors.size(); ++i) {
    const SensorSpec& x = s.sensors[i];
    EXPECT_EQ(x.name, s.input_names[i]);
    ASSERT_GE(x.mirror, 0) << x.name;
    const SensorSpec& m = s.sensors[std::size_t(x.mirror)];
    EXPECT_EQ(s.sensors[std::size_t(m.mirror)].name, x.name);
    EXPECT_EQ(x.mirror_sign, m.mirror_sign) << x.name;
    if (x.name.rfind("l_", 0) == 0) {
      EXPECT_EQ(m.name, "r_" + x.name.substr(2));
    }
  }
}

// A controller that is not the Elman network runs a whole trial through the same loop: the
// trial resets it once and calls it at the control rate.
TEST(Pipeline, ATestOnlySineControllerDrivesATrial) {
  Config c = standing();
  c.trial.duration = 2.0;
  const RobotSpec s = make_robot_spec(c);
  test::SineController sine(s, 0.2, 1.0);
  TrialRecording rec;
  rec.want_trace = true;
  const TrialResult r = run_trial(s, sine, c, &rec);
  EXPECT_EQ(sine.resets, 1);
  EXPECT_EQ(sine.calls, 200);  // 2 s at 10 ms
  EXPECT_FALSE(r.diverged);
  // The knees follow their sines: the left knee's angle varies by a good part of 0.2 rad.
  const std::size_t knee = column(rec, "l_knee_angle_rad");
  double lo = 1e9, hi = -1e9;
  for (auto& row : rec.trace) {
    lo = std::min(lo, row[knee]);
    hi = std::max(hi, row[knee]);
  }
  EXPECT_GT(hi - lo, 0.1);
}

// On a slope the robot starts standing: both feet down, flat on the incline (ankles turned by
// the slope, toes up uphill), the torso upright.
TEST(Pipeline, TheRobotStartsStandingFlatOnASlope) {
  for (double slope : {5.0, -5.0, 10.0}) {
    Config c = standing();
    c.world.slope_deg = slope;
    c.trial.duration = 0.02;
    const RobotSpec s = make_robot_spec(c);
    TrialRecording rec;
    rec.want_trace = true;
    run_trial(s, neutral_genes(s), c, &rec);
    ASSERT_FALSE(rec.trace.empty());
    const auto& row = rec.trace.front();
    EXPECT_NEAR(row[column(rec, "l_ankle_angle_rad")], slope * kDeg, 0.01) << slope;
    EXPECT_NEAR(row[column(rec, "r_ankle_angle_rad")], slope * kDeg, 0.01) << slope;
    EXPECT_EQ(row[column(rec, "l_contact")], 1.0) << slope;
    EXPECT_EQ(row[column(rec, "r_contact")], 1.0) << slope;
    ASSERT_EQ(rec.world.geoms.size(), 1u);
    EXPECT_NEAR(rec.world.geoms[0].normal[0], -std::sin(slope * kDeg), 1e-12);
  }
}

// The fall height is measured above the terrain under the torso: a torso far down a slope is
// standing if it is as high above the slope as at the start.
TEST(Pipeline, FallHeightIsMeasuredAboveTheTerrain) {
  Config c;
  c.world.slope_deg = -10.0;
  const RobotSpec spec = make_robot_spec(c);
  const WorldSpec scene = make_world_spec(c);
  State start;
  start.bodies.resize(spec.bodies.size());
  start.bodies[std::size_t(spec.torso)].pos = {0, 0, 2.0};
  TrialMetrics m(spec, scene, c, start);
  State later = start;
  const double x = 20.0, ground = x * std::tan(-10.0 * kDeg);  // about 3.5 m down
  later.bodies[std::size_t(spec.torso)].pos = {x, 0, ground + 2.0};
  EXPECT_FALSE(m.fallen(later));
  later.bodies[std::size_t(spec.torso)].pos = {x, 0, ground + 2.0 * c.trial.fall_height_fraction - 0.01};
  EXPECT_TRUE(m.fallen(later));
  EXPECT_NEAR(ground_height(scene, x, 5.0), ground, 1e-12);
}

// On a frictionless floor nothing but the push acts horizontally: a push of J N s gives the
// robot J / mass of velocity in the push's direction.
TEST(Pipeline, APushOfJNewtonSecondsChangesTheMomentumByJ) {
  Config c = standing();
  c.robot.friction = 0.0;
  c.trial.duration = 1.0;
  c.perturb.push_impulse = 20.0;
  c.perturb.push_time = 0.1;
  c.perturb.push_duration = 0.2;
  c.perturb.push_dir_deg = 90.0;  // +y, to the left
  const RobotSpec s = make_robot_spec(c);
  TrialRecording rec;
  rec.want_trace = true;
  run_trial(s, neutral_genes(s), c, &rec);
  const std::size_t y = column(rec, "com_y_m"), x = column(rec, "com_x_m");
  // Rows every 10 ms; between 0.5 s and 1.0 s the CoM coasts.
  const auto& a = rec.trace[49];
  const auto& b = rec.trace[99];
  const double vy = (b[y] - a[y]) / (b[0] - a[0]), vx = (b[x] - a[x]) / (b[0] - a[0]);
  EXPECT_NEAR(vy, 20.0 / total_mass(s), 1e-6);
  EXPECT_NEAR(vx, 0.0, 1e-6);
}

// Noise is a pure function of perturb.seed; zero noise is no noise; other seeds differ.
TEST(Pipeline, NoiseIsDeterministicPerSeedAndOffAtZero) {
  Config c;
  c.controller.mirrored = true;
  c.controller.output_mapping = "rest";
  const RobotSpec s = make_robot_spec(c);
  const Genes g = random_genes(topology_for(s).gene_count(), 3);
  std::uint64_t plain = 0, zero = 0, n1 = 0, n1b = 0, n2 = 0;
  run_trial(s, g, c, nullptr, {}, &plain);
  c.perturb.seed = 7;
  run_trial(s, g, c, nullptr, {}, &zero);
  EXPECT_EQ(plain, zero);
  for (const char* which : {"motor", "sensor"}) {
    Config n = c;
    (std::string(which) == "motor" ? n.perturb.motor_noise : n.perturb.sensor_noise) = 0.05;
    run_trial(s, g, n, nullptr, {}, &n1);
    run_trial(s, g, n, nullptr, {}, &n1b);
    n.perturb.seed = 8;
    run_trial(s, g, n, nullptr, {}, &n2);
    EXPECT_EQ(n1, n1b) << which;
    EXPECT_NE(n1, plain) << which;
    EXPECT_NE(n1, n2) << which;
  }
}

// A motor delay of d holds the standing pose for d, then replays the undelayed targets d late.
TEST(Pipeline, AMotorDelayShiftsTheTargets) {
  Config c = standing();
  c.trial.duration = 1.0;
  c.robot.friction = 1.0;
  const RobotSpec s = make_robot_spec(c);
  test::SineController sine(s, 0.3, 1.0);
  std::uint64_t h0 = 0, h1 = 0;
  run_trial(s, sine, c, nullptr, {}, &h0);
  c.perturb.motor_delay_s = 0.05;
  run_trial(s, sine, c, nullptr, {}, &h1);
  EXPECT_NE(h0, h1);
  c.perturb.motor_delay_s = 0.0;
  std::uint64_t h2 = 0;
  run_trial(s, sine, c, nullptr, {}, &h2);
  EXPECT_EQ(h0, h2);
}

// A heavier torso makes a heavier robot; a start yaw turns the heading sensor; a start speed
// moves the robot.
TEST(Pipeline, MassScaleStartYawAndStartSpeedAreTrialConditions) {
  Config c = standing();
  const double m0 = total_mass(make_robot_spec(c));
  c.perturb.torso_mass_scale = 1.1;
  EXPECT_NEAR(total_mass(make_robot_spec(c)) - m0, 0.1 * c.robot.torso_mass, 1e-9);

  Config y = standing();
  y.perturb.start_yaw_deg = 30.0;
  y.trial.duration = 0.01;
  const RobotSpec s = make_robot_spec(y);
  EXPECT_EQ(topology_for(s).fingerprint(), topology_for(make_robot_spec(standing())).fingerprint());
  State st;
  TrialRecording rec;
  rec.want_frames = true;
  run_trial(s, neutral_genes(s), y, &rec);
  // Torso quaternion of the first frame: a turn of 30 degrees about z.
  const auto& f = rec.frames.front();
  const std::size_t q = 1 + 7 * std::size_t(s.torso) + 3;
  EXPECT_NEAR(2 * std::atan2(f[q + 3], f[q]), 30.0 * kDeg, 1e-3);

  Config v = standing();
  v.trial.duration = 0.5;
  v.perturb.start_speed = 0.5;
  v.perturb.start_dir_deg = 180.0;
  const TrialResult r = run_trial(make_robot_spec(v), neutral_genes(s), v);
  EXPECT_LT(r.forward_m, -0.05);
}
