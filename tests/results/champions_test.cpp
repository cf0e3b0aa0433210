// The committed champions (results/*.genome, docs/RESULTS.md) under the current code: each
// one's model fingerprint is what its own embedded configuration gives.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "config.hpp"
#include "genome.hpp"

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
