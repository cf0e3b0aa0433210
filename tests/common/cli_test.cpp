// The command line as a user meets it: one JSON line, exit codes, refusals that name
// the problem, and a genome file that reproduces its own fitness.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "fsutil.hpp"
#include "genome.hpp"
#include "test_util.hpp"
#include "trial.hpp"

using namespace gaitevo;
using test::run_gaitevo;

TEST(Cli, EvalPrintsExactlyOneLineOfJson) {
  auto r = run_gaitevo("eval --random-genome 3 --duration 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"distance_m", "speed_mps", "fell", "fall_time_s", "steps", "status", "fitness"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["fell"].is_boolean());
  EXPECT_TRUE(j["gait"].contains("class"));
}

TEST(Cli, EvalInASecondProcessMatchesThisProcess) {
  Config cfg;
  cfg.trial.duration = 3;
  const RobotSpec s = make_robot_spec(cfg);
  const TrialResult here = run_trial(s, random_genes(topology_for(s).gene_count(), 17), cfg);
  auto r = run_gaitevo("eval --random-genome 17 --set trial.duration=3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["fitness"].get<double>(), here.fitness);
  EXPECT_EQ(j["steps"].get<int>(), here.steps);
}

TEST(Cli, AGenomeFileAloneReproducesItsFitness) {
  Config cfg;
  cfg.trial.duration = 4;
  cfg.robot.friction = 0.8;  // not the default: the embedded config must be used
  const RobotSpec s = make_robot_spec(cfg);
  GenomeFile g = test::genome_written_with(cfg, 5);
  const TrialResult want = run_trial(s, g.genes, cfg);
  g.fitness = want.fitness;
  const std::string dir = test::temp_dir();
  write_genome_file(dir + "/g.genome", g);
  auto r = run_gaitevo("eval --genome " + dir + "/g.genome");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["fitness"].get<double>(), want.fitness);
  EXPECT_EQ(r.err, "");  // no warning
  // --config overrides, with a warning naming the fitness-relevant keys that changed
  std::ofstream(dir + "/other.toml") << "[robot]\nfriction = 1.0\n[trial]\nduration = 4.0\n";
  r = run_gaitevo("eval --genome " + dir + "/g.genome --config " + dir + "/other.toml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("robot.friction"), std::string::npos) << r.err;
}

// A randomised genome's eval names its validation set: the trials, how many the robot survived
// (neither fell nor diverged), the share randomize.champion_survival compares, and each trial.
TEST(Cli, EvalOfARandomisedGenomeCountsTheValidationSetsSurvivors) {
  // Starts at up to 3 m/s in any direction over 0.5 s: some trials fall, some do not.
  auto r = run_gaitevo("eval --random-genome 4 --set randomize.trials=1 --set randomize.validation_trials=8 "
                       "--set randomize.duration_min=0.5 --set randomize.duration_max=0.5 "
                       "--set randomize.start_speed=3 --set trial.duration=0.2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto v = nlohmann::json::parse(r.out).at("validation");
  ASSERT_EQ(v.at("trials").get<int>(), 8);
  ASSERT_EQ(v.at("results").size(), 8u);
  int kept = 0;
  for (const auto& t : v.at("results")) kept += t.at("fell").get<bool>() || t.at("diverged").get<bool>() ? 0 : 1;
  ASSERT_GT(kept, 0);
  ASSERT_LT(kept, 8) << "the set should mix falls and survivals, or the count proves nothing";
  EXPECT_EQ(v.at("survived").get<int>(), kept);
  EXPECT_DOUBLE_EQ(v.at("survival").get<double>(), kept / 8.0);
  EXPECT_FALSE(v.at("results")[0].at("fell").get<bool>()) << "trial 0 is the plain 0.2-s trial";
  EXPECT_FALSE(nlohmann::json::parse(run_gaitevo("eval --random-genome 4 --duration 1").out).contains("validation"));
}

TEST(Cli, TraceHasOneRowPerControlStep) {
  const std::string dir = test::temp_dir();
  auto r = run_gaitevo("eval --random-genome 1 --duration 1 --set trial.stop_on_fall=false --trace " + dir + "/t.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string csv = read_file(dir + "/t.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 100);  // header + 1 s at 10 ms
  EXPECT_EQ(csv.rfind("time_s,l_hip_flexion_angle_rad", 0), 0u) << csv.substr(0, 80);
  EXPECT_NE(csv.find("l_contact,r_contact"), std::string::npos);
}

TEST(Cli, ConfigErrorsExitTwoAndNameKeyValueRange) {
  auto r = run_gaitevo("eval --random-genome 1 --set ga.crossover_rate=2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ga.crossover_rate"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[0, 1]"), std::string::npos) << r.err;
  r = run_gaitevo("eval --random-genome 1 --set robot.nothing=2");
  EXPECT_EQ(r.exit_code, 2);
  r = run_gaitevo("eval --random-genome 1 --config /nonexistent.toml");
  EXPECT_EQ(r.exit_code, 2);
  r = run_gaitevo("eval --bogus-flag");
  EXPECT_EQ(r.exit_code, 2);
  r = run_gaitevo("eval");
  EXPECT_EQ(r.exit_code, 2);
  r = run_gaitevo("eval --random-genome -1");  // a seed, not a count that wraps to 2^64 - 1
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--random-genome"), std::string::npos) << r.err;
  r = run_gaitevo("evolve --out " + test::temp_dir() + "/run --seed -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
  const std::string dir = test::temp_dir();
  std::ofstream(dir + "/bad.toml") << "[trial]\nduration = -3\n";
  r = run_gaitevo("eval --random-genome 1 --config " + dir + "/bad.toml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("trial.duration"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(Cli, BadGenomeFilesExitThree) {
  const std::string dir = test::temp_dir();
  std::ofstream(dir + "/short.genome")
      << R"({"format":"gaitevo-genome","format_version":1,"gene_count":2,"topology":"elman-i18-h20-o14","genes":[0.5,0.5]})";
  auto r = run_gaitevo("eval --genome " + dir + "/short.genome");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("genes"), std::string::npos) << r.err;
  std::ofstream(dir + "/garbage.genome") << "\x01\x02garbage";
  r = run_gaitevo("eval --genome " + dir + "/garbage.genome");
  EXPECT_EQ(r.exit_code, 3);
}

TEST(Cli, GenomeFileRefusalsNameTheProblemAndExitThree) {
  const std::string dir = test::temp_dir();
  auto write = [&](const std::string& name, const std::string& genes, const std::string& topo, int count) {
    std::ofstream(dir + "/" + name) << R"({"format":"gaitevo-genome","format_version":1,"gene_count":)" << count
                                    << R"(,"topology":")" << topo << R"(","genes":)" << genes << "}";
  };
  write("nan.genome", "[0.5, NaN]", "elman-i18-h20-o14", 2);
  auto r = run_gaitevo("eval --genome " + dir + "/nan.genome");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("NaN"), std::string::npos) << r.err;
  write("topo.genome", "[0.5]", "elman-i1-h1-o1", 1);
  r = run_gaitevo("eval --genome " + dir + "/topo.genome");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("topology"), std::string::npos) << r.err;
  write("huge.genome", "[1e400]", "elman-i1-h1-o1", 1);
  r = run_gaitevo("eval --genome " + dir + "/huge.genome");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  write("range.genome", "[0.5, 1.5]", "elman-i18-h20-o14", 2);
  r = run_gaitevo("eval --genome " + dir + "/range.genome");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("outside [0, 1]"), std::string::npos) << r.err;
  r = run_gaitevo("eval --genome " + dir + "/missing.genome");
  EXPECT_EQ(r.exit_code, 3);
}

TEST(Cli, AModelFingerprintMismatchIsWarnedAbout) {
  Config cfg;
  cfg.trial.duration = 1;
  GenomeFile g = test::genome_written_with(cfg, 5);
  g.model_fingerprint = "0123456789abcdef";
  const std::string dir = test::temp_dir();
  write_genome_file(dir + "/g.genome", g);
  auto r = run_gaitevo("eval --genome " + dir + "/g.genome");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.err.find("0123456789abcdef"), std::string::npos) << r.err;
}

// `eval --genome G --duration 30` runs the same genome under another condition: it says so,
// with both values, and says nothing about another model; a model key does.
TEST(Cli, EvalUnderAnotherConditionNamesItAndNotAModel) {
  Config cfg;
  cfg.trial.duration = 1;
  const GenomeFile g = test::genome_written_with(cfg, 5);
  const std::string dir = test::temp_dir();
  write_genome_file(dir + "/g.genome", g);
  for (const char* args : {"--duration 2", "--set trial.duration=2"}) {
    auto r = run_gaitevo("eval --genome " + dir + "/g.genome " + args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("trial.duration 1.0 -> 2.0"), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(r.err.find("model"), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
  auto r = run_gaitevo("eval --genome " + dir + "/g.genome --duration 2 --set robot.torso_mass=31");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("robot.torso_mass 30.0 -> 31.0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the model differs"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(Cli, AConfigErrorWritesNothing) {
  const std::string dir = test::temp_dir();
  auto r = run_gaitevo("eval --random-genome 1 --trace " + dir + "/t.csv --set trial.dt=9");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::ifstream(dir + "/t.csv").good());
}

TEST(Cli, TheTrialBenchRunsAndReportsBitIdenticalPhysics) {
  auto r = run_gaitevo("bench --trials 1 --rounds 1 --set trial.duration=0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["bit_identical"].get<bool>());
  EXPECT_GT(j["trials_per_s"].get<double>(), 0.0);
  EXPECT_GT(j["ratio"].get<double>(), 0.0);
}

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"", "eval", "info", "config", "bench", "evolve", "report", "summary", "courses"}) {
    auto r = run_gaitevo(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub << r.out;
  }
}

TEST(Cli, InfoReportsTheGeneCount) {
  auto r = run_gaitevo("info --json");
  ASSERT_EQ(r.exit_code, 0);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["gene_count"].get<int>(), 20 * (18 + 20) + 20 + 14 * 20 + 14);
  EXPECT_EQ(j["outputs"].size(), 14u);
}

TEST(Cli, ConfigDefaultsListsEveryKey) {
  auto r = run_gaitevo("config --defaults");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("[robot]"), std::string::npos);
  EXPECT_NE(r.out.find("crossover_rate = 0.7 "), std::string::npos) << r.out.substr(0, 200);
  EXPECT_NE(r.out.find("torso_width = 0.9 "), std::string::npos) << r.out.substr(0, 200);
}

// `gaitevo courses` walks a genome over the held-out course seeds, each trial the same as
// `gaitevo eval` on that course; a genome written with other inputs is refused with exit 3.
TEST(Cli, CoursesRunsTheHeldOutSeedsLikeEval) {
  Config cfg;
  cfg.controller.output_mapping = "rest";
  cfg.controller.heading_inputs = true;
  cfg.trial.duration = 2;
  GenomeFile g = test::genome_written_with(cfg, 9);
  g.inputs = make_robot_spec(cfg).input_names;
  const std::string dir = test::temp_dir();
  write_genome_file(dir + "/g.genome", g);
  auto r = run_gaitevo("courses --genome " + dir + "/g.genome --count 2 --duration 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["courses"].size(), 2u);
  EXPECT_EQ(j["courses"][1]["course_seed"].get<std::uint64_t>(), 1000001u);
  auto e = run_gaitevo("eval --genome " + dir + "/g.genome --set world.course=random --set world.course_seed=1000001");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto one = nlohmann::json::parse(e.out);
  EXPECT_EQ(one["course"]["progress_m"].get<double>(), j["courses"][1]["progress_m"].get<double>());
  EXPECT_EQ(one["course"]["waypoints"].get<int>(), 3);
  auto refused = run_gaitevo("courses --genome " + dir + "/g.genome --count 1 --set controller.heading_inputs=false "
                             "--set controller.range_rays=2");
  EXPECT_EQ(refused.exit_code, 3) << refused.err;
  EXPECT_NE(refused.err.find("input 19 is goal_sin"), std::string::npos) << refused.err;
  // A course file is one course: walking it "per seed" would label the same row many times.
  {
    std::ofstream(dir + "/c.toml") << "waypoints = [[5.0, 0.0]]\n";
  }
  auto file = run_gaitevo("courses --genome " + dir + "/g.genome --count 2 --set world.course=" + dir + "/c.toml");
  EXPECT_EQ(file.exit_code, 2) << file.err;
  EXPECT_NE(file.err.find("walk it with `gaitevo eval`"), std::string::npos) << file.err;
}

// `courses --lesion` reaches the steering reflex: a genome whose reflex steers by the heading
// and yields to the rays runs without either (the yield goes with them: without the heading
// inputs it is not refused as a yield without a steer_gain).
TEST(Cli, CoursesLesionTurnsOffTheReflexPartsThatReadTheInputs) {
  Config cfg;
  cfg.controller.output_mapping = "rest";
  cfg.controller.heading_inputs = true;
  cfg.controller.range_rays = 3;
  cfg.controller.steer_gain = 0.5;
  cfg.controller.steer_yield_s = 0.5;
  cfg.trial.duration = 2;
  GenomeFile g = test::genome_written_with(cfg, 9);
  g.inputs = make_robot_spec(cfg).input_names;
  const std::string dir = test::temp_dir();
  write_genome_file(dir + "/g.genome", g);
  const std::string courses = "courses --genome " + dir + "/g.genome --count 1 --duration 2 --json";
  for (const char* lesion : {"heading", "rays"}) {
    auto r = run_gaitevo(courses + " --lesion " + lesion);
    EXPECT_EQ(r.exit_code, 0) << lesion << ": " << r.err;
  }
}

// `gaitevo summary` of a run: the champion's row with the run's cost from timing.csv, and
// its cached battery once there is one (a run with run.battery caches it).
TEST(Cli, SummaryReportsTheRunsCostAndTheChampionsCachedBattery) {
  const std::string dir = test::temp_dir();
  auto r = run_gaitevo("evolve --out " + dir + "/run --population 6 --generations 2 --set trial.duration=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_gaitevo("summary --json " + dir + "/run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["generations"], 2);
  EXPECT_EQ(j["trials"], 6 + 5) << "6 genomes, then 5 (one elite kept)";
  EXPECT_GT(j["simulated_s"].get<double>(), 0.0);
  EXPECT_TRUE(j["battery"].is_null()) << "no battery cached yet";
  r = run_gaitevo("robustness --genome " + dir + "/run/champion.genome --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto battery = nlohmann::json::parse(r.out);
  r = run_gaitevo("summary --json " + dir + "/run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["battery"]["passed"], battery["passed"]);
  EXPECT_EQ(j["battery"]["conditions"], 59);
  r = run_gaitevo("summary " + dir + "/run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(" " + std::to_string(battery["passed"].get<int>()) + "/59 |"), std::string::npos) << r.out;
}
