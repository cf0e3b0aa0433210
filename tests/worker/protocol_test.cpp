// The master/worker messages (src/worker/protocol.hpp) and the launcher detection.
#include "protocol.hpp"

#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "../common/test_util.hpp"
#include "mpi_session.hpp"
#include "result_check.hpp"

namespace gaitevo {
namespace {

TEST(Protocol, GenomeMessageCarriesIndexTaskThenGenes) {
  const std::vector<double> genes{0.0, 0.25, 1.0, 0.123456789012345678};
  const TaskSpec task{TrialKind::Training, 12, 3, 5};
  const std::vector<double> msg = mpi::genome_message(97, task, genes);
  ASSERT_EQ(msg.size(), genes.size() + mpi::kGenomeHeaderSize);
  EXPECT_EQ(msg[0], 97.0);
  const TaskSpec back = mpi::task_of_message(msg);
  EXPECT_EQ(back.kind, TrialKind::Training);
  EXPECT_EQ(back.generation, 12);
  EXPECT_EQ(back.trial, 3);
  EXPECT_EQ(back.level, 5);
  EXPECT_EQ(std::vector<double>(msg.begin() + mpi::kGenomeHeaderSize, msg.end()), genes);
  EXPECT_THROW(mpi::task_of_message(std::vector<double>{1.0, 9.0, 0.0, 0.0, -1.0}), std::runtime_error);
}

TEST(Protocol, ResultMessageRoundTrips) {
  const TrialResult r = test::result_with_every_field();
  const auto msg = mpi::result_message(41, r);
  EXPECT_EQ(msg[0], 41.0);
  const TrialResult back = mpi::result_from_message(msg);
  EXPECT_EQ(pack(back), pack(r));
  EXPECT_EQ(back.gait.gait_class, r.gait.gait_class);
  EXPECT_EQ(result_json(back).dump(), result_json(r).dump());
}

// The master refuses a worker's result that is garbage: wrong size, unknown job, a NaN
// fitness, an int that is no int, a flag that is no flag; a diverged trial's values are data.
TEST(Protocol, MalformedResultMessagesAreRefusedWithTheReason) {
  TrialResult r = test::result_with_every_field();
  r.diverged = false;
  const auto good = mpi::result_message(3, r);
  const std::span<const double> msg(good);
  EXPECT_EQ(mpi::result_message_problem(msg, mpi::kResultMessageSize, 10), "");
  EXPECT_NE(mpi::result_message_problem(msg, mpi::kResultMessageSize - 1, 10).find("doubles where"), std::string::npos);
  EXPECT_NE(mpi::result_message_problem(msg, mpi::kResultMessageSize, 3).find("task id 3"), std::string::npos);
  auto with = [&](std::string_view field, double v) {
    auto m = good;
    for (const ResultField& f : kResultFields)
      if (f.name == field) m[1 + std::size_t(f.slot)] = v;
    return mpi::result_message_problem(m, mpi::kResultMessageSize, 10);
  };
  EXPECT_EQ(with("fitness", std::nan("")), "fitness is nan");
  EXPECT_NE(with("fitness", HUGE_VAL), "");
  EXPECT_NE(with("distance_m", std::nan("")).find("did not diverge"), std::string::npos);
  EXPECT_NE(with("steps", 2.5).find("not a whole number"), std::string::npos);
  EXPECT_NE(with("steps", 1e300).find("not a whole number"), std::string::npos);
  EXPECT_NE(with("fell", 0.5).find("not 0 or 1"), std::string::npos);
  TrialResult d = r;
  d.diverged = true;
  d.fitness = 0.0;
  auto diverged = mpi::result_message(3, d);
  for (const ResultField& f : kResultFields)
    if (f.name == "distance_m") diverged[1 + std::size_t(f.slot)] = std::nan("");
  EXPECT_EQ(mpi::result_message_problem(diverged, mpi::kResultMessageSize, 10), "");
}

TEST(Protocol, LauncherDetection) {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) unsetenv(v);
  EXPECT_FALSE(mpi::launched_by_mpi());
  setenv("OMPI_COMM_WORLD_SIZE", "2", 1);
  EXPECT_TRUE(mpi::launched_by_mpi());
  unsetenv("OMPI_COMM_WORLD_SIZE");
  setenv("PMIX_RANK", "0", 1);
  EXPECT_TRUE(mpi::launched_by_mpi());
  unsetenv("PMIX_RANK");
}

}  // namespace
}  // namespace gaitevo
