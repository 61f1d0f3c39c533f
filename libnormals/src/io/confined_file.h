// Files that another file names (a glTF's buffers, an OBJ's material libraries), read only where they may be:
// regular files inside the naming file's folder, never a FIFO or a device, which could block or never end.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

namespace normals::io::detail {

// The canonical path of `path` (absolute, or relative to the current directory) when it names a regular file
// inside `canonical_folder` or below it, after resolving "..", "." and symbolic links; nullopt otherwise.
std::optional<std::filesystem::path> file_inside(const std::filesystem::path& canonical_folder,
                                                 const std::filesystem::path& path);

// The whole content of the regular file at `path`; nullopt when it cannot be opened or is no regular file.
std::optional<std::vector<unsigned char>> regular_file_content(const std::filesystem::path& path);

}  // namespace normals::io::detail
