// Fuzz target: checkpoints (decode_checkpoint) and what a resume derives from one. The
// harness gives a mutated file a valid length and checksum, so that the payload decoder is
// reached; the raw input is decoded too, for the header checks.
#include <cstring>

#include "checkpoint.hpp"
#include "genome.hpp"
#include "harness.hpp"
#include "hash.hpp"
#include "run_folder.hpp"

namespace {
using namespace gaitevo;

void put_le(std::string& s, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s[at + std::size_t(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
}

// The input with header bytes 16..31 (payload length and checksum) made valid; an input
// without a header becomes the payload of one.
std::string with_valid_checksum(std::string bytes) {
  if (bytes.size() < kCheckpointHeaderSize || bytes.compare(0, 8, "GEVOCKPT") != 0) {
    std::string header("GEVOCKPT\x01\0\0\0\x20\0\0\0", 16);
    header.resize(kCheckpointHeaderSize, '\0');
    bytes = header + bytes;
  }
  const std::string_view view(bytes);
  put_le(bytes, 16, bytes.size() - kCheckpointHeaderSize);
  put_le(bytes, 24, fnv1a64(view.substr(kCheckpointHeaderSize), fnv1a64(view.substr(0, 24))));
  return bytes;
}

// What a resume does with a decoded checkpoint: its configuration, statistics and champion.
void use(const Checkpoint& c) {
  fuzz::accepted([&] { parse_config(c.config_toml, "fuzz (embedded config)"); });
  const std::string csv = stats_csv(c.state.history) + curriculum_csv(c.state.history);
  GenomeFile g;
  g.genes = c.state.champion.genes;
  g.topology = c.topology;
  const std::string json = genome_to_json(g);
  fuzz::require(!csv.empty() && !json.empty(), "stats and champion text");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string raw = fuzz::text_of(data, size);
  fuzz::accepted([&] { use(decode_checkpoint(raw, "fuzz")); });
  const std::string fixed = with_valid_checksum(raw);
  fuzz::accepted([&] {
    const Checkpoint c = decode_checkpoint(fixed, "fuzz");
    use(c);
    fuzz::require(decode_checkpoint(encode_checkpoint(c), "again").state.generation == c.state.generation,
                  "a decoded checkpoint encodes and decodes again");
  });
  return 0;
}
