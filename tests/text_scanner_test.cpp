#include "normals/io/text_scanner.h"

#include <cstdint>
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

}  // namespace
}  // namespace normals::io
