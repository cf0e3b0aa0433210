// Genome files: bit-exact round trip, and every malformed file refused with a message.
#include <gtest/gtest.h>

#include <fstream>

#include "errors.hpp"
#include "genome.hpp"
#include "test_util.hpp"

using namespace gaitevo;

namespace {
std::string refusal(const std::string& text) {
  try {
    genome_from_json(text, "g.genome");
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}
std::string valid(const std::string& genes, const std::string& count) {
  return R"({"format":"gaitevo-genome","format_version":1,"gene_count":)" + count +
         R"(,"topology":"elman-i1-h1-o1","genes":)" + genes + "}";
}
}  // namespace

TEST(Genome, RoundTripsBitForBit) {
  GenomeFile g;
  g.genes = random_genes(1074, 7);
  g.genes.push_back(0.1 + 0.2);
  g.genes.push_back(1.0);
  g.genes.push_back(0.0);
  g.genes.push_back(5e-324);
  g.topology = "elman-i18-h20-o14";
  g.fitness = 1.0 / 3.0;
  g.generation = 12;
  g.seed = 99;
  g.config_toml = to_toml(Config{});
  const std::string dir = test::temp_dir();
  write_genome_file(dir + "/a.genome", g);
  const GenomeFile h = read_genome_file(dir + "/a.genome");
  ASSERT_EQ(h.genes.size(), g.genes.size());
  for (std::size_t i = 0; i < g.genes.size(); ++i) ASSERT_EQ(h.genes[i], g.genes[i]) << i;
  EXPECT_EQ(*h.fitness, *g.fitness);
  EXPECT_EQ(*h.generation, 12);
  EXPECT_EQ(*h.seed, 99u);
  EXPECT_EQ(*h.config_toml, *g.config_toml);
  EXPECT_EQ(genome_to_json(h), genome_to_json(g));  // same content, same bytes
}

TEST(Genome, RandomGenesAreInTheUnitIntervalAndSeeded) {
  auto a = random_genes(500, 1), b = random_genes(500, 1), c = random_genes(500, 2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (double x : a) EXPECT_TRUE(x >= 0.0 && x < 1.0);
}

TEST(Genome, RefusesMalformedFiles) {
  EXPECT_EQ(refusal(valid("[0.5]", "1")), "");
  EXPECT_NE(refusal("{not json").find("JSON"), std::string::npos);
  EXPECT_NE(refusal(valid("[0.5, NaN]", "2")).find("NaN"), std::string::npos);
  EXPECT_NE(refusal(valid("[0.5, 1.5]", "2")).find("gene 1 = 1.5 is outside [0, 1]"), std::string::npos);
  EXPECT_NE(refusal(valid("[-0.1]", "1")).find("outside"), std::string::npos);
  EXPECT_NE(refusal(valid("[0.5, \"x\"]", "2")).find("not a number"), std::string::npos);
  EXPECT_NE(refusal(valid("[0.5]", "3")).find("gene_count"), std::string::npos);
  EXPECT_NE(refusal(R"({"format":"other"})").find("format"), std::string::npos);
  EXPECT_NE(refusal(R"({"format":"gaitevo-genome","format_version":9})").find("format_version"), std::string::npos);
}

TEST(Genome, RefusesAGenomeThatDoesNotFitTheController) {
  GenomeFile g = genome_from_json(valid("[0.5, 0.5]", "2"), "g");
  EXPECT_THROW(check_genome_fits(g, {2, "elman-i18-h20-o14", {}}, "g"), DataError);
  EXPECT_THROW(check_genome_fits(g, {3, "elman-i1-h1-o1", {}}, "g"), DataError);
  EXPECT_NO_THROW(check_genome_fits(g, {2, "elman-i1-h1-o1", {"goal_sin"}}, "g"));
}

// A genome that records its inputs fits only a controller with the same inputs in the same
// order; the refusal names the first one that differs (exit 3 at the command line).
TEST(Genome, RecordedInputsMustMatchTheConfiguredOnes) {
  GenomeFile g = genome_from_json(valid("[0.5, 0.5]", "2"), "g");
  g.inputs = {"l_contact", "goal_sin"};
  const GenomeFile back = genome_from_json(genome_to_json(g), "back");
  EXPECT_EQ(back.inputs, g.inputs);
  EXPECT_NO_THROW(check_genome_fits(back, {2, "elman-i1-h1-o1", {"l_contact", "goal_sin"}}, "g"));
  try {
    check_genome_fits(back, {2, "elman-i1-h1-o1", {"l_contact", "ray_0"}}, "g");
    FAIL() << "inputs differ";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("input 2 is goal_sin"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ray_0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(genome_from_json(R"({"format":"gaitevo-genome","format_version":1,"gene_count":1,"topology":"t",
                                   "inputs":[1],"genes":[0.5]})", "g"), DataError);
}

// A file written before genomes listed their inputs (the flat and robust champions) is held to
// the inputs its embedded configuration gives: foot angles in the slots of its clock and tilt
// inputs (the same count, another meaning) are refused, not run.
TEST(Genome, AGenomeWithoutAnInputListIsHeldToItsConfigurationsInputs) {
  Config own;
  own.controller.clock_inputs = true;
  own.controller.tilt_inputs = true;
  const GenomeFile g = test::genome_written_with(own, 3);
  ASSERT_TRUE(g.inputs.empty());
  EXPECT_EQ(recorded_inputs(g, "g"), make_robot_spec(own).input_names);
  EXPECT_NO_THROW(check_genome_fits(g, controller_layout(make_robot_spec(own)), "g"));
  Config other = own;
  other.controller.clock_inputs = false;
  other.controller.tilt_inputs = false;
  other.controller.foot_angle_inputs = true;
  const ControllerLayout layout = controller_layout(make_robot_spec(other));
  ASSERT_EQ(layout.topology, g.topology) << "the test needs the same input count";
  try {
    check_genome_fits(g, layout, "g");
    FAIL() << "inputs differ";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("its inputs differ"), std::string::npos) << e.what();
  }
}

TEST(Genome, MissingFileIsADataError) { EXPECT_THROW(read_genome_file("/nonexistent/x.genome"), DataError); }

// ---- evaluation_warnings: what differs between a genome's configuration and an evaluation's

namespace {
GenomeFile written_with(const Config& cfg) { return test::genome_written_with(cfg, 1); }
std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& m : v) s += m + "\n";
  return s;
}
}  // namespace

TEST(EvaluationWarnings, NoneForTheGenomesOwnConfiguration) {
  Config cfg;
  cfg.robot.torso_mass = 31.0;
  EXPECT_TRUE(evaluation_warnings(written_with(cfg), cfg, "g").empty());
  Config other = cfg;
  other.ga.population = 7;  // the GA's settings change no trial
  EXPECT_TRUE(evaluation_warnings(written_with(cfg), other, "g").empty());
}

TEST(EvaluationWarnings, OtherConditionsAreNamedWithBothValuesButNoModel) {
  const Config own;
  Config longer = own;
  longer.trial.duration = 30.0;
  longer.robot.friction = 0.5;
  const auto w = evaluation_warnings(written_with(own), longer, "g");
  ASSERT_EQ(w.size(), 1u) << joined(w);
  EXPECT_NE(w[0].find("trial.duration 10.0 -> 30.0"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("robot.friction 1.0 -> 0.5"), std::string::npos) << w[0];
  EXPECT_EQ(w[0].find("model"), std::string::npos) << w[0];
}

TEST(EvaluationWarnings, AnotherModelIsNamedAsSuch) {
  const Config own;
  Config heavier = own;
  heavier.trial.duration = 30.0;
  heavier.robot.torso_mass = 31.0;
  const auto w = evaluation_warnings(written_with(own), heavier, "g");
  ASSERT_EQ(w.size(), 1u) << joined(w);
  EXPECT_NE(w[0].find("robot.torso_mass 30.0 -> 31.0"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("trial.duration 10.0 -> 30.0 (a trial condition)"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("the model differs"), std::string::npos) << w[0];
}

// A genome judged on a validation set: a condition its drawn trials set for themselves (the
// slope, the push, the horizon) reaches the plain trial only, and eval says so with the way
// to one trial under it; a friction override, which the draws scale, reaches every trial.
TEST(EvaluationWarnings, AConditionTheValidationDrawsReplaceIsNamed) {
  Config own;
  own.randomize.trials = 2;
  own.randomize.validation_trials = 3;
  own.randomize.slope_deg = 3.0;
  own.randomize.friction_min = 0.8;  // the draws scale the friction: its override still reaches them
  own.randomize.friction_max = 1.2;
  Config sloped = own;
  sloped.world.slope_deg = 5.0;
  sloped.robot.friction = 0.5;
  const auto w = evaluation_warnings(written_with(own), sloped, "g");
  ASSERT_EQ(w.size(), 2u) << joined(w);
  EXPECT_NE(w[1].find("draw their own world.slope_deg: the override reaches the plain trial only"), std::string::npos)
      << w[1];
  EXPECT_NE(w[1].find("randomize.trials=0"), std::string::npos) << w[1];
  Config slippery = own;
  slippery.robot.friction = 0.5;
  EXPECT_EQ(evaluation_warnings(written_with(own), slippery, "g").size(), 1u);
  sloped.randomize.trials = 0;  // one trial under the slope: nothing redrawn
  EXPECT_EQ(evaluation_warnings(written_with(own), sloped, "g").size(), 1u);
  // With randomize.plain_validation_s the plain trial has its own horizon: a trial.duration
  // override reaches no trial of the set, and the warning says so.
  Config long_plain = own;
  long_plain.randomize.plain_validation_s = 60;
  Config longer = long_plain;
  longer.trial.duration = 20;
  const auto d = evaluation_warnings(written_with(long_plain), longer, "g");
  ASSERT_EQ(d.size(), 2u) << joined(d);
  EXPECT_NE(d[1].find("trial.duration not even that one: randomize.plain_validation_s = 60 s"), std::string::npos) << d[1];
}

// A fingerprint that the genome's own configuration does not give: another model version
// wrote it (or the file was edited); nothing the evaluation changed explains it.
TEST(EvaluationWarnings, AFingerprintItsOwnConfigurationDoesNotGive) {
  const Config own;
  GenomeFile g = written_with(own);
  g.model_fingerprint = "0123456789abcdef";
  const auto w = evaluation_warnings(g, own, "g.genome");
  ASSERT_EQ(w.size(), 1u) << joined(w);
  EXPECT_NE(w[0].find("g.genome was written for model 0123456789abcdef"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find(model_fingerprint(own)), std::string::npos) << w[0];
}

TEST(EvaluationWarnings, WithoutAnEmbeddedConfigurationOnlyTheFingerprintsCompare) {
  const Config own;
  GenomeFile g = written_with(own);
  g.config_toml.reset();
  EXPECT_TRUE(evaluation_warnings(g, own, "g").empty());
  Config other = own;
  other.robot.torso_mass = 31.0;
  const auto w = evaluation_warnings(g, other, "g");
  ASSERT_EQ(w.size(), 1u) << joined(w);
  EXPECT_NE(w[0].find("no configuration"), std::string::npos) << w[0];
}
