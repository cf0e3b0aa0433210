// Fuzz target: genome files (genome_from_json), the checks eval makes before a trial, and
// the documented round trip: a genome written again reads back bit for bit.
#include <cstring>

#include "genome.hpp"
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitevo;
  const std::string text = fuzz::text_of(data, size);
  fuzz::accepted([&] {
    const GenomeFile g = genome_from_json(text, "fuzz");
    fuzz::accepted([&] { evaluation_warnings(g, Config{}, "fuzz"); });
    fuzz::accepted([&] { check_genome_fits(g, {int(g.genes.size()), g.topology, g.inputs}, "fuzz"); });
    const GenomeFile back = genome_from_json(genome_to_json(g), "again");
    fuzz::require(back.genes.size() == g.genes.size() &&
                      std::memcmp(back.genes.data(), g.genes.data(), g.genes.size() * sizeof(double)) == 0,
                  "genes read back bit for bit");
    fuzz::require(back.topology == g.topology && back.inputs == g.inputs && back.config_toml == g.config_toml, "fields read back");
  });
  return 0;
}
