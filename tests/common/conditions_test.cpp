// Trial conditions: randomised draws, the validation set, aggregation and the battery.
#include <gtest/gtest.h>

#include <set>

#include "battery.hpp"
#include "conditions.hpp"
#include "elman.hpp"
#include "errors.hpp"
#include <map>
#include "genome.hpp"
#include "trial.hpp"

using namespace gaitevo;

namespace {
Config randomised() {
  Config c;
  RandomizeConfig& rz = c.randomize;
  rz.trials = 4;
  rz.duration_min = 10;
  rz.duration_max = 30;
  rz.friction_min = 0.5;
  rz.friction_max = 1.5;
  rz.slope_deg = 5;
  rz.push_impulse = 30;
  rz.motor_noise = 0.05;
  rz.sensor_noise = 0.02;
  rz.torso_mass = 0.1;
  rz.start_yaw_deg = 5;
  rz.start_speed = 0.3;
  return c;
}
// randomised() under the adaptive schedule, from generation 5, over 10 levels.
Config adaptive_randomised() {
  Config c = randomised();
  c.randomize.start_generation = 5;
  c.randomize.ramp_generations = 10;
  c.randomize.schedule = "adaptive";
  return c;
}
std::string text(const Config& c) { return to_toml(c); }
}  // namespace

// A training condition is a pure function of (seed, generation, trial): the same for every
// genome and every process, different across trials, generations and seeds.
TEST(Conditions, TrainingDrawsDependOnSeedGenerationAndTrialOnly) {
  const Config c = randomised();
  const Config a = task_config(c, {TrialKind::Training, 3, 1});
  EXPECT_EQ(text(a), text(task_config(c, {TrialKind::Training, 3, 1})));
  EXPECT_NE(text(a), text(task_config(c, {TrialKind::Training, 3, 2})));
  EXPECT_NE(text(a), text(task_config(c, {TrialKind::Training, 4, 1})));
  Config other = c;
  other.ga.seed = 2;
  EXPECT_NE(text(a), text(task_config(other, {TrialKind::Training, 3, 1})));
  // Inside the ranges, the horizon in whole control periods.
  for (int t = 0; t < 50; ++t) {
    const Config d = task_config(c, {TrialKind::Training, 7, t});
    EXPECT_GE(d.trial.duration, 10.0 - 1e-9);
    EXPECT_LE(d.trial.duration, 30.0 + 1e-9);
    EXPECT_NEAR(std::fmod(d.trial.duration / d.trial.control_dt + 0.5, 1.0), 0.5, 1e-6);
    EXPECT_GE(d.robot.friction, 0.5);
    EXPECT_LE(d.robot.friction, 1.5);
    EXPECT_LE(std::fabs(d.world.slope_deg), 5.0);
    EXPECT_LE(d.perturb.push_impulse, 30.0);
    EXPECT_GE(d.perturb.push_time, 1.0);
    EXPECT_LE(d.perturb.push_time, d.trial.duration - 1.0 + 1e-9);
    EXPECT_NO_THROW(validate(d));
  }
}

// Changing one range leaves every other field's draw as it was.
TEST(Conditions, ARangeChangesOnlyItsOwnField) {
  const Config c = randomised();
  Config d = c;
  d.randomize.slope_deg = 0;
  const Config a = task_config(c, {TrialKind::Training, 2, 0}), b = task_config(d, {TrialKind::Training, 2, 0});
  EXPECT_EQ(b.world.slope_deg, 0.0);
  EXPECT_EQ(a.robot.friction, b.robot.friction);
  EXPECT_EQ(a.perturb.push_impulse, b.perturb.push_impulse);
  EXPECT_EQ(a.perturb.seed, b.perturb.seed);
}

// The validation set does not depend on the run's seed; its first condition is the plain trial.
TEST(Conditions, TheValidationSetIsFixedAndStartsWithThePlainTrial) {
  Config c = randomised();
  EXPECT_EQ(text(task_config(c, {TrialKind::Validation, 0, 0})), text(c));
  const std::string v3 = text(task_config(c, {TrialKind::Validation, 0, 3}));
  c.ga.seed = 99;
  Config v = task_config(c, {TrialKind::Validation, 0, 3});
  v.ga.seed = randomised().ga.seed;
  EXPECT_EQ(text(v), v3);
  EXPECT_DOUBLE_EQ(v.trial.duration, 30.0);  // validation horizons are the longest
}

