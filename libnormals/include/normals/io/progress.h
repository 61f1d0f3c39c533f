// How far a reader has got, for a progress display: called now and then (every 65536 statements or records)
// with the bytes consumed so far and the total, and once at the end with done == total.
#pragma once

#include <cstddef>
#include <functional>

namespace normals::io {

using Progress = std::function<void(std::size_t done, std::size_t total)>;

}  // namespace normals::io
