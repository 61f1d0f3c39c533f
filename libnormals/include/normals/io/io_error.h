// The one error type of the readers and writers: where (file, line or byte offset) and what.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace normals::io {

class IoError : public std::runtime_error {
 public:
  // line: 1-based line of a text file, 0 when not known or not a text position.
  // byte_offset: offset into a binary file, -1 when not a binary position.
  IoError(std::string path, std::size_t line, std::int64_t byte_offset, const std::string& what);

  const std::string& path() const { return path_; }
  std::size_t line() const { return line_; }
  std::int64_t byte_offset() const { return byte_offset_; }
  const std::string& description() const { return description_; }  // the "what", without the place

  // "FILE:LINE: what", "FILE: byte N: what" or "FILE: what".
  static std::string format(const std::string& path, std::size_t line, std::int64_t byte_offset,
                            const std::string& what);

 private:
  std::string path_;
  std::string description_;
  std::size_t line_;
  std::int64_t byte_offset_;
};

}  // namespace normals::io
