#pragma once
// Genome files: a documented JSON text format (docs/FORMATS.md).
#include <optional>
#include <string>
#include <vector>

#include "config.hpp"
#include "controller.hpp"

namespace gaitevo {

using Genes = std::vector<double>;

struct GenomeFile {
  Genes genes;
  std::string topology;                 // ElmanTopology::fingerprint()
  std::vector<std::string> inputs;      // the network's input names in order (empty: not recorded)
  std::string model_fingerprint;        // model_fingerprint(config) when written
  std::optional<double> fitness;
  std::optional<int> generation;
  std::optional<std::uint64_t> seed;
  std::string gaitevo_version = kGaitevoVersion;
  std::optional<std::string> config_toml;  // the configuration it was evaluated with
};

// Writes atomically (temporary file, fsync, rename). Genes read back bit for bit.
void write_genome_file(const std::string& path, const GenomeFile& g);
std::string genome_to_json(const GenomeFile& g);
// Reads and checks structure (genes finite and in [0,1]). Throws DataError naming the problem.
GenomeFile read_genome_file(const std::string& path);
GenomeFile genome_from_json(const std::string& text, const std::string& origin);
// The genome's input names: those it lists, or for files written before genomes listed them,
// those its embedded configuration gives (empty without either, or when this gaitevo cannot
// read that configuration).
std::vector<std::string> recorded_inputs(const GenomeFile& g, const std::string& origin);
// Checks topology, gene count and the input names (recorded_inputs, when there are any)
// against the configured controller's; throws DataError naming the first difference.
void check_genome_fits(const GenomeFile& g, const ControllerLayout& layout, const std::string& origin);

// What to tell the user before genome g (read from `origin`) is evaluated with cfg, one
// message per problem, none when the evaluation is the genome's own:
// - the fitness-relevant keys whose values differ from the genome's embedded configuration,
//   each with both values; the model is named only when a model key differs (condition
//   keys, KeyRole::Condition, are what a trial runs under, not a different model);
// - a model fingerprint that the genome's own configuration does not give (the simulation
//   code changed since, or the file was edited), or, without an embedded configuration,
//   one that cfg does not give;
// - condition keys cfg overrides that its validation set's drawn trials set for themselves
//   (randomize.trials > 0), unless single_trial (the evaluation runs one trial of its own,
//   `eval --condition`).
std::vector<std::string> evaluation_warnings(const GenomeFile& g, const Config& cfg, const std::string& origin,
                                             bool single_trial = false);

// Uniform random genes in [0,1] from a seed (Boost.Random, portable).
Genes random_genes(int count, std::uint64_t seed);

}  // namespace gaitevo
