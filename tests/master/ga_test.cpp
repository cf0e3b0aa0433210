// Properties of the GA (src/master/ga.hpp), with in-process test evaluators; no MPI.
#include "ga.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include <gtest/gtest.h>

#include "conditions.hpp"
#include "errors.hpp"
#include "run_folder.hpp"
#include "scheduler_bench.hpp"
#include "test_support.hpp"

namespace gaitevo {
namespace {

// Fitness = a smooth function of the genes, so that selection has something to find.
class SumEvaluator : public test::PerGenomeEvaluator {
 protected:
  TrialResult score(const Genes& g) const override {
    TrialResult r;
    double s = 0;
    for (std::size_t i = 0; i < g.size(); ++i) s += g[i] * (i % 3 == 0 ? 1.0 : -0.5);
    r.fitness = std::max(0.0, s + 2.0);
    r.distance_m = r.fitness;
    r.speed_mps = r.fitness / 10.0;
    r.fell = g[0] < 0.5;
    return r;
  }
};

// Throws after `limit` genomes, as an interrupted evaluator does.
class InterruptingEvaluator : public SumEvaluator {
 public:
  explicit InterruptingEvaluator(long limit) : limit_(limit) {}
  std::vector<TrialResult> run(const std::vector<Genes>& genomes, const std::vector<Task>& tasks) override {
    if (calls + static_cast<long>(tasks.size()) > limit_) throw EvaluationInterrupted();
    return SumEvaluator::run(genomes, tasks);
  }

 private:
  long limit_;
};

GaConfig small_ga(std::uint64_t seed = 1) {
  GaConfig ga;
  ga.population = 20;
  ga.generations = 30;
  ga.seed = seed;
  return ga;
}

TEST(Ga, ElitismNeverLowersTheBestFitness) {
  for (std::uint64_t seed : {1u, 2u, 3u, 42u}) {
    GaConfig ga = small_ga(seed);
    ga.mutation_rate = 0.2;  // plenty of disruption
    ga.mutation_sigma = 0.5;
    GeneticAlgorithm alg(ga, 12);
    SumEvaluator ev;
    double best = -1;
    for (int g = 0; g < 30; ++g) {
      const GenerationStats& s = alg.step(ev);
      EXPECT_GE(s.best_fitness, best) << "seed " << seed << " generation " << s.generation;
      best = s.best_fitness;
      EXPECT_EQ(s.champion_fitness, best);
    }
  }
}

TEST(Ga, ElitesPassUnchangedAndAreNotReevaluated) {
  GaConfig ga = small_ga();
  GeneticAlgorithm alg(ga, 8);
  SumEvaluator ev;
  alg.step(ev);
  EXPECT_EQ(ev.calls, 20);
  const GaState before = alg.state();
  const GenerationStats& s = alg.step(ev);
  EXPECT_EQ(s.evaluations, 16);  // 20 % of 20 are elites
  EXPECT_EQ(ev.calls, 36);
  std::vector<double> f;
  for (const auto& r : before.results) f.push_back(r.fitness);
  const std::vector<int> order = rank_order(f);
  for (int k = 0; k < elite_count(ga); ++k) {
    EXPECT_EQ(alg.state().population[k], before.population[order[k]]);
    EXPECT_EQ(alg.state().results[k].fitness, before.results[order[k]].fitness);
  }
}

// A run started from one genome: generation 1 is that genome and mutated copies of it, drawn
// from the run's engine (the same seed, the same population).
TEST(Ga, AnAncestorSeedsTheFirstGeneration) {
  GaConfig ga;
  ga.population = 12;
  ga.mutation_rate = 0.2;
  const Genes ancestor(30, 0.5);
  Engine a(ga.seed), b(ga.seed);
  const std::vector<Genes> pop = initial_population_from(ancestor, ga, a);
  ASSERT_EQ(pop.size(), 12u);
  EXPECT_EQ(pop[0], ancestor);
  std::set<Genes> distinct(pop.begin(), pop.end());
  EXPECT_GT(distinct.size(), 10u);
  for (const Genes& g : pop) {
    int changed = 0;
    for (std::size_t i = 0; i < g.size(); ++i) changed += g[i] != ancestor[i];
    EXPECT_LE(changed, 20);
  }
  EXPECT_EQ(initial_population_from(ancestor, ga, b), pop);
}

TEST(Ga, EliteCount) {
  GaConfig ga;
  EXPECT_EQ(elite_count(ga), 20);
  ga.population = 10;
  EXPECT_EQ(elite_count(ga), 2);
  ga.population = 8;
  EXPECT_EQ(elite_count(ga), 1);
  ga.elitism = 0;
  EXPECT_EQ(elite_count(ga), 0);
  ga.elitism = 1;
  EXPECT_EQ(elite_count(ga), 8);
}

TEST(Ga, MutationRateZeroChangesNoGene) {
  Engine e(7);
  Genes g(500);
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = static_cast<double>(i) / 499.0;
  const Genes before = g;
  EXPECT_EQ(mutate(g, 0.0, 0.5, Bounds::Clamp, e), 0);
  EXPECT_EQ(g, before);
  // Without crossover and mutation every child is a copy of a parent.
  GaConfig ga = small_ga();
  ga.mutation_rate = 0;
  ga.crossover_rate = 0;
  Engine e2(3);
  std::vector<Genes> parents = initial_population(ga.population, 10, e2);
  std::vector<double> fit(parents.size());
  for (std::size_t i = 0; i < fit.size(); ++i) fit[i] = static_cast<double>(i);
  const Offspring off = breed(ga, parents, fit, e2);
  ASSERT_EQ(off.genomes.size(), parents.size());
  for (const Genes& child : off.genomes) {
    EXPECT_NE(std::find(parents.begin(), parents.end(), child), parents.end());
  }
}

TEST(Ga, MutationKeepsGenesInRange) {
  for (Bounds b : {Bounds::Clamp, Bounds::Reflect}) {
    Engine e(11);
    Genes g(2000, 0.95);
    const int changed = mutate(g, 1.0, 0.3, b, e);
    EXPECT_GT(changed, 1900);
    for (double x : g) {
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0);
    }
  }
  EXPECT_EQ(bound_gene(1.2, Bounds::Clamp), 1.0);
  EXPECT_EQ(bound_gene(-0.3, Bounds::Clamp), 0.0);
  EXPECT_DOUBLE_EQ(bound_gene(1.25, Bounds::Reflect), 0.75);
  EXPECT_DOUBLE_EQ(bound_gene(-0.25, Bounds::Reflect), 0.25);
  EXPECT_DOUBLE_EQ(bound_gene(2.25, Bounds::Reflect), 0.25);
  EXPECT_DOUBLE_EQ(bound_gene(0.4, Bounds::Reflect), 0.4);
  EXPECT_THROW(parse_bounds("wrap"), std::exception);
}

TEST(Ga, MutationRateIsPerGene) {
  Engine e(5);
  long changed = 0;
  const int n = 100000;
  Genes g(n, 0.5);
  changed = mutate(g, 0.01, 0.1, Bounds::Clamp, e);
  // Binomial(100000, 0.01): mean 1000, sd ~31.5.
  EXPECT_NEAR(static_cast<double>(changed), 1000.0, 5 * 31.5);
}

TEST(Ga, CrossoverPointsInRange) {
  Engine e(9);
  const int n = 7;
  std::set<int> seen;
  for (int i = 0; i < 5000; ++i) {
    const int cut = crossover_point(n, e);
    ASSERT_GE(cut, 1);
    ASSERT_LE(cut, n - 1);
    seen.insert(cut);
  }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(n - 1));  // every point occurs
  const Genes a(n, 0.0), b(n, 1.0);
  for (int cut = 1; cut < n; ++cut) {
    const Genes c = crossover(a, b, cut);
    ASSERT_EQ(c.size(), a.size());
    for (int i = 0; i < n; ++i) EXPECT_EQ(c[i], i < cut ? 0.0 : 1.0);
  }
}

