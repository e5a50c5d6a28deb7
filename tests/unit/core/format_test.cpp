// format_double: shortest round trip, and byte-for-byte %.Ng for the files compared by bytes.

#include "teleop/core/format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace teleop {
namespace {

/// The significant digits of a number's text: "0.0250" and "2.5e-02" have 2, "100" has 1.
int significant_digits(const std::string& text) {
  std::string digits;
  for (const char c : text.substr(0, text.find('e'))) {
    if (c >= '0' && c <= '9') digits += c;
  }
  const auto first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 1;
  const auto last = digits.find_last_not_of('0');
  return static_cast<int>(last - first + 1);
}

TEST(FormatDouble, WritesTheShortestTextThatReadsBackTheSame) {
  EXPECT_EQ(format_double(0.1), "0.1");
  EXPECT_EQ(format_double(100.0), "100");
  EXPECT_EQ(format_double(-2.5), "-2.5");
  EXPECT_EQ(format_double(1e300), "1e+300");
  EXPECT_EQ(format_double(0.0), "0");
  EXPECT_EQ(format_double(-0.0), "-0");
  EXPECT_EQ(format_double(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_double(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(format_double(std::numeric_limits<double>::quiet_NaN()), "nan");
  std::string line = "x=";
  append_double(line, 0.25);
  EXPECT_EQ(line, "x=0.25");
}

TEST(FormatDouble, RoundTripsRandomBitPatterns) {
  std::mt19937_64 rng(42);
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t bits = rng();
    double v = 0;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string s = format_double(v);
    ASSERT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
    // Shortest: as many significant digits as the fewest with which %g reads back, unless
    // written as a whole integer, which std::to_chars chooses when that text is shorter
    // ("-218470626061754144", not "-2.1847062606175414e+17").
    if (s.find_first_of(".e") == std::string::npos) {
      EXPECT_LE(s.size(), format_double(v, 17).size()) << s;
      continue;
    }
    int fewest = 1;
    char buffer[64];
    for (; fewest < 17; ++fewest) {
      std::snprintf(buffer, sizeof buffer, "%.*g", fewest, v);
      if (std::strtod(buffer, nullptr) == v) break;
    }
    ASSERT_EQ(significant_digits(s), fewest) << s;
  }
}

TEST(FormatDouble, WithSignificantDigitsIsPrintfsPercentGByteForByte) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  char expected[64];
  for (int i = 0; i < 100000; ++i) {
    const double v = i % 2 == 0 ? std::ldexp(unit(rng), exponent(rng)) : unit(rng);
    for (const int digits : {17, 6, 3}) {
      std::snprintf(expected, sizeof expected, "%.*g", digits, v);
      ASSERT_EQ(format_double(v, digits), expected) << digits << " digits";
    }
  }
  for (const double v :
       {0.0, -0.0, 1.0, 1e21, 1e-7, 123456789012345678.0, std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::denorm_min(),
        std::numeric_limits<double>::max()}) {
    std::snprintf(expected, sizeof expected, "%.17g", v);
    EXPECT_EQ(format_double(v, 17), expected);
  }
  std::string line = "sv";
  line += ' ';
  append_double(line, 0.1, 17);
  EXPECT_EQ(line, "sv 0.10000000000000001");
}

}  // namespace
}  // namespace teleop
