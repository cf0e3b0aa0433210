#pragma once
// FNV-1a 64 (Fowler, Noll, Vo): the checksum of checkpoint files, the model and topology
// fingerprints and the golden pose hash of the trial. Incremental: a hash continues over
// more bytes, so fnv1a64(b, fnv1a64(a)) == fnv1a64(a + b).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace gaitevo {

inline constexpr std::uint64_t kFnv1a64Offset = 0xcbf29ce484222325ULL;  // the offset basis
inline constexpr std::uint64_t kFnv1a64Prime = 0x100000001b3ULL;
// The start value of the model fingerprint and of the trial's golden pose hash since their
// first version: the offset basis 14695981039346656037 with its last decimal digit lost. Not
// FNV-1a's own, but kept: the fingerprints of every existing genome, run and checkpoint, and
// the golden hash of the trial tests, depend on it. Checkpoint checksums use kFnv1a64Offset.
inline constexpr std::uint64_t kFingerprintOffset = 1469598103934665603ULL;

// Continues the hash h over `bytes` (h = kFnv1a64Offset starts a new one). For an object's
// bytes, e.g. a pose as double[7]: h = fnv1a64(std::as_bytes(std::span(pose)), h).
constexpr std::uint64_t fnv1a64(std::span<const std::byte> bytes,
                                std::uint64_t h = kFnv1a64Offset) noexcept {
  for (std::byte b : bytes) {
    h ^= static_cast<std::uint64_t>(b);
    h *= kFnv1a64Prime;
  }
  return h;
}

// The same over the characters of `text`.
constexpr std::uint64_t fnv1a64(std::string_view text, std::uint64_t h = kFnv1a64Offset) noexcept {
  for (char c : text) {
    h ^= static_cast<std::uint64_t>(static_cast<unsigned char>(c));
    h *= kFnv1a64Prime;
  }
  return h;
}

// A hash as 16 lower-case hex digits, the form of the fingerprints.
std::string hex64(std::uint64_t h);

}  // namespace gaitevo