TEST(Ga, LinearScalingNormalCase) {
  const std::vector<double> f{5, 6, 6, 7, 7, 7, 8, 10};
  const std::vector<double> w = linear_scaling(f, 2.0);
  const double mean_f = 7.0;
  const double mean_w = std::accumulate(w.begin(), w.end(), 0.0) / w.size();
  EXPECT_NEAR(mean_w, mean_f, 1e-12);
  EXPECT_NEAR(*std::max_element(w.begin(), w.end()), 2.0 * mean_f, 1e-12);
  EXPECT_TRUE(std::is_sorted(w.begin(), w.end()));
  EXPECT_GT(w[0], 0.0);
}

TEST(Ga, LinearScalingThatWouldGoNegativeStopsAtZero) {
  // One outlier far below: the c-line would give it a negative weight.
  const std::vector<double> f{0.0, 9.0, 9.5, 10.0};
  const std::vector<double> w = linear_scaling(f, 2.0);
  const double mean_f = 7.125;
  const double mean_w = std::accumulate(w.begin(), w.end(), 0.0) / w.size();
  EXPECT_NEAR(mean_w, mean_f, 1e-12);
  EXPECT_NEAR(w[0], 0.0, 1e-12);
  for (double x : w) EXPECT_GE(x, 0.0);
}

TEST(Ga, LinearScalingDegenerateCases) {
  for (const std::vector<double>& f : {std::vector<double>{3, 3, 3}, std::vector<double>{0, 0, 0}}) {
    for (double x : linear_scaling(f, 2.0)) EXPECT_EQ(x, 1.0);
  }
  // Negative fitness is shifted, so weights stay non-negative and ordered.
  const std::vector<double> neg{-5, -1, -3};
  const std::vector<double> w = linear_scaling(neg, 2.0);
  EXPECT_GE(w[0], 0.0);
  EXPECT_GT(w[1], w[2]);
  EXPECT_GT(w[2], w[0]);
  // Non-finite fitness counts as the lowest.
  const std::vector<double> nan{1.0, std::nan(""), 2.0};
  const std::vector<double> wn = linear_scaling(nan, 2.0);
  EXPECT_LE(wn[1], wn[0]);
  // c = 1: no selection pressure.
  for (double x : linear_scaling(std::vector<double>{1, 2, 3}, 1.0)) EXPECT_EQ(x, 1.0);
}

TEST(Ga, RouletteFrequenciesFollowScaledFitness) {
  // Chi-square goodness of fit with a fixed seed: 10 categories, 9 degrees of freedom;
  // 27.88 is the 0.999 quantile.
  const std::vector<double> f{0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 6, 9};
  const std::vector<double> w = linear_scaling(f, 2.0);
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  Engine e(2024);
  const int draws = 200000;
  std::vector<int> count(w.size(), 0);
  for (int i = 0; i < draws; ++i) ++count[roulette_pick(w, e)];
  double chi2 = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double expected = draws * w[i] / total;
    chi2 += (count[i] - expected) * (count[i] - expected) / expected;
  }
  EXPECT_LT(chi2, 27.88) << "chi-square " << chi2;
  // Zero weight is never picked.
  const std::vector<double> z{0.0, 1.0, 0.0, 1.0};
  for (int i = 0; i < 1000; ++i) {
    const int k = roulette_pick(z, e);
    EXPECT_TRUE(k == 1 || k == 3);
  }
}

TEST(Ga, RankOrderBreaksTiesByIndex) {
  const std::vector<double> f{1.0, 3.0, 3.0, 2.0, 3.0, std::nan("")};
  const std::vector<int> order = rank_order(f);
  EXPECT_EQ(order, (std::vector<int>{1, 2, 4, 3, 0, 5}));
}

