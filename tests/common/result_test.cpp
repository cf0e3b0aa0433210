// The result table (src/common/result.hpp): the packed form keeps the slots of the first
// version, every field survives pack/unpack, shorter stored forms leave the missing fields
// at their defaults, and the eval JSON keeps its keys and order.
#include "result.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <vector>

#include <gtest/gtest.h>

#include "errors.hpp"
#include "test_util.hpp"

using namespace gaitevo;

namespace {
TrialResult sample() { return test::result_with_every_field(); }
}  // namespace

// What pack() of commit 572e9d9 wrote, slot by slot: MPI peers and checkpoints on disk read it.
TEST(Result, PackedSlotsAreThoseOfTheFirstVersion) {
  const auto p = pack(sample());
  const std::array<double, 17> v1 = {3.25, -1.5, 0.325, 1.0, 4.5,  4.75, 900.0, 1.0,   3.125,
                                     0.75, 4.0,  5.0,   6.0, 0.125, 0.25, 33.0, 0.0625};
  ASSERT_GE(p.size(), v1.size());
  for (std::size_t i = 0; i < v1.size(); ++i) EXPECT_EQ(p[i], v1[i]) << "slot " << i;
  EXPECT_EQ(kPackedResultSizeV1, 17);
}

TEST(Result, EveryFieldSurvivesPackAndUnpack) {
  const TrialResult r = sample();
  const TrialResult back = unpack(pack(r));
  EXPECT_EQ(pack(back), pack(r));
  EXPECT_EQ(back.gait.gait_class, "hop");
  EXPECT_EQ(result_json(back).dump(), result_json(r).dump());
  for (std::string_view c : kGaitClasses) {
    TrialResult g;
    g.gait.gait_class = std::string(c);
    EXPECT_EQ(unpack(pack(g)).gait.gait_class, c);
  }
}

TEST(Result, AnUnknownGaitClassPacksAsNone) {
  TrialResult r;
  r.gait.gait_class = "moonwalk";
  EXPECT_EQ(pack(r)[10], 0.0);
  std::array<double, kPackedResultSize> p = pack(sample());
  p[10] = 99;
  EXPECT_EQ(unpack(p).gait.gait_class, "none");
}

// A checkpoint written before a field existed stores fewer doubles: the fields of the
// missing slots keep their defaults, the others are read.
TEST(Result, MissingTrailingSlotsKeepTheirDefaults) {
  const auto p = pack(sample());
  const TrialResult r = unpack(std::span<const double>(p).first(16));
  EXPECT_EQ(r.excess_tilt, TrialResult{}.excess_tilt);
  EXPECT_EQ(r.gait.max_tilt_deg, 33.0);
  EXPECT_EQ(r.fitness, 3.125);
}

// A result written before the obstacle gap (26 doubles) reads it as the cap, as a trial that
// came near no tall obstacle: an old course champion is not scored as touching a box.
TEST(Result, AResultFromBeforeTheObstacleGapReadsTheCap) {
  const auto p = pack(sample());
  EXPECT_EQ(unpack(p).course.obstacle_gap_m, 0.375);
  EXPECT_EQ(unpack(std::span<const double>(p).first(26)).course.obstacle_gap_m, 1.0);
}

TEST(Result, StoredFormsOfAnotherLengthAreRefused) {
  const auto p = pack(sample());
  EXPECT_EQ(pack(unpack_stored(p)), p);
  std::vector<double> longer(p.begin(), p.end());
  longer.push_back(1.0);
  try {
    unpack_stored(longer);
    FAIL() << "a result with more fields than this gaitevo knows was accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("newer gaitevo"), std::string::npos) << e.what();
  }
  EXPECT_THROW(unpack_stored(std::span<const double>(p).first(kPackedResultSizeV1 - 1)), DataError);
}

