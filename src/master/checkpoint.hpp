#pragma once
// Per-generation checkpoints in OUT/checkpoints (docs/EVOLVE.md, "Checkpoints").
//
// File layout, little-endian, a 32-byte header then the payload:
//   bytes  0..7   magic "GEVOCKPT"
//   bytes  8..11  format version (kCheckpointFormat)
//   bytes 12..15  header size (32)
//   bytes 16..23  payload length in bytes
//   bytes 24..31  FNV-1a 64 of header bytes 0..23 followed by the payload
//   payload       a Boost.Serialization binary archive of Checkpoint
// The header is verified (magic, version, length, checksum) before anything is
// deserialised. Files are named gen-NNNNNN.ckpt after the generation they hold.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ga.hpp"

namespace gaitevo {

// Format 2 appends the curriculum (GaState::randomize_level, each generation's level and
// elite survival) and the champion's validation survival; format 1 is still read (those at
// their defaults). Format 3: trial results carry the course fields (25 doubles, result.hpp);
// the layout is that of format 2, whose shorter results read with the course fields at zero.
// Format 4 appends GaState::attempt_start (ga.restart_after), then each generation's; older
// formats read them as 1. Format 5 appends GaState::simulated_s_total (ga.max_simulated_s);
// older formats read it as 0, so such a run's budget counts from its resume.
inline constexpr std::uint32_t kCheckpointFormat = 5;
inline constexpr std::uint32_t kOldestCheckpointFormat = 1;
inline constexpr std::size_t kCheckpointHeaderSize = 32;

struct Checkpoint {
  std::string config_toml;        // to_toml() of the run's configuration
  std::string model_fingerprint;  // model_fingerprint(config) of the code that wrote it
  std::string topology;           // ElmanTopology::fingerprint()
  int gene_count = 0;
  GaState state;                  // after generation state.generation was evaluated
};

// Header + payload, ready to write.
std::string encode_checkpoint(const Checkpoint& c);
// Verifies and decodes; throws DataError naming `origin` and what is wrong.
Checkpoint decode_checkpoint(std::string_view bytes, const std::string& origin);

std::string checkpoint_file_name(int generation);  // "gen-000012.ckpt"
// Checkpoint files in dir as (generation, path), oldest first; others are ignored.
std::vector<std::pair<int, std::string>> list_checkpoints(const std::string& dir);

// Writes dir/gen-NNNNNN.ckpt atomically (write_file_atomic), then removes checkpoints of
// later generations (an abandoned timeline) and all but the newest `keep`. Returns the path.
// A failing write throws and leaves the earlier checkpoints as they were.
std::string save_checkpoint(const std::string& dir, const Checkpoint& c, int keep);

struct LoadedCheckpoint {
  Checkpoint checkpoint;
  std::string path;
  std::vector<std::string> rejected;  // "path: reason" of each newer one that was invalid
};
// The newest valid checkpoint in dir. nullopt when dir holds no checkpoint file at all;
// throws DataError listing every file and its problem when none is valid.
std::optional<LoadedCheckpoint> load_latest_checkpoint(const std::string& dir);

}  // namespace gaitevo
