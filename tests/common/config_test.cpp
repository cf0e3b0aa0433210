// Configuration: defaults, round trip, and every error names key, value and range.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "config.hpp"
#include "errors.hpp"
#include "text.hpp"

using namespace gaitevo;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Values next to `value` (the text of key k) in k's type: the other boolean, the other
// choices, the next integers, the next doubles up and down. Some may be out of range.
std::vector<std::string> neighbours(const KeyInfo& k, const std::string& value) {
  if (k.type == "bool") return {value == "true" ? "false" : "true"};
  std::vector<std::string> out;
  if (k.type == "string") {  // range: one of "a" "b" ...
    for (std::size_t a = k.range.find('"'); a != std::string::npos;) {
      const std::size_t b = k.range.find('"', a + 1);
      const std::string choice = k.range.substr(a, b - a + 1);
      if (choice != value) out.push_back(choice);
      a = k.range.find('"', b + 1);
    }
    return out;
  }
  if (k.type == "int") {
    const long long v = std::stoll(value);
    return {std::to_string(v + 1), std::to_string(v - 1)};
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (double towards : {inf, -inf})
    out.push_back(as_toml_float(format_shortest(std::nextafter(std::stod(value), towards))));
  return out;
}

// `cfg` with key k set to the first of its neighbours that validate() accepts along with the
// rest of cfg; false when there is none.
bool change_key(Config& cfg, const KeyInfo& k) {
  for (const std::string& v : neighbours(k, config_value_text(cfg, k.key))) {
    Config changed = cfg;
    if (!error_of([&] { apply_override(changed, k.key + "=" + v); validate(changed); }).empty())
      continue;
    EXPECT_EQ(config_value_text(changed, k.key), v) << k.key;
    cfg = changed;
    return true;
  }
  return false;
}
}  // namespace

TEST(Config, DefaultsAreThePapersGaSettings) {
  Config c;
  EXPECT_EQ(c.ga.population, 100);
  EXPECT_DOUBLE_EQ(c.ga.elitism, 0.2);
  EXPECT_DOUBLE_EQ(c.ga.crossover_rate, 0.7);
  EXPECT_DOUBLE_EQ(c.ga.mutation_rate, 0.01);
  EXPECT_EQ(c.ga.generations, 200);
  EXPECT_DOUBLE_EQ(c.trial.duration, 10.0);
}

TEST(Config, TomlRoundTripsBitForBit) {
  Config c;
  c.robot.torso_mass = 0.1 + 0.2;  // not exactly representable in short decimal
  c.trial.dt = 1.0 / 300.0;
  c.trial.control_dt = 2.0 / 300.0;
  c.ga.seed = 123456789012345ull;
  c.fitness.measure = "forward";
  c.controller.clock_inputs = true;
  const Config d = parse_config(to_toml(c), "test");
  EXPECT_EQ(to_toml(c), to_toml(d));
  EXPECT_EQ(d.robot.torso_mass, c.robot.torso_mass);
  EXPECT_EQ(d.trial.dt, c.trial.dt);
  EXPECT_EQ(d.ga.seed, c.ga.seed);
  EXPECT_TRUE(differing_keys(c, d, false).empty());
}