// docs/FORMATS.md's `gaitevo eval` output: these keys in this order, nothing else.
TEST(Result, EvalJsonKeepsItsKeysAndOrder) {
  const nlohmann::ordered_json j = result_json(sample());
  std::vector<std::string> keys, gait;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  for (auto it = j["gait"].begin(); it != j["gait"].end(); ++it) gait.push_back(it.key());
  // The keys of 572e9d9 in their order, then the ones added since.
  EXPECT_EQ(keys, (std::vector<std::string>{"fitness", "distance_m", "forward_m", "speed_mps", "fell", "fall_time_s",
                                            "time_s", "steps", "status", "upright", "gait", "energy_j",
                                            "cost_of_transport"}));
  EXPECT_EQ(gait, (std::vector<std::string>{"class", "steps_left", "steps_right", "double_support", "flight",
                                            "max_tilt_deg"}));
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_EQ(result_json(TrialResult{})["status"], "ok");
  EXPECT_TRUE(j["fell"].is_boolean());
  EXPECT_TRUE(j["steps"].is_number_integer());
  EXPECT_EQ(j["gait"]["class"], "hop");
  EXPECT_EQ(j.dump(),
            R"({"fitness":3.125,"distance_m":3.25,"forward_m":-1.5,"speed_mps":0.325,"fell":true,"fall_time_s":4.5,)"
            R"("time_s":4.75,"steps":900,"status":"diverged","upright":0.75,"gait":{"class":"hop","steps_left":5,)"
            R"("steps_right":6,"double_support":0.125,"flight":0.25,"max_tilt_deg":33.0},"energy_j":812.5,)"
            R"("cost_of_transport":0.375})");
}

// Every field is documented in docs/FORMATS.md ("Trial results"), with its slot.
TEST(Result, EveryFieldIsDocumented) {
  std::ifstream in(std::string(GAITEVO_SOURCE_DIR) + "/docs/FORMATS.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(doc.empty());
  for (const ResultField& f : kResultFields) {
    const std::string row = "| `" + std::string(f.name) + "` | " + std::to_string(f.slot) + " |";
    EXPECT_NE(doc.find(row), std::string::npos) << row;
  }
}

// Walking needs every part of the criterion; each one alone failing makes it not walk.
TEST(Result, WalkingNeedsEveryPartOfTheCriterion) {
  TrialResult w;
  w.gait.gait_class = "walk";
  w.gait.steps_left = w.gait.steps_right = 6;
  w.gait.max_tilt_deg = 30.0;
  w.speed_mps = 0.94;
  ASSERT_TRUE(walks(w));
  auto without = [&](auto change) {
    TrialResult r = w;
    change(r);
    return walks(r);
  };
  EXPECT_FALSE(without([](TrialResult& r) { r.gait.gait_class = "hop"; }));
  EXPECT_FALSE(without([](TrialResult& r) { r.gait.steps_left = 5; }));
  EXPECT_FALSE(without([](TrialResult& r) { r.gait.steps_right = 5; }));
  EXPECT_FALSE(without([](TrialResult& r) { r.gait.max_tilt_deg = 30.5; }));
  EXPECT_FALSE(without([](TrialResult& r) { r.fell = true; }));
  EXPECT_FALSE(without([](TrialResult& r) { r.speed_mps = 0.93; }));
  EXPECT_TRUE(walks(w, WalkCriterion{.target_speed_mps = 0.5}));
  EXPECT_EQ(describe(WalkCriterion{}), "class walk, >= 6 steps per foot, tilt <= 30 deg, no fall, >= 0.94 m/s");
}

// The validation set's and the curriculum's survivors: neither fell nor diverged, and kept at
// least the speed; at 0 m/s, every trial survived.
TEST(Result, SurvivorsNeitherFellNorDivergedAndKeptTheSpeed) {
  std::vector<TrialResult> set(5);
  set[0].speed_mps = 0.6;
  set[1].speed_mps = 0.2;
  set[2].speed_mps = 0.0;
  set[3].speed_mps = 0.9;
  set[3].fell = true;
  set[4].speed_mps = 0.9;
  set[4].diverged = true;
  EXPECT_EQ(survivors(set), 3u);
  EXPECT_EQ(survivors(set), std::size_t(std::count_if(set.begin(), set.end(), [](const TrialResult& r) { return survived(r); })));
  EXPECT_EQ(survivors(set, 0.2), 2u);
  EXPECT_EQ(survivors(set, 0.5), 1u);
  EXPECT_EQ(survivors(std::span<const TrialResult>()), 0u);
}
