#include "normals/io/io_error.h"

namespace normals::io {

IoError::IoError(std::string path, std::size_t line, std::int64_t byte_offset, const std::string& what)
    : std::runtime_error(format(path, line, byte_offset, what)),
      path_(std::move(path)),
      line_(line),
      byte_offset_(byte_offset) {}

std::string IoError::format(const std::string& path, std::size_t line, std::int64_t byte_offset,
                            const std::string& what) {
  const std::string name = path == "-" ? "<stdin>" : path;
  if (line > 0) return name + ":" + std::to_string(line) + ": " + what;
  if (byte_offset >= 0) return name + ": byte " + std::to_string(byte_offset) + ": " + what;
  return name + ": " + what;
}

}  // namespace normals::io
