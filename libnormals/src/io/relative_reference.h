// References from one file to another (OBJ mtllib, glTF image URIs) kept valid when the file is written into
// another folder.
#pragma once

#include <string>

namespace normals::io::detail {

// `name`, relative to folder `from`, as a path relative to folder `to` that names the same file; `name` itself
// when it is absolute, when the folders are the same, or when no relative path exists.
std::string rebased_reference(const std::string& name, const std::string& from, const std::string& to);

}  // namespace normals::io::detail
