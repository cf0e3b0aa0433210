#include "ga.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include "errors.hpp"

namespace gaitevo {
namespace {

// Each draw builds a fresh distribution, so the engine's state alone defines the stream
// (no distribution carries a cached value across a checkpoint).
double uniform01(Engine& e) { return boost::random::uniform_real_distribution<double>(0.0, 1.0)(e); }

double standard_normal(Engine& e) { return boost::random::normal_distribution<double>(0.0, 1.0)(e); }

double rank_key(double f) { return std::isfinite(f) ? f : -std::numeric_limits<double>::infinity(); }

// Simulated seconds of these trials, summed in task order (the same bits on any rank count).
double simulated_seconds(std::span<const TrialResult> trials) {
  double s = 0.0;
  for (const TrialResult& t : trials) s += t.time_s;
  return s;
}

}  // namespace

std::string engine_state(const Engine& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

void set_engine_state(Engine& e, const std::string& state) {
  std::istringstream is(state);
  is >> e;  // Boost's extractor may set failbit at the end of the text even when it succeeded
  if (engine_state(e) != state) throw DataError("random engine state does not parse");
}

Bounds parse_bounds(const std::string& name) {
  if (name == "clamp") return Bounds::Clamp;
  if (name == "reflect") return Bounds::Reflect;
  throw ConfigError("ga.mutation_bounds must be \"clamp\" or \"reflect\", while \"" + name +
                    "\" was given");
}

std::vector<int> rank_order(std::span<const double> fitness) {
  std::vector<int> order(fitness.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return rank_key(fitness[a]) > rank_key(fitness[b]); });
  return order;
}

std::vector<double> linear_scaling(std::span<const double> fitness, double c) {
  const std::size_t n = fitness.size();
  std::vector<double> w(n, 1.0);
  if (n == 0) return w;
  // Non-finite values count as the lowest finite one (or 0 when none is finite).
  double lowest = std::numeric_limits<double>::infinity();
  for (double f : fitness) {
    if (std::isfinite(f)) lowest = std::min(lowest, f);
  }
  if (!std::isfinite(lowest)) return w;
  std::vector<double> f(n);
  for (std::size_t i = 0; i < n; ++i) f[i] = std::isfinite(fitness[i]) ? fitness[i] : lowest;
  // Shift negative fitness so that the minimum is 0.
  if (lowest < 0.0) {
    for (double& x : f) x -= lowest;
  }
  const double fmin = *std::min_element(f.begin(), f.end());
  const double fmax = *std::max_element(f.begin(), f.end());
  double sum = 0.0;
  for (double x : f) sum += x;
  const double favg = sum / static_cast<double>(n);
  // Degenerate: all equal, a zero mean, or c <= 1 (no selection pressure asked for).
  const double tol = 1e-12 * std::max(1.0, std::fabs(fmax));
  if (!(c > 1.0) || !(favg > 0.0) || fmax - favg <= tol) return w;
  double a = 0.0;
  double b = 0.0;
  if (fmin > (c * favg - fmax) / (c - 1.0)) {
    const double delta = fmax - favg;  // normal case: max(w) = c mean(f)
    a = (c - 1.0) * favg / delta;
    b = favg * (fmax - c * favg) / delta;
  } else {
    const double delta = favg - fmin;  // would go negative: min(w) = 0
    a = favg / delta;
    b = -fmin * favg / delta;
  }
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    w[i] = std::max(0.0, a * f[i] + b);
    total += w[i];
  }
  if (!(total > 0.0) || !std::isfinite(total)) std::fill(w.begin(), w.end(), 1.0);
  return w;
}

int roulette_pick(std::span<const double> weights, Engine& engine) {
  if (weights.empty()) throw std::logic_error("roulette_pick: no weights");
  double total = 0.0;
  for (double w : weights) total += w;
  const double r = uniform01(engine) * total;
  double cum = 0.0;
  int last_positive = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (weights[i] <= 0.0) continue;
    cum += weights[i];
    last_positive = static_cast<int>(i);
    if (r < cum) return last_positive;
  }
  return last_positive;  // r == total after rounding
}

