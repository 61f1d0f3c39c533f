#include "normals/io/sharp_edges.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "huge_pages.h"
#include "normals/io/file_io.h"
#include "normals/io/file_normals.h"
#include "normals/io/io_error.h"
#include "normals/io/text_scanner.h"

namespace normals::io {
namespace {

// The file's normal at corner c, or nullptr where it has no usable one.
const Vec3d* corner_normal(const NormalsAttribute& normals, std::span<const Index> file_indices, std::size_t c) {
  const Index i = normals.per_corner() ? normals.corner_values[c] : file_indices[c];
  if (i >= normals.values.size()) return nullptr;
  const Vec3d& n = normals.values[i];
  return is_finite(n) && n != Vec3d{} ? &n : nullptr;
}

bool normals_differ(const Vec3d* a, const Vec3d* b) {
  static const double cos_limit = std::cos(split_normal_degrees * 3.14159265358979323846 / 180);
  if (!a || !b) return false;  // no normal on one side: nothing authored to keep
  return dot(*a, *b) < cos_limit * length(*a) * length(*b);
}

}  // namespace

std::vector<std::array<Index, 2>> edges_where_normals_differ(std::span<const Index> file_indices,
                                                             std::span<const Index> face_offsets,
                                                             std::span<const Index> welded_indices,
                                                             const NormalsAttribute& normals, bool only_at_splits) {
  // Per edge of the welded connectivity: the first face side's corners at its low and high endpoint.
  struct Seen {
    Index corner_at_low, corner_at_high;
    bool sharp;
  };
  std::unordered_map<std::uint64_t, Seen> edges;
  edges.reserve(welded_indices.size());
  const auto endpoint_differs = [&](Index c, Index d) {
    if (only_at_splits && file_indices[c] == file_indices[d]) return false;
    return normals_differ(corner_normal(normals, file_indices, c), corner_normal(normals, file_indices, d));
  };
  for (std::size_t f = 0; f + 1 < face_offsets.size(); ++f) {
    const Index first = face_offsets[f];
    const Index size = face_offsets[f + 1] - first;
    for (Index i = 0; i < size; ++i) {
      const Index ca = first + i, cb = first + (i + 1 == size ? 0 : i + 1);
      const Index a = welded_indices[ca], b = welded_indices[cb];
      if (a == b) continue;
      const Seen here = a < b ? Seen{ca, cb, false} : Seen{cb, ca, false};
      const auto [it, inserted] = edges.try_emplace(edge_key(a, b), here);
      if (!inserted && !it->second.sharp)
        it->second.sharp = endpoint_differs(it->second.corner_at_low, here.corner_at_low) ||
                           endpoint_differs(it->second.corner_at_high, here.corner_at_high);
    }
  }
  std::vector<std::array<Index, 2>> sharp;
  for (const auto& [key, seen] : edges)
    if (seen.sharp) sharp.push_back({static_cast<Index>(key >> 32), static_cast<Index>(key & 0xffffffffu)});
  std::sort(sharp.begin(), sharp.end());  // a deterministic order, whatever the hash table's
  return sharp;
}

FileSharpEdges find_file_sharp_edges(const MeshFile& file, const SharpEdgeSources& sources) {
  FileSharpEdges result;
  const PolygonMesh& mesh = file.mesh();
  if (const auto* obj = std::get_if<ObjDocument>(&file.document)) {
    // Empty unless the file has an `s` statement (ObjDocument).
    if (sources.smoothing_groups) result.face_smoothing_groups = obj->face_smoothing_groups;
  }
  if (const auto* ply = std::get_if<PlyDocument>(&file.document); ply && sources.ply_edge_element) {
    if (const PlyElement* edge = ply->find("edge")) {
      const PlyProperty* a = edge->find("vertex1");
      const PlyProperty* b = edge->find("vertex2");
      if (a && b && !a->is_list && !b->is_list) {
        for (std::size_t e = 0; e < edge->count; ++e) {
          const double va = a->values[e], vb = b->values[e];
          if (va >= 0 && vb >= 0 && va < static_cast<double>(mesh.vertex_count()) &&
              vb < static_cast<double>(mesh.vertex_count()))
            result.edges.push_back({static_cast<Index>(va), static_cast<Index>(vb)});
        }
        result.ply_edges = edge->count;
      }
    }
  }
  return result;
}

std::vector<std::array<Index, 2>> read_sharp_edge_list(const std::string& path, std::size_t vertex_count) {
  const std::string text = read_file(path);
  TextScanner scanner(text);
  std::vector<std::array<Index, 2>> edges;
  for (std::size_t line = 1; !scanner.at_end(); ++line) {
    std::string_view content = scanner.rest_of_line();
    content = content.substr(0, content.find('#'));
    TextScanner fields(content);
    if (fields.at_line_end()) continue;
    std::int64_t a, b;
    if (!fields.read_int(a) || !fields.read_int(b) || !fields.at_line_end())
      throw IoError(path, line, -1, "expected two vertex indices");
    for (const std::int64_t v : {a, b})
      if (v < 0 || static_cast<std::uint64_t>(v) >= vertex_count)
        throw IoError(
            path, line, -1,
            "vertex index " + std::to_string(v) + " out of range (" + std::to_string(vertex_count) + " vertices)");
    edges.push_back({static_cast<Index>(a), static_cast<Index>(b)});
  }
  return edges;
}

namespace {

using NormalBits = std::array<std::uint64_t, 3>;

NormalBits bits_of(const Vec3d& n) {
  return {std::bit_cast<std::uint64_t>(n.x), std::bit_cast<std::uint64_t>(n.y), std::bit_cast<std::uint64_t>(n.z)};
}

std::uint64_t hash_of(const NormalBits& k) {
  const std::uint64_t h =
      (k[0] * 0x9E3779B97F4A7C15ull) ^ (k[1] * 0xC2B2AE3D27D4EB4Full) ^ (k[2] * 0x165667B19E3779F9ull);
  return h ^ (h << 29);  // the low bits mixed into the high ones, which pick the bucket
}

// For values[i], i < n: the smallest j with the same bits (i itself when none is earlier). The values are
// partitioned by the high bits of their hash into buckets of about 32 (one counting pass and one scatter, in
// order), and each bucket is sorted by hash in cache; only equal hashes compare bits. A hash table over all
// values instead costs a cache miss or two per value (a std::unordered_map here was a third of an OBJ run
// with a crease, a flat open-addressing table still 165 ns a value).
std::vector<Index> first_equal(std::span<const Vec3d> values) {
  const std::size_t n = values.size();
  const int bucket_bits = std::clamp(static_cast<int>(std::bit_width(n / 32)), 1, 24);
  std::vector<std::uint64_t> hashes(n);
  std::vector<Index> starts((std::size_t{1} << bucket_bits) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    hashes[i] = hash_of(bits_of(values[i]));
    ++starts[(hashes[i] >> (64 - bucket_bits)) + 1];
  }
  for (std::size_t b = 1; b < starts.size(); ++b) starts[b] += starts[b - 1];
  std::vector<Index> order(n);  // by bucket, ascending i within one
  std::vector<Index> next(starts.begin(), starts.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order[next[hashes[i] >> (64 - bucket_bits)]++] = static_cast<Index>(i);
  std::vector<Index> first(n);
  for (std::size_t b = 0; b + 1 < starts.size(); ++b) {
    const auto bucket = std::span(order).subspan(starts[b], starts[b + 1] - starts[b]);
    std::sort(bucket.begin(), bucket.end(),
              [&](Index x, Index y) { return hashes[x] != hashes[y] ? hashes[x] < hashes[y] : x < y; });
    // A run of equal hashes, in ascending i, holds one value's copies (or, by a 2^-64 chance, a few values'):
    // each is compared with the run's distinct values so far, the first of each, so a million copies of one
    // normal (a flat region) cost a million comparisons, not a million squared.
    std::vector<Index> distinct;  // in the current run
    for (std::size_t k = 0; k < bucket.size(); ++k) {
      const Index i = bucket[k];
      if (k == 0 || hashes[bucket[k - 1]] != hashes[i]) distinct.clear();
      const auto same = std::find_if(distinct.begin(), distinct.end(),
                                     [&](Index d) { return bits_of(values[d]) == bits_of(values[i]); });
      first[i] = same == distinct.end() ? i : *same;
      if (same == distinct.end()) distinct.push_back(i);
    }
  }
  return first;
}

// Distinct normals for `corners` corners, corner c's being value(source(c)) with source(c) < `sources`: the
// sources in the order corners first name them, their values, and each one's first equal (first_equal).
template <class Source, class Value>
NormalsAttribute deduplicate(std::size_t corners, std::size_t sources, const Source& source, const Value& value) {
  constexpr Index none = ~Index(0);
  std::vector<Index> used(sources, none);  // per source: its place in the order of first use
  std::vector<Vec3d> in_use_order;
  NormalsAttribute result;
  normals::detail::resize_huge(result.corner_values, corners);
  for (std::size_t c = 0; c < corners; ++c) {
    const std::size_t from = source(c);
    if (used[from] == none) {
      used[from] = static_cast<Index>(in_use_order.size());
      in_use_order.push_back(value(from));
    }
    result.corner_values[c] = used[from];
  }
  const std::vector<Index> first = first_equal(in_use_order);
  std::vector<Index> number(in_use_order.size());  // per value in use order: its distinct number
  for (std::size_t i = 0; i < in_use_order.size(); ++i) {
    if (first[i] != i) {
      number[i] = number[first[i]];
      continue;
    }
    number[i] = static_cast<Index>(result.values.size());
    result.values.push_back(in_use_order[i]);
  }
  for (Index& c : result.corner_values) c = number[c];
  return result;
}

}  // namespace

NormalsAttribute deduplicate_normals(const PolygonMesh& mesh, const NormalsAttribute& normals) {
  const std::size_t missing = normals.values.size();  // the source of every corner without a normal
  return deduplicate(
      mesh.corner_count(), missing + 1,
      [&](std::size_t c) {
        const Index i = normals.per_corner() ? normals.corner_values[c] : mesh.face_indices[c];
        return i < missing ? std::size_t{i} : missing;
      },
      [&](std::size_t i) { return i < missing ? normals.values[i] : Vec3d{}; });
}

NormalsAttribute deduplicate_corner_normals(std::span<const Vec3d> corner_normals) {
  return deduplicate(
      corner_normals.size(), corner_normals.size(), [](std::size_t c) { return c; },
      [&](std::size_t c) { return corner_normals[c]; });
}

}  // namespace normals::io
