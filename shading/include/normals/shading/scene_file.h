// Scene files: JSON, annotated in data/scenes/example.json. Unknown fields are errors (a misspelt field would
// otherwise be silently ignored), and every error names the file and the field: "FILE: lights[0].position:
// expected an array of 4 numbers".
#pragma once

#include <stdexcept>
#include <string>

#include "normals/io/io_error.h"
#include "normals/shading/scene.h"

namespace normals::shading {

// "FILE: path.to.field: what", as every reader of this project's files says it.
using SceneError = io::IoError;

// Mesh paths in the scene are relative to base_directory. Throws SceneError.
Scene parse_scene(const std::string& text, const std::string& file, const std::string& base_directory);
// Throws io::IoError when unreadable or invalid.
Scene load_scene(const std::string& path);

}  // namespace normals::shading
