// Checkpoint format (src/master/checkpoint.hpp): round trip, verification before
// deserialising, atomic save with pruning, fallback to the previous one.
#include "checkpoint.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "errors.hpp"
#include "genome.hpp"
#include "test_support.hpp"
#include "fsutil.hpp"

namespace gaitevo {
namespace fs = std::filesystem;
namespace {

// Every field of the result set, so that the round trip checks them all.
class Fitness : public test::PerGenomeEvaluator {
 protected:
  TrialResult score(const Genes& g) const override {
    TrialResult r;
    r.fitness = g[0] + g[1];
    r.distance_m = r.fitness;
    r.forward_m = -0.25;
    r.speed_mps = 0.1;
    r.fell = g[2] > 0.5;
    r.fall_time_s = 1.25;
    r.time_s = 2.0;
    r.steps = 400;
    r.upright = 0.875;
    r.gait.gait_class = "walk";
    r.gait.steps_left = 3;
    r.gait.steps_right = 4;
    return r;
  }
};

Checkpoint sample(int generations = 3, std::uint64_t seed = 4) {
  GaConfig ga;
  ga.population = 10;
  ga.seed = seed;
  GeneticAlgorithm alg(ga, 6);
  Fitness ev;
  for (int g = 0; g < generations; ++g) alg.step(ev);
  Checkpoint c;
  c.config_toml = "[ga]\npopulation = 10\n";
  c.model_fingerprint = "0123456789abcdef";
  c.topology = "elman-i2-h1-o2";
  c.gene_count = 6;
  c.state = alg.state();
  return c;
}

struct TempDir : test::TempDir {
  TempDir() : test::TempDir("gaitevo-ckpt-test") {}
};

void expect_same(const Checkpoint& a, const Checkpoint& b) {
  EXPECT_EQ(a.config_toml, b.config_toml);
  EXPECT_EQ(a.model_fingerprint, b.model_fingerprint);
  EXPECT_EQ(a.topology, b.topology);
  EXPECT_EQ(a.gene_count, b.gene_count);
  EXPECT_EQ(a.state.generation, b.state.generation);
  EXPECT_EQ(a.state.population, b.state.population);
  EXPECT_EQ(a.state.engine, b.state.engine);
  EXPECT_EQ(a.state.evaluations_total, b.state.evaluations_total);
  EXPECT_EQ(a.state.simulated_s_total, b.state.simulated_s_total);
  ASSERT_EQ(a.state.results.size(), b.state.results.size());
  for (std::size_t i = 0; i < a.state.results.size(); ++i) {
    EXPECT_EQ(pack(a.state.results[i]), pack(b.state.results[i]));
  }
  ASSERT_EQ(a.state.history.size(), b.state.history.size());
  for (std::size_t i = 0; i < a.state.history.size(); ++i) {
    const auto &x = a.state.history[i], &y = b.state.history[i];
    EXPECT_EQ(x.generation, y.generation);
    EXPECT_EQ(x.best_fitness, y.best_fitness);
    EXPECT_EQ(x.mean_fitness, y.mean_fitness);
    EXPECT_EQ(x.std_fitness, y.std_fitness);
    EXPECT_EQ(x.evaluations_total, y.evaluations_total);
    EXPECT_EQ(x.best_gait, y.best_gait);
    EXPECT_EQ(x.champion_generation, y.champion_generation);
    EXPECT_EQ(x.randomize_level, y.randomize_level);
    EXPECT_EQ(x.elite_survival, y.elite_survival);
  }
  EXPECT_EQ(a.state.randomize_level, b.state.randomize_level);
  EXPECT_EQ(a.state.champion.survival, b.state.champion.survival);
  EXPECT_EQ(a.state.champion.genes, b.state.champion.genes);
  EXPECT_EQ(a.state.champion.generation, b.state.champion.generation);
  EXPECT_EQ(a.state.champion.index, b.state.champion.index);
  EXPECT_EQ(pack(a.state.champion.result), pack(b.state.champion.result));
}

TEST(Checkpoint, RoundTripsBitForBit) {
  const Checkpoint c = sample();
  const std::string bytes = encode_checkpoint(c);
  const Checkpoint d = decode_checkpoint(bytes, "test");
  expect_same(c, d);
  EXPECT_EQ(encode_checkpoint(d), bytes);
}

// Format 2 keeps the adaptive curriculum's level, each generation's level and elite survival,
// and the champion's validation survival; format 4 the attempt's first generation
// (ga.restart_after); format 5 the simulated seconds so far (ga.max_simulated_s); values
// outside their ranges are refused.
TEST(Checkpoint, CurriculumAndSurvivalRoundTrip) {
  Checkpoint c = sample();
  c.state.simulated_s_total = 703337.25;
  c.state.randomize_level = 7;
  c.state.attempt_start = c.state.generation;
  c.state.champion.survival = 0.625;
  c.state.history[1].randomize_level = 6;
  c.state.history[1].elite_survival = 0.75;
  const Checkpoint d = decode_checkpoint(encode_checkpoint(c), "test");
  expect_same(c, d);
  EXPECT_EQ(d.state.attempt_start, c.state.generation);
  for (auto bad : {+[](Checkpoint& k) { k.state.champion.survival = 1.5; },
                   +[](Checkpoint& k) { k.state.randomize_level = -2; },
                   +[](Checkpoint& k) { k.state.attempt_start = 0; },
                   +[](Checkpoint& k) { k.state.simulated_s_total = -1.0; },
                   +[](Checkpoint& k) { k.state.simulated_s_total = std::nan(""); },
                   +[](Checkpoint& k) { k.state.attempt_start = k.state.generation + 2; },
                   +[](Checkpoint& k) { k.state.history[0].elite_survival = std::nan(""); }}) {
    Checkpoint e = c;
    bad(e);
    EXPECT_THROW(decode_checkpoint(encode_checkpoint(e), "test"), DataError);
  }
}

TEST(Checkpoint, ResumedGaContinuesIdentically) {
  GaConfig ga;
  ga.population = 10;
  ga.seed = 4;
  Fitness ev;
  GeneticAlgorithm whole(ga, 6);
  for (int g = 0; g < 6; ++g) whole.step(ev);
  const Checkpoint c = decode_checkpoint(encode_checkpoint(sample(3)), "test");
  GeneticAlgorithm resumed(ga, 6, c.state);
  for (int g = 0; g < 3; ++g) resumed.step(ev);
  EXPECT_EQ(resumed.state().population, whole.state().population);
  EXPECT_EQ(resumed.state().engine, whole.state().engine);
}

TEST(Checkpoint, EveryCorruptByteIsDetected) {
  const std::string bytes = encode_checkpoint(sample());
  // Header bytes and a spread of payload bytes.
  for (std::size_t i = 0; i < bytes.size(); i += (i < 40 ? 1 : 97)) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x5a);
    EXPECT_THROW(decode_checkpoint(bad, "corrupt"), DataError) << "byte " << i;
  }
}

