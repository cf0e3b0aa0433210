#include "genome.hpp"

#include <algorithm>
#include <cmath>
#include <regex>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_01.hpp>
#include <nlohmann/json.hpp>

#include "conditions.hpp"
#include "errors.hpp"
#include "fsutil.hpp"
#include "robot.hpp"
#include "text.hpp"

namespace gaitevo {

using nlohmann::json;

namespace {
constexpr const char* kFormat = "gaitevo-genome";
constexpr int kFormatVersion = 1;
}  // namespace

std::string genome_to_json(const GenomeFile& g) {
  // Key order is fixed (ordered_json) so a file's bytes depend only on its content.
  nlohmann::ordered_json j;
  j["format"] = kFormat;
  j["format_version"] = kFormatVersion;
  j["gene_count"] = g.genes.size();
  j["topology"] = g.topology;
  if (!g.inputs.empty()) j["inputs"] = g.inputs;
  j["model_fingerprint"] = g.model_fingerprint;
  j["gaitevo_version"] = g.gaitevo_version;
  if (g.fitness) j["fitness"] = *g.fitness;
  if (g.generation) j["generation"] = *g.generation;
  if (g.seed) j["seed"] = *g.seed;
  if (g.config_toml) j["config"] = *g.config_toml;
  j["genes"] = g.genes;  // shortest round-trip decimal: reads back bit for bit
  return j.dump(1) + "\n";
}

void write_genome_file(const std::string& path, const GenomeFile& g) { write_file_atomic(path, genome_to_json(g)); }

namespace {
GenomeFile genome_from_json_checked(const std::string& text, const std::string& origin);
}

GenomeFile genome_from_json(const std::string& text, const std::string& origin) {
  try {
    return genome_from_json_checked(text, origin);
  } catch (const nlohmann::json::exception& e) {
    throw DataError(origin + ": not a genome file (" + e.what() + ")");
  }
}

namespace {
GenomeFile genome_from_json_checked(const std::string& text, const std::string& origin) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    // JSON has no NaN or Infinity; name them when a gene list holds one.
    static const std::regex non_finite(R"([\[,]\s*[-+]?(NaN|nan|Infinity|inf)\s*[,\]])");
    std::smatch m;
    if (std::regex_search(text, m, non_finite))
      throw DataError(origin + ": genes must be finite numbers in [0, 1]; found '" + m[1].str() + "'");
    throw DataError(origin + ": not a genome file (JSON error: " + e.what() + ")");
  }
  auto need = [&](const char* key) -> const json& {
    if (!j.is_object() || !j.contains(key)) throw DataError(origin + ": genome file has no '" + key + "'");
    return j.at(key);
  };
  if (need("format") != kFormat) throw DataError(origin + ": 'format' is not \"gaitevo-genome\"");
  if (!need("format_version").is_number_integer() || need("format_version").get<int>() != kFormatVersion)
    throw DataError(origin + ": unsupported genome format_version " + need("format_version").dump() +
                    " (this gaitevo reads version 1)");
  GenomeFile g;
  const json& genes = need("genes");
  if (!genes.is_array()) throw DataError(origin + ": 'genes' is not an array");
  for (std::size_t i = 0; i < genes.size(); ++i) {
    if (!genes[i].is_number())
      throw DataError(origin + ": gene " + std::to_string(i) + " is not a number (" + genes[i].dump() + ")");
    double v = genes[i].get<double>();
    if (!std::isfinite(v)) throw DataError(origin + ": gene " + std::to_string(i) + " is not finite");
    if (v < 0.0 || v > 1.0)
      throw DataError(origin + ": gene " + std::to_string(i) + " = " + genes[i].dump() + " is outside [0, 1]");
    g.genes.push_back(v);
  }
  const json& count = need("gene_count");
  if (!count.is_number_unsigned() || count.get<std::size_t>() != g.genes.size())
    throw DataError(origin + ": gene_count " + count.dump() + " does not match the " +
                    std::to_string(g.genes.size()) + " genes listed");
  if (!need("topology").is_string()) throw DataError(origin + ": 'topology' is not a string");
  g.topology = j["topology"].get<std::string>();
  if (j.contains("inputs")) {
    const json& in = j["inputs"];
    if (!in.is_array() || !std::all_of(in.begin(), in.end(), [](const json& x) { return x.is_string(); }))
      throw DataError(origin + ": 'inputs' is not an array of input names");
    for (const json& x : in) g.inputs.push_back(x.get<std::string>());
  }
  if (j.contains("model_fingerprint") && j["model_fingerprint"].is_string())
    g.model_fingerprint = j["model_fingerprint"].get<std::string>();
  if (j.contains("gaitevo_version") && j["gaitevo_version"].is_string())
    g.gaitevo_version = j["gaitevo_version"].get<std::string>();
  if (j.contains("fitness")) {
    if (!j["fitness"].is_number()) throw DataError(origin + ": 'fitness' is not a number");
    g.fitness = j["fitness"].get<double>();
  }
  if (j.contains("generation")) {
    if (!j["generation"].is_number_integer()) throw DataError(origin + ": 'generation' is not an integer");
    g.generation = j["generation"].get<int>();
  }
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) throw DataError(origin + ": 'seed' is not a non-negative integer");
    g.seed = j["seed"].get<std::uint64_t>();
  }
  if (j.contains("config")) {
    if (!j["config"].is_string()) throw DataError(origin + ": 'config' is not a TOML string");
    g.config_toml = j["config"].get<std::string>();
  }
  return g;
}
}  // namespace

