// The master/worker messages (src/worker/protocol.hpp) and the launcher detection.
#include "protocol.hpp"

#include <cstdlib>

#include <gtest/gtest.h>

#include "../common/test_util.hpp"
#include "mpi_session.hpp"

namespace gaitevo {
namespace {

TEST(Protocol, GenomeMessageCarriesIndexThenGenes) {
  const std::vector<double> genes{0.0, 0.25, 1.0, 0.123456789012345678};
  const std::vector<double> msg = mpi::genome_message(97, genes);
  ASSERT_EQ(msg.size(), genes.size() + 1);
  EXPECT_EQ(msg[0], 97.0);
  EXPECT_EQ(std::vector<double>(msg.begin() + 1, msg.end()), genes);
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
