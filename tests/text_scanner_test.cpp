#include "normals/io/text_scanner.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace normals::io {
namespace {

// The integer read_int finds at the start of text, or nullopt where it refuses (position then unchanged).
std::optional<std::int64_t> int_of(const std::string& text) {
  TextScanner scanner(text);
  std::int64_t value = 0;
  if (!scanner.read_int(value)) {
    EXPECT_EQ(scanner.position(), 0u) << text;
    return std::nullopt;
  }
  return value;
}

TEST(TextScanner, ReadIntTakesWhatFromCharsTakesAndALeadingPlus) {
  EXPECT_EQ(int_of("0"), 0);
  EXPECT_EQ(int_of("  42 7"), 42);
  EXPECT_EQ(int_of("\t-17\r\n"), -17);
  EXPECT_EQ(int_of("+5"), 5);
  EXPECT_EQ(int_of("+-5"), -5);  // '+' dropped, then "-5" as from_chars reads it
  EXPECT_EQ(int_of("007/8"), 7);
  EXPECT_EQ(int_of("9223372036854775807"), INT64_MAX);
  EXPECT_EQ(int_of("-9223372036854775808"), INT64_MIN);
  EXPECT_EQ(int_of("9223372036854775808"), std::nullopt);
  EXPECT_EQ(int_of("-9223372036854775809"), std::nullopt);
  EXPECT_EQ(int_of("99999999999999999999"), std::nullopt);
  EXPECT_EQ(int_of("12a"), std::nullopt);
  EXPECT_EQ(int_of("1.5"), std::nullopt);
  EXPECT_EQ(int_of("-"), std::nullopt);
  EXPECT_EQ(int_of("+"), std::nullopt);
  EXPECT_EQ(int_of("--1"), std::nullopt);
  EXPECT_EQ(int_of(""), std::nullopt);
}

TEST(TextScanner, ReadIntStopsAtAFaceReferenceSlash) {
  TextScanner scanner("3/14//15");
  std::int64_t v = 0;
  ASSERT_TRUE(scanner.read_int(v));
  EXPECT_EQ(v, 3);
  EXPECT_EQ(scanner.position(), 1u);
}

// Numbers beyond the double range read as their nearest value: signed zero below it (1e-400 was refused as
// a non-numeric token), infinity above it, which the readers then refuse as not finite.
TEST(TextScanner, ReadDoubleRoundsNumbersBeyondTheRangeToTheNearestValue) {
  const auto double_of = [](const std::string& text) -> std::optional<double> {
    TextScanner scanner(text);
    double value = 7;
    if (!scanner.read_double(value)) return std::nullopt;
    EXPECT_EQ(scanner.position(), text.find(' ') == std::string::npos ? text.size() : text.find(' ')) << text;
    return value;
  };
  const double infinity = std::numeric_limits<double>::infinity();
  EXPECT_EQ(double_of("1e-320"), 1e-320);  // subnormal: in range
  EXPECT_EQ(double_of("1e-400 2"), 0.0);
  EXPECT_TRUE(std::signbit(*double_of("-1e-400")));
  EXPECT_EQ(double_of("0.0001e-320"), 0.0);
  EXPECT_EQ(double_of("1000000000000000000000000e-350"), 0.0);  // 1e-326: below the smallest subnormal
  EXPECT_EQ(double_of("0.0000001e312"), 1e305);
  EXPECT_EQ(double_of("1e400"), infinity);
  EXPECT_EQ(double_of("-1e400"), -infinity);
  EXPECT_EQ(double_of("+1e400"), infinity);
  EXPECT_EQ(double_of("0.000000001e318"), infinity);  // 1e309
  EXPECT_EQ(double_of("1.8e308"), infinity);
  EXPECT_EQ(double_of("2e-324"), 0.0);  // below half the smallest subnormal
  EXPECT_EQ(double_of("1e99999999999999999999999"), infinity);
  EXPECT_EQ(double_of("1e-99999999999999999999999"), 0.0);
  EXPECT_EQ(double_of("1ee5"), std::nullopt);
}

}  // namespace
}  // namespace normals::io