// randomize.validation_set = "single": each validation trial after the plain one perturbs one
// condition only, in the outer half of its range, on the full horizon; the ten conditions of
// these ranges come in turn, so 10 trials visit each once.
TEST(Conditions, TheSingleValidationSetPerturbsOneConditionAtATimeInItsOuterHalf) {
  Config c = randomised();
  c.randomize.validation_set = "single";
  EXPECT_EQ(text(task_config(c, {TrialKind::Validation, 0, 0})), text(c));
  const Config nominal = c;
  std::multiset<std::string> seen;
  for (int v = 1; v <= 20; ++v) {
    const Config k = task_config(c, {TrialKind::Validation, 0, v});
    EXPECT_DOUBLE_EQ(k.trial.duration, 30.0) << v;
    const PerturbConfig& p = k.perturb;
    std::vector<std::string> changed;
    if (k.robot.friction < nominal.robot.friction) {
      changed.push_back("friction-");
      EXPECT_LE(k.robot.friction, nominal.robot.friction * 0.75) << v;
    }
    if (k.robot.friction > nominal.robot.friction) {
      changed.push_back("friction+");
      EXPECT_GE(k.robot.friction, nominal.robot.friction * 1.25) << v;
    }
    if (k.world.slope_deg != 0.0) {
      changed.push_back(k.world.slope_deg < 0 ? "slope-" : "slope+");
      EXPECT_GE(std::abs(k.world.slope_deg), 2.5) << v;
    }
    if (p.push_impulse != 0.0) {
      changed.push_back("push");
      EXPECT_GE(p.push_impulse, 15.0) << v;
      EXPECT_GE(p.push_time, 1.0) << v;
      EXPECT_LE(p.push_time, k.trial.duration - 1.0) << v;
    }
    if (p.motor_noise != 0.0) {
      changed.push_back("motor");
      EXPECT_GE(p.motor_noise, 0.025) << v;
    }
    if (p.sensor_noise != 0.0) {
      changed.push_back("sensor");
      EXPECT_GE(p.sensor_noise, 0.01) << v;
    }
    if (p.torso_mass_scale != 1.0) {
      changed.push_back(p.torso_mass_scale < 1 ? "mass-" : "mass+");
      EXPECT_GE(std::abs(p.torso_mass_scale - 1.0), 0.05) << v;
    }
    if (p.start_yaw_deg != 0.0 || p.start_speed != 0.0) {
      changed.push_back("start");
      EXPECT_GE(std::abs(p.start_yaw_deg), 2.5) << v;
      EXPECT_GE(p.start_speed, 0.15) << v;
    }
    ASSERT_EQ(changed.size(), 1u) << "trial " << v << ": one condition, not " << changed.size();
    seen.insert(changed.front());
    // In turn: trial 1 (and 11) friction down, trial 2 (and 12) friction up, ..., 10 the start.
    const char* order[] = {"friction-", "friction+", "slope-", "slope+", "push", "motor", "sensor", "mass-", "mass+", "start"};
    EXPECT_EQ(changed.front(), order[(v - 1) % 10]) << v;
  }
  const std::set<std::string> distinct(seen.begin(), seen.end());
  EXPECT_EQ(distinct.size(), 10u);
  for (const std::string& name : distinct) EXPECT_EQ(seen.count(name), 2u) << name;
  // A friction range on one side of the nominal factor has only that side, and draws stay inside it.
  Config high = c;
  high.randomize.friction_min = 1.4;
  high.randomize.friction_max = 1.5;
  Config low = c;
  low.randomize.friction_min = 0.5;
  low.randomize.friction_max = 0.7;
  for (int v = 1; v <= 18; ++v) {
    const double fh = task_config(high, {TrialKind::Validation, 0, v}).robot.friction / c.robot.friction;
    const double fl = task_config(low, {TrialKind::Validation, 0, v}).robot.friction / c.robot.friction;
    if (fh != 1.0) {
      EXPECT_TRUE(fh >= 1.4 && fh <= 1.5) << v << ": " << fh;
    }
    if (fl != 1.0) {
      EXPECT_TRUE(fl >= 0.5 && fl <= 0.7) << v << ": " << fl;
    }
  }
  EXPECT_GT(task_config(high, {TrialKind::Validation, 0, 1}).robot.friction, c.robot.friction) << "the up side first";
  // A range without width is skipped; with none the trial is the plain one on the full horizon.
  c.randomize.slope_deg = 0;
  for (int v = 1; v <= 8; ++v) EXPECT_EQ(task_config(c, {TrialKind::Validation, 0, v}).world.slope_deg, 0.0);
  Config none;
  none.randomize.trials = 1;
  none.randomize.duration_max = 20;
  none.randomize.validation_set = "single";
  Config plain = none;
  plain.trial.duration = 20;
  plain.perturb.seed = task_config(none, {TrialKind::Validation, 0, 2}).perturb.seed;
  EXPECT_EQ(text(task_config(none, {TrialKind::Validation, 0, 2})), text(plain));
}

