#pragma once
// The genetic algorithm of section 3.4.1 and Table 2: generational, elitism, roulette
// selection on linearly scaled fitness, single-point crossover, per-gene Gaussian mutation.
// Every random draw comes from one boost::random::mt19937_64 owned by the GA state, through
// Boost.Random distributions (their output is fixed by the library, unlike std::'s).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <boost/random/mersenne_twister.hpp>

#include "config.hpp"
#include "evaluator.hpp"
#include "genome.hpp"
#include "trial.hpp"

namespace gaitevo {

using Engine = boost::random::mt19937_64;

// The engine's full state as text (operator<<), and back; used by checkpoints.
std::string engine_state(const Engine& e);
void set_engine_state(Engine& e, const std::string& state);

enum class Bounds { Clamp, Reflect };
Bounds parse_bounds(const std::string& name);  // "clamp" / "reflect"; throws ConfigError

// 1 - Ranking: genome indices, best fitness first; equal fitness by lower index.
std::vector<int> rank_order(std::span<const double> fitness);

// 2 - Linear fitness scaling (Goldberg 1989), the paper's "linear fitness function":
// w_i = a f_i + b with mean(w) = mean(f) and max(w) = c * mean(f), so that the best genome
// expects c offspring whatever the spread of raw fitness. When that line would give the
// worst genome a negative weight, the line through (min f, 0) and (mean f, mean f) is used
// instead (min(w) = 0, mean kept). Fitness below 0 is first shifted so its minimum is 0.
// When every fitness is equal (or the mean is 0) every weight is 1: uniform selection.
// Non-finite fitness counts as the lowest. Returns weights >= 0 with a positive sum.
std::vector<double> linear_scaling(std::span<const double> fitness, double c);

// 3 - Roulette wheel: index i with probability weights[i] / sum(weights). One uniform draw.
int roulette_pick(std::span<const double> weights, Engine& engine);

// 2' - Linear rank weights (ga.selection = "rank"): the best 2, the worst 0, mean 1, whatever
// the fitness values (a population that has collapsed keeps its selection pressure).
std::vector<double> rank_weights(std::span<const double> fitness);
// 3' - Tournament (ga.selection = "tournament"): `size` indices drawn uniformly (with
// replacement); the fittest wins, the lower index among equals. `size` draws.
int tournament_pick(std::span<const double> fitness, int size, Engine& engine);

// Number of elites: floor(elitism * population), at most population.
int elite_count(const GaConfig& ga);

// Whether a run that has simulated this many seconds has spent ga.max_simulated_s (never when 0).
bool budget_spent(const GaConfig& ga, double simulated_s);

// 4 - Single-point crossover: child = a[0, cut) + b[cut, n). cut in [1, n-1].
Genes crossover(const Genes& a, const Genes& b, int cut);
// A crossover point uniform in [1, n-1] (n >= 2).
int crossover_point(int gene_count, Engine& engine);

// 5 - Mutation: each gene with probability `rate` gets N(0, sigma) added, then is put back
// into [0,1] by clamping (to 0 or 1) or reflecting (x < 0 -> -x, x > 1 -> 2 - x, repeated).
// Returns how many genes changed.
int mutate(Genes& genes, double rate, double sigma, Bounds bounds, Engine& engine);
double bound_gene(double x, Bounds bounds);

// The next generation, before evaluation: indices [0, elites) are the elites (copies of the
// best parents, in rank order); the rest are children.
struct Offspring {
  std::vector<Genes> genomes;
  std::vector<int> elite_parent;  // parent index of each elite; size elites
  std::vector<int> parent;        // of every genome: its (first) parent's index
};
Offspring breed(const GaConfig& ga, const std::vector<Genes>& parents,
                std::span<const double> fitness, Engine& engine);

// Uniform random genes in [0,1] for a whole population, drawn from the engine.
std::vector<Genes> initial_population(int population, int gene_count, Engine& engine);
// A population descended from one genome (`evolve --init-genome`): the ancestor itself, then
// ga.population - 1 copies mutated as offspring are (ga.mutation_rate, mutation_sigma,
// mutation_bounds), drawn from the engine.
std::vector<Genes> initial_population_from(const Genes& ancestor, const GaConfig& ga, Engine& engine);

// One row of stats.csv: statistics of one evaluated generation, in genome-index order.
struct GenerationStats {
  int generation = 0;            // 1-based
  double best_fitness = 0.0;     // of the best genome (lowest index among equals)
  double mean_fitness = 0.0;
  double std_fitness = 0.0;      // population standard deviation (divides by N)
  double best_distance_m = 0.0;  // of the best genome
  double best_speed_mps = 0.0;   // of the best genome
  int evaluations = 0;           // trials run for this generation (elites are not re-run, but
                                 // in randomised generations; validation trials included)
  double fell_fraction = 0.0;    // share of the population that fell
  int diverged = 0;              // genomes whose trial diverged
  long long evaluations_total = 0;  // trials run so far in the whole run
  int best_index = 0;            // genome index of the best in this generation
  double mean_distance_m = 0.0;
  double champion_fitness = 0.0; // best fitness of any generation so far
  int champion_generation = 0;   // generation the champion was found in
  std::string best_gait = "none";  // gait class of the best genome
  // Randomised generations (not in stats.csv; curriculum.csv): the level its training trials
  // ran at (range_scale = level / randomize.ramp_generations) and the share of the elite's
  // trials (the best elite_count genomes by fitness) that neither fell nor diverged. -1: plain.
  int randomize_level = -1;
  double elite_survival = -1.0;
  int attempt_start = 1;         // ga.restart_after: the first generation of its attempt
};

// The best genome of the run so far: first to reach the highest fitness.
struct Champion {
  Genes genes;
  TrialResult result;
  int generation = 0;  // 0: none yet
  int index = 0;       // genome index within its generation
  double survival = -1.0;  // share of its validation trials survived (-1: not judged on them)
};

// Everything the GA carries from one generation to the next; a checkpoint stores it.
struct GaState {
  int generation = 0;                 // generations evaluated so far (0: none)
  std::vector<Genes> population;      // of generation `generation`
  std::vector<TrialResult> results;   // results[i] belongs to population[i]
  std::string engine;                 // engine_state() after breeding `population`
  std::vector<GenerationStats> history;  // one entry per generation, 1..generation
  Champion champion;
  long long evaluations_total = 0;
  double simulated_s_total = 0.0;     // s: simulated time of every trial run so far, summed in
                                      // task order (ga.max_simulated_s; checkpoint format 5)
  int randomize_level = 1;            // randomize.schedule = "adaptive": the level of the next
                                      // randomised generation
  int attempt_start = 1;              // ga.restart_after: the generation the current attempt began
                                      // with (random genes, then its own plain phase); 1 without restarts
  // Not checkpointed: how the last generation's best genome was judged, when that differs
  // from its result (randomised runs: its validation result). For its hall-of-fame file.
  std::optional<TrialResult> best_judged;
};

class GeneticAlgorithm {
 public:
  // A fresh run: engine seeded with cfg.ga.seed, no generation evaluated. With
  // randomize.trials > 0 every genome runs that many randomised trials (conditions.hpp) and
  // the champion is judged on the validation set.
  GeneticAlgorithm(const GaConfig& ga, int gene_count, const RandomizeConfig& randomize = {});
  // Continues from a saved state.
  GeneticAlgorithm(const GaConfig& ga, int gene_count, GaState state, const RandomizeConfig& randomize = {});