TEST(Checkpoint, ExplainsWhatIsWrong) {
  const std::string bytes = encode_checkpoint(sample());
  auto message = [](const std::string& b) {
    try {
      decode_checkpoint(b, "f.ckpt");
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(bytes.substr(0, 10)).find("too short"), std::string::npos);
  EXPECT_NE(message(bytes.substr(0, bytes.size() - 5)).find("truncated"), std::string::npos);
  EXPECT_NE(message("XXXXXXXX" + bytes.substr(8)).find("bad magic"), std::string::npos);
  std::string v = bytes;
  v[8] = 9;
  EXPECT_NE(message(v).find("format 9"), std::string::npos);
  std::string p = bytes;
  p[bytes.size() - 3] ^= 1;
  EXPECT_NE(message(p).find("checksum"), std::string::npos);
  EXPECT_NE(message(p).find("f.ckpt"), std::string::npos);
}

TEST(Checkpoint, SaveKeepsTheNewestK) {
  TempDir d;
  Checkpoint c = sample(1);
  for (int g = 1; g <= 6; ++g) {
    c.state.generation = g;
    save_checkpoint(d.path.string(), c, 3);
  }
  const auto all = list_checkpoints(d.path.string());
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].first, 4);
  EXPECT_EQ(all[2].first, 6);
  // Writing an earlier generation (a resume from a fallback) drops the later ones.
  c.state.generation = 5;
  save_checkpoint(d.path.string(), c, 1);
  const auto after = list_checkpoints(d.path.string());
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(after[0].first, 5);
}

