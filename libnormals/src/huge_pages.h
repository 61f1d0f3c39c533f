// Transparent huge pages for large arrays, asked for before their first touch. Internal.
//
// Where the kernel gives huge pages only on request (Debian's default, "madvise"), a first touch of fresh memory
// takes one page fault per 4 KiB: measured at 1-10 us each on the hypervisors here, a third to a half of reading
// a large OBJ file. Advised, a fault maps 2 MiB at once. The advice is only that: elsewhere, or refused, nothing
// changes.
#pragma once

#include <cstddef>

namespace normals::detail {

// Advises the whole 2 MiB-aligned pages inside [data, data + bytes); nothing for fewer than two such pages.
void advise_huge_pages(const void* data, std::size_t bytes);

// vector.reserve(count) with the new storage advised before anything touches it.
template <class Vector>
void reserve_huge(Vector& vector, std::size_t count) {
  if (count <= vector.capacity()) return;
  vector.reserve(count);
  advise_huge_pages(vector.data(), vector.capacity() * sizeof(typename Vector::value_type));
}

// vector.resize(count), its new storage advised first.
template <class Vector>
void resize_huge(Vector& vector, std::size_t count) {
  reserve_huge(vector, count);
  vector.resize(count);
}

}  // namespace normals::detail
