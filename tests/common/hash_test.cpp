// FNV-1a 64 (src/common/hash.hpp): the published test vectors, and hashing in pieces gives
// the hash of the whole.
#include "hash.hpp"

#include <array>

#include <gtest/gtest.h>

using namespace gaitevo;

TEST(Hash, PublishedFnv1a64Vectors) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
  static_assert(fnv1a64("a") == 0xaf63dc4c8601ec8cULL, "usable at compile time");
}

TEST(Hash, PiecesHashLikeTheWhole) {
  const std::string a = "gaitevo-model-1\n", b = "[robot]\ntorso_mass = 30.0\n";
  EXPECT_EQ(fnv1a64(b, fnv1a64(a)), fnv1a64(a + b));
  EXPECT_NE(fnv1a64(b, fnv1a64(a)), fnv1a64(b + a));
}

TEST(Hash, BytesOfAnObjectHashLikeTheSameCharacters) {
  const std::array<double, 2> pose{1.5, -0.25};
  const std::string_view chars(reinterpret_cast<const char*>(pose.data()), sizeof pose);
  EXPECT_EQ(fnv1a64(std::as_bytes(std::span(pose))), fnv1a64(chars));
  // Continuing from a previous hash, as the trial's pose hash does step after step.
  const std::uint64_t h = fnv1a64("step 1");
  EXPECT_EQ(fnv1a64(std::as_bytes(std::span(pose)), h), fnv1a64(chars, h));
}

// The fingerprints' start value is the offset basis without its last digit, as it always was.
TEST(Hash, FingerprintsKeepTheirHistoricStartValue) {
  EXPECT_EQ(kFingerprintOffset, 14695981039346656037ULL / 10);
  EXPECT_NE(fnv1a64("gaitevo", kFingerprintOffset), fnv1a64("gaitevo"));
}

TEST(Hash, HexHasSixteenLowerCaseDigits) {
  EXPECT_EQ(hex64(0xcbf29ce484222325ULL), "cbf29ce484222325");
  EXPECT_EQ(hex64(0x1ULL), "0000000000000001");
}
