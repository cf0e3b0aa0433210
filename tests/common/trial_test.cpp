// The trial: no NaN, falls detected, deterministic to the bit in any order and process.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>

#include "controller.hpp"
#include "fitness.hpp"
#include "genome.hpp"
#include "test_util.hpp"
#include "trial.hpp"

using namespace gaitevo;

#ifndef GOLDEN_POSE_HASH
#define GOLDEN_POSE_HASH 0xbada6c9c1fb03fdfull
#endif

namespace {
Genes genes_for(const Config& cfg, std::uint64_t seed) {
  return random_genes(topology_for(make_robot_spec(cfg)).gene_count(), seed);
}
bool same(const TrialResult& a, const TrialResult& b) { return pack(a) == pack(b); }
}  // namespace

TEST(Trial, ZeroOutputsGiveNoNanOverAFullTrial) {
  for (const char* mapping : {"range", "rest"}) {
    Config cfg;
    cfg.controller.output_mapping = mapping;
    cfg.trial.stop_on_fall = false;
    const RobotSpec s = make_robot_spec(cfg);
    TrialRecording rec;
    rec.want_trace = true;
    rec.want_frames = true;
    const TrialResult r = run_trial(s, Genes(std::size_t(topology_for(s).gene_count()), 0.5), cfg, &rec);
    EXPECT_FALSE(r.diverged) << mapping;
    EXPECT_EQ(r.steps, 2000) << mapping;
    EXPECT_TRUE(std::isfinite(r.fitness));
    for (auto& row : rec.trace)
      for (double v : row) ASSERT_TRUE(std::isfinite(v)) << mapping;
    for (auto& row : rec.frames)
      for (double v : row) ASSERT_TRUE(std::isfinite(v)) << mapping;
  }
}

// With zero outputs the robot stands still for the whole trial, with or without the balance
// reflex: the reflex is feedback around the network's pose, not a gait of its own.
TEST(Trial, TheStandingPoseHoldsForTheWholeTrial) {
  for (const bool reflex : {false, true}) {
    Config cfg;
    cfg.controller.output_mapping = "rest";
    if (reflex) {
      cfg.controller.posture_kp = 2.0;
      cfg.controller.posture_kd = 0.3;
      cfg.controller.step_kv = 0.3;
    }
    const RobotSpec s = make_robot_spec(cfg);
    const TrialResult r = run_trial(s, Genes(std::size_t(topology_for(s).gene_count()), 0.5), cfg);
    EXPECT_FALSE(r.fell) << "reflex " << reflex;
    EXPECT_NEAR(r.time_s, 10.0, 1e-9);
    EXPECT_LT(r.distance_m, 0.05);
    EXPECT_EQ(r.gait.gait_class, "stand");
  }
}

TEST(Trial, ARobotPushedOverIsDetectedAsFallen) {
  Config cfg;
  cfg.controller.output_mapping = "rest";
  const RobotSpec s = make_robot_spec(cfg);
  TrialOptions push;
  push.push_velocity = {0, 3.0, 0};  // sideways
  const TrialResult r = run_trial(s, Genes(std::size_t(topology_for(s).gene_count()), 0.5), cfg, nullptr, push);
  EXPECT_TRUE(r.fell);
  EXPECT_GT(r.fall_time_s, 0.0);
  EXPECT_LT(r.fall_time_s, 5.0);
  EXPECT_LT(r.time_s, 10.0);  // stop_on_fall ends the trial at the fall
  EXPECT_NEAR(r.time_s, r.fall_time_s, 1e-12);
}

TEST(Trial, ALimpRobotFalls) {
  Config cfg;
  cfg.robot.hip_torque = cfg.robot.knee_torque = cfg.robot.ankle_torque = 0;
  const RobotSpec s = make_robot_spec(cfg);
  const TrialResult r = run_trial(s, genes_for(cfg, 3), cfg);
  EXPECT_TRUE(r.fell);
  EXPECT_EQ(r.fitness, r.distance_m);  // the paper's fitness: distance to the fall
}