std::vector<double> rank_weights(std::span<const double> fitness) {
  const std::size_t n = fitness.size();
  std::vector<double> w(n, 1.0);
  if (n < 2) return w;
  const std::vector<int> order = rank_order(fitness);
  for (std::size_t r = 0; r < n; ++r) w[std::size_t(order[r])] = 2.0 * double(n - 1 - r) / double(n - 1);
  return w;
}

int tournament_pick(std::span<const double> fitness, int size, Engine& engine) {
  if (fitness.empty()) throw std::logic_error("tournament_pick: no genomes");
  boost::random::uniform_int_distribution<int> pick(0, static_cast<int>(fitness.size()) - 1);
  int best = pick(engine);
  for (int k = 1; k < size; ++k) {
    const int i = pick(engine);
    const double fi = rank_key(fitness[std::size_t(i)]), fb = rank_key(fitness[std::size_t(best)]);
    if (fi > fb || (fi == fb && i < best)) best = i;
  }
  return best;
}

bool budget_spent(const GaConfig& ga, double simulated_s) {
  return ga.max_simulated_s > 0.0 && simulated_s >= ga.max_simulated_s;
}

int elite_count(const GaConfig& ga) {
  const int e = static_cast<int>(std::floor(ga.elitism * ga.population + 1e-9));
  return std::clamp(e, 0, ga.population);
}

Genes crossover(const Genes& a, const Genes& b, int cut) {
  if (a.size() != b.size()) throw std::logic_error("crossover: parents of different length");
  if (cut < 0 || static_cast<std::size_t>(cut) > a.size()) throw std::logic_error("crossover: bad cut");
  Genes child(a.begin(), a.begin() + cut);
  child.insert(child.end(), b.begin() + cut, b.end());
  return child;
}

int crossover_point(int gene_count, Engine& engine) {
  if (gene_count < 2) return gene_count;
  return boost::random::uniform_int_distribution<int>(1, gene_count - 1)(engine);
}

double bound_gene(double x, Bounds bounds) {
  if (std::isnan(x)) return 0.5;
  if (bounds == Bounds::Clamp) return std::clamp(x, 0.0, 1.0);
  if (!std::isfinite(x)) return x > 0 ? 1.0 : 0.0;
  double y = std::fmod(std::fabs(x), 2.0);  // reflection has period 2
  if (y > 1.0) y = 2.0 - y;
  return y;
}

int mutate(Genes& genes, double rate, double sigma, Bounds bounds, Engine& engine) {
  int changed = 0;
  for (double& g : genes) {
    if (uniform01(engine) < rate) {
      const double before = g;
      g = bound_gene(g + sigma * standard_normal(engine), bounds);
      if (g != before) ++changed;
    }
  }
  return changed;
}

Offspring breed(const GaConfig& ga, const std::vector<Genes>& parents,
                std::span<const double> fitness, Engine& engine) {
  const int n = static_cast<int>(parents.size());
  if (static_cast<int>(fitness.size()) != n) throw std::logic_error("breed: fitness count");
  const Bounds bounds = parse_bounds(ga.mutation_bounds);
  const int elites = std::min(elite_count(ga), n);
  Offspring out;
  out.genomes.reserve(static_cast<std::size_t>(ga.population));
  // 1 - Elitism: the best pass unchanged, in rank order.
  const std::vector<int> order = rank_order(fitness);
  for (int k = 0; k < elites; ++k) {
    out.genomes.push_back(parents[order[k]]);
    out.elite_parent.push_back(order[k]);
    out.parent.push_back(order[k]);
  }
  // 2 - Scaling of the parents' fitness for selection.
  if (ga.selection != "roulette" && ga.selection != "rank" && ga.selection != "tournament")
    throw std::logic_error("breed: no selection scheme \"" + ga.selection + "\"");
  const bool tournament = ga.selection == "tournament";
  const std::vector<double> w = ga.selection == "rank" ? rank_weights(fitness)
                                : tournament          ? std::vector<double>{}
                                                      : linear_scaling(fitness, ga.scaling_c);
  auto select = [&] { return tournament ? tournament_pick(fitness, ga.tournament_size, engine) : roulette_pick(w, engine); };
  for (int child = elites; child < ga.population; ++child) {
    // 3 - Selection.
    const int a = select();
    // 4 - Crossover, else a copy of the first parent.
    Genes genes;
    if (uniform01(engine) < ga.crossover_rate) {
      const int b = select();
      const int cut = crossover_point(static_cast<int>(parents[a].size()), engine);
      genes = crossover(parents[a], parents[b], cut);
    } else {
      genes = parents[a];
    }
    // 5 - Mutation.
    mutate(genes, ga.mutation_rate, ga.mutation_sigma, bounds, engine);
    out.genomes.push_back(std::move(genes));
    out.parent.push_back(a);
  }
  return out;
}

