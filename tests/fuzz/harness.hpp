#pragma once
// What every fuzz target shares (docs/RELIABILITY.md, "Fuzzing"). A loader may refuse an
// input only with DataError or ConfigError; anything else escapes the target and is a
// finding (libFuzzer reports the uncaught exception, the replay test fails).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "errors.hpp"

namespace gaitevo::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs f; the documented refusals are fine, the rest propagates.
template <class F>
bool accepted(F&& f) {
  try {
    f();
    return true;
  } catch (const DataError&) {
  } catch (const ConfigError&) {
  }
  return false;
}

// A property that must hold for an accepted input: a finding when it does not.
inline void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz: property violated: %s\n", what);
  std::abort();
}

}  // namespace gaitevo::fuzz