GenomeFile read_genome_file(const std::string& path) { return genome_from_json(read_file(path), path); }

std::vector<std::string> recorded_inputs(const GenomeFile& g, const std::string& origin) {
  if (!g.inputs.empty() || !g.config_toml) return g.inputs;
  // Files written before genomes listed their inputs: the inputs their own configuration gives.
  try {
    return make_robot_spec(parse_config(*g.config_toml, origin + " (embedded config)")).input_names;
  } catch (const ConfigError&) {
    return {};  // a configuration this gaitevo no longer reads names nothing: the topology check stands
  }
}

void check_genome_fits(const GenomeFile& g, const ControllerLayout& layout, const std::string& origin) {
  if (g.topology != layout.topology)
    throw DataError(origin + ": genome topology " + g.topology + " does not match the configured controller " +
                    layout.topology);
  if (int(g.genes.size()) != layout.gene_count)
    throw DataError(origin + ": genome has " + std::to_string(g.genes.size()) + " genes, the controller needs " +
                    std::to_string(layout.gene_count));
  const std::vector<std::string> inputs = recorded_inputs(g, origin);
  if (inputs.empty() || inputs == layout.inputs) return;
  std::size_t i = 0;
  while (i < inputs.size() && i < layout.inputs.size() && inputs[i] == layout.inputs[i]) ++i;
  const auto name = [i](const std::vector<std::string>& v) { return i < v.size() ? v[i] : std::string("(none)"); };
  throw DataError(origin + ": the genome's input " + std::to_string(i + 1) + " is " + name(inputs) +
                  ", the configured controller's is " + name(layout.inputs) +
                  " (its inputs differ: see controller.foot_angle_inputs, heading_inputs, range_rays)");
}

namespace {
// The condition keys among `keys` that the validation set's drawn trials (after the plain one)
// set for themselves, so that an override of them reaches the plain trial only (robot.friction
// is scaled by the draws, so its override reaches every trial).
std::vector<std::string> redrawn_keys(const Config& cfg, const std::vector<std::string>& keys) {
  std::vector<std::string> candidates, out;
  if (cfg.randomize.trials <= 0) return out;
  for (const std::string& key : keys)
    if (key != "robot.friction" && config_key(key).rule.role == KeyRole::Condition) candidates.push_back(key);
  if (candidates.empty()) return out;  // no trial built for a search or model key
  std::vector<Config> drawn;
  for (int v = 1; v < cfg.randomize.validation_trials; ++v) drawn.push_back(task_config(cfg, {TrialKind::Validation, 0, v}));
  for (const std::string& key : candidates) {
    const std::string set = config_value_text(cfg, key);
    if (std::any_of(drawn.begin(), drawn.end(), [&](const Config& c) { return config_value_text(c, key) != set; }))
      out.push_back(key);
  }
  return out;
}
}  // namespace

