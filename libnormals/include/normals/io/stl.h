// STL (ascii and binary) as an input. STL stores each triangle with its own three corners; vertices are
// welded by exact position (bit-identical coordinates), so the mesh has shared vertices to smooth over.
#pragma once

#include <string>

#include "normals/io/progress.h"
#include "normals/mesh.h"

namespace normals::io {

struct StlMesh {
  PolygonMesh mesh;                 // welded
  std::size_t corners_read = 0;     // 3 per triangle
  std::size_t welded_vertices = 0;  // corners_read - mesh.vertex_count()
  bool binary = false;
};

// Binary when the size matches the triangle count in the header (84 + 50 n bytes), ascii otherwise.
StlMesh read_stl(std::string_view bytes, const std::string& path, const Progress& progress = {});

}  // namespace normals::io
