#pragma once
// Derived seeds: independent random streams named by numbers (run seed, generation, trial
// index, stream), so that no stream depends on how many draws another one made.
#include <cstdint>
#include <initializer_list>

namespace gaitevo {

// SplitMix64's finaliser: a bijection of 64-bit words that spreads every input bit.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The seed of the stream named by `parts`, in order.
constexpr std::uint64_t derive_seed(std::initializer_list<std::uint64_t> parts) {
  std::uint64_t h = 0x6761697465766f31ULL;  // "gaitevo1"
  for (std::uint64_t p : parts) h = splitmix64(h ^ splitmix64(p));
  return h;
}

}  // namespace gaitevo