TEST(Trial, SameResultTwiceAndInAnyOrder) {
  Config cfg;
  const RobotSpec s = make_robot_spec(cfg);
  const Genes a = genes_for(cfg, 11), b = genes_for(cfg, 12);
  const TrialResult b0 = run_trial(s, b, cfg);  // b first, then a, b, a
  const TrialResult a1 = run_trial(s, a, cfg);
  const TrialResult b1 = run_trial(s, b, cfg);
  const TrialResult a2 = run_trial(s, a, cfg);
  EXPECT_TRUE(same(a1, a2));
  EXPECT_TRUE(same(b0, b1));
}

TEST(Trial, GoldenHashOfAllBodyPoses) {
  // A fixed genome, 500 steps, hashed pose by pose. A change here means the simulation
  // changed: bump kModelVersion, and say so in the change.
  Config cfg;
  cfg.trial.duration = 2.5;
  cfg.trial.stop_on_fall = false;
  const RobotSpec s = make_robot_spec(cfg);
  std::uint64_t h1 = 0, h2 = 0;
  run_trial(s, genes_for(cfg, 42), cfg, nullptr, {}, &h1);
  run_trial(s, genes_for(cfg, 42), cfg, nullptr, {}, &h2);
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(h1, GOLDEN_POSE_HASH) << "pose hash " << std::hex << h1;
}

TEST(Trial, ReplayingRecordedCommandsGivesTheSamePhysics) {
  Config cfg;
  cfg.trial.duration = 3;
  cfg.trial.stop_on_fall = false;
  const RobotSpec s = make_robot_spec(cfg);
  TrialRecording rec;
  rec.want_commands = true;
  std::uint64_t h1 = 0, h2 = 0;
  run_trial(s, genes_for(cfg, 5), cfg, &rec, {}, &h1);
  TrialOptions replay;
  replay.replay_commands = &rec.commands;
  run_trial(s, {}, cfg, nullptr, replay, &h2);
  EXPECT_EQ(h1, h2);
}

TEST(Trial, AThousandRandomGenomesNeitherCrashNorGiveNan) {
  Config cfg;
  const RobotSpec s = make_robot_spec(cfg);
  const int n = topology_for(s).gene_count();
  int diverged = 0;
  for (std::uint64_t seed = 0; seed < 1000; ++seed) {
    const TrialResult r = run_trial(s, random_genes(n, seed), cfg);
    ASSERT_TRUE(std::isfinite(r.fitness)) << seed;
    ASSERT_TRUE(std::isfinite(r.distance_m)) << seed;
    ASSERT_GE(r.fitness, 0.0) << seed;
    diverged += r.diverged;
  }
  EXPECT_LT(diverged, 50);
}

TEST(Trial, ExtremeGenomesAndWeightsNeverYieldNan) {
  Config cfg;
  cfg.controller.weight_range = 1000;
  cfg.robot.servo_gain = 1000;
  cfg.robot.max_joint_speed = 100;
  cfg.robot.hip_torque = cfg.robot.knee_torque = cfg.robot.ankle_torque = 10000;
  const RobotSpec s = make_robot_spec(cfg);
  const int n = topology_for(s).gene_count();
  for (double v : {0.0, 1.0}) {
    const TrialResult r = run_trial(s, Genes(std::size_t(n), v), cfg);
    EXPECT_TRUE(std::isfinite(r.fitness));
  }
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const TrialResult r = run_trial(s, random_genes(n, seed), cfg);
    ASSERT_TRUE(std::isfinite(r.fitness)) << seed;
    if (r.diverged) {
      EXPECT_EQ(r.fitness, 0.0);
    }
  }
}

TEST(Trial, PackRoundTrips) {
  Config cfg;
  const TrialResult r = run_trial(make_robot_spec(cfg), genes_for(cfg, 8), cfg);
  EXPECT_TRUE(same(unpack(pack(r)), r));
  EXPECT_EQ(unpack(pack(r)).gait.gait_class, r.gait.gait_class);
}

