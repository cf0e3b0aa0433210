// Failpoints (src/common/failpoint.hpp): unset they never fire; NAME:N fires on the N-th
// visit only; "any" matches every file; malformed names are ignored with a warning.
#include "failpoint.hpp"

#include <cstdlib>

#include <gtest/gtest.h>

using namespace gaitevo;

namespace {
void set_failpoints(const char* value) {
  if (value) setenv("GAITEVO_FAILPOINT", value, 1);
  else unsetenv("GAITEVO_FAILPOINT");
  reload_failpoints();
}
}  // namespace

TEST(Failpoint, UnsetNeverFires) {
  set_failpoints(nullptr);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(failpoint("checkpoint", "write"), FailAction::None);
}

TEST(Failpoint, FiresOnTheNthVisitOnly) {
  set_failpoints("stats.rename.fail:3");
  EXPECT_EQ(failpoint("stats", "rename"), FailAction::None);
  EXPECT_EQ(failpoint("checkpoint", "rename"), FailAction::None);  // another file: not counted
  EXPECT_EQ(failpoint("stats", "rename"), FailAction::None);
  EXPECT_EQ(failpoint("stats", "rename"), FailAction::Fail);
  EXPECT_EQ(failpoint("stats", "rename"), FailAction::None);
  set_failpoints(nullptr);
}

TEST(Failpoint, AnyFileAndSeveralNames) {
  set_failpoints("any.fsync.kill,champion.write.short:2");
  EXPECT_EQ(failpoint("report", "fsync"), FailAction::Kill);
  EXPECT_EQ(failpoint("champion", "write"), FailAction::None);
  EXPECT_EQ(failpoint("champion", "write"), FailAction::Short);
  set_failpoints(nullptr);
}

TEST(Failpoint, MalformedNamesAreIgnored) {
  set_failpoints("checkpoint.write,nonsense,stats.write.explode,stats.write.fail:0,chekpoint.write.kill,"
                 "stats.rename.short,stats.wirte.fail,checkpoint.write.nan");
  EXPECT_EQ(failpoint("checkpoint", "write"), FailAction::None);
  EXPECT_EQ(failpoint("stats", "write"), FailAction::None);
  EXPECT_EQ(failpoint("chekpoint", "write"), FailAction::None);
  EXPECT_EQ(failpoint("stats", "rename"), FailAction::None);
  set_failpoints("result.send.nan:2");
  EXPECT_EQ(failpoint("result", "send"), FailAction::None);
  EXPECT_EQ(failpoint("result", "send"), FailAction::Nan);
  set_failpoints(nullptr);
}

TEST(Failpoint, FileKindsFollowTheRunFolderNames) {
  EXPECT_EQ(failpoint_file_kind("run/checkpoints/gen-000003.ckpt"), "checkpoint");
  EXPECT_EQ(failpoint_file_kind("run/stats.csv"), "stats");
  EXPECT_EQ(failpoint_file_kind("run/champion.genome"), "champion");
  EXPECT_EQ(failpoint_file_kind("run/best/gen-0003.genome"), "best");
  EXPECT_EQ(failpoint_file_kind("results/robust-seed1.genome"), "genome");
  EXPECT_EQ(failpoint_file_kind("results/robust-seed1.robustness.json"), "cache");
  EXPECT_EQ(failpoint_file_kind("results/robust-seed1.robustness.mujoco.json"), "cache");
  EXPECT_EQ(failpoint_file_kind("run/report.html"), "report");
  EXPECT_EQ(failpoint_file_kind("run/run.toml"), "run");
  EXPECT_EQ(failpoint_file_kind("run/timing.csv"), "timing");
}