std::vector<Genes> initial_population(int population, int gene_count, Engine& engine) {
  std::vector<Genes> pop(static_cast<std::size_t>(population));
  for (Genes& g : pop) {
    g.resize(static_cast<std::size_t>(gene_count));
    for (double& x : g) x = uniform01(engine);
  }
  return pop;
}

std::vector<Genes> initial_population_from(const Genes& ancestor, const GaConfig& ga, Engine& engine) {
  const Bounds bounds = parse_bounds(ga.mutation_bounds);
  std::vector<Genes> pop(static_cast<std::size_t>(ga.population), ancestor);
  for (std::size_t i = 1; i < pop.size(); ++i) mutate(pop[i], ga.mutation_rate, ga.mutation_sigma, bounds, engine);
  return pop;
}

GenerationStats population_stats(const std::vector<TrialResult>& results) {
  GenerationStats s;
  const std::size_t n = results.size();
  if (n == 0) return s;
  std::vector<double> f(n);
  for (std::size_t i = 0; i < n; ++i) f[i] = results[i].fitness;
  const int best = rank_order(f)[0];
  double sum = 0.0;
  double dist = 0.0;
  int fell = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sum += f[i];
    dist += results[i].distance_m;
    if (results[i].fell) ++fell;
    if (results[i].diverged) ++s.diverged;
  }
  s.mean_fitness = sum / static_cast<double>(n);
  double sq = 0.0;
  for (double x : f) sq += (x - s.mean_fitness) * (x - s.mean_fitness);
  s.std_fitness = std::sqrt(sq / static_cast<double>(n));
  s.best_index = best;
  s.best_fitness = f[best];
  s.best_distance_m = results[best].distance_m;
  s.best_speed_mps = results[best].speed_mps;
  s.best_gait = results[best].gait.gait_class;
  s.mean_distance_m = dist / static_cast<double>(n);
  s.fell_fraction = static_cast<double>(fell) / static_cast<double>(n);
  return s;
}

GeneticAlgorithm::GeneticAlgorithm(const GaConfig& ga, int gene_count, const RandomizeConfig& randomize)
    : ga_(ga), rz_(randomize), gene_count_(gene_count) {
  Engine e(ga.seed);
  state_.engine = engine_state(e);
}

GeneticAlgorithm::GeneticAlgorithm(const GaConfig& ga, int gene_count, GaState state,
                                   const RandomizeConfig& randomize)
    : ga_(ga), rz_(randomize), gene_count_(gene_count), state_(std::move(state)) {
  if (state_.generation > 0 && static_cast<int>(state_.population.size()) != ga_.population) {
    throw DataError("saved population holds " + std::to_string(state_.population.size()) +
                    " genomes, the configuration asks for " + std::to_string(ga_.population));
  }
}

GaConfig GeneticAlgorithm::breeding_config(int parents_gen, int bred_level, int attempt_start) const {
  GaConfig ga = ga_;
  if (ga.randomize_selection != "same" && randomised_generation(rz_, attempt_generation(parents_gen, attempt_start)) &&
      bred_level >= ga.randomize_selection_level)
    ga.selection = ga.randomize_selection;
  return ga;
}

