// The committed champions (results/*.genome, docs/RESULTS.md) under the current code: each
// one's model fingerprint is what its own embedded configuration gives, its recorded fitness
// reproduces bit for bit as `gaitevo eval` computes it, and each one listed in
// results/WALKING still walks by issue 5's criterion (walks() in result.hpp, the one that
// `gaitevo summary` applies).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "battery.hpp"
#include "config.hpp"
#include "course.hpp"
#include "evaluator.hpp"
#include "fsutil.hpp"
#include "genome.hpp"
#include "robustness.hpp"
#include "trial.hpp"

using namespace gaitevo;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> champions() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(GAITEVO_SOURCE_DIR) / "results"))
    if (e.path().extension() == ".genome") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

// The fingerprint hashes the model text of the configuration; a change to how that text is
// written (number format, key order, a new key) must leave every existing genome's alone.
TEST(Champions, FingerprintsFollowFromTheirOwnConfiguration) {
  const std::vector<fs::path> files = champions();
  ASSERT_GE(files.size(), 6u);
  for (const fs::path& f : files) {
    const GenomeFile g = read_genome_file(f.string());
    ASSERT_TRUE(g.config_toml) << f;
    ASSERT_EQ(g.model_fingerprint.size(), 16u) << f;
    EXPECT_EQ(model_fingerprint(parse_config(*g.config_toml, f.string())), g.model_fingerprint) << f;
  }
}

TEST(Champions, ReproduceTheirFitnessAndTheClaimedOnesWalk) {
  std::set<std::string> claimed;
  std::ifstream list(fs::path(GAITEVO_SOURCE_DIR) / "results/WALKING");
  for (std::string line; std::getline(list, line);)
    if (!line.empty() && line[0] != '#') claimed.insert(line);
  ASSERT_FALSE(claimed.empty());
  for (const fs::path& f : champions()) {
    const GenomeFile g = read_genome_file(f.string());
    ASSERT_TRUE(g.config_toml && g.fitness) << f;
    const Config cfg = parse_config(*g.config_toml, f.string());
    const TrialResult r = evaluate(make_robot_spec(cfg), g.genes, cfg);
    EXPECT_EQ(r.fitness, *g.fitness) << f;
    const bool walking = walks(r);
    if (claimed.erase(f.filename().string())) {
      EXPECT_TRUE(walking) << f << " is listed in results/WALKING but no longer walks ("
                           << describe(WalkCriterion{}) << "): " << result_json(r).dump();
    }
  }
  EXPECT_TRUE(claimed.empty()) << "results/WALKING lists files that do not exist: " << *claimed.begin();
}

namespace {

// The champions with a committed battery (FILE.robustness.json).
std::vector<fs::path> with_battery() {
  std::vector<fs::path> out;
  for (const fs::path& f : champions())
    if (fs::exists(battery_cache_path(f.string(), "ode"))) out.push_back(f);
  return out;
}

}  // namespace

TEST(Champions, AtLeastSixHaveACommittedBattery) { EXPECT_GE(with_battery().size(), 6u); }

// Each champion with a committed battery passes it as recorded: the battery run again under
// the current code gives the same JSON, condition by condition. One test per champion, so
// that ctest spreads them over the cores.
class ChampionBattery : public testing::TestWithParam<fs::path> {};

TEST_P(ChampionBattery, PassesItAsRecorded) {
  const fs::path& f = GetParam();
  const GenomeFile g = read_genome_file(f.string());
  const Config cfg = parse_config(*g.config_toml, f.string());
  InProcessEvaluator evaluator(cfg);
  const nlohmann::ordered_json now = run_battery(evaluator, cfg, g.genes);
  const nlohmann::ordered_json recorded =
      nlohmann::ordered_json::parse(read_file(battery_cache_path(f.string(), "ode")));
  EXPECT_EQ(now["key"], recorded["key"]) << f << ": the cache is for another genome or configuration";
  EXPECT_EQ(now["passed"], recorded["passed"]) << f;
  EXPECT_EQ(now.dump(), recorded.dump()) << f;
}

INSTANTIATE_TEST_SUITE_P(Champions, ChampionBattery, testing::ValuesIn(with_battery()),
                         [](const testing::TestParamInfo<fs::path>& info) {
                           std::string name = info.param.stem().string();
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// The robust champions (results/robust-seed*.genome, issue 11) meet its other two targets as
// well: 60 s on flat ground without a fall (`eval --duration 60` of the plain trial), and at
// least 90% of the robustness battery as recorded beside them.
TEST(Champions, RobustOnesStayUpSixtySecondsAndPassNinetyPercent) {
  for (const fs::path& f : champions()) {
    if (f.filename().string().rfind("robust-", 0) != 0) continue;
    const GenomeFile g = read_genome_file(f.string());
    Config cfg = parse_config(*g.config_toml, f.string());
    cfg.trial.duration = 60;
    const TrialResult r = run_trial(make_robot_spec(cfg), g.genes, cfg);
    EXPECT_FALSE(r.fell) << f << " falls at " << r.fall_time_s << " s of 60";
    const auto recorded = nlohmann::ordered_json::parse(read_file(battery_cache_path(f.string(), "ode")));
    EXPECT_GE(recorded["pass_rate"].get<double>(), 0.9) << f;
  }
}

// Each course champion with a committed held-out check (FILE.courses.json: the `gaitevo
// courses --json` it printed and the --set overrides it ran under) walks those courses as
// recorded: course by course the same waypoints reached, completion, fall, progress, heading
// error and time (the heading step's criteria among them).
TEST(Champions, WalkTheirHeldOutCoursesAsRecorded) {
  int checked = 0;
  for (const fs::path& f : champions()) {
    fs::path cache = f;
    cache.replace_extension(".courses.json");
    if (!fs::exists(cache)) continue;
    const nlohmann::ordered_json recorded = nlohmann::ordered_json::parse(read_file(cache.string()));
    const GenomeFile g = read_genome_file(f.string());
    Config cfg = parse_config(*g.config_toml, f.string());
    for (const auto& s : recorded["overrides"]) apply_override(cfg, s.get<std::string>());
    const auto& check = recorded["courses"];
    for (const auto& row : check["courses"]) {
      const std::uint64_t seed = row["course_seed"].get<std::uint64_t>();
      const Config c = course_check_config(cfg, seed, check["duration_s"].get<double>());
      const TrialResult r = run_trial(make_robot_spec(c), g.genes, c);
      EXPECT_EQ(r.course.reached, row["reached"].get<int>()) << f << " course " << seed;
      EXPECT_EQ(r.course.completed, row["completed"].get<bool>()) << f << " course " << seed;
      EXPECT_EQ(r.fell, row["fell"].get<bool>()) << f << " course " << seed;
      EXPECT_EQ(r.course.progress_m, row["progress_m"].get<double>()) << f << " course " << seed;
      EXPECT_EQ(r.course.heading_error_deg, row["heading_error_deg"].get<double>()) << f << " course " << seed;
      EXPECT_EQ(course_check_time_s(r), row["time_s"].get<double>()) << f << " course " << seed;
    }
    ++checked;
  }
  EXPECT_GE(checked, 1);
}
