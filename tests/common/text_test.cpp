// Number formatting (src/common/text.hpp): the shortest form reads back bit for bit and is
// never longer than %.17g; %.17g stays what stats.csv and the model text have always had.
#include "text.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include <boost/random/mersenne_twister.hpp>

#include <gtest/gtest.h>

using namespace gaitevo;

TEST(Text, ShortestReadsBackBitForBitAndIsNeverLongerThanG17) {
  boost::random::mt19937_64 engine(7);
  for (int i = 0; i < 20000; ++i) {
    // Random bit patterns: every exponent, subnormals included.
    double v;
    const std::uint64_t bits = engine();
    static_assert(sizeof v == sizeof bits);
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string s = format_shortest(v);
    const double back = std::strtod(s.c_str(), nullptr);
    ASSERT_EQ(std::memcmp(&back, &v, sizeof v), 0) << s;
    ASSERT_LE(s.size(), format_g17(v).size()) << s;
  }
}

TEST(Text, ShortestIsWhatAPersonWouldWrite) {
  EXPECT_EQ(format_shortest(0.9), "0.9");
  EXPECT_EQ(format_shortest(0.7), "0.7");
  EXPECT_EQ(format_shortest(1e-5), "1e-05");
  EXPECT_EQ(format_shortest(3.0), "3");
  EXPECT_EQ(format_shortest(0.1 + 0.2), "0.30000000000000004");
}

TEST(Text, G17IsPrintfs) {
  EXPECT_EQ(format_g17(0.9), "0.90000000000000002");
  EXPECT_EQ(format_g17(3.0), "3");
  EXPECT_EQ(format_g(3.828104888741501, 6), "3.8281");
  EXPECT_EQ(format_g(0.123456789123, 9), "0.123456789");
}

TEST(Text, TomlFloatsAlwaysLookLikeFloats) {
  EXPECT_EQ(as_toml_float("3"), "3.0");
  EXPECT_EQ(as_toml_float("-0"), "-0.0");
  EXPECT_EQ(as_toml_float("0.9"), "0.9");
  EXPECT_EQ(as_toml_float("1e-05"), "1e-05");
  EXPECT_EQ(as_toml_float("inf"), "inf");
  EXPECT_EQ(as_toml_float("nan"), "nan");
}