TEST(Trial, FitnessOptionsShapeTheDistanceAsDocumented) {
  Config paper;
  const RobotSpec s = make_robot_spec(paper);
  const Genes g = genes_for(paper, 21);
  const TrialResult base = run_trial(s, g, paper);
  ASSERT_TRUE(base.fell);
  EXPECT_EQ(base.fitness, base.distance_m);  // the paper: distance to the fall

  Config c = paper;
  c.fitness.survival_power = 1;
  const TrialResult r1 = run_trial(s, g, c);
  EXPECT_DOUBLE_EQ(r1.fitness, base.distance_m * (base.fall_time_s / c.trial.duration));

  c = paper;
  c.fitness.measure = "forward";
  EXPECT_DOUBLE_EQ(run_trial(s, g, c).fitness, std::max(0.0, base.forward_m));

  c = paper;
  c.fitness.tilt_weight = 4;
  c.fitness.tilt_limit_deg = 5;
  const TrialResult rt = run_trial(s, g, c);
  EXPECT_GT(rt.excess_tilt, 0.0);
  EXPECT_DOUBLE_EQ(rt.fitness, base.distance_m * std::exp(-4 * rt.excess_tilt));

  c = paper;
  c.fitness.fallen_factor = 0.5;
  EXPECT_DOUBLE_EQ(run_trial(s, g, c).fitness, 0.5 * base.distance_m);

  c = paper;
  c.fitness.survival_weight = 0.3;
  EXPECT_DOUBLE_EQ(run_trial(s, g, c).fitness, base.distance_m + 0.3 * base.fall_time_s);
}

TEST(Trial, OutputTimeConstantSmoothsButZeroIsThePlainNetwork) {
  Config c;
  c.trial.duration = 2;
  c.trial.stop_on_fall = false;
  const RobotSpec s = make_robot_spec(c);
  const Genes g = genes_for(c, 4);
  TrialRecording plain, smooth;
  plain.want_trace = smooth.want_trace = true;
  run_trial(s, g, c, &plain);
  Config t = c;
  t.controller.output_tau = 0.2;
  run_trial(s, g, t, &smooth);
  // total variation of the first output: smaller with the low-pass
  const std::size_t col = 1 + s.axes.size();
  auto variation = [&](const TrialRecording& r) {
    double v = 0;
    for (std::size_t i = 1; i < r.trace.size(); ++i) v += std::fabs(r.trace[i][col] - r.trace[i - 1][col]);
    return v;
  };
  EXPECT_LT(variation(smooth), variation(plain));
}

TEST(Trial, RobustFitnessIsTheSmallestOverThePushedTrials) {
  Config c;
  const RobotSpec s = make_robot_spec(c);
  const Genes g = genes_for(c, 9);
  TrialOptions energy;
  energy.measure_energy = true;
  const TrialResult plain = evaluate(s, g, c);
  EXPECT_TRUE(same(plain, run_trial(s, g, c, nullptr, energy)));  // one trial: exactly run_trial
  EXPECT_TRUE(same(evaluate_genes(c, g), run_trial(s, g, c)));    // evaluators skip the energy
  c.fitness.robust_trials = 3;
  c.fitness.robust_push = 0.5;
  const TrialResult robust = evaluate(s, g, c);
  double smallest = run_trial(s, g, c).fitness;
  for (double vy : {0.5, -0.5}) {
    TrialOptions o;
    o.push_velocity = {0, vy, 0};
    smallest = std::min(smallest, run_trial(s, g, c, nullptr, o).fitness);
  }
  EXPECT_EQ(robust.fitness, smallest);
  EXPECT_EQ(robust.distance_m, run_trial(s, g, c).distance_m);  // the plain trial's result
  EXPECT_TRUE(same(evaluate_plain(s, g, c, nullptr, true), robust));
  TrialResult unmeasured = evaluate_genes(c, g);  // the same but for the energy fields
  unmeasured.energy_j = robust.energy_j;
  unmeasured.cost_of_transport = robust.cost_of_transport;
  EXPECT_TRUE(same(unmeasured, robust));
}