TEST(Ga, SameSeedSameRunOtherSeedOtherRun) {
  auto run = [](std::uint64_t seed) {
    GeneticAlgorithm alg(small_ga(seed), 10);
    SumEvaluator ev;
    for (int g = 0; g < 5; ++g) alg.step(ev);
    return alg.state();
  };
  const GaState a = run(5), b = run(5), c = run(6);
  EXPECT_EQ(a.population, b.population);
  EXPECT_EQ(a.engine, b.engine);
  EXPECT_NE(a.population, c.population);
}

TEST(Ga, ContinuingFromASavedStateGivesTheSameRun) {
  const GaConfig ga = small_ga(13);
  GeneticAlgorithm whole(ga, 10);
  SumEvaluator ev;
  for (int g = 0; g < 8; ++g) whole.step(ev);
  GeneticAlgorithm first(ga, 10);
  for (int g = 0; g < 3; ++g) first.step(ev);
  GeneticAlgorithm second(ga, 10, first.state());
  for (int g = 0; g < 5; ++g) second.step(ev);
  EXPECT_EQ(second.state().population, whole.state().population);
  EXPECT_EQ(second.state().engine, whole.state().engine);
  ASSERT_EQ(second.state().history.size(), 8u);
  for (int g = 0; g < 8; ++g) {
    EXPECT_EQ(second.state().history[g].best_fitness, whole.state().history[g].best_fitness);
    EXPECT_EQ(second.state().history[g].mean_fitness, whole.state().history[g].mean_fitness);
  }
}

TEST(Ga, AnInterruptedStepLeavesTheStateAsItWas) {
  GeneticAlgorithm alg(small_ga(), 10);
  InterruptingEvaluator ev(30);  // the first generation (20), not the second (16)
  alg.step(ev);
  const GaState before = alg.state();
  EXPECT_THROW(alg.step(ev), EvaluationInterrupted);
  EXPECT_EQ(alg.state().generation, 1);
  EXPECT_EQ(alg.state().population, before.population);
  EXPECT_EQ(alg.state().engine, before.engine);
  EXPECT_EQ(alg.state().history.size(), 1u);
}

TEST(Ga, ChampionIsTheFirstToReachTheBestFitness) {
  // Constant fitness: the first genome of generation 1 stays champion.
  class Flat : public Evaluator {
   public:
    std::vector<TrialResult> run(const std::vector<Genes>&, const std::vector<Task>& t) override {
      std::vector<TrialResult> r(t.size());
      for (auto& x : r) x.fitness = 1.0;
      return r;
    }
  } flat;
  GeneticAlgorithm alg(small_ga(), 6);
  const GaState* st = nullptr;
  for (int g = 0; g < 4; ++g) {
    alg.step(flat);
    st = &alg.state();
  }
  EXPECT_EQ(st->champion.generation, 1);
  EXPECT_EQ(st->champion.index, 0);
  EXPECT_EQ(st->history.back().best_index, 0);
}

// A test evaluator whose score depends on the task: training trials score the genes' sum plus a
// per-trial offset (so the aggregate is checkable); validation trials score the opposite, so
// that the champion by validation is not the best by training.
class ConditionEvaluator : public test::PerGenomeEvaluator {
 public:
  mutable int training = 0, validation = 0, plain = 0;

 protected:
  TrialResult score(const Genes& g) const override { return score(g, TaskSpec{}); }
  TrialResult score(const Genes& g, const TaskSpec& t) const override {
    TrialResult r;
    const double sum = std::accumulate(g.begin(), g.end(), 0.0);
    if (t.kind == TrialKind::Training) {
      ++training;
      r.fitness = sum + 0.1 * t.trial + 0.001 * t.generation;
    } else if (t.kind == TrialKind::Validation) {
      ++validation;
      r.fitness = 100.0 - sum + t.trial;
    } else {
      ++plain;
      r.fitness = sum;
    }
    return r;
  }
};

// Under randomize.trials = K every genome, elites included, runs the generation's K draws; its
// fitness is their mean; the generation's best few are judged on the validation set and the
// champion is the best judged, with the validation result.
TEST(Ga, RandomisedGenerationsRunEveryGenomeOnEveryDrawAndJudgeTheChampion) {
  RandomizeConfig rz;
  rz.trials = 3;
  rz.validation_trials = 2;
  rz.validate_top = 4;
  rz.start_generation = 2;
  GaConfig ga = small_ga(5);
  ga.overlap_validation = false;  // each step evaluates its own generation only (counted below)
  GeneticAlgorithm alg(ga, 8, rz);
  ConditionEvaluator ev;
  alg.step(ev);  // generation 1: plain trials (the curriculum), champion still judged
  EXPECT_EQ(ev.plain, ga.population);
  EXPECT_EQ(ev.training, 0);
  EXPECT_EQ(ev.validation, 4 * 2);
  const GenerationStats& s2 = alg.step(ev);
  EXPECT_EQ(ev.training, ga.population * 3);  // elites re-run on the new draws
  EXPECT_EQ(s2.evaluations, ga.population * 3 + 4 * 2);
  const GaState& st = alg.state();
  for (std::size_t i = 0; i < st.population.size(); ++i) {
    const double sum = std::accumulate(st.population[i].begin(), st.population[i].end(), 0.0);
    EXPECT_NEAR(st.results[i].fitness, sum + 0.1 + 0.002, 1e-12);  // mean of +0, +0.1, +0.2
  }
  // The champion is, among the four best by training, the one the validation set likes best.
  std::vector<double> f;
  for (const auto& r : st.results) f.push_back(r.fitness);
  const std::vector<int> order = rank_order(f);
  double best_val = -1e9;
  for (int k = 0; k < 4; ++k) {
    const auto& g = st.population[std::size_t(order[std::size_t(k)])];
    best_val = std::max(best_val, 100.0 - std::accumulate(g.begin(), g.end(), 0.0) + 0.5);
  }
  EXPECT_GE(st.champion.result.fitness, best_val - 1e-12);
  ASSERT_TRUE(st.best_judged.has_value());
  const auto& best = st.population[std::size_t(s2.best_index)];
  EXPECT_NEAR(st.best_judged->fitness, 100.0 - std::accumulate(best.begin(), best.end(), 0.0) + 0.5, 1e-12);
}

