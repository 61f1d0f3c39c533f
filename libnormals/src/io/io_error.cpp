#include "normals/io/io_error.h"

#include <cstdio>

namespace normals::io {

IoError::IoError(std::string path, std::size_t line, std::int64_t byte_offset, const std::string& what)
    : std::runtime_error(format(path, line, byte_offset, what)),
      path_(std::move(path)),
      description_(what),
      line_(line),
      byte_offset_(byte_offset) {}

std::string IoError::format(const std::string& path, std::size_t line, std::int64_t byte_offset,
                            const std::string& what) {
  // A control character in a file name (a newline above all) would split the one error line: escaped.
  std::string name;
  for (const char c : path == "-" ? std::string("<stdin>") : path) {
    if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) {
      name += c;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, c == '\n' ? "\\n" : "\\x%02x", static_cast<unsigned char>(c));
      name += escaped;
    }
  }
  if (line > 0) return name + ":" + std::to_string(line) + ": " + what;
  if (byte_offset >= 0) return name + ": byte " + std::to_string(byte_offset) + ": " + what;
  return name + ": " + what;
}

}  // namespace normals::io
