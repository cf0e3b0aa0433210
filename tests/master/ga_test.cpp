// Properties of the GA (src/master/ga.hpp), with in-process test evaluators; no MPI.
#include "ga.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include <gtest/gtest.h>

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
  const GaConfig ga = small_ga(5);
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

}  // namespace
}  // namespace gaitevo