// ga.overlap_validation: a generation's validation set runs in one batch with the next
// generation's trials (one barrier per generation instead of two), and the run is the same
// bits: every generation's statistics, population, results and champion; the same trials in
// all; a plain and an adaptive schedule; the last generation evaluates nothing beyond.
TEST(Ga, OverlappedValidationIsTheSameRunInOneBatchPerGeneration) {
  for (const std::string schedule : {"generation", "adaptive"}) {
    RandomizeConfig rz;
    rz.trials = 3;
    rz.validation_trials = 2;
    rz.validate_top = 4;
    rz.start_generation = 3;  // plain generations first, validated too
    rz.schedule = schedule;
    rz.ramp_generations = 4;
    struct Batches : ConditionEvaluator {
      int batches = 0;
      std::vector<TrialResult> run(const std::vector<Genes>& g, const std::vector<Task>& t) override {
        ++batches;
        return ConditionEvaluator::run(g, t);
      }
      // The level a trial runs at counts too, and some trials fall (the adaptive schedule moves).
      TrialResult score(const Genes& g, const TaskSpec& t) const override {
        TrialResult r = ConditionEvaluator::score(g, t);
        r.fitness += 0.0001 * t.level;
        r.fell = t.kind == TrialKind::Training && g[0] < 0.3;
        return r;
      }
    };
    GaConfig ga = small_ga(7);
    ga.generations = 8;
    ga.overlap_validation = false;
    GeneticAlgorithm apart(ga, 8, rz);
    ga.overlap_validation = true;
    GeneticAlgorithm together(ga, 8, rz);
    Batches a, b;
    for (int g = 1; g <= ga.generations; ++g) {
      const GenerationStats sa = apart.step(a);
      const GenerationStats sb = together.step(b);
      EXPECT_EQ(stats_csv_row(sa), stats_csv_row(sb)) << schedule << " generation " << g;
      EXPECT_EQ(sa.randomize_level, sb.randomize_level);
      EXPECT_EQ(sa.elite_survival, sb.elite_survival);
      EXPECT_EQ(apart.state().population, together.state().population);
      EXPECT_EQ(apart.state().engine, together.state().engine);
      EXPECT_EQ(apart.state().champion.genes, together.state().champion.genes);
      EXPECT_EQ(apart.state().champion.result.fitness, together.state().champion.result.fitness);
      EXPECT_EQ(apart.state().randomize_level, together.state().randomize_level);
      EXPECT_EQ(b.batches, g + 1) << "one batch per generation after the first";
    }
    EXPECT_EQ(a.batches, 2 * ga.generations);
    EXPECT_EQ(a.calls, b.calls) << "no trial more: the last generation evaluates nothing beyond";
    // A GA rebuilt from the state (a resume) has no look-ahead: it evaluates the next
    // generation itself, to the same bits.
    ga.generations = 10;
    GeneticAlgorithm resumed(ga, 8, together.state(), rz);
    GeneticAlgorithm continued(ga, 8, apart.state(), rz);
    Batches c, d;
    EXPECT_EQ(stats_csv_row(resumed.step(c)), stats_csv_row(continued.step(d)));
  }
}

// Rank weights depend on the order only: a collapsed population (one genome far above a
// bulk near zero) keeps the same selection pressure as a spread-out one.
TEST(Ga, RankWeightsGiveTheBestTwiceTheMeanWhateverTheValues) {
  const std::vector<double> spread{3.0, 1.0, 2.0, 0.0, 4.0};
  const std::vector<double> collapsed{0.011, 0.010, 0.0105, 0.0, 5.0};
  const std::vector<double> w = rank_weights(spread);
  EXPECT_EQ(w, rank_weights(collapsed));
  EXPECT_DOUBLE_EQ(w[4], 2.0);  // the best
  EXPECT_DOUBLE_EQ(w[3], 0.0);  // the worst
  EXPECT_DOUBLE_EQ(std::accumulate(w.begin(), w.end(), 0.0) / double(w.size()), 1.0);
  EXPECT_LT(w[1], w[2]);
  EXPECT_EQ(rank_weights(std::vector<double>{7.0}), std::vector<double>{1.0});
}

// A tournament of one is a uniform draw; a tournament far larger than the population almost
// always finds the best; the fittest of the drawn ones always wins.
TEST(Ga, TournamentPicksTheFittestOfItsDraws) {
  const std::vector<double> f{0.5, 3.0, 1.0, 2.0};
  Engine e(7);
  std::vector<int> counts(4, 0);
  for (int i = 0; i < 4000; ++i) ++counts[std::size_t(tournament_pick(f, 1, e))];
  for (int c : counts) EXPECT_NEAR(c, 1000, 150);
  int best = 0;
  for (int i = 0; i < 200; ++i) best += tournament_pick(f, 40, e) == 1;
  EXPECT_GE(best, 199);
  // Size 2 ranks above uniform: the worst wins only when drawn twice (1/16).
  std::fill(counts.begin(), counts.end(), 0);
  for (int i = 0; i < 16000; ++i) ++counts[std::size_t(tournament_pick(f, 2, e))];
  EXPECT_NEAR(counts[0], 1000, 200);
  EXPECT_NEAR(counts[1], 7000, 400);
}

