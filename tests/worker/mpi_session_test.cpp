// The launch checks that do not need a launcher: world size refusals and the host summary
// the preflight prints.
#include <gtest/gtest.h>

#include <string>

#include "errors.hpp"
#include "mpi_session.hpp"

namespace gaitevo::mpi {
namespace {

TEST(LaunchCheck, AWorldOfTheExpectedSizeOrNoExpectationIsAccepted) {
  EXPECT_NO_THROW(check_world_size(4, 4));
  EXPECT_NO_THROW(check_world_size(1, 0));
  EXPECT_NO_THROW(check_world_size(7, 0));
}

TEST(LaunchCheck, AnotherSizeIsRefusedNamingBothAndTheLikelyCause) {
  try {
    check_world_size(1, 8);
    FAIL() << "accepted 1 rank where 8 were expected";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("1 rank(s), expected 8"), std::string::npos) << m;
    EXPECT_NE(m.find("separate one-rank copies"), std::string::npos) << m;
  }
  try {
    check_world_size(3, 2);
    FAIL() << "accepted 3 ranks where 2 were expected";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("3 rank(s), expected 2"), std::string::npos) << e.what();
  }
}

TEST(LaunchCheck, HostsAreCountedInFirstSeenOrder) {
  EXPECT_EQ(summarize_hosts({"n1", "n1", "n2", "n1"}), "n1 x3, n2");
  EXPECT_EQ(summarize_hosts({"vm"}), "vm");
  EXPECT_EQ(summarize_hosts({}), "");
}

}  // namespace
}  // namespace gaitevo::mpi