std::vector<std::string> evaluation_warnings(const GenomeFile& g, const Config& cfg, const std::string& origin,
                                             bool single_trial) {
  std::vector<std::string> out;
  const std::string fp = model_fingerprint(cfg);
  if (!g.config_toml) {
    if (!g.model_fingerprint.empty() && g.model_fingerprint != fp)
      out.push_back(origin + " was written for model " + g.model_fingerprint + ", this configuration gives model " +
                    fp + " (the genome carries no configuration that would name the keys that differ); its "
                    "recorded fitness may not reproduce");
    return out;
  }
  Config own;
  try {
    own = parse_config(*g.config_toml, origin + " (embedded config)");
  } catch (const ConfigError& e) {
    throw DataError(e.what());
  }
  const std::string own_fp = model_fingerprint(own);
  if (!g.model_fingerprint.empty() && g.model_fingerprint != own_fp)
    out.push_back(origin + " was written for model " + g.model_fingerprint + ", but its own configuration gives model " +
                  own_fp + " with this gaitevo (" + kModelVersion + "): the simulation changed since, or the file was "
                  "edited; its recorded fitness may not reproduce");
  std::string changes;
  std::vector<std::string> model_keys;
  const std::vector<std::string> differing = differing_keys(own, cfg, true);
  for (const std::string& key : differing) {
    const bool condition = config_key(key).rule.role == KeyRole::Condition;
    if (!condition) model_keys.push_back(key);
    changes += (changes.empty() ? " " : ", ") + key + " " + config_value_text(own, key) + " -> " +
               config_value_text(cfg, key) + (condition ? " (a trial condition)" : "");
  }
  if (changes.empty()) return out;
  std::string msg = "overriding the genome's embedded configuration changes fitness-relevant keys:" + changes;
  if (model_keys.empty()) {
    msg += "; only trial conditions differ: the recorded fitness is for the genome's own conditions";
  } else {
    msg += "; the model differs from the one the genome was evolved for (model " + own_fp + " -> " + fp +
           "): its recorded fitness does not apply";
  }
  out.push_back(msg);
  if (const std::vector<std::string> redrawn = single_trial ? std::vector<std::string>{} : redrawn_keys(cfg, differing);
      !redrawn.empty()) {
    // randomize.plain_validation_s sets the plain trial's horizon too: trial.duration then
    // reaches no trial of the set.
    const bool plain_own_horizon = cfg.randomize.plain_validation_s > 0 &&
                                   std::find(redrawn.begin(), redrawn.end(), "trial.duration") != redrawn.end();
    std::string names;
    for (const std::string& key : redrawn) names += (names.empty() ? "" : ", ") + key;
    out.push_back("the genome's fitness is its validation set's (randomize.trials > 0), whose trials after the plain "
                  "one draw their own " + names + ": the override reaches the plain trial only" +
                  (plain_own_horizon ? std::string(" (and trial.duration not even that one: randomize.plain_validation_s = ") +
                                           format_shortest(cfg.randomize.plain_validation_s) + " s is its horizon)"
                                     : std::string()) +
                  "; add --set randomize.trials=0 for one trial under it");
  }
  return out;
}

Genes random_genes(int count, std::uint64_t seed) {
  boost::random::mt19937_64 engine(seed);
  boost::random::uniform_01<double> u;
  Genes g(static_cast<std::size_t>(count));
  for (auto& x : g) x = u(engine);
  return g;
}

}  // namespace gaitevo