// Every selection scheme is a deterministic function of the engine: the same seed breeds the
// same children, and a different scheme breeds different ones.
TEST(Ga, SelectionSchemesAreDeterministicAndDiffer) {
  std::vector<std::vector<Genes>> bred;
  for (const char* scheme : {"roulette", "rank", "tournament"}) {
    GaConfig ga = small_ga(3);
    ga.selection = scheme;
    ga.tournament_size = 3;
    std::vector<Genes> runs[2];
    for (auto& r : runs) {
      GeneticAlgorithm alg(ga, 6);
      SumEvaluator ev;
      for (int g = 0; g < 5; ++g) alg.step(ev);
      r = alg.state().population;
    }
    EXPECT_EQ(runs[0], runs[1]) << scheme;
    bred.push_back(runs[0]);
  }
  EXPECT_NE(bred[0], bred[1]);
  EXPECT_NE(bred[1], bred[2]);
}

// A test evaluator for the adaptive curriculum: a training trial falls when its level is above
// `limit` (the conditions are then too hard for anyone), survives otherwise.
class LevelEvaluator : public test::PerGenomeEvaluator {
 public:
  explicit LevelEvaluator(int limit) : limit_(limit) {}
  mutable std::vector<int> levels;  // the level of every training task, in order

 protected:
  TrialResult score(const Genes& g) const override { return score(g, TaskSpec{}); }
  TrialResult score(const Genes& g, const TaskSpec& t) const override {
    TrialResult r;
    r.fitness = std::accumulate(g.begin(), g.end(), 0.0);
    if (t.kind == TrialKind::Training) {
      levels.push_back(t.level);
      r.fell = t.level > limit_;
      if (r.fell) r.fitness *= 0.1;
    }
    return r;
  }

 private:
  int limit_;
};

RandomizeConfig adaptive(int steps) {
  RandomizeConfig rz;
  rz.trials = 2;
  rz.start_generation = 3;
  rz.ramp_generations = steps;
  rz.schedule = "adaptive";
  rz.validation_trials = 1;
  rz.validate_top = 1;
  return rz;
}

// The population after each of `generations` generations of a 6-gene run.
std::vector<std::vector<Genes>> populations_of(const GaConfig& ga, const RandomizeConfig& rz, Evaluator& ev,
                                               int generations) {
  GeneticAlgorithm alg(ga, 6, rz);
  std::vector<std::vector<Genes>> pops;
  for (int g = 0; g < generations; ++g) {
    alg.step(ev);
    pops.push_back(alg.state().population);
  }
  return pops;
}

// ga.randomize_selection breeds the children of randomised generations only: the run is the
// same as with "same" until the first randomised generation has been bred from, then differs;
// naming ga.selection's own scheme changes nothing.
TEST(Ga, RandomisedPhaseSelectionStartsWithTheFirstRandomisedParents) {
  const auto populations = [](const std::string& selection) {
    GaConfig ga = small_ga(6);
    ga.randomize_selection = selection;
    ConditionEvaluator ev;
    return populations_of(ga, adaptive(4), ev, 5);  // randomised from generation 3
  };
  const auto same = populations("same"), rank = populations("rank");
  for (int g = 0; g < 3; ++g) EXPECT_EQ(same[std::size_t(g)], rank[std::size_t(g)]) << "generation " << g + 1;
  EXPECT_NE(same[3], rank[3]);  // generation 4: bred from the randomised generation 3
  EXPECT_EQ(same, populations("roulette"));
  // "same" is no scheme of breed's own: passed on by mistake, it is refused, not read as roulette.
  GaConfig ga = small_ga();
  ga.selection = "same";
  Engine e(3);
  const std::vector<Genes> parents = initial_population(ga.population, 4, e);
  EXPECT_THROW(breed(ga, parents, std::vector<double>(parents.size(), 1.0), e), std::logic_error);
}

// ga.randomize_selection_level: the randomised phase's selection breeds only generations that
// run at that curriculum level or higher, ga.selection the rest. A level the run never reaches
// leaves the run as under "same"; level 0 (the default) is every randomised generation; from
// level 3 the run parts from "same" at generation 5, the first bred to run at level 3 (the
// levels climb 1, 2, 3, ... from generation 3).
TEST(Ga, RandomisedPhaseSelectionWaitsForItsCurriculumLevel) {
  const auto populations = [](const std::string& selection, int from_level) {
    GaConfig ga = small_ga(6);
    ga.randomize_selection = selection;
    ga.randomize_selection_level = from_level;
    LevelEvaluator ev(100);  // never falls: the level climbs one step per generation
    return populations_of(ga, adaptive(8), ev, 6);
  };
  const auto same = populations("same", 0), rank = populations("rank", 0);
  EXPECT_EQ(same, populations("rank", 1000));
  EXPECT_EQ(rank, populations("rank", 1));  // generation 4, the first bred from a randomised one, runs at level 2
  const auto from3 = populations("rank", 3);
  EXPECT_EQ(from3[3], same[3]);  // generation 4 runs at level 2: ga.selection
  EXPECT_NE(from3[4], same[4]);  // generation 5 at level 3: rank
}

