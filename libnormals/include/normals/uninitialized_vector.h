// UninitializedVector: a std::vector (same interface, contiguous) for large arrays that are written whole right
// after they are sized, such as the adjacency's and the face pass's.
#pragma once

#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace normals {

// An allocator whose resize leaves new elements of a trivial type uninitialized, so that the workers filling an
// array touch its fresh pages first, each its own share, instead of one thread clearing all of it first (on a
// large mesh, clearing fresh pages is a large part of the run).
template <class T>
struct UninitializedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* at) noexcept {
    ::new (static_cast<void*>(at)) U;
  }
  template <class U, class... Args>
  void construct(U* at, Args&&... args) {
    ::new (static_cast<void*>(at)) U(std::forward<Args>(args)...);
  }
};
template <class T>
using UninitializedVector = std::vector<T, UninitializedAllocator<T>>;

}  // namespace normals
