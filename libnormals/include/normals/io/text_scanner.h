// A forward scanner over text with exact, locale-independent number parsing (std::from_chars).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace normals::io {

class TextScanner {
 public:
  explicit TextScanner(std::string_view text) : text_(text) {}

  bool at_end() const { return position_ >= text_.size(); }
  std::size_t position() const { return position_; }
  void seek(std::size_t position) { position_ = position; }
  std::string_view text() const { return text_; }

  // Skips spaces and tabs (not line ends). Inline: it runs before every token and number.
  void skip_blanks() {
    while (position_ < text_.size() && (text_[position_] == ' ' || text_[position_] == '\t')) ++position_;
  }
  // The next run of non-blank characters on this line, empty at a line end.
  std::string_view token();
  // Parses a number after skipping blanks; false (position unchanged) if the next token is not one.
  bool read_double(double& value);
  bool read_int(std::int64_t& value);
  // The rest of the current line without its line end ("\n", "\r\n"), and moves past the line end.
  std::string_view rest_of_line();
  // True at "\n", "\r\n" or the end of text, after skipping blanks.
  bool at_line_end();

 private:
  template <class Number>
  bool read_number(Number& value);

  std::string_view text_;
  std::size_t position_ = 0;
};

// Shortest text that reads back to exactly the same value (std::to_chars), appended to out.
void append_number(std::string& out, double value);
void append_number(std::string& out, float value);
void append_number(std::string& out, std::int64_t value);

}  // namespace normals::io