  // Breeds the next generation (the random initial one first), has the evaluator run every
  // genome but the elites (in randomised generations every genome, elites included, on the
  // generation's draws), and updates statistics and champion. When the evaluator throws
  // (EvaluationInterrupted included) the state is left as it was.
  const GenerationStats& step(Evaluator& evaluator);

  // A fresh run's first generation descends from this genome instead of random genes
  // (initial_population_from); ignored once a generation is evaluated.
  void set_ancestor(Genes ancestor) { ancestor_ = std::move(ancestor); }
  // A random first generation (the run's or a restart's) starts its last `count` genes at
  // `value` (ga.reflex_gene_start = "configured": the reflex gain genes at the configured gains).
  // From the configuration, not GA state: a resumed run sets it again.
  void set_start_tail(int count, double value) { tail_count_ = count; tail_value_ = value; }

  const GaState& state() const { return state_; }
  int generation() const { return state_.generation; }

 private:
  // Genomes' results over several trials each: aggregated, and the share survived.
  struct Judged {
    std::vector<TrialResult> results;
    std::vector<double> survival;
  };
  // A generation bred, with the tasks that evaluate it (genome indices into `pop`).
  struct Bred {
    int gen = 0;
    std::vector<Genes> pop;
    std::vector<TrialResult> kept;  // plain generations: the elites' results, kept
    std::vector<Task> tasks;
    int level = -1;                 // randomised: the level it trains at; -1 plain
    std::string engine;             // engine_state() after breeding it
  };
  // A generation evaluated, not yet judged on the validation set.
  struct Evaluated {
    int gen = 0;
    std::vector<Genes> pop;
    std::vector<TrialResult> results;
    std::vector<double> survival;   // randomised: per genome
    int level = -1;
    int evaluations = 0;
    double simulated_s = 0.0;       // of its trials, in task order
    std::string engine;
  };
  // Generation gen + 1 from generation gen's population and results (gen 0: the initial one),
  // the engine's state after gen and the adaptive schedule's level.
  // attempt_start: the current attempt's first generation (gen + 1: a restart, random genes).
  Bred breed_next(int gen, const std::vector<Genes>& population, const std::vector<TrialResult>& results,
                  const std::string& engine, int randomize_level, int attempt_start) const;
  // Generation gen counted within the attempt that began at attempt_start (its first is 1), which
  // is what the plain phase and randomize.start_generation count.
  static int attempt_generation(int gen, int attempt_start) { return gen - attempt_start + 1; }
  // ga.restart_after: whether the attempt that began at attempt_start ends after generation s
  // (its randomised generations so far, s included, never trained at ga.restart_level).
  bool restart_due(const GenerationStats& s, int attempt_start) const;
  // The GA settings that breed from generation parents_gen a generation that runs at curriculum
  // level bred_level (-1: plain): ga_, with ga.randomize_selection when the parents' generation
  // was randomised (counted within the attempt that began at attempt_start) and bred_level is
  // ga.randomize_selection_level or more.
  GaConfig breeding_config(int parents_gen, int bred_level, int attempt_start) const;
  // A bred generation with the results of its tasks.
  Evaluated evaluated(Bred bred, std::span<const TrialResult> task_results) const;
  // The validation-set tasks of the candidate genomes (indices into the batch's genomes).
  std::vector<Task> validation_tasks(const std::vector<int>& candidates, double expected_s) const;
  // Survival counts the trials that neither fell nor diverged, at min_speed_mps or more.
  Judged aggregate(std::span<const TrialResult> trials, std::size_t count, int k, double min_speed_mps = 0.0) const;
  // The level generation `gen` trains at (the adaptive schedule: randomize_level), and the
  // next randomised generation's after it.
  int level_of(int gen, int randomize_level) const;
  int next_level(int level, double elite_survival) const;
  // Whether candidate a (its validation result and survival) beats b as champion.
  bool better_champion(const TrialResult& a, double survival_a, const TrialResult& b, double survival_b) const;

  GaConfig ga_;
  RandomizeConfig rz_;
  int gene_count_;
  GaState state_;
  std::optional<Genes> ancestor_;
  int tail_count_ = 0;
  double tail_value_ = 0.5;
  // ga.overlap_validation: the next generation, evaluated in the batch that validated the
  // last one (in memory only: a resumed run evaluates it again, to the same bits).
  std::optional<Evaluated> lookahead_;
};

// Statistics of an evaluated population (generation number and totals filled by the caller).
GenerationStats population_stats(const std::vector<TrialResult>& results);

}  // namespace gaitevo