GeneticAlgorithm::Bred GeneticAlgorithm::breed_next(int gen, const std::vector<Genes>& population,
                                                    const std::vector<TrialResult>& results,
                                                    const std::string& engine_text, int randomize_level,
                                                    int attempt_start) const {
  Engine engine;
  set_engine_state(engine, engine_text);
  Bred b;
  b.gen = gen + 1;
  std::vector<double> expected_s;  // each genome's parent's trial time: a guess of its own
  int first_new = 0;
  const int in_attempt = attempt_generation(b.gen, attempt_start);
  const bool randomised = randomised_generation(rz_, in_attempt);
  const int level = randomised ? level_of(in_attempt, randomize_level) : -1;
  if (in_attempt == 1) {  // the run's first generation, or a restart's (ga.restart_after): nothing kept
    if (gen == 0 && ancestor_) {
      b.pop = initial_population_from(*ancestor_, ga_, engine);
    } else {
      b.pop = initial_population(ga_.population, gene_count_, engine);
      for (Genes& g : b.pop) std::fill(g.end() - tail_count_, g.end(), tail_value_);
    }
  } else {
    std::vector<double> fitness(results.size());
    for (std::size_t i = 0; i < fitness.size(); ++i) fitness[i] = results[i].fitness;
    Offspring off = breed(breeding_config(gen, level, attempt_start), population, fitness, engine);
    b.pop = std::move(off.genomes);
    for (int p : off.parent) expected_s.push_back(results[std::size_t(p)].time_s);
    first_new = static_cast<int>(off.elite_parent.size());
    // Elites keep their results: trials are deterministic.
    for (int p : off.elite_parent) b.kept.push_back(results[std::size_t(p)]);
  }
  b.engine = engine_state(engine);
  const auto guess = [&](int g) { return std::size_t(g) < expected_s.size() ? expected_s[std::size_t(g)] : 0.0; };
  if (randomised) {
    // Every genome on this generation's draws, elites included.
    b.level = level;
    const int spec_level = rz_.schedule == "adaptive" ? b.level : -1;
    for (int g = 0; g < static_cast<int>(b.pop.size()); ++g)
      for (int t = 0; t < rz_.trials; ++t) b.tasks.push_back({g, {TrialKind::Training, b.gen, t, spec_level}, guess(g)});
  } else {
    for (int g = first_new; g < static_cast<int>(b.pop.size()); ++g) b.tasks.push_back({g, TaskSpec{}, guess(g)});
  }
  return b;
}

GeneticAlgorithm::Evaluated GeneticAlgorithm::evaluated(Bred bred, std::span<const TrialResult> task_results) const {
  if (task_results.size() != bred.tasks.size()) throw std::logic_error("evaluator returned a wrong result count");
  Evaluated e;
  e.gen = bred.gen;
  e.level = bred.level;
  e.engine = std::move(bred.engine);
  e.evaluations = static_cast<int>(bred.tasks.size());
  e.simulated_s = simulated_seconds(task_results);
  if (bred.level >= 0) {
    Judged trained = aggregate(task_results, bred.pop.size(), rz_.trials, rz_.advance_speed);
    e.results = std::move(trained.results);
    e.survival = std::move(trained.survival);
  } else {
    e.results = std::move(bred.kept);
    e.results.insert(e.results.end(), task_results.begin(), task_results.end());
  }
  e.pop = std::move(bred.pop);
  return e;
}

std::vector<Task> GeneticAlgorithm::validation_tasks(const std::vector<int>& candidates, double expected_s) const {
  std::vector<Task> tasks;
  for (int c : candidates)
    for (int t = 0; t < rz_.validation_trials; ++t)
      tasks.push_back({c, {TrialKind::Validation, 0, t}, t == 0 && rz_.plain_validation_s > 0 ? rz_.plain_validation_s : expected_s});
  return tasks;
}