// Each key, changed alone to the next value its range allows, reads back bit for bit, is the
// only key that differs, and moves the fingerprint exactly when its rule puts it in the model.
// A key that only has a meaning with another set (a steering gain and the sensors it steers
// by) is changed on a default that has the other set.
Config default_for(const std::string& key) {
  Config c;
  if (key == "controller.steer_gain" || key == "controller.heading_lookahead_m" || key == "controller.heading_reference")
    c.controller.heading_inputs = true;
  if (key == "controller.steer_rate_deg_s" || key == "controller.steer_yield_s") {
    c.controller.heading_inputs = true;
    c.controller.steer_gain = 0.5;
  }
  if (key == "controller.steer_yield_s") c.controller.range_rays = 2;
  if (key == "controller.avoid_gain" || key == "controller.range_height_m") c.controller.range_rays = 1;
  if (key.starts_with("controller.detour_")) {
    c.controller.heading_inputs = true;
    c.controller.range_rays = 1;
    c.controller.range_height_m = 0.3;
    if (key != "controller.detour_rays") c.controller.detour_rays = 9;
    if (key == "controller.detour_low_margin_m") c.controller.detour_low_height_m = 0.01;
  }
  if (key == "fitness.heading_weight" || key == "fitness.heading_free_deg") {
    c.fitness.measure = "course";
    c.world.course = "random";
  }
  if (key == "fitness.heading_free_deg") c.fitness.heading_weight = 0.5;
  if (key == "fitness.clearance_floor") c.fitness.clearance_m = 0.08;
  if (key == "ga.reflex_gene_start") c.controller.reflex_gain_octaves = 1.0;
  if (key == "fitness.obstacle_gap_m" || key == "fitness.obstacle_gap_floor") c.world.course = "random";
  if (key == "fitness.obstacle_gap_floor") c.fitness.obstacle_gap_m = 0.1;
  if (key == "randomize.champion_order") {
    c.randomize.champion_must_walk = true;
    c.randomize.champion_survival = 0.8;
  }
  if (key == "randomize.speed_scale") c.randomize.speed_target = 0.94;
  return c;
}

TEST(Config, EveryKeyChangedAloneRoundTrips) {
  for (const KeyInfo& k : config_keys()) {
    const Config def = default_for(k.key);
    Config c = def;
    ASSERT_TRUE(change_key(c, k)) << k.key << ": no neighbouring value is valid";
    const Config d = parse_config(to_toml(c), "test");
    EXPECT_EQ(to_toml(d), to_toml(c)) << k.key;
    EXPECT_EQ(differing_keys(def, d, false), std::vector<std::string>{k.key});
    const bool in_model = k.rule.fingerprint != Fingerprint::Never;
    EXPECT_EQ(model_fingerprint(d) != model_fingerprint(def), in_model) << k.key;
  }
}

// All keys changed at once, as far as the cross-field rules allow (fitness.robust_trials > 1
// excludes randomize.trials > 0), read back bit for bit.
TEST(Config, EveryKeyChangedTogetherRoundTrips) {
  Config c;
  std::size_t changed = 0;
  for (const KeyInfo& k : config_keys()) changed += change_key(c, k);
  // All but ten: randomize.trials (above), world.course and perturb.start_pitch_deg (both
  // refused on world.slope_deg's slope), controller.steer_yield_s (it needs two rays; the
  // loop gives controller.range_rays 1), fitness.heading_weight (it needs the course
  // measure; the loop gives fitness.measure "forward"), fitness.heading_free_deg (it needs
  // fitness.heading_weight), fitness.obstacle_gap_m (it needs a
  // course), fitness.obstacle_gap_floor (it needs fitness.obstacle_gap_m),
  // controller.detour_low_height_m (it must stay below controller.range_height_m, which the
  // loop moves only one step above 0) and controller.detour_low_margin_m (it needs the low fan).
  EXPECT_GE(changed + 10, config_keys().size());
  const Config d = parse_config(to_toml(c), "test");
  EXPECT_EQ(to_toml(d), to_toml(c));
  EXPECT_EQ(model_toml(d), model_toml(c));
  EXPECT_EQ(differing_keys(Config{}, d, false).size(), changed);
  EXPECT_TRUE(differing_keys(c, d, false).empty());
}