TEST(Checkpoint, ListIgnoresOtherFiles) {
  TempDir d;
  for (const char* name : {"gen-000001.ckpt", "gen-000002.ckpt.tmp", "gen-3.ckpt", "notes.txt",
                           ".gen-000004.ckpt.XXXX"}) {
    std::ofstream(d.path / name) << "x";
  }
  const auto all = list_checkpoints(d.path.string());
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].first, 1);
  EXPECT_TRUE(list_checkpoints((d.path / "missing").string()).empty());
}

TEST(Checkpoint, LoadFallsBackToThePreviousOne) {
  TempDir d;
  const std::string dir = d.path.string();
  EXPECT_FALSE(load_latest_checkpoint(dir).has_value());  // none yet: a fresh start
  Checkpoint c2 = sample(2), c3 = sample(3);
  save_checkpoint(dir, c2, 3);
  const std::string newest = save_checkpoint(dir, c3, 3);
  std::string bytes = read_file(newest);
  bytes[bytes.size() / 2] ^= 0x01;
  write_file_atomic(newest, bytes);
  const auto loaded = load_latest_checkpoint(dir);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->checkpoint.state.generation, 2);
  ASSERT_EQ(loaded->rejected.size(), 1u);
  EXPECT_NE(loaded->rejected[0].find("gen-000003.ckpt"), std::string::npos);
  expect_same(loaded->checkpoint, c2);
}

TEST(Checkpoint, OnlyInvalidOnesAreRefused) {
  TempDir d;
  const std::string dir = d.path.string();
  std::ofstream(d.path / "gen-000001.ckpt") << "garbage";
  std::ofstream(d.path / "gen-000002.ckpt") << "";
  try {
    load_latest_checkpoint(dir);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no valid checkpoint"), std::string::npos);
    EXPECT_NE(m.find("gen-000001.ckpt"), std::string::npos);
    EXPECT_NE(m.find("gen-000002.ckpt"), std::string::npos);
  }
}

TEST(Checkpoint, FileNameMustMatchItsGeneration) {
  TempDir d;
  const Checkpoint c = sample(2);
  write_file_atomic((d.path / "gen-000007.ckpt").string(), encode_checkpoint(c));
  EXPECT_THROW(load_latest_checkpoint(d.path.string()), DataError);
}

// ---- checkpoints written by earlier versions (tests/data/README.md) --------------------

const fs::path kOld = fs::path(GAITEVO_SOURCE_DIR) / "tests/data/resume-572e9d9";

// Its results have the 17 fields of that version; written again they carry the later fields
// (at their defaults) and read back to the same results.
TEST(Checkpoint, AFileOfCommit572e9d9ReadsAndWritesBackTheSameState) {
  const std::string bytes = read_file((kOld / "checkpoints/gen-000002.ckpt").string());
  const Checkpoint c = decode_checkpoint(bytes, "572e9d9");
  EXPECT_EQ(c.state.generation, 2);
  ASSERT_EQ(c.state.results.size(), 10u);
  const Checkpoint again = decode_checkpoint(encode_checkpoint(c), "re-encoded");
  EXPECT_EQ(again.config_toml, c.config_toml);
  EXPECT_EQ(again.state.population, c.state.population);
  EXPECT_EQ(again.state.engine, c.state.engine);
  for (std::size_t i = 0; i < c.state.results.size(); ++i) {
    EXPECT_EQ(pack(again.state.results[i]), pack(c.state.results[i]));
    EXPECT_EQ(c.state.results[i].energy_j, 0.0);  // a field 572e9d9 did not know
  }
  EXPECT_EQ(encode_checkpoint(again), encode_checkpoint(c));
}