// The adaptive schedule's level sets the width the way the ramp's step does: level L of a
// generation draws what the ramp draws L generations after its start, from the same stream.
TEST(Conditions, ALevelWidensTheRangesAsTheRampsStepDoes) {
  Config c = randomised();
  c.randomize.start_generation = 10;
  c.randomize.ramp_generations = 10;
  for (int t = 0; t < 4; ++t) {
    Config ramped = task_config(c, {TrialKind::Training, 12, t});
    Config levelled = task_config(c, {TrialKind::Training, 12, t, 3});
    EXPECT_EQ(text(ramped), text(levelled)) << t;  // step 3 of the ramp = level 3
    EXPECT_NE(text(task_config(c, {TrialKind::Training, 12, t, 7})), text(ramped)) << t;
  }
  EXPECT_EQ(range_scale(c.randomize, {TrialKind::Training, 40, 0, 4}), 0.4);
  EXPECT_EQ(range_scale(c.randomize, {TrialKind::Training, 40, 0, 0}), 0.0);
  EXPECT_EQ(range_scale(c.randomize, {TrialKind::Training, 40, 0, 99}), 1.0);
  EXPECT_EQ(range_scale(c.randomize, {TrialKind::Training, 40, 0}), 1.0);
  EXPECT_EQ(task_config(c, {TrialKind::Training, 12, 1, 0}).world.slope_deg, 0.0);
}

// The curriculum: no perturbation in the first ramped generation's ranges beyond 1/ramp of
// full width, full width after the ramp.
TEST(Conditions, TheRampWidensTheRangesLinearly) {
  Config c = randomised();
  c.randomize.start_generation = 10;
  c.randomize.ramp_generations = 10;
  double widest_early = 0, widest_late = 0;
  for (int t = 0; t < 40; ++t) {
    widest_early = std::max(widest_early, std::fabs(task_config(c, {TrialKind::Training, 10, t}).world.slope_deg));
    widest_late = std::max(widest_late, std::fabs(task_config(c, {TrialKind::Training, 25, t}).world.slope_deg));
  }
  EXPECT_LE(widest_early, 0.5 + 1e-12);  // 1/10 of 5 degrees
  EXPECT_GT(widest_late, 3.0);
  EXPECT_FALSE(randomised_generation(c.randomize, 9));
  EXPECT_TRUE(randomised_generation(c.randomize, 10));
}

// randomize.include_plain: trial 0 of every generation is the plain trial, the others drawn.
TEST(Conditions, IncludePlainMakesTheFirstTrialThePlainOne) {
  Config c = randomised();
  c.randomize.include_plain = true;
  EXPECT_EQ(text(task_config(c, {TrialKind::Training, 5, 0})), text(c));
  EXPECT_NE(text(task_config(c, {TrialKind::Training, 5, 1})), text(c));
  Config drawn = task_config(c, {TrialKind::Training, 5, 1});
  drawn.randomize.include_plain = false;  // the other draws are as without the plain trial
  EXPECT_EQ(text(drawn), text(task_config(randomised(), {TrialKind::Training, 5, 1})));
}