// `count` genomes' `k` trials each, in task order, aggregated per genome in trial-index order.
GeneticAlgorithm::Judged GeneticAlgorithm::aggregate(std::span<const TrialResult> trials, std::size_t count,
                                                     int k, double min_speed_mps) const {
  if (trials.size() != count * std::size_t(k)) throw std::logic_error("evaluator returned a wrong result count");
  Judged out;
  for (std::size_t g = 0; g < count; ++g) {
    const auto mine = trials.subspan(g * std::size_t(k), std::size_t(k));
    out.results.push_back(aggregate_result(mine, rz_));
    out.survival.push_back(double(survivors(mine, min_speed_mps)) / double(k));
  }
  return out;
}

int GeneticAlgorithm::level_of(int gen, int randomize_level) const {
  if (rz_.schedule == "adaptive") return randomize_level;
  return std::clamp(gen - rz_.start_generation + 1, 0, std::max(rz_.ramp_generations, 0));
}

bool GeneticAlgorithm::restart_due(const GenerationStats& s, int attempt_start) const {
  if (!restarts_on(ga_, rz_) || s.randomize_level < 0) return false;
  int randomised = 1, peak = s.randomize_level;
  for (const GenerationStats& h : state_.history) {
    if (h.generation < attempt_start || h.randomize_level < 0) continue;
    ++randomised;
    peak = std::max(peak, h.randomize_level);
  }
  return randomised >= ga_.restart_after && peak < ga_.restart_level;
}

int GeneticAlgorithm::next_level(int level, double elite_survival) const {
  if (rz_.schedule != "adaptive") return state_.randomize_level;
  if (rz_.ramp_generations <= 0) return level;  // full ranges from the start: nothing to adapt
  if (elite_survival >= rz_.advance_survival) return std::min(level + 1, rz_.ramp_generations);
  if (elite_survival < rz_.retreat_survival) return std::max(level - 1, 0);
  return level;
}

bool GeneticAlgorithm::better_champion(const TrialResult& a, double survival_a, const TrialResult& b,
                                       double survival_b) const {
  // Each gate: a over b (true), b over a (false), or no preference (nullopt).
  std::optional<bool> walk, survive;
  if (rz_.champion_must_walk && walks(a) != walks(b)) walk = walks(a);
  if (rz_.champion_survival > 0.0) {
    const bool sa = survival_a >= rz_.champion_survival, sb = survival_b >= rz_.champion_survival;
    if (sa != sb) survive = sa;
  }
  const bool survival_first = rz_.champion_order == "survival_first";
  if (const std::optional<bool> first = survival_first ? survive : walk) return *first;
  if (const std::optional<bool> second = survival_first ? walk : survive) return *second;
  return a.fitness > b.fitness;
}

