// "This range lies inside that buffer", in overflow-safe arithmetic: the one check every reader (and the glTF
// writer) makes before touching bytes whose offsets and counts come from a file. Internal.
#pragma once

#include <cstdint>

namespace normals::io::detail {

// Whether count elements of element_size bytes, the first at offset and each next one stride bytes on, lie
// inside [0, size): offset + (count - 1) * stride + element_size <= size, computed without any wrap-around.
// Zero elements always fit.
inline bool elements_inside(std::uint64_t offset, std::uint64_t count, std::uint64_t stride, std::uint64_t element_size,
                            std::uint64_t size) {
  if (count == 0) return true;
  std::uint64_t span = 0, end = 0;
  return !__builtin_mul_overflow(count - 1, stride, &span) && !__builtin_add_overflow(span, element_size, &span) &&
         !__builtin_add_overflow(offset, span, &end) && end <= size;
}

// Whether [offset, offset + length) lies inside [0, size).
inline bool bytes_inside(std::uint64_t offset, std::uint64_t length, std::uint64_t size) {
  std::uint64_t end = 0;
  return !__builtin_add_overflow(offset, length, &end) && end <= size;
}

}  // namespace normals::io::detail