TEST(Conditions, AggregatesAreMeanMinAndTheLowerQuantile) {
  RandomizeConfig rz;
  const std::vector<double> f{4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(aggregate_fitness(f, rz), 2.5);
  rz.aggregate = "min";
  EXPECT_DOUBLE_EQ(aggregate_fitness(f, rz), 1.0);
  rz.aggregate = "quantile";
  rz.quantile = 0.5;
  EXPECT_DOUBLE_EQ(aggregate_fitness(f, rz), 2.0);
  rz.quantile = 1.0;
  EXPECT_DOUBLE_EQ(aggregate_fitness(f, rz), 4.0);
}

// A randomised trial's fitness is per trial.duration seconds: the same walk over a horizon
// twice as long scores about the same, not twice as much.
TEST(Conditions, RandomisedFitnessIsScaledToTheNominalDuration) {
  Config c;
  c.randomize.trials = 1;
  c.randomize.duration_min = c.randomize.duration_max = 20.0;
  const Genes g = random_genes(topology_for(make_robot_spec(c)).gene_count(), 5);
  const TaskSpec t{TrialKind::Training, 1, 0};
  const Config d = task_config(c, t);
  ASSERT_DOUBLE_EQ(d.trial.duration, 20.0);
  const TrialResult raw = run_trial(make_robot_spec(d), g, d);
  EXPECT_DOUBLE_EQ(run_task(c, t, g).fitness, raw.fitness * 0.5);
}

// How a randomised genome is judged (eval, report): the validation set's aggregate, with the
// plain trial's metrics; exactly what the master computes from the tasks.
TEST(Conditions, EvaluateJudgesARandomisedGenomeOnTheValidationSet) {
  Config c = randomised();
  c.randomize.validation_trials = 3;
  c.randomize.duration_max = 12;
  const RobotSpec s = make_robot_spec(c);
  const Genes g = random_genes(topology_for(s).gene_count(), 8);
  std::vector<TrialResult> trials;
  for (int v = 0; v < 3; ++v) trials.push_back(run_task(c, {TrialKind::Validation, 0, v}, g));
  std::vector<TrialResult> set;
  const TrialResult judged = evaluate(s, g, c, nullptr, &set);
  EXPECT_EQ(judged.fitness, aggregate_result(trials, c.randomize).fitness);
  EXPECT_EQ(judged.distance_m, run_trial(s, g, c).distance_m);
  // The set handed back is the master's trials, in index order (what eval's survival counts).
  ASSERT_EQ(set.size(), trials.size());
  for (std::size_t v = 0; v < set.size(); ++v) {
    EXPECT_EQ(set[v].fitness, trials[v].fitness) << v;
    EXPECT_EQ(set[v].fell, trials[v].fell) << v;
  }
}

// randomize.plain_validation_s: the validation set's plain trial runs this long (nothing else
// changes: every drawn trial and every training trial is as without it), its fitness scaled to
// trial.duration like a drawn horizon's, and eval's aggregate is the master's. A walker that
// falls between 10 and 60 s no longer walks by the champion rule's criterion.
TEST(Conditions, ThePlainValidationTrialLastsPlainValidationSeconds) {
  const GenomeFile flat = read_genome_file(std::string(GAITEVO_SOURCE_DIR) + "/results/flat-seed1.genome");
  Config c = parse_config(*flat.config_toml, "flat-seed1");
  c.randomize = randomised().randomize;
  c.randomize.validation_trials = 2;
  c.randomize.duration_max = 10;
  Config longer = c;
  longer.randomize.plain_validation_s = 60;
  EXPECT_NO_THROW(validate(longer));
  const Config plain = task_config(longer, {TrialKind::Validation, 0, 0});
  EXPECT_DOUBLE_EQ(plain.trial.duration, 60.0);
  Config back = plain;
  back.trial.duration = c.trial.duration;
  back.randomize.plain_validation_s = 0;
  EXPECT_EQ(text(back), text(c)) << "only the horizon changes";
  for (const TaskSpec& t : std::vector<TaskSpec>{{TrialKind::Validation, 0, 1}, {TrialKind::Training, 3, 2}}) {
    Config got = task_config(longer, t);
    got.randomize.plain_validation_s = 0;
    EXPECT_EQ(text(got), text(task_config(c, t))) << int(t.kind) << " " << t.trial;
  }
  // flat-seed1 walks the 10-s trial and falls before 60 s (docs/RESULTS.md, "Past the trial").
  const TrialResult ten = run_task(c, {TrialKind::Validation, 0, 0}, flat.genes);
  const TrialResult sixty = run_task(longer, {TrialKind::Validation, 0, 0}, flat.genes);
  EXPECT_TRUE(walks(ten));
  EXPECT_TRUE(sixty.fell);
  EXPECT_FALSE(walks(sixty));
  EXPECT_DOUBLE_EQ(sixty.fitness, run_trial(make_robot_spec(plain), flat.genes, plain).fitness * 10.0 / 60.0);
  std::vector<TrialResult> trials{sixty, run_task(longer, {TrialKind::Validation, 0, 1}, flat.genes)};
  const TrialResult judged = evaluate(make_robot_spec(longer), flat.genes, longer);
  EXPECT_EQ(judged.fitness, aggregate_result(trials, longer.randomize).fitness);
  EXPECT_EQ(judged.fell, sixty.fell);
  // Without a validation set (randomize.trials = 0, as the battery and `eval --set
  // randomize.trials=0` make one) it does nothing, like the other validation keys.
  Config alone = longer;
  alone.randomize.trials = 0;
  EXPECT_NO_THROW(validate(alone));
  EXPECT_EQ(evaluate(make_robot_spec(alone), flat.genes, alone).fitness, run_trial(make_robot_spec(c), flat.genes, c).fitness);
}

// randomize.clearance_m: the swing-clearance target of the randomised phase. It sets
// fitness.clearance_m in every training trial of a randomised generation (level 0 included) and
// in every validation trial, so those fitnesses are scaled; the plain phase's trials and the
// battery keep the configuration's own fitness, and no condition changes.
TEST(Conditions, TheRandomisedClearanceTargetScalesOnlyTheRandomisedAndValidationTrials) {
  Config c = adaptive_randomised();
  c.fitness.clearance_m = 0.03;
  Config gated = c;
  gated.randomize.clearance_m = 0.08;
  Config with_plain = gated;
  with_plain.randomize.include_plain = true;  // its plain training trial is a training trial too
  EXPECT_EQ(task_config(with_plain, {TrialKind::Training, 6, 0, 2}).fitness.clearance_m, 0.08);
  const std::vector<TaskSpec> scaled{{TrialKind::Training, 5, 0, 0}, {TrialKind::Training, 9, 2, 4},
                                     {TrialKind::Validation, 0, 0}, {TrialKind::Validation, 0, 3}};
  for (const TaskSpec& t : scaled) {
    Config expected = task_config(c, t);
    expected.fitness.clearance_m = 0.08;
    Config got = task_config(gated, t);
    got.randomize.clearance_m = 0;  // the key itself; everything else as drawn without it
    EXPECT_EQ(text(got), text(expected)) << int(t.kind) << " " << t.trial;
  }
  EXPECT_EQ(task_config(gated, {TrialKind::Plain, 0, 0}).fitness.clearance_m, 0.03);
  EXPECT_EQ(task_config(gated, {TrialKind::Battery, 0, 3}).fitness.clearance_m, 0.03);
  // On a walking genome the fitness of a validation trial is the one with the term set by hand.
  const GenomeFile walker = read_genome_file(std::string(GAITEVO_SOURCE_DIR) + "/results/flat-seed1.genome");
  Config w = parse_config(*walker.config_toml, "flat-seed1");
  w.randomize = c.randomize;
  w.randomize.duration_max = 10;
  Config by_hand = w;
  by_hand.fitness.clearance_m = 0.5;  // above any foot lift: the term scales the fitness down
  w.randomize.clearance_m = 0.5;
  const TrialResult a = run_task(w, {TrialKind::Validation, 0, 0}, walker.genes);
  const TrialResult b = run_task(by_hand, {TrialKind::Validation, 0, 0}, walker.genes);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_LT(a.fitness, run_task(w, {TrialKind::Plain, 0, 0}, walker.genes).fitness * 0.5);
  // eval judges such a genome as the master did: the validation trials' aggregate, term included.
  w.randomize.validation_trials = 2;
  std::vector<TrialResult> trials;
  for (int v = 0; v < 2; ++v) trials.push_back(run_task(w, {TrialKind::Validation, 0, v}, walker.genes));
  EXPECT_EQ(evaluate(make_robot_spec(w), walker.genes, w).fitness, aggregate_result(trials, w.randomize).fitness);
}

// randomize.speed_target: the pace asked of the randomised phase's training trials from range
// scale randomize.speed_scale on (level / ramp_generations) and of every validation trial; the
// narrower levels, the plain phase and the battery keep fitness.speed_target; no condition
// changes. A scale threshold without a target is refused, naming the key.
TEST(Conditions, TheRandomisedSpeedTargetAppliesFromItsScaleAndToTheValidationSet) {
  Config c = adaptive_randomised();
  c.fitness.speed_target_mps = 0.3;
  Config gated = c;
  gated.randomize.speed_target = 0.94;
  gated.randomize.speed_scale = 0.5;
  const auto target = [&](const TaskSpec& t) { return task_config(gated, t).fitness.speed_target_mps; };
  EXPECT_EQ(target({TrialKind::Training, 9, 1, 4}), 0.3);   // level 4 of 10: narrower
  EXPECT_EQ(target({TrialKind::Training, 9, 1, 5}), 0.94);  // level 5: half the width
  EXPECT_EQ(target({TrialKind::Training, 9, 1, 10}), 0.94);
  EXPECT_EQ(target({TrialKind::Validation, 0, 0}), 0.94);
  EXPECT_EQ(target({TrialKind::Validation, 0, 3}), 0.94);
  EXPECT_EQ(target({TrialKind::Plain, 0, 0}), 0.3);
  EXPECT_EQ(target({TrialKind::Battery, 0, 3}), 0.3);
  Config got = task_config(gated, {TrialKind::Training, 9, 2, 7});
  got.randomize = c.randomize;
  got.fitness.speed_target_mps = 0.3;
  EXPECT_EQ(text(got), text(task_config(c, {TrialKind::Training, 9, 2, 7})));  // the same draws
  Config from_zero = gated;
  from_zero.randomize.speed_scale = 0.0;
  EXPECT_EQ(task_config(from_zero, {TrialKind::Training, 5, 0, 0}).fitness.speed_target_mps, 0.94);
  Config threshold_only = c;
  threshold_only.randomize.speed_scale = 0.5;
  std::string refusal = "accepted";
  try {
    validate(threshold_only);
  } catch (const ConfigError& e) {
    refusal = e.what();
  }
  EXPECT_NE(refusal.find("randomize.speed_scale"), std::string::npos) << refusal;
}

TEST(Battery, ListsTheDocumentedConditions) {
  Config c;
  c.controller.clock_inputs = true;
  c.controller.clock_hz = 0.8;
  const auto b = robustness_battery(c);
  std::map<std::string, int> groups;
  std::set<std::string> names;
  for (const auto& x : b) {
    ++groups[x.group];
    names.insert(x.name);
    EXPECT_NO_THROW(battery_config(c, x)) << x.name;
  }
  EXPECT_EQ(names.size(), b.size());  // unique names
  EXPECT_EQ(groups["nominal"], 1);
  EXPECT_EQ(groups["friction"], 4);
  EXPECT_EQ(groups["slope"], 4);
  EXPECT_EQ(groups["push"], 32);
  EXPECT_EQ(groups["integrator"], 4);
  EXPECT_DOUBLE_EQ(b.front().duration, 60.0);
  // The push times cover one stride (1.25 s) after 5 s.
  const Config p7 = battery_config(c, b[std::size_t(1 + 4 + 4 + 7)]);
  EXPECT_DOUBLE_EQ(p7.perturb.push_time, 5.0 + 1.25 * 7 / 8);
  EXPECT_DOUBLE_EQ(p7.perturb.push_impulse, 20.0);
}

TEST(Battery, PassingNeedsNoFallAndHalfAMetrePerSecondForward) {
  TrialResult r;
  r.forward_m = 15.0;
  EXPECT_TRUE(battery_passed(r, 30.0));
  r.forward_m = 14.9;
  EXPECT_FALSE(battery_passed(r, 30.0));  // standing still is not walking
  r.forward_m = 40.0;
  r.fell = true;
  EXPECT_FALSE(battery_passed(r, 30.0));
  const std::vector<BatteryCondition> conds{{"a", "g1", 30.0, {}}, {"b", "g2", 30.0, {}}};
  TrialResult ok;
  ok.forward_m = 20;
  const auto j = battery_json(Config{}, conds, {ok, r});
  EXPECT_EQ(j["conditions"], 2);
  EXPECT_EQ(j["passed"], 1);
  EXPECT_DOUBLE_EQ(j["pass_rate"].get<double>(), 0.5);
  EXPECT_EQ(j["groups"]["g1"]["passed"], 1);
}

namespace gaitevo {
namespace {

// A cached battery stays valid when only how a run searches changes (GA keys, present or
// future), and goes stale when anything a trial depends on, or the battery's push, changes.
TEST(Battery, CacheKeyFollowsWhatATrialDependsOn) {
  const Config c = randomised();
  const std::vector<double> genes{0.1, 0.2};
  const auto key = battery_key(c, genes, "ode");
  Config search = c;
  search.ga.selection = "tournament";
  search.ga.population = 7;
  search.run.report_every = 3;
  EXPECT_EQ(battery_key(search, genes, "ode"), key);
  for (auto change : {+[](Config& k) { k.robot.friction *= 1.01; }, +[](Config& k) { k.battery.push_impulse = 40; },
                      +[](Config& k) { k.controller.posture_kp += 0.5; }, +[](Config& k) { k.trial.dt /= 2; }}) {
    Config d = c;
    change(d);
    EXPECT_NE(battery_key(d, genes, "ode"), key);
  }
  EXPECT_NE(battery_key(c, {0.1, 0.3}, "ode"), key);
  EXPECT_NE(battery_key(c, genes, "mujoco"), key) << "the engine is part of the key";
}

// Each engine's battery has its own cache file beside the genome: a MuJoCo battery never
// replaces the ODE one a champion was committed with (FILE.robustness.json).
TEST(Battery, EachEngineCachesInItsOwnFile) {
  EXPECT_EQ(battery_cache_path("results/robust-seed1.genome", "ode"), "results/robust-seed1.robustness.json");
  EXPECT_EQ(battery_cache_path("results/robust-seed1.genome", "mujoco"), "results/robust-seed1.robustness.mujoco.json");
}

// The integrator group perturbs each engine's own settings, never the other engine's keys.
TEST(Battery, IntegratorConditionsAreTheEnginesOwn) {
  for (const std::string engine : {"ode", "mujoco"}) {
    Config c;
    c.trial.engine = engine;
    int integrator = 0;
    for (const BatteryCondition& b : robustness_battery(c)) {
      if (b.group != "integrator") continue;
      ++integrator;
      const Config d = battery_config(c, b);
      const bool mujoco_keys = d.trial.mujoco_iterations != c.trial.mujoco_iterations ||
                               d.trial.mujoco_contact_timeconst != c.trial.mujoco_contact_timeconst ||
                               d.trial.mujoco_contact_dampratio != c.trial.mujoco_contact_dampratio;
      const bool ode_keys = d.trial.solver_iterations != c.trial.solver_iterations ||
                            d.robot.contact_erp != c.robot.contact_erp || d.robot.contact_cfm != c.robot.contact_cfm;
      const bool dt = d.trial.dt != c.trial.dt;
      EXPECT_EQ(int(mujoco_keys) + int(ode_keys) + int(dt), 1) << engine << " " << b.name;
      EXPECT_FALSE(engine == "ode" ? mujoco_keys : ode_keys) << engine << " " << b.name;
    }
    EXPECT_EQ(integrator, 4) << engine;
  }
}

// randomize.mujoco_share: that share of the drawn trials runs in MuJoCo, drawn after every
// other field, so the rest of each condition is the same draw whatever the share.
TEST(Conditions, TheEngineIsDrawnLastAtItsShare) {
  Config c = randomised();
  Config half = c;
  half.randomize.mujoco_share = 0.5;
  int mujoco = 0, n = 0;
  for (int gen = 1; gen <= 50; ++gen)
    for (int t = 0; t < 4; ++t, ++n) {
      const Config a = task_config(c, {TrialKind::Training, gen, t});
      Config b = task_config(half, {TrialKind::Training, gen, t});
      EXPECT_EQ(a.trial.engine, "ode");
      mujoco += b.trial.engine == "mujoco";
      b.trial.engine = a.trial.engine;
      b.randomize.mujoco_share = a.randomize.mujoco_share;
      EXPECT_TRUE(differing_keys(a, b, false).empty()) << gen << "/" << t;
    }
  EXPECT_GT(mujoco, n * 35 / 100);
  EXPECT_LT(mujoco, n * 65 / 100);
}

}  // namespace
}  // namespace gaitevo
