#include "relative_reference.h"

#include <filesystem>

namespace normals::io::detail {

std::string rebased_reference(const std::string& name, const std::string& from, const std::string& to) {
  namespace fs = std::filesystem;
  const fs::path file(name);
  if (file.is_absolute() || to.empty() || from == to) return name;
  std::error_code ec;
  // Canonical folders: ".." after a symbolic link leads where the link points, not back up its name.
  const fs::path source_folder = fs::weakly_canonical(fs::absolute(from.empty() ? "." : from, ec), ec);
  const fs::path source = (source_folder / file).lexically_normal();
  const fs::path target = fs::weakly_canonical(fs::absolute(to, ec), ec);
  const fs::path relative = source.lexically_relative(target);
  return ec || relative.empty() ? name : relative.generic_string();
}

}  // namespace normals::io::detail
