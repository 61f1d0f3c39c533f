// OFF (with its COFF, NOFF, CNOFF variants) as an input, read into a PLY document so that writing PLY carries
// everything it had: x y z, nx ny nz (NOFF), red green blue [alpha] per vertex (COFF) and per face (uchar
// when the file's colours are integers, float otherwise). Faces of any size are read.
#pragma once

#include <string>

#include "normals/io/ply.h"

namespace normals::io {

// The document's encoding is binary little-endian: what an OFF input becomes when written as PLY.
PlyDocument read_off(std::string_view text, const std::string& path, const Progress& progress = {});

}  // namespace normals::io