// Under randomize.schedule = "adaptive" the ranges widen one step per generation while the
// elite survives, narrow when it falls, and never leave 0..ramp_generations: with conditions
// too hard above level 4 the level climbs 1, 2, 3, 4, 5 and then stays between 4 and 5.
TEST(Ga, AdaptiveCurriculumFollowsTheElitesSurvival) {
  GeneticAlgorithm alg(small_ga(), 6, adaptive(8));
  LevelEvaluator ev(4);
  std::vector<int> level;
  for (int g = 0; g < 14; ++g) level.push_back(alg.step(ev).randomize_level);
  EXPECT_EQ(level[0], -1);  // plain generations before start_generation
  EXPECT_EQ(level[1], -1);
  EXPECT_EQ(std::vector<int>(level.begin() + 2, level.begin() + 7), (std::vector<int>{1, 2, 3, 4, 5}));
  for (std::size_t g = 7; g < level.size(); ++g) {
    EXPECT_GE(level[g], 4) << g;
    EXPECT_LE(level[g], 5) << g;
  }
  for (int l : ev.levels) EXPECT_GE(l, 0);  // the level travels with every training task
  const GenerationStats& at5 = alg.state().history[6];
  EXPECT_EQ(at5.elite_survival, 0.0);
  EXPECT_EQ(alg.state().history[5].elite_survival, 1.0);
  // Easy conditions: the level reaches the full ranges and stays there.
  GeneticAlgorithm easy(small_ga(), 6, adaptive(3));
  LevelEvaluator never_falls(100);
  int last = 0;
  for (int g = 0; g < 10; ++g) last = easy.step(never_falls).randomize_level;
  EXPECT_EQ(last, 3);
}

// randomize.advance_speed: a trial that stays up below that speed is no survival for the
// curriculum, so a population that only stands keeps the first step; one fast enough climbs.
TEST(Ga, AdaptiveCurriculumAdvancesOnlyOnTrialsFastEnough) {
  struct Standing : LevelEvaluator {
    double speed;
    explicit Standing(double v) : LevelEvaluator(100), speed(v) {}
    TrialResult score(const Genes& g, const TaskSpec& t) const override {
      TrialResult r = LevelEvaluator::score(g, t);
      r.speed_mps = speed;
      return r;
    }
  };
  for (const double v : {0.3, 0.7}) {
    RandomizeConfig rz = adaptive(3);
    rz.advance_speed = 0.5;
    GeneticAlgorithm alg(small_ga(), 6, rz);
    Standing ev(v);
    int last = 0;
    for (int g = 0; g < 10; ++g) last = alg.step(ev).randomize_level;
    EXPECT_EQ(last, v < 0.5 ? 0 : 3) << v;  // below the speed: no trial counts, and the level retreats
  }
}

// The level is part of the GA state: a run continued from a copy of its state (as a checkpoint
// restores it) trains on the same levels and breeds the same population as one never stopped.
TEST(Ga, AdaptiveCurriculumResumesExactly) {
  LevelEvaluator ev(3);
  GeneticAlgorithm whole(small_ga(), 6, adaptive(6));
  for (int g = 0; g < 12; ++g) whole.step(ev);
  GeneticAlgorithm first(small_ga(), 6, adaptive(6));
  for (int g = 0; g < 7; ++g) first.step(ev);
  GeneticAlgorithm resumed(small_ga(), 6, first.state(), adaptive(6));
  for (int g = 0; g < 5; ++g) resumed.step(ev);
  EXPECT_EQ(resumed.state().population, whole.state().population);
  EXPECT_EQ(resumed.state().randomize_level, whole.state().randomize_level);
  for (std::size_t g = 0; g < 12; ++g)
    EXPECT_EQ(resumed.state().history[g].randomize_level, whole.state().history[g].randomize_level) << g;
}

// ga.restart_after: an attempt whose curriculum has not trained at ga.restart_level within that
// many randomised generations starts again with the next generation: random genes (no elite
// kept), its own plain phase (randomize.start_generation counted from the restart) and the
// first level. With level 1 too hard the curriculum goes 1, 0, 1 and the run restarts after
// generations 5 and 10; one that reaches the level in time never restarts; a run continued
// from a copy of its state after a restart goes on as the one never stopped.
TEST(Ga, AStuckAttemptRestartsFromRandomGenesWithItsOwnPlainPhase) {
  GaConfig ga = small_ga();
  ga.restart_after = 3;
  ga.restart_level = 2;
  GeneticAlgorithm alg(ga, 6, adaptive(6));  // start_generation 3
  LevelEvaluator stuck(0);
  std::vector<int> level, attempt;
  std::vector<std::vector<Genes>> pops;
  for (int g = 0; g < 12; ++g) {
    level.push_back(alg.step(stuck).randomize_level);
    attempt.push_back(alg.state().attempt_start);
    pops.push_back(alg.state().population);
  }
  EXPECT_EQ(level, (std::vector<int>{-1, -1, 1, 0, 1, -1, -1, 1, 0, 1, -1, -1}));
  EXPECT_EQ(attempt, (std::vector<int>{1, 1, 1, 1, 6, 6, 6, 6, 6, 11, 11, 11}));
  for (const Genes& g : pops[5])  // generation 6: new genes, none of generation 5's elites
    EXPECT_EQ(std::count(pops[4].begin(), pops[4].end(), g), 0);
  EXPECT_GT(alg.state().champion.generation, 0);  // the champion outlives the attempts
  const std::string csv = curriculum_csv(alg.state().history, true);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "generation,randomize_level,elite_survival,attempt_start");
  EXPECT_NE(csv.find("\n5,1,0,1\n8,1,0,6\n"), std::string::npos) << csv;

  const auto run = [](GaConfig cfg, int limit) {
    GeneticAlgorithm a(cfg, 6, adaptive(6));
    LevelEvaluator ev(limit);
    for (int g = 0; g < 12; ++g) a.step(ev);
    return a.state();
  };
  GaConfig off = ga;
  off.restart_after = 0;
  const GaState climbs = run(ga, 1);  // level 2 at generation 4: in time
  EXPECT_EQ(climbs.attempt_start, 1);
  EXPECT_EQ(climbs.population, run(off, 1).population);

  GeneticAlgorithm first(ga, 6, adaptive(6));
  for (int g = 0; g < 7; ++g) first.step(stuck);
  ASSERT_EQ(first.state().attempt_start, 6);
  GeneticAlgorithm resumed(ga, 6, first.state(), adaptive(6));
  for (int g = 0; g < 5; ++g) resumed.step(stuck);
  EXPECT_EQ(resumed.state().population, alg.state().population);
  EXPECT_EQ(resumed.state().attempt_start, 11);
  // Continued from the state right at the restart (generation 5 done, 6 not yet bred), and
  // without the validation lookahead: the same run.
  GeneticAlgorithm at_restart(ga, 6, adaptive(6));
  for (int g = 0; g < 5; ++g) at_restart.step(stuck);
  ASSERT_EQ(at_restart.state().attempt_start, 6);
  GeneticAlgorithm from_restart(ga, 6, at_restart.state(), adaptive(6));
  for (int g = 0; g < 7; ++g) from_restart.step(stuck);
  EXPECT_EQ(from_restart.state().population, alg.state().population);
  GaConfig serial = ga;
  serial.overlap_validation = !ga.overlap_validation;
  GeneticAlgorithm other(serial, 6, adaptive(6));
  for (int g = 0; g < 12; ++g) other.step(stuck);
  EXPECT_EQ(other.state().population, alg.state().population);
}