TEST(Trial, MirroredControllerDrivesBothSidesFromOneSideOfGenes) {
  Config c;
  c.controller.mirrored = true;
  c.trial.duration = 0.5;
  c.trial.stop_on_fall = false;
  const RobotSpec s = make_robot_spec(c);
  const ElmanTopology t = topology_for(s);
  EXPECT_EQ(t.outputs, 7);
  EXPECT_EQ(t.fingerprint(), "elman-i18-h20-o7-mirrored");
  const Genes g = genes_for(c, 13);
  TrialRecording rec;
  rec.want_trace = true;
  run_trial(s, g, c, &rec);
  // The robot starts mirror-symmetric, so without a clock both copies see the same
  // (mirrored) inputs at the first control step and give the same outputs.
  const std::size_t first_output = 1 + s.axes.size();
  auto output_of = [&](const TrialRecording& r, const std::string& axis) {
    for (std::size_t i = 0; i < s.axes.size(); ++i)
      if (s.axes[i].name == axis) return r.trace.front()[first_output + i];
    ADD_FAILURE() << axis;
    return 0.0;
  };
  for (const char* a : {"hip_flexion", "hip_abduction", "knee", "ankle", "shoulder"})
    EXPECT_EQ(output_of(rec, std::string("l_") + a), output_of(rec, std::string("r_") + a)) << a;
  // With the clock, the right side runs half a period later: the outputs differ.
  c.controller.clock_inputs = true;
  const RobotSpec sc = make_robot_spec(c);
  TrialRecording rc;
  rc.want_trace = true;
  run_trial(sc, genes_for(c, 13), c, &rc);
  EXPECT_NE(output_of(rc, "l_hip_flexion"), output_of(rc, "r_hip_flexion"));
}

// The balance reflex counters tilt in the right direction: pushed forward, backward or to either
// side, a robot standing on the reflex leans less than the same robot without it.
TEST(Trial, BalanceReflexReducesTheTiltOfAPushedRobot) {
  for (const std::array<double, 3> v : {std::array<double, 3>{0.6, 0, 0}, {-0.3, 0, 0}, {0, 0.8, 0}, {0, -0.8, 0}}) {
    Config cfg;
    cfg.controller.output_mapping = "rest";
    cfg.trial.duration = 3.0;
    cfg.trial.stop_on_fall = false;
    const RobotSpec s = make_robot_spec(cfg);
    const Genes neutral(std::size_t(topology_for(s).gene_count()), 0.5);
    TrialOptions push;
    push.push_velocity = v;
    const TrialResult off = run_trial(s, neutral, cfg, nullptr, push);
    cfg.controller.posture_kp = 1.0;
    cfg.controller.posture_kd = 0.2;
    const TrialResult on = run_trial(make_robot_spec(cfg), neutral, cfg, nullptr, push);
    EXPECT_LT(on.gait.max_tilt_deg, off.gait.max_tilt_deg) << "push " << v[0] << "," << v[1];
    // The same gains with the signs reversed (outside the keys' valid range) push the torso
    // further over: the direction, not just the stiffening, is what helps.
    cfg.controller.posture_kp = -1.0;
    cfg.controller.posture_kd = -0.2;
    const TrialResult reversed = run_trial(make_robot_spec(cfg), neutral, cfg, nullptr, push);
    EXPECT_GT(reversed.gait.max_tilt_deg, off.gait.max_tilt_deg) << "push " << v[0] << "," << v[1];
    EXPECT_GT(off.gait.max_tilt_deg, 1.0) << "the push must tilt the robot for the test to mean anything";
    std::cout << "push (" << v[0] << ", " << v[1] << "): max tilt " << off.gait.max_tilt_deg << " deg without, "
              << on.gait.max_tilt_deg << " with the reflex; fell " << off.fell << "/" << on.fell << "\n";
  }
}

