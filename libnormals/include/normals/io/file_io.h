// Reading whole files and writing them atomically.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace normals::io {

// The whole content of path ("-" reads standard input). Throws IoError naming the file.
std::string read_file(const std::string& path);

// Calls produce(out) to get the content, writes it to a temporary file beside path, and renames it into place
// only when everything succeeded, so a failure (an exception from produce, a full disk) leaves no partial file
// and the previous content of path intact. path "-" writes to standard output once produce has succeeded.
void write_file_atomically(const std::string& path, const std::function<void(std::string& out)>& produce);

}  // namespace normals::io