// Resumes a copy of fixture/checkpoints/gen-000002.ckpt with this gaitevo to generation 5:
// stats.csv (and curriculum.csv when expected) byte for byte, the champion's genes, fitness,
// generation, seed, topology and fingerprint as fixture/expected has them.
void expect_resume_to_expected(const fs::path& fixture) {
  TempDir d;
  const fs::path run = d.path / "run";
  fs::create_directories(run / "checkpoints");
  fs::copy_file(fixture / "checkpoints/gen-000002.ckpt", run / "checkpoints/gen-000002.ckpt");
  const std::string cmd = std::string(GAITEVO_BIN) + " evolve --out " + run.string() +
                          " --resume --generations 5 2>" + (d.path / "stderr").string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_file((d.path / "stderr").string());
  EXPECT_EQ(read_file((run / "stats.csv").string()), read_file((fixture / "expected/stats.csv").string()));
  if (fs::exists(fixture / "expected/curriculum.csv")) {
    EXPECT_EQ(read_file((run / "curriculum.csv").string()), read_file((fixture / "expected/curriculum.csv").string()));
  }
  const GenomeFile want = read_genome_file((fixture / "expected/champion.genome").string());
  const GenomeFile got = read_genome_file((run / "champion.genome").string());
  EXPECT_EQ(got.genes, want.genes);
  EXPECT_EQ(got.fitness, want.fitness);
  EXPECT_EQ(got.generation, want.generation);
  EXPECT_EQ(got.seed, want.seed);
  EXPECT_EQ(got.topology, want.topology);
  EXPECT_EQ(got.model_fingerprint, want.model_fingerprint);
}

// The gate for changes that must keep runs bit-identical: simulation, GA, statistics,
// checkpoint format. A run of commit 572e9d9, resumed by this gaitevo, ends where that
// commit's own resume ended.
TEST(Checkpoint, AFileOfCommit572e9d9ResumesToTheSameRun) { expect_resume_to_expected(kOld); }

// The same gate for randomised runs and checkpoint format 2 (results of 19 fields, the
// adaptive curriculum's level and the champion's survival, before the course fields):
// a run of commit a23ea44 with randomised trials, the adaptive curriculum, the survival
// gate and rank selection ends, resumed by this gaitevo, where that commit's resume ended
// (training and validation draws, curriculum levels, champion).
const fs::path kFormat2 = fs::path(GAITEVO_SOURCE_DIR) / "tests/data/resume-a23ea44";

TEST(Checkpoint, AFormat2FileOfCommitA23ea44ReadsWithTheLaterFieldsAtTheirDefaults) {
  const std::string bytes = read_file((kFormat2 / "checkpoints/gen-000002.ckpt").string());
  ASSERT_GE(bytes.size(), 12u);
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]), 2u) << "the fixture is of checkpoint format 2";
  EXPECT_EQ(bytes.substr(9, 3), std::string(3, '\0'));
  const Checkpoint c = decode_checkpoint(bytes, "a23ea44");
  EXPECT_EQ(c.state.generation, 2);
  ASSERT_EQ(c.state.results.size(), 10u);
  EXPECT_EQ(c.state.randomize_level, 2) << "the level of generation 3 (expected/curriculum.csv)";
  EXPECT_EQ(c.state.attempt_start, 1) << "no restart before format 4";
  EXPECT_EQ(c.state.simulated_s_total, 0.0) << "no simulated seconds before format 5";
  const Checkpoint again = decode_checkpoint(encode_checkpoint(c), "re-encoded");
  EXPECT_EQ(encode_checkpoint(again), encode_checkpoint(c));
}

TEST(Checkpoint, AFormat2FileOfCommitA23ea44ResumesToTheSameRandomisedRun) { expect_resume_to_expected(kFormat2); }

}  // namespace
}  // namespace gaitevo
