#pragma once
// Small file helpers shared by genome files, checkpoints and run folders.
#include <string>

namespace gaitevo {

// Writes `data` to `path` atomically: temporary file in the same folder, flushed and
// fsynced, renamed over `path`, folder fsynced. Throws std::runtime_error on failure (a
// failed folder fsync included) and leaves any previous file at `path` untouched. Each step
// is a failpoint (failpoint.hpp).
void write_file_atomic(const std::string& path, const std::string& data);
// Reads a whole file; throws DataError when it cannot be read.
std::string read_file(const std::string& path);

}  // namespace gaitevo
