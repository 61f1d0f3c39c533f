#include "normals/io/text_scanner.h"

#include <algorithm>
#include <charconv>
#include <limits>

namespace normals::io {

bool TextScanner::at_line_end() {
  skip_blanks();
  return position_ >= text_.size() || text_[position_] == '\n' ||
         (text_[position_] == '\r' && (position_ + 1 >= text_.size() || text_[position_ + 1] == '\n'));
}

std::string_view TextScanner::token() {
  skip_blanks();
  const std::size_t begin = position_;
  while (position_ < text_.size()) {
    const char c = text_[position_];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') break;
    ++position_;
  }
  return text_.substr(begin, position_ - begin);
}

namespace {

// The sign of the decimal exponent of a number that from_chars found out of range (its text is [begin, end),
// digits, an optional point and exponent): positive for an overflow, else an underflow. Counted, not parsed
// by strtod, whose decimal point is the locale's.
bool overflows(const char* begin, const char* end) {
  const char* at = begin + (begin < end && *begin == '-');
  long long magnitude = 0;  // the position of the first nonzero digit relative to the point, plus the exponent
  bool seen_digit = false, after_point = false;
  for (; at < end && *at != 'e' && *at != 'E'; ++at) {
    if (*at == '.') {
      after_point = true;
    } else if (*at != '0' || seen_digit) {
      seen_digit = true;
      magnitude += !after_point;
    } else if (after_point) {
      --magnitude;  // a zero between the point and the first nonzero digit
    }
  }
  if (at < end) {  // the exponent, saturated: its digits may be many
    ++at;
    const bool negative = at < end && *at == '-';
    at += at < end && (*at == '-' || *at == '+');
    long long exponent = 0;
    for (; at < end; ++at) exponent = std::min<long long>(exponent * 10 + (*at - '0'), 1LL << 40);
    magnitude += negative ? -exponent : exponent;
  }
  return magnitude > 0;
}

}  // namespace

template <class Number>
bool TextScanner::read_number(Number& value) {
  skip_blanks();
  const char* begin = text_.data() + position_;
  const char* end = text_.data() + text_.size();
  // from_chars rejects a leading '+', which some writers emit.
  const char* start = (begin < end && *begin == '+') ? begin + 1 : begin;
  const auto [stop, error] = std::from_chars(start, end, value);
  if (error == std::errc::result_out_of_range) {
    // Beyond the type's range (from_chars leaves the value as it was): the nearest value is signed zero for an
    // underflow (1e-400: read so) and infinity for an overflow (which the readers refuse as not finite).
    const bool negative = *start == '-';
    const Number magnitude = overflows(start, stop) ? std::numeric_limits<Number>::infinity() : Number(0);
    value = negative ? -magnitude : magnitude;
  } else if (error != std::errc() || stop == start) {
    return false;
  }
  // A number ends at a blank, a line end, or the '/' of an OBJ face reference.
  if (stop < end && !(*stop == ' ' || *stop == '\t' || *stop == '\n' || *stop == '\r' || *stop == '/')) return false;
  position_ = static_cast<std::size_t>(stop - text_.data());
  return true;
}

bool TextScanner::read_double(double& value) {
  return read_number(value);
}
// By hand: std::from_chars for integers was a tenth of reading an OBJ. The same text is accepted: an optional
// '+' (which from_chars rejects), then what from_chars takes (an optional '-', decimal digits, no overflow).
bool TextScanner::read_int(std::int64_t& value) {
  skip_blanks();
  const char* at = text_.data() + position_;
  const char* const end = text_.data() + text_.size();
  if (at < end && *at == '+') ++at;
  const bool negative = at < end && *at == '-';
  if (negative) ++at;
  const char* const digits = at;
  while (at < end && *at == '0') ++at;  // leading zeros count for nothing
  const char* const significant = at;
  std::uint64_t magnitude = 0;  // 19 digits cannot overflow it; more are out of range
  for (; at < end && static_cast<unsigned char>(*at - '0') < 10; ++at)
    magnitude = magnitude * 10 + static_cast<std::uint64_t>(*at - '0');
  if (at == digits) return false;
  const std::uint64_t limit = negative ? std::uint64_t{1} << 63 : (std::uint64_t{1} << 63) - 1;
  if (at - significant > 19 || magnitude > limit) return false;  // out of range, as from_chars says
  if (at < end && !(*at == ' ' || *at == '\t' || *at == '\n' || *at == '\r' || *at == '/')) return false;
  value = negative ? static_cast<std::int64_t>(0 - magnitude) : static_cast<std::int64_t>(magnitude);
  position_ = static_cast<std::size_t>(at - text_.data());
  return true;
}

std::string_view TextScanner::rest_of_line() {
  const std::size_t begin = position_;
  while (position_ < text_.size() && text_[position_] != '\n') ++position_;
  std::size_t end = position_;
  if (end > begin && text_[end - 1] == '\r') --end;
  if (position_ < text_.size()) ++position_;
  return text_.substr(begin, end - begin);
}

namespace {
template <class T>
void append_with_to_chars(std::string& out, T value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}
}  // namespace

void append_number(std::string& out, double value) {
  append_with_to_chars(out, value);
}
void append_number(std::string& out, float value) {
  append_with_to_chars(out, value);
}
void append_number(std::string& out, std::int64_t value) {
  append_with_to_chars(out, value);
}

}  // namespace normals::io