// controller.reflex_gain_octaves: the genome's last three genes scale the reflex's gains. At gene
// 0.5 a trial is the one with the configured gains, bit for bit; a gene at 1 (or 0) is the
// trial with that gain 2^octaves times larger (or smaller); the network's genes read as before.
TEST(Trial, ReflexGenesScaleTheConfiguredGainsAndAtOneHalfChangeNothing) {
  Config fixed;
  fixed.controller.output_mapping = "rest";
  fixed.controller.posture_kp = 1.0;
  fixed.controller.posture_kd = 0.2;
  fixed.controller.step_kv = 0.3;
  fixed.trial.duration = 2.0;
  fixed.trial.stop_on_fall = false;
  const Genes net = genes_for(fixed, 21);
  Config evolved = fixed;
  evolved.controller.reflex_gain_octaves = 2.0;
  const RobotSpec se = make_robot_spec(evolved);
  ASSERT_EQ(controller_layout(se).gene_count, int(net.size()) + kReflexGenes);
  EXPECT_EQ(controller_layout(se).topology, topology_for(se).fingerprint() + "-reflex3");
  const auto with_tail = [&](double kp, double kd, double kv) {
    Genes g = net;
    g.insert(g.end(), {kp, kd, kv});
    return g;
  };
  EXPECT_TRUE(same(run_trial(se, with_tail(0.5, 0.5, 0.5), evolved), run_trial(make_robot_spec(fixed), net, fixed)));
  Config scaled = fixed;
  scaled.controller.posture_kp = 4.0;
  scaled.controller.posture_kd = 0.05;
  const TrialResult by_genes = run_trial(se, with_tail(1.0, 0.0, 0.5), evolved);
  EXPECT_TRUE(same(by_genes, run_trial(make_robot_spec(scaled), net, scaled)));
  EXPECT_FALSE(same(by_genes, run_trial(make_robot_spec(fixed), net, fixed))) << "the genes must reach the reflex";
  const ControllerConfig g = genome_reflex_gains(evolved.controller, with_tail(1.0, 0.0, 0.75));
  EXPECT_EQ(g.posture_kp, 4.0);
  EXPECT_EQ(g.posture_kd, 0.05);
  EXPECT_DOUBLE_EQ(g.step_kv, 0.6);
  // The reflex off (every gain 0, the ablation): the genes scale nothing, the network runs alone.
  Config off = evolved, bare = fixed;
  off.controller.posture_kp = off.controller.posture_kd = off.controller.step_kv = 0;
  bare.controller.posture_kp = bare.controller.posture_kd = bare.controller.step_kv = 0;
  EXPECT_TRUE(same(run_trial(make_robot_spec(off), with_tail(1.0, 0.0, 0.75), off), run_trial(make_robot_spec(bare), net, bare)));
}

// A genome without reflex genes starts a run that has them at gene 0.5 (the configured gains);
// one with them keeps them, and is refused by a configuration without them or one where they
// would scale other gains; a lesion keeps them.
TEST(Trial, ReflexGenesTravelWithTheGenomeThroughTransferAndLesion) {
  Config fixed;
  fixed.controller.posture_kp = 2.0;
  Config evolved = fixed;
  evolved.controller.reflex_gain_octaves = 1.5;
  const RobotSpec sf = make_robot_spec(fixed), se = make_robot_spec(evolved);
  const Genes net = genes_for(fixed, 5);
  const std::vector<double> up = transfer_genome(net, sf, sf.input_names, se);
  ASSERT_EQ(up.size(), net.size() + 3);
  EXPECT_TRUE(std::equal(net.begin(), net.end(), up.begin()));
  EXPECT_EQ(std::vector<double>(up.end() - 3, up.end()), std::vector<double>(3, 0.5));
  Genes tailed = net;
  tailed.insert(tailed.end(), {0.1, 0.2, 0.9});
  EXPECT_EQ(transfer_genome(tailed, se, se.input_names, se), tailed);
  EXPECT_THROW(transfer_genome(tailed, se, se.input_names, sf), std::invalid_argument);
  // Under other octaves or other gains the same genes would be other gains: refused.
  Config wider = evolved, stiffer = evolved;
  wider.controller.reflex_gain_octaves = 2.0;
  stiffer.controller.posture_kp = 3.0;
  EXPECT_THROW(transfer_genome(tailed, se, se.input_names, make_robot_spec(wider)), std::invalid_argument);
  EXPECT_THROW(transfer_genome(tailed, se, se.input_names, make_robot_spec(stiffer)), std::invalid_argument);
  const std::vector<double> lesioned = lesion_network_inputs(tailed, se, {se.input_names.front()});
  ASSERT_EQ(lesioned.size(), tailed.size());
  EXPECT_EQ(std::vector<double>(lesioned.end() - 3, lesioned.end()), (std::vector<double>{0.1, 0.2, 0.9}));
  EXPECT_EQ(lesioned[0], 0.5);
}