// ga.reflex_gene_start = "configured": a random first generation, the run's or a restart's,
// starts its last genes (the reflex gain genes) at 0.5; the others are the draws they would be
// without it, and later generations breed all genes alike.
TEST(Ga, AStartTailHoldsTheLastGenesOfEveryRandomFirstGeneration) {
  GaConfig ga = small_ga();
  ga.restart_after = 3;
  ga.restart_level = 2;
  ga.mutation_rate = 0.5;
  GeneticAlgorithm plain(ga, 6, adaptive(6)), tailed(ga, 6, adaptive(6));
  tailed.set_start_tail(2, 0.5);
  LevelEvaluator stuck(0);
  bool bred_tail_moved = false;
  for (int g = 0; g < 7; ++g) {
    plain.step(stuck);
    tailed.step(stuck);
    const bool first_of_attempt = g == 0 || g == 5;  // the run's generation 1, the restart's 6
    for (std::size_t i = 0; i < tailed.state().population.size(); ++i) {
      const Genes& t = tailed.state().population[i];
      if (first_of_attempt) {
        EXPECT_EQ(t[4], 0.5) << "generation " << g + 1;
        EXPECT_EQ(t[5], 0.5) << "generation " << g + 1;
        EXPECT_TRUE(std::equal(t.begin(), t.begin() + 4, plain.state().population[i].begin())) << g + 1;
      } else {
        bred_tail_moved = bred_tail_moved || t[4] != 0.5 || t[5] != 0.5;
      }
    }
  }
  ASSERT_EQ(tailed.state().attempt_start, 6);
  EXPECT_TRUE(bred_tail_moved) << "mutation must reach the tail genes";
}

// After a restart the plain phase breeds with ga.selection again: the attempt's own generations
// count, not the run's. Rank and roulette draw alike from the engine, so the two runs differ
// only where rank breeds (generations 4 and 5, from randomised parents) and meet again at the
// restart's random genes (6) and their plain children (7).
TEST(Ga, ARestartedAttemptBreedsItsPlainPhaseWithTheRunsSelection) {
  const auto populations = [](const std::string& selection) {
    GaConfig ga = small_ga();
    ga.restart_after = 3;
    ga.restart_level = 2;
    ga.randomize_selection = selection;
    GeneticAlgorithm alg(ga, 6, adaptive(6));
    LevelEvaluator stuck(0);
    std::vector<std::vector<Genes>> pops;
    for (int g = 0; g < 7; ++g) {
      alg.step(stuck);
      pops.push_back(alg.state().population);
    }
    return pops;
  };
  const auto same = populations("same"), rank = populations("rank");
  EXPECT_NE(rank[3], same[3]);
  EXPECT_EQ(rank[5], same[5]);
  EXPECT_EQ(rank[6], same[6]);
}

// The "generation" schedule sends no level (the workers ramp by the generation, as before) and
// records the ramp's step.
TEST(Ga, GenerationScheduleRampsByTheGenerationCount) {
  RandomizeConfig rz = adaptive(4);
  rz.schedule = "generation";
  GeneticAlgorithm alg(small_ga(), 6, rz);
  LevelEvaluator ev(0);
  std::vector<int> level;
  for (int g = 0; g < 9; ++g) level.push_back(alg.step(ev).randomize_level);
  EXPECT_EQ(level, (std::vector<int>{-1, -1, 1, 2, 3, 4, 4, 4, 4}));
  for (int l : ev.levels) EXPECT_EQ(l, -1);
}

// Validation trials survive or fall by index: even ones fall. Fitness favours high gene sums.
class SurvivalEvaluator : public test::PerGenomeEvaluator {
 protected:
  TrialResult score(const Genes& g) const override { return score(g, TaskSpec{}); }
  TrialResult score(const Genes& g, const TaskSpec& t) const override {
    TrialResult r;
    const double sum = std::accumulate(g.begin(), g.end(), 0.0);
    r.fitness = sum;
    // The fitter half of genomes (sum above 3) falls in every validation trial but the first.
    if (t.kind == TrialKind::Validation) r.fell = sum > 3.0 && t.trial > 0;
    return r;
  }
};

// randomize.champion_survival: a champion must survive that share of its validation trials
// to beat one that does not; fitness decides among equals. Off (0): fitness alone.
// Randomised generations judged on 4 validation trials, every genome judged: the champion's
// gene sum and validation survival after 3 generations.
std::pair<double, double> champion_after_three(RandomizeConfig rz, Evaluator& ev) {
  rz.trials = 1;
  rz.validation_trials = 4;
  rz.validate_top = 20;
  GeneticAlgorithm alg(small_ga(2), 6, rz);
  for (int g = 0; g < 3; ++g) alg.step(ev);
  const Champion& c = alg.state().champion;
  return {std::accumulate(c.genes.begin(), c.genes.end(), 0.0), c.survival};
}

