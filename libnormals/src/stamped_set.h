// A set of indices below a fixed bound that empties in constant time, for scratch reused across the vertices
// one worker visits (the rings' vertices, an estimate's faces). Internal.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "normals/mesh.h"

namespace normals::detail {

// Membership is a stamp per index: the current stamp means present. Emptying takes a new stamp instead of
// clearing (the stamps are written whole only on first use, for a new bound, and when the stamp wraps).
class StampedSet {
 public:
  // Empties the set, for indices below `bound`.
  void clear(std::size_t bound) {
    if (stamp_of_.size() != bound || ++stamp_ == 0) {
      stamp_of_.assign(bound, 0);
      stamp_ = 1;
    }
  }

  // Adds i; returns whether it was absent. Branch-free, so that callers can count without branching on it.
  bool insert(Index i) {
    const bool absent = stamp_of_[i] != stamp_;
    stamp_of_[i] = stamp_;
    return absent;
  }

 private:
  std::vector<std::uint32_t> stamp_of_;  // per index: stamp_ while present
  std::uint32_t stamp_ = 0;
};

}  // namespace normals::detail