// fitness.hold_s simulates past the trial: what the trial measured stays, but a fall in the
// hold shortens the survival fraction; a robot that stands through the hold keeps its fitness.
TEST(Trial, AFallInTheHoldLowersTheFitnessAndNothingElse) {
  Config cfg;
  cfg.controller.output_mapping = "rest";
  cfg.trial.duration = 0.5;
  cfg.fitness.survival_power = 1.0;
  const RobotSpec s = make_robot_spec(cfg);
  const Genes neutral(std::size_t(topology_for(s).gene_count()), 0.5);
  TrialOptions push;
  push.push_velocity = {0, 3.0, 0};  // falls sideways within about a second
  const TrialResult plain = run_trial(s, neutral, cfg, nullptr, push);
  ASSERT_FALSE(plain.fell) << "the push must not topple the robot within the trial itself";
  cfg.fitness.hold_s = 5.0;
  const TrialResult held = run_trial(s, neutral, cfg, nullptr, push);
  EXPECT_FALSE(held.fell);  // the trial's own fall criterion did not fire
  EXPECT_EQ(held.distance_m, plain.distance_m);
  EXPECT_EQ(held.gait.max_tilt_deg, plain.gait.max_tilt_deg);
  EXPECT_GT(held.time_s, 0.5);
  EXPECT_LT(held.time_s, 5.5);  // the hold ended at the fall
  EXPECT_NEAR(held.fitness, plain.fitness * held.time_s / 5.5, 1e-12);

  // Standing through the hold: the full span survived, the same fitness as without it.
  const TrialResult stand0 = run_trial(s, neutral, cfg);
  EXPECT_NEAR(stand0.time_s, 5.5, 1e-9);
  cfg.fitness.hold_s = 0.0;
  EXPECT_NEAR(run_trial(s, neutral, cfg).fitness, stand0.fitness, 1e-12);
}

// The swing-foot clearance (fitness.clearance_m's input): a standing robot takes no step and
// measures 0; a walking champion lifts each swing foot a few centimetres (flat-seed1: between
// 1 and 30 cm on average), and the term scales its fitness by min(1, clearance / target)
// without changing the trial.
TEST(Trial, TheSwingClearanceIsMeasuredPerStepAndScalesTheFitnessBelowItsTarget) {
  Config stand;
  stand.controller.output_mapping = "rest";
  const RobotSpec ss = make_robot_spec(stand);
  EXPECT_EQ(run_trial(ss, Genes(std::size_t(topology_for(ss).gene_count()), 0.5), stand).swing_clearance_m, 0.0);

  const GenomeFile walker = read_genome_file(std::string(GAITEVO_SOURCE_DIR) + "/results/flat-seed1.genome");
  Config cfg = parse_config(*walker.config_toml, "flat-seed1");
  const RobotSpec s = make_robot_spec(cfg);
  const TrialResult base = run_trial(s, walker.genes, cfg);
  ASSERT_GE(base.gait.steps_left + base.gait.steps_right, 12);
  EXPECT_GT(base.swing_clearance_m, 0.01);
  EXPECT_LT(base.swing_clearance_m, 0.30);
  cfg.fitness.clearance_m = 2 * base.swing_clearance_m;
  const TrialResult halved = run_trial(s, walker.genes, cfg);
  EXPECT_EQ(halved.distance_m, base.distance_m);
  EXPECT_DOUBLE_EQ(halved.fitness, 0.5 * base.fitness);
  cfg.fitness.clearance_m = 0.5 * base.swing_clearance_m;
  EXPECT_EQ(run_trial(s, walker.genes, cfg).fitness, base.fitness);
}

