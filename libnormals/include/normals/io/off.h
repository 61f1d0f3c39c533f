// OFF (with its COFF, NOFF, CNOFF variants) as an input: positions and polygons. Per-vertex normals and
// colours of the variants are skipped for now; faces of any size are read.
#pragma once

#include <string>

#include "normals/mesh.h"

namespace normals::io {

PolygonMesh read_off(const std::string& text, const std::string& path);

}  // namespace normals::io
