// The evolve driver (src/master/evolve.hpp) in-process with a fast fake evaluator: an
// interrupted run resumes to the files of an uninterrupted one; the refusals; the report hook.
#include "evolve.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "checkpoint.hpp"
#include "elman.hpp"
#include "errors.hpp"
#include "failpoint.hpp"
#include "genome.hpp"
#include "robot.hpp"
#include "test_support.hpp"
#include "fsutil.hpp"
#include "report_hook.hpp"
#include "run_folder.hpp"

namespace gaitevo {
namespace fs = std::filesystem;
namespace {

class Fake : public test::PerGenomeEvaluator {
 protected:
  TrialResult score(const Genes& g) const override {
    TrialResult r;
    double s = 0;
    for (std::size_t i = 0; i < g.size(); i += 7) s += g[i];
    r.fitness = s;
    r.distance_m = s;
    r.speed_mps = s / 10;
    r.fell = g[1] < 0.3;
    return r;
  }
};

struct TempDir : test::TempDir {
  TempDir() : test::TempDir("gaitevo-evolve-test") {}
};

EvolveRequest request(const fs::path& out, int generations, bool resume = false) {
  EvolveRequest r;
  r.out_dir = out.string();
  r.resume = resume;
  r.config.ga.population = 12;
  r.config.ga.generations = generations;
  r.config.run.report_every = 3;
  r.config_given = true;
  return r;
}

TEST(Evolve, InterruptedRunResumesToIdenticalFiles) {
  TempDir d;
  Fake ev;
  {
    EvolveRun whole(request(d.path / "whole", 7));
    EXPECT_EQ(whole.run(ev, {}), kExitOk);
  }
  for (int stop_after = 1; stop_after < 7; stop_after += 2) {
    const fs::path out = d.path / ("part" + std::to_string(stop_after));
    int generations_seen = 0;
    {
      EvolveRun part(request(out, 7));
      // Stops after `stop_after` generations, as a signal would.
      auto stop = [&] { return generations_seen++ >= stop_after; };
      EXPECT_EQ(part.run(ev, stop), kExitInterrupted);
    }
    EvolveRequest again = request(out, 7, true);
    again.config_given = false;  // the run's own configuration
    again.config = Config{};
    EvolveRun rest(again);
    EXPECT_EQ(rest.start_generation(), stop_after);
    EXPECT_EQ(rest.run(ev, {}), kExitOk);
    for (const char* f : {"stats.csv", "champion.genome", "run.toml", "best/gen-0007.genome"}) {
      EXPECT_EQ(read_file((out / f).string()), read_file((d.path / "whole" / f).string()))
          << f << " after a stop at " << stop_after;
    }
  }
}

TEST(Evolve, ExtendingAFinishedRunEqualsALongerRun) {
  TempDir d;
  Fake ev;
  EvolveRun(request(d.path / "long", 6)).run(ev, {});
  EvolveRun(request(d.path / "ext", 4)).run(ev, {});
  {
    EvolveRequest more = request(d.path / "ext", 6, true);  // same config, --generations 6
    more.generations = 6;
    EvolveRun ext(more);
    EXPECT_FALSE(ext.nothing_to_do());
    EXPECT_EQ(ext.run(ev, {}), kExitOk);
  }
  for (const char* f : {"stats.csv", "champion.genome", "run.toml", "best/gen-0002.genome"}) {
    EXPECT_EQ(read_file((d.path / "ext" / f).string()), read_file((d.path / "long" / f).string())) << f;
  }
  EvolveRequest same = request(d.path / "ext", 6, true);
  EXPECT_TRUE(EvolveRun(same).nothing_to_do());
  // A configuration whose own limit is larger does not extend a finished run: only
  // --generations does (issue 3).
  EvolveRequest config_only = request(d.path / "ext", 9, true);
  EXPECT_TRUE(EvolveRun(config_only).nothing_to_do());
}

// Fake's scores, with trials whose simulated length depends on the genome (1-11 s).
class TimedFake : public Fake {
 protected:
  TrialResult score(const Genes& g) const override {
    TrialResult r = Fake::score(g);
    r.time_s = 1.0 + 10.0 * g[2];
    return r;
  }
};

double simulated_after(const fs::path& run, int generation) {
  const fs::path ck = run / "checkpoints" / checkpoint_file_name(generation);
  return decode_checkpoint(read_file(ck.string()), ck.string()).state.simulated_s_total;
}

// The same statistics, champion and last best genome (the genome files embed each run's own
// [ga] limits, so their genes, fitness and generation are compared).
void expect_same_run(const fs::path& a, const fs::path& b, int last) {
  EXPECT_TRUE(read_file((a / "stats.csv").string()) == read_file((b / "stats.csv").string())) << a << " vs " << b;
  for (const fs::path& f : {fs::path("champion.genome"), fs::path("best") / best_file_name(last)}) {
    const GenomeFile x = read_genome_file((a / f).string()), y = read_genome_file((b / f).string());
    EXPECT_EQ(x.genes, y.genes) << f;
    EXPECT_EQ(x.fitness, y.fitness) << f;
    EXPECT_EQ(x.generation, y.generation) << f;
  }
}

// ga.max_simulated_s ends a run after the generation whose trials reach the budget: the run is
// the shorter run it would be with that generation limit, a resume with another budget goes
// on to the longer run's files, and a spent budget leaves nothing to do. Plain, and
// randomised (validation trials, the next generation evaluated ahead: ga.overlap_validation).
void expect_budget_ends_the_run(bool randomised) {
  TempDir d;
  TimedFake ev;
  const auto req = [&](const char* name, int generations, bool resume = false) {
    EvolveRequest r = request(d.path / name, generations, resume);
    if (randomised) {
      r.config.randomize.trials = 2;
      r.config.randomize.validation_trials = 3;
      r.config.randomize.validate_top = 2;
    }
    return r;
  };
  EvolveRequest whole = req("long", 8);
  whole.config.run.checkpoint_keep = 100;
  EvolveRun(whole).run(ev, {});
  EvolveRun(req("short", 4)).run(ev, {});
  const double before = simulated_after(d.path / "long", 3), after = simulated_after(d.path / "long", 4);
  ASSERT_LT(before, after);
  EXPECT_GT(before, 0.0);

  EvolveRequest budget = req("budget", 8);
  budget.config.ga.max_simulated_s = (before + after) / 2;
  {
    EvolveRun run(budget);
    EXPECT_EQ(run.run(ev, {}), kExitOk);
  }
  EXPECT_EQ(simulated_after(d.path / "budget", 4), after);
  expect_same_run(d.path / "budget", d.path / "short", 4);
  EXPECT_FALSE(fs::exists(d.path / "budget/best/gen-0005.genome"));

  EvolveRequest own = req("budget", 8, true);
  own.config_given = false;  // the run's own configuration, its budget spent
  own.config = Config{};
  EXPECT_TRUE(EvolveRun(own).nothing_to_do());
  EvolveRequest config_only = req("budget", 8, true);  // a file's own budget (none) does not extend it
  config_only.config.ga.max_simulated_s = 0;
  EXPECT_TRUE(EvolveRun(config_only).nothing_to_do());
  EvolveRequest generations_only = own;  // nor do more generations
  generations_only.generations = 9;
  EXPECT_TRUE(EvolveRun(generations_only).nothing_to_do());

  EvolveRequest more = own;
  more.max_simulated_s = 0.0;  // --max-simulated-s 0: no budget
  {
    EvolveRun rest(more);
    EXPECT_FALSE(rest.nothing_to_do());
    EXPECT_EQ(rest.run(ev, {}), kExitOk);
  }
  expect_same_run(d.path / "budget", d.path / "long", 8);
  EXPECT_EQ(simulated_after(d.path / "budget", 8), simulated_after(d.path / "long", 8));
}

TEST(Evolve, ABudgetOfSimulatedSecondsEndsTheRunWhereItsGenerationsWouldHave) {
  expect_budget_ends_the_run(false);
  expect_budget_ends_the_run(true);
}

TEST(Evolve, Refusals) {
  TempDir d;
  Fake ev;
  EvolveRun(request(d.path / "run", 3)).run(ev, {});
  EXPECT_THROW(EvolveRun(request(d.path / "run", 3)), ConfigError);  // holds a run
  EvolveRequest other = request(d.path / "run", 3, true);
  other.config.ga.mutation_sigma = 0.2;
  try {
    EvolveRun r(other);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ga.mutation_sigma"), std::string::npos) << e.what();
  }
  // The lock: a second run on a folder in use.
  EvolveRun holder(request(d.path / "busy", 3));
  EXPECT_THROW(EvolveRun(request(d.path / "busy", 3, true)), ConfigError);
}

// --init-genome: generation 1 descends from a genome of another controller (here without the
// heading inputs, whose weights start at 0); the mapped ancestor is kept as init.genome, two
// runs from it are identical, and it cannot be given to a run that resumes.
TEST(Evolve, AnInitGenomeSeedsTheFirstGenerationAndIsKept) {
  TempDir d;
  Fake ev;
  const Config plain;
  const RobotSpec from = make_robot_spec(plain);
  GenomeFile g;
  g.genes = random_genes(topology_for(from).gene_count(), 3);
  g.topology = topology_for(from).fingerprint();
  g.config_toml = to_toml(plain);
  write_genome_file((d.path / "a.genome").string(), g);
  auto req = [&](const fs::path& out, bool resume) {
    EvolveRequest r = request(out, 2, resume);
    r.config.controller.heading_inputs = true;
    r.init_genome = (d.path / "a.genome").string();
    return r;
  };
  EvolveRun(req(d.path / "one", false)).run(ev, {});
  EvolveRun(req(d.path / "two", false)).run(ev, {});
  EXPECT_EQ(read_file((d.path / "one" / "stats.csv").string()), read_file((d.path / "two" / "stats.csv").string()));
  const GenomeFile kept = read_genome_file((d.path / "one" / "init.genome").string());
  const RobotSpec to = make_robot_spec(req(d.path, false).config);
  EXPECT_EQ(kept.inputs, to.input_names);
  EXPECT_EQ(kept.genes, transfer_inputs(g.genes, topology_for(from), from.input_names, topology_for(to), to.input_names));
  EXPECT_THROW(EvolveRun(req(d.path / "one", true)), ConfigError);
  GenomeFile bare = g;
  bare.config_toml.reset();
  write_genome_file((d.path / "a.genome").string(), bare);
  EXPECT_THROW(EvolveRun(req(d.path / "three", false)), DataError);
}

// The reflex gain genes in a run: the genome files carry them (topology -reflex3); a random
// first generation starts them at 0.5 (the configured gains) unless ga.reflex_gene_start asks
// for random ones; an ancestor without them gets them at 0.5.
TEST(Evolve, ReflexGenesStartAtTheConfiguredGainsUnlessAskedForRandomOnes) {
  TempDir d;
  Fake ev;
  auto req = [&](const fs::path& out, const std::string& start) {
    EvolveRequest r = request(out, 1);
    r.config.controller.posture_kp = 2.0;
    r.config.controller.reflex_gain_octaves = 1.0;
    r.config.ga.reflex_gene_start = start;
    return r;
  };
  const auto tail_of = [](const GenomeFile& g) { return std::vector<double>(g.genes.end() - 3, g.genes.end()); };
  EvolveRun(req(d.path / "configured", "configured")).run(ev, {});
  EvolveRun(req(d.path / "random", "random")).run(ev, {});
  const GenomeFile configured = read_genome_file((d.path / "configured" / "champion.genome").string());
  const RobotSpec spec = make_robot_spec(req(d.path, "configured").config);
  EXPECT_EQ(configured.topology, topology_for(spec).fingerprint() + "-reflex3");
  EXPECT_EQ(configured.genes.size(), std::size_t(topology_for(spec).gene_count() + 3));
  EXPECT_EQ(tail_of(configured), std::vector<double>(3, 0.5));
  EXPECT_NE(tail_of(read_genome_file((d.path / "random" / "champion.genome").string())), std::vector<double>(3, 0.5));

  const Config plain;
  GenomeFile a;
  a.genes = random_genes(topology_for(make_robot_spec(plain)).gene_count(), 3);
  a.topology = topology_for(make_robot_spec(plain)).fingerprint();
  a.config_toml = to_toml(plain);
  write_genome_file((d.path / "a.genome").string(), a);
  EvolveRequest from = req(d.path / "from", "configured");
  from.init_genome = (d.path / "a.genome").string();
  EvolveRun(from).run(ev, {});
  const GenomeFile kept = read_genome_file((d.path / "from" / "init.genome").string());
  EXPECT_TRUE(std::equal(a.genes.begin(), a.genes.end(), kept.genes.begin()));
  EXPECT_EQ(tail_of(kept), std::vector<double>(3, 0.5));
}

// Training never runs a held-out course: evolve refuses world.course_seed >= 1000000.
TEST(Evolve, AHeldOutCourseSeedIsRefusedForTraining) {
  TempDir d;
  EvolveRequest r = request(d.path / "held", 1);
  r.config.world.course = "random";
  r.config.world.course_seed = 1000000;
  EXPECT_THROW(EvolveRun{r}, ConfigError);
  r.config.world.course_seed = 999999;
  EXPECT_NO_THROW(EvolveRun{r});
}

TEST(Evolve, ResumeWithoutCheckpointStartsAfresh) {
  TempDir d;
  Fake ev;
  fs::create_directories(d.path / "empty");
  EvolveRun r(request(d.path / "empty", 2, true));
  EXPECT_EQ(r.start_generation(), 0);
  EXPECT_EQ(r.run(ev, {}), kExitOk);
}

TEST(Evolve, ReportHookAfterEveryKthGenerationAndAtTheEnd) {
  TempDir d;
  Fake ev;
  int calls = 0;
  std::string seen;
  set_report_hook([&](const std::string& dir) {
    ++calls;
    seen = dir;
  });
  EvolveRun(request(d.path / "rep", 7)).run(ev, {});  // report_every = 3: 3, 6, end (7)
  set_report_hook({});
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(seen, (d.path / "rep").string());
}

// run.battery: the champion's battery once, after the last generation, cached beside it and
// then the report; a finished run owes it only while the cache is missing.
TEST(Evolve, RunBatteryCachesTheChampionsBatteryAfterTheLastGenerationThenReports) {
  TempDir d;
  Fake ev;
  std::vector<bool> cached_at_report;
  const fs::path cache = d.path / "bat" / "champion.robustness.json";
  set_report_hook([&](const std::string&) { cached_at_report.push_back(fs::exists(cache)); });
  EvolveRequest req = request(d.path / "bat", 3);  // report_every = 3: generation 3, then after the battery
  req.config.run.battery = true;
  {
    EvolveRun run(req);
    EXPECT_EQ(run.run(ev, {}), kExitOk);
    EXPECT_FALSE(run.battery_due());
  }
  set_report_hook({});
  EXPECT_EQ(cached_at_report, (std::vector<bool>{false, true}));
  const auto b = nlohmann::json::parse(read_file(cache.string()));
  EXPECT_EQ(b["conditions"], 59);
  EXPECT_EQ(b["entries"].size(), 59u);
  const std::string bytes = read_file(cache.string());

  fs::remove(cache);  // as a stop during the battery leaves the folder
  EvolveRequest again = request(d.path / "bat", 3, true);
  again.config_given = false;
  again.config = Config{};
  EvolveRun finished(again);
  ASSERT_TRUE(finished.nothing_to_do());
  ASSERT_TRUE(finished.battery_due());
  EXPECT_EQ(finished.champion_battery(ev), kExitOk);
  EXPECT_EQ(read_file(cache.string()), bytes) << "the battery run again is the same";
  EXPECT_FALSE(finished.battery_due());
}

// Without run.battery no battery is run or owed.
TEST(Evolve, NoBatteryUnlessRunBatteryAsks) {
  TempDir d;
  Fake ev;
  EvolveRun run(request(d.path / "nobat", 2));
  EXPECT_EQ(run.run(ev, {}), kExitOk);
  EXPECT_FALSE(run.battery_due());
  EXPECT_FALSE(fs::exists(d.path / "nobat" / "champion.robustness.json"));
}

// A cache that cannot be written fails the run (exit 1 in the CLI) after the report is
// refreshed, and leaves the battery owed, so that the resume runs it again.
TEST(Evolve, AFailedBatteryCacheWriteIsAnErrorTheReportStillComesAndTheBatteryStaysOwed) {
  TempDir d;
  Fake ev;
  int reports = 0;
  set_report_hook([&](const std::string&) { ++reports; });
  EvolveRequest req = request(d.path / "badcache", 2);
  req.config.run.battery = true;
  req.config.run.report_every = 0;
  EvolveRun run(req);
  setenv("GAITEVO_FAILPOINT", "cache.rename.fail", 1);
  reload_failpoints();
  EXPECT_ANY_THROW(run.run(ev, {}));
  unsetenv("GAITEVO_FAILPOINT");
  reload_failpoints();
  set_report_hook({});
  EXPECT_EQ(reports, 1);
  EXPECT_TRUE(run.battery_due());
}

TEST(Evolve, StatsCsvHasTheDocumentedColumns) {
  TempDir d;
  Fake ev;
  EvolveRun(request(d.path / "s", 2)).run(ev, {});
  const std::string csv = read_file((d.path / "s" / "stats.csv").string());
  EXPECT_EQ(csv.rfind("generation,best_fitness,mean_fitness,std_fitness,best_distance_m,"
                      "best_speed_mps,evaluations,fell_fraction,diverged,",
                      0),
            0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
}

// timing.csv: each rank's busy seconds in the last column; a resume that truncates a
// timing.csv of an older gaitevo (no per_rank_busy_s) gives its rows that column empty, so
// every row has as many fields as the header.
TEST(TimingCsv, BusyColumnAndOldRowsKeepTheShape) {
  const std::string row = timing_csv_row(4, 2.5, 12, 0.01, {4, 8}, 30.0, {2.25, 2.0});
  EXPECT_EQ(row, "4,2.500000,12,4.800,0.010000,2,4;8,30.000,2.250;2.000\n");
  const std::string old = "generation,wall_s,evaluations,evals_per_s,checkpoint_s,ranks,per_rank_evaluations,simulated_s\n"
                          "1,1.0,10,10.0,0.01,2,5;5,20.0\n2,1.0,8,8.0,0.01,2,4;4,20.0\n";
  const std::string kept = timing_csv_truncate(old + row, 4);
  EXPECT_EQ(kept, timing_csv_header() + "1,1.0,10,10.0,0.01,2,5;5,20.0,\n2,1.0,8,8.0,0.01,2,4;4,20.0,\n" + row);
  EXPECT_EQ(timing_csv_truncate(kept, 1), timing_csv_header() + "1,1.0,10,10.0,0.01,2,5;5,20.0,\n");
}

}  // namespace
}  // namespace gaitevo