// fitness.clearance_floor: the share of the fitness the clearance term leaves a gait that takes
// no step, so a population that has not stepped yet keeps the gradient of how far it got; above
// the floor the term is the same ramp to the target, and at the target nothing changes.
TEST(Trial, TheClearanceFloorKeepsItsShareOfTheFitnessOfAGaitWithoutSteps) {
  TrialResult lunge;  // 1.2 m forward, fell at 4 s, no completed step
  lunge.forward_m = lunge.distance_m = 1.2;
  lunge.fell = true;
  lunge.fall_time_s = 4.0;
  FitnessConfig fc;
  fc.measure = "forward";
  fc.survival_power = 1.0;
  const double unshaped = trial_fitness(lunge, fc, 10.0);
  ASSERT_GT(unshaped, 0.0);
  fc.clearance_m = 0.08;
  EXPECT_EQ(trial_fitness(lunge, fc, 10.0), 0.0);
  fc.clearance_floor = 0.4;
  EXPECT_DOUBLE_EQ(trial_fitness(lunge, fc, 10.0), 0.4 * unshaped);
  TrialResult stepper = lunge;
  stepper.swing_clearance_m = 0.04;  // half the target: half-way from the floor to 1
  EXPECT_DOUBLE_EQ(trial_fitness(stepper, fc, 10.0), 0.7 * unshaped);
  stepper.swing_clearance_m = 0.10;
  EXPECT_EQ(trial_fitness(stepper, fc, 10.0), unshaped);
}

// fitness.speed_target: a gait below the target pace (the measured distance over the time it
// took, at least 1 s) keeps the fraction pace / target of its fitness, whatever the other
// terms; at or above it nothing changes; a fall counts only the time up to it, a hold adds
// survival but no time to the pace, and a completed course is paced to its finish.
TEST(Trial, TheSpeedTargetScalesASlowGaitByItsPaceAndLeavesAFastOne) {
  TrialResult slow;  // 6 m in 10 s, up: 0.6 m/s
  slow.distance_m = 6.0;
  slow.time_s = 10.0;
  FitnessConfig fc;
  const double unshaped = trial_fitness(slow, fc, 10.0);
  fc.speed_target_mps = 0.8;
  EXPECT_DOUBLE_EQ(trial_fitness(slow, fc, 10.0), unshaped * 0.75);
  TrialResult fast = slow;  // 9 m in 10 s
  fast.distance_m = 9.0;
  EXPECT_EQ(trial_fitness(fast, fc, 10.0), trial_fitness(fast, FitnessConfig{}, 10.0));
  TrialResult fell = slow;  // 3.2 m before a fall at 4 s: 0.8 m/s while up
  fell.distance_m = 3.2;
  fell.fell = true;
  fell.fall_time_s = 4.0;
  EXPECT_EQ(trial_fitness(fell, fc, 10.0), trial_fitness(fell, FitnessConfig{}, 10.0));
  TrialResult lunge = fell;  // 0.4 m before a fall at 0.2 s: paced over 1 s
  lunge.distance_m = 0.4;
  lunge.fall_time_s = 0.2;
  EXPECT_DOUBLE_EQ(trial_fitness(lunge, fc, 10.0), trial_fitness(lunge, FitnessConfig{}, 10.0) * 0.5);
  FitnessConfig shaped = fc;  // the pace is the distance's, not the shaped fitness's
  shaped.survival_power = 2.0;
  FitnessConfig shaped_off = shaped;
  shaped_off.speed_target_mps = 0.0;
  EXPECT_DOUBLE_EQ(trial_fitness(lunge, shaped, 10.0), trial_fitness(lunge, shaped_off, 10.0) * 0.5);
  TrialResult held = slow;  // 6 m in the 10-s trial, up through a 10-s hold: still 0.6 m/s
  held.time_s = 20.0;
  FitnessConfig hold = fc;
  hold.hold_s = 10.0;
  FitnessConfig hold_off = hold;
  hold_off.speed_target_mps = 0.0;
  EXPECT_DOUBLE_EQ(trial_fitness(held, hold, 10.0), trial_fitness(held, hold_off, 10.0) * 0.75);
  TrialResult course;  // a 12-m course completed at 12 s of 30: 1 m/s, above the target
  course.course.progress_m = 12.0;
  course.course.completed = true;
  course.time_s = 12.0;
  FitnessConfig on_course = fc;
  on_course.measure = "course";
  FitnessConfig on_course_off = on_course;
  on_course_off.speed_target_mps = 0.0;
  EXPECT_EQ(trial_fitness(course, on_course, 30.0), trial_fitness(course, on_course_off, 30.0));
}
