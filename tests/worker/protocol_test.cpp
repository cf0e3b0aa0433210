// The master/worker messages (src/worker/protocol.hpp) and the launcher detection.
#include "protocol.hpp"

#include <cstdlib>

#include <gtest/gtest.h>

#include "../common/test_util.hpp"
#include "mpi_session.hpp"

namespace gaitevo {
namespace {

TEST(Protocol, GenomeMessageCarriesIndexTaskThenGenes) {
  const std::vector<double> genes{0.0, 0.25, 1.0, 0.123456789012345678};
  const TaskSpec task{TrialKind::Training, 12, 3};
  const std::vector<double> msg = mpi::genome_message(97, task, genes);
  ASSERT_EQ(msg.size(), genes.size() + mpi::kGenomeHeaderSize);
  EXPECT_EQ(msg[0], 97.0);
  const TaskSpec back = mpi::task_of_message(msg);
  EXPECT_EQ(back.kind, TrialKind::Training);
  EXPECT_EQ(back.generation, 12);
  EXPECT_EQ(back.trial, 3);
  EXPECT_EQ(std::vector<double>(msg.begin() + mpi::kGenomeHeaderSize, msg.end()), genes);
  EXPECT_THROW(mpi::task_of_message(std::vector<double>{1.0, 9.0, 0.0, 0.0}), std::runtime_error);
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