TEST(Config, UnknownKeyIsNamed) {
  auto msg = error_of([] { parse_config("[robot]\ntorso_mas = 3\n", "f.toml"); });
  EXPECT_NE(msg.find("robot.torso_mas"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown"), std::string::npos) << msg;
}

TEST(Config, OutOfRangeValueNamesKeyValueAndRange) {
  auto msg = error_of([] { parse_config("[ga]\ncrossover_rate = 1.5\n", "f.toml"); });
  EXPECT_NE(msg.find("ga.crossover_rate"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1.5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0, 1]"), std::string::npos) << msg;
}

TEST(Config, WrongTypeIsNamed) {
  auto msg = error_of([] { parse_config("[ga]\npopulation = \"many\"\n", "f.toml"); });
  EXPECT_NE(msg.find("ga.population"), std::string::npos) << msg;
  EXPECT_NE(msg.find("integer"), std::string::npos) << msg;
  msg = error_of([] { parse_config("[trial]\nstop_on_fall = 1\n", "f.toml"); });
  EXPECT_NE(msg.find("trial.stop_on_fall"), std::string::npos) << msg;
  msg = error_of([] { parse_config("[fitness]\nmeasure = \"manhattan\"\n", "f.toml"); });
  EXPECT_NE(msg.find("euclidean"), std::string::npos) << msg;
}

TEST(Config, SyntaxErrorGivesTheLine) {
  auto msg = error_of([] { parse_config("[ga]\npopulation = = 3\n", "f.toml"); });
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
}

TEST(Config, OverridesUseTheSameChecks) {
  Config c;
  apply_override(c, "trial.duration=3.5");
  EXPECT_DOUBLE_EQ(c.trial.duration, 3.5);
  apply_override(c, "fitness.measure=forward");
  EXPECT_EQ(c.fitness.measure, "forward");
  apply_override(c, "ga.population=10");
  EXPECT_EQ(c.ga.population, 10);
  auto msg = error_of([&] { apply_override(c, "trial.dt=-1"); });
  EXPECT_NE(msg.find("trial.dt"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-1"), std::string::npos) << msg;
  EXPECT_FALSE(error_of([&] { apply_override(c, "nokey"); }).empty());
  EXPECT_FALSE(error_of([&] { apply_override(c, "ga.nokey=1"); }).empty());
}

TEST(Config, RelatedOverridesMayComeInAnyOrder) {
  for (bool dt_first : {true, false}) {
    Config c;
    if (dt_first) {
      apply_override(c, "trial.dt=0.004");
      apply_override(c, "trial.control_dt=0.008");
    } else {
      apply_override(c, "trial.control_dt=0.008");
      apply_override(c, "trial.dt=0.004");
    }
    EXPECT_NO_THROW(validate(c));
    EXPECT_DOUBLE_EQ(c.trial.control_dt, 0.008);
  }
  Config c;
  apply_override(c, "robot.knee_min_deg=110");
  apply_override(c, "robot.knee_max_deg=150");
  EXPECT_NO_THROW(validate(c));
  apply_override(c, "trial.control_dt=0.007");
  EXPECT_THROW(validate(c), ConfigError);
}

TEST(Config, CrossFieldRulesAreChecked) {
  EXPECT_NE(error_of([] { parse_config("[trial]\ncontrol_dt = 0.007\n", "f"); }).find("trial.control_dt"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_config("[robot]\nknee_min_deg = 50\nknee_max_deg = 10\n", "f"); }).find("knee"),
            std::string::npos);
  // A tournament larger than the population, whichever phase selects by tournament.
  for (const char* ga : {"selection = \"tournament\"", "randomize_selection = \"tournament\""})
    EXPECT_NE(error_of([&] { parse_config(std::string("[ga]\npopulation = 10\ntournament_size = 11\n") + ga + "\n", "f"); })
                  .find("ga.tournament_size: 11 is above ga.population = 10"),
              std::string::npos)
        << ga;
  // Restarts follow the adaptive curriculum's level, and a level it can reach; without the
  // curriculum (a battery condition, a plain eval of such a run's genome) they are inert.
  EXPECT_NO_THROW(parse_config("[ga]\nrestart_after = 2\n", "f"));
  const std::string adaptive = "[randomize]\ntrials = 2\nschedule = \"adaptive\"\nramp_generations = 4\n";
  EXPECT_NE(error_of([&] { parse_config(adaptive + "[ga]\nrestart_after = 15\nrestart_level = 5\n", "f"); })
                .find("ga.restart_level: 5 is above randomize.ramp_generations = 4"),
            std::string::npos);
  EXPECT_NO_THROW(parse_config(adaptive + "[ga]\nrestart_after = 15\nrestart_level = 4\n", "f"));
  EXPECT_NE(error_of([&] { parse_config(adaptive + "[ga]\nrestart_after = 2\n", "f"); })
                .find("ga.restart_after: 2 generations are too few to reach ga.restart_level = 3"),
            std::string::npos);
  // A floor for a clearance term that is off changes no trial.
  EXPECT_NE(error_of([] { parse_config("[fitness]\nclearance_floor = 0.5\n", "f"); }).find("fitness.clearance_floor"),
            std::string::npos);
}

TEST(Config, DefaultsListingHasEveryKeyWithUnitAndRange) {
  const std::string d = describe_defaults();
  for (auto& k : config_keys()) {
    EXPECT_NE(d.find(k.key.substr(k.key.find('.') + 1) + " = "), std::string::npos) << k.key;
  }
  EXPECT_NE(d.find("[kg]"), std::string::npos);
  EXPECT_NE(d.find("range [0, 1]"), std::string::npos);
}

TEST(Config, ModelFingerprintIgnoresGaSettings) {
  Config a, b;
  b.ga.seed = 99;
  b.ga.population = 7;
  EXPECT_EQ(model_fingerprint(a), model_fingerprint(b));
  b.robot.friction = 0.5;
  EXPECT_NE(model_fingerprint(a), model_fingerprint(b));
}

// What gaitevo 0.1.0 has always printed (`gaitevo info`) for the defaults and the two job
// files: genomes and runs on disk carry these.
TEST(Config, ModelFingerprintsOfTheShippedConfigurationsAreUnchanged) {
  EXPECT_EQ(model_fingerprint(Config{}), "df6252d9ea91f116");
  EXPECT_EQ(model_fingerprint(load_config(std::string(GAITEVO_SOURCE_DIR) + "/jobs/flat.toml")), "850581b1c076b820");
  EXPECT_EQ(model_fingerprint(load_config(std::string(GAITEVO_SOURCE_DIR) + "/jobs/paper.toml")), "df6252d9ea91f116");
}

// The configuration files people read and write (run.toml, `gaitevo config`, genome files)
// have the shortest decimals that read back exactly; the model text keeps %.17g.
TEST(Config, TomlHasTheShortestDecimalsTheModelTextKeepsG17) {
  const Config def;
  EXPECT_NE(to_toml(def).find("\ntorso_width = 0.9\n"), std::string::npos);
  EXPECT_NE(to_toml(def).find("\ncontact_cfm = 1e-05\n"), std::string::npos);
  EXPECT_NE(to_toml(def).find("\nduration = 10.0\n"), std::string::npos);
  EXPECT_NE(describe_defaults().find("\ntorso_width = 0.9 "), std::string::npos);
  EXPECT_NE(model_toml(def).find("\ntorso_width = 0.90000000000000002\n"), std::string::npos);
  EXPECT_EQ(config_value_text(def, "robot.torso_width"), "0.9");
  EXPECT_EQ(config_value_text(def, "controller.output_mapping"), "\"range\"");
  EXPECT_THROW(config_value_text(def, "robot.nothing"), ConfigError);
}

// Each key declares how it enters the fingerprint and what it is to a genome. The GA, run and
// battery settings never change a trial; trial.duration, robot.friction and the world,
// perturbation and randomisation keys are conditions, added later ones left out of the
// fingerprint at their default.
TEST(Config, EveryKeyDeclaresItsRule) {
  for (const KeyInfo& k : config_keys()) {
    const bool search_section =
        k.key.rfind("ga.", 0) == 0 || k.key.rfind("run.", 0) == 0 || k.key.rfind("battery.", 0) == 0;
    for (const char* later : {"world.", "perturb.", "randomize."})
      if (k.key.rfind(later, 0) == 0) {
        EXPECT_EQ(k.rule.role, KeyRole::Condition) << k.key;
        EXPECT_EQ(k.rule.fingerprint, Fingerprint::OmitAtDefault) << k.key;
      }
    EXPECT_EQ(k.rule.role == KeyRole::Search, search_section) << k.key;
    EXPECT_EQ(k.rule.fingerprint == Fingerprint::Never, search_section) << k.key;
    EXPECT_EQ(k.fitness_relevant(), !search_section) << k.key;
  }
  EXPECT_EQ(config_key("trial.duration").rule.role, KeyRole::Condition);
  EXPECT_EQ(config_key("robot.friction").rule.role, KeyRole::Condition);
  EXPECT_EQ(config_key("robot.torso_mass").rule.role, KeyRole::Model);
  EXPECT_EQ(config_key("fitness.hold_s").rule.fingerprint, Fingerprint::OmitAtDefault);
  EXPECT_EQ(config_key("fitness.heading_weight").rule.fingerprint, Fingerprint::OmitAtDefault);
  EXPECT_THROW(config_key("robot.nothing"), ConfigError);
}

// Keys added after the model text was fixed (the balance reflex, the hold) are left out of it at
// their off default, so runs and genomes made before they existed keep their fingerprint; set,
// they are part of the model like any other key.
TEST(Config, LaterKeysAtTheirDefaultLeaveTheFingerprintAlone) {
  const Config def;
  for (const char* key : {"hold_s", "posture_kp", "posture_kd", "step_kv", "reflex_gain_octaves", "heading_weight", "heading_free_deg", "clearance_m",
                          "clearance_floor", "obstacle_gap_m", "obstacle_gap_floor"})
    EXPECT_EQ(model_toml(def).find(std::string(key) + " ="), std::string::npos) << key;
  Config held = def;
  held.fitness.hold_s = 5.0;
  EXPECT_NE(model_toml(held).find("hold_s = 5.0"), std::string::npos);
  EXPECT_NE(model_fingerprint(held), model_fingerprint(def));
  Config reflex = def;
  reflex.controller.step_kv = 0.3;
  EXPECT_NE(model_fingerprint(reflex), model_fingerprint(def));
  // The full configuration text (run.toml, genome files) still lists every key.
  EXPECT_NE(to_toml(def).find("hold_s = 0.0"), std::string::npos);
}

// How the reflex gain genes start means nothing without them: the refusal names both keys. The
// genes with every gain at 0 are accepted (they scale nothing: the reflex-off ablation).
TEST(Config, ReflexGeneStartNeedsReflexGenes) {
  const std::string msg = error_of([] { parse_config("[ga]\nreflex_gene_start = \"random\"\n", "f.toml"); });
  EXPECT_NE(msg.find("ga.reflex_gene_start"), std::string::npos) << msg;
  EXPECT_NE(msg.find("controller.reflex_gain_octaves"), std::string::npos) << msg;
  EXPECT_TRUE(error_of([] { parse_config("[controller]\nreflex_gain_octaves = 1.0\n[ga]\nreflex_gene_start = \"random\"\n", "f.toml"); }).empty());
}

TEST(Config, HoldMustBeAWholeNumberOfControlPeriods) {
  Config c;
  c.fitness.hold_s = 0.013;
  try {
    validate(c);
    FAIL() << "fitness.hold_s 0.013 with control_dt 0.01 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("fitness.hold_s"), std::string::npos) << e.what();
  }
  c.fitness.hold_s = 5.0;
  EXPECT_NO_THROW(validate(c));
}

TEST(Config, ShippedJobConfigsLoad) {
  for (const char* f : {"/jobs/paper.toml", "/jobs/flat.toml"}) {
    const std::string path = std::string(GAITEVO_SOURCE_DIR) + f;
    EXPECT_NO_THROW(load_config(path)) << path;
  }
  const Config paper = load_config(std::string(GAITEVO_SOURCE_DIR) + "/jobs/paper.toml");
  EXPECT_EQ(paper.ga.population, 100);
  EXPECT_EQ(paper.fitness.measure, "euclidean");
}

// Restarts (what curriculum.csv's attempt_start column and the GA's restart rule follow) need
// ga.restart_after > 0, randomised trials and the adaptive schedule, all three.
TEST(Config, RestartsNeedRestartAfterRandomisedTrialsAndTheAdaptiveSchedule) {
  GaConfig ga;
  RandomizeConfig rz;
  ga.restart_after = 15;
  rz.trials = 4;
  rz.schedule = "adaptive";
  EXPECT_TRUE(restarts_on(ga, rz));
  EXPECT_FALSE(restarts_on(GaConfig{}, rz));
  RandomizeConfig plain = rz;
  plain.trials = 0;
  EXPECT_FALSE(restarts_on(ga, plain));
  RandomizeConfig by_generation = rz;
  by_generation.schedule = "generation";
  EXPECT_FALSE(restarts_on(ga, by_generation));
}