TEST(Ga, ChampionSurvivalGateCrownsTheSurvivor) {
  for (double gate : {0.0, 0.75}) {
    RandomizeConfig rz;
    rz.champion_survival = gate;
    SurvivalEvaluator ev;
    const auto [sum, survival] = champion_after_three(rz, ev);
    if (gate > 0) {
      EXPECT_LE(sum, 3.0);
      EXPECT_EQ(survival, 1.0);
    } else {
      EXPECT_GT(sum, 3.0);
      EXPECT_EQ(survival, 0.25);
    }
  }
}

// A walker that falls: the fitter half (gene sum above 3) walks its plain validation trial by
// the project's criterion and falls in the others; the rest stand through every trial.
class WalkOrSurviveEvaluator : public SurvivalEvaluator {
 protected:
  using SurvivalEvaluator::score;
  TrialResult score(const Genes& g, const TaskSpec& t) const override {
    TrialResult r = SurvivalEvaluator::score(g, t);
    const bool walker = std::accumulate(g.begin(), g.end(), 0.0) > 3.0;
    r.gait.gait_class = walker ? "walk" : "stand";
    r.gait.steps_left = r.gait.steps_right = walker ? 8 : 0;
    r.speed_mps = walker ? 1.0 : 0.0;
    return r;
  }
};

// randomize.champion_order: with both gates, "walk_first" crowns the walker that falls,
// "survival_first" the genome that survives; the order is refused without both gates.
TEST(Ga, ChampionOrderSaysWhichGateRanksFirst) {
  for (const std::string order : {"walk_first", "survival_first"}) {
    RandomizeConfig rz;
    rz.champion_must_walk = true;
    rz.champion_survival = 0.75;
    rz.champion_order = order;
    WalkOrSurviveEvaluator ev;
    const auto [sum, survival] = champion_after_three(rz, ev);
    if (order == "walk_first") {
      EXPECT_GT(sum, 3.0) << order;
      EXPECT_EQ(survival, 0.25) << order;
    } else {
      EXPECT_LE(sum, 3.0) << order;
      EXPECT_EQ(survival, 1.0) << order;
    }
  }
  Config cfg;
  cfg.randomize.champion_order = "survival_first";
  try {
    validate(cfg);
    ADD_FAILURE() << "survival_first without the gates was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("randomize.champion_order"), std::string::npos) << e.what();
  }
}

TEST(Ga, EngineStateRoundTrips) {
  Engine e(99);
  for (int i = 0; i < 1000; ++i) e();
  Engine f;
  set_engine_state(f, engine_state(e));
  EXPECT_EQ(e, f);
  EXPECT_EQ(e(), f());
  EXPECT_THROW(set_engine_state(f, "garbage"), std::exception);
}

TEST(Ga, PopulationStats) {
  std::vector<TrialResult> r(4);
  const double fit[] = {1.0, 4.0, 4.0, 3.0};
  for (int i = 0; i < 4; ++i) {
    r[i].fitness = fit[i];
    r[i].distance_m = fit[i] * 2;
    r[i].speed_mps = fit[i] / 10;
    r[i].fell = i % 2 == 0;
    r[i].diverged = i == 3;
  }
  const GenerationStats s = population_stats(r);
  EXPECT_EQ(s.best_index, 1);
  EXPECT_EQ(s.best_fitness, 4.0);
  EXPECT_EQ(s.best_distance_m, 8.0);
  EXPECT_DOUBLE_EQ(s.mean_fitness, 3.0);
  EXPECT_DOUBLE_EQ(s.std_fitness, std::sqrt(1.5));
  EXPECT_DOUBLE_EQ(s.fell_fraction, 0.5);
  EXPECT_EQ(s.diverged, 1);
}

// The synthetic task of `bench --scheduler` (docs/SCALING.md): a genome's time follows from
// its genes, and no task outlasts its trial's horizon (trial.duration, drawn per trial in
// randomised generations) over the median fall: a long-lived genome takes its horizon.
TEST(SyntheticTrial, ATaskEndsAtItsTrialsHorizon) {
  Config cfg;
  cfg.randomize.trials = 4;
  cfg.randomize.duration_min = 10.0;
  cfg.randomize.duration_max = 30.0;
  const TrialFunction trial = synthetic_trial(0.0, 1.0);
  const std::vector<double> tall(64, 1.0), median(64, 0.5), short_lived(64, 0.0);
  std::set<double> horizons;
  for (int t = 0; t < 4; ++t) {
    const TaskSpec task{TrialKind::Training, 1, t, -1};
    const double horizon_s = task_config(cfg, task).trial.duration;
    EXPECT_GE(horizon_s, 10.0);
    EXPECT_LE(horizon_s, 30.0);
    horizons.insert(horizon_s);
    EXPECT_DOUBLE_EQ(trial(cfg, task, tall).time_s, horizon_s) << "a genome that never falls";
    EXPECT_TRUE(trial(cfg, task, short_lived).fell);
    EXPECT_DOUBLE_EQ(trial(cfg, task, short_lived).time_s, kSyntheticMedianFallS / 20.0);
    EXPECT_DOUBLE_EQ(trial(cfg, task, median).time_s, kSyntheticMedianFallS) << "z = 0: the median";
  }
  EXPECT_EQ(horizons.size(), 4u) << "the horizons are drawn per trial";
  const TaskSpec plain{};
  cfg.randomize.trials = 0;
  EXPECT_DOUBLE_EQ(trial(cfg, plain, tall).time_s, cfg.trial.duration);
}

}  // namespace
}  // namespace gaitevo