const GenerationStats& GeneticAlgorithm::step(Evaluator& evaluator) {
  // 1 - This generation, bred and evaluated: by the last step's batch (ga.overlap_validation),
  // or now.
  std::optional<Evaluated> ahead = std::move(lookahead_);
  lookahead_.reset();
  Evaluated cur;
  if (ahead && ahead->gen == state_.generation + 1) {
    cur = std::move(*ahead);
  } else {
    Bred b = breed_next(state_.generation, state_.population, state_.results, state_.engine, state_.randomize_level,
                        state_.attempt_start);
    const std::vector<TrialResult> r = evaluator.run(b.pop, b.tasks);
    cur = evaluated(std::move(b), r);
  }
  const std::vector<TrialResult>& results = cur.results;

  GenerationStats s = population_stats(results);
  s.generation = cur.gen;
  s.attempt_start = state_.attempt_start;
  int evaluations = cur.evaluations;
  double simulated_s = cur.simulated_s;
  int next = state_.randomize_level;
  std::vector<double> fitness(results.size());
  for (std::size_t i = 0; i < fitness.size(); ++i) fitness[i] = results[i].fitness;
  const std::vector<int> order = rank_order(fitness);
  if (cur.level >= 0) {
    const std::size_t elites = std::clamp<std::size_t>(std::size_t(elite_count(ga_)), 1, order.size());
    double sum = 0.0;
    for (std::size_t k = 0; k < elites; ++k) sum += cur.survival[std::size_t(order[k])];
    s.randomize_level = cur.level;
    s.elite_survival = sum / double(elites);
    next = next_level(cur.level, s.elite_survival);
  }
  // ga.restart_after: an attempt stuck below ga.restart_level starts again with the next
  // generation, from random genes and the curriculum's first level.
  int attempt = state_.attempt_start;
  if (restart_due(s, attempt)) {
    attempt = cur.gen + 1;
    next = GaState{}.randomize_level;
  }
  // 2 - The champion: the best so far by its result, or in randomised runs by the validation
  // set (the generation's best few by training fitness are judged on it). The validation batch
  // also evaluates the next generation when ga.overlap_validation allows: breeding does not
  // depend on the validation, and results are stored by task, so no bit changes.
  Champion champion = state_.champion;
  std::optional<TrialResult> best_judged;
  std::vector<int> candidates{s.best_index};
  Judged judged{{results[std::size_t(s.best_index)]}, {-1.0}};
  std::optional<Evaluated> following;
  if (rz_.trials > 0) {
    candidates.assign(order.begin(), order.begin() + std::min<std::size_t>(order.size(), std::size_t(rz_.validate_top)));
    // Validation trials run the full horizon (the longest a trial can be): dispatched first,
    // they do not hold the barrier.
    std::vector<Task> tasks = validation_tasks(candidates, std::max(rz_.duration_max, rz_.duration_min));
    const std::size_t n_validation = tasks.size();
    std::vector<Genes> genomes = cur.pop;
    std::optional<Bred> bred;
    // The next generation is not bred ahead when this one may spend the budget (ga.max_simulated_s):
    // its validation trials counted at their full horizon, the hold (fitness.hold_s) aside.
    const double validation_bound = double(n_validation) * std::max({rz_.duration_max, rz_.duration_min, rz_.plain_validation_s});
    if (ga_.overlap_validation && cur.gen < ga_.generations &&
        !budget_spent(ga_, state_.simulated_s_total + simulated_s + validation_bound)) {
      bred = breed_next(cur.gen, cur.pop, results, cur.engine, next, attempt);
      const int offset = static_cast<int>(genomes.size());
      genomes.insert(genomes.end(), bred->pop.begin(), bred->pop.end());
      for (Task t : bred->tasks) {
        t.genome += offset;
        tasks.push_back(t);
      }
    }
    const std::vector<TrialResult> all = evaluator.run(genomes, tasks);
    if (all.size() != tasks.size()) throw std::logic_error("evaluator returned a wrong result count");
    judged = aggregate(std::span(all).first(n_validation), candidates.size(), rz_.validation_trials);
    if (bred) following = evaluated(std::move(*bred), std::span(all).subspan(n_validation));
    evaluations += static_cast<int>(n_validation);
    simulated_s += simulated_seconds(std::span(all).first(n_validation));
    best_judged = judged.results.front();
  }
  // Walking (randomize.champion_must_walk) and survival (champion_survival), in
  // champion_order, then fitness.
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    if (champion.generation == 0 ||
        better_champion(judged.results[c], judged.survival[c], champion.result, champion.survival)) {
      champion.genes = cur.pop[std::size_t(candidates[c])];
      champion.result = judged.results[c];
      champion.survival = judged.survival[c];
      champion.generation = s.generation;
      champion.index = candidates[c];
    }
  }
  s.evaluations = evaluations;
  s.evaluations_total = state_.evaluations_total + s.evaluations;
  s.champion_fitness = champion.result.fitness;
  s.champion_generation = champion.generation;

  // 3 - Commit: nothing above changed the state, so an exception leaves it as it was.
  state_.generation = s.generation;
  state_.population = std::move(cur.pop);
  state_.results = std::move(cur.results);
  state_.engine = std::move(cur.engine);
  state_.champion = std::move(champion);
  state_.evaluations_total = s.evaluations_total;
  state_.simulated_s_total += simulated_s;
  state_.randomize_level = next;
  state_.attempt_start = attempt;
  state_.best_judged = std::move(best_judged);
  state_.history.push_back(std::move(s));
  lookahead_ = std::move(following);
  return state_.history.back();
}

}  // namespace gaitevo
