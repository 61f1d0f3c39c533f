// Static-partition parallel loop. Each index is processed exactly once by one worker, and the work of an index
// never depends on which worker runs it, so callers that write only their own elements are bit-identical for
// any thread count.
#pragma once

#include <cstddef>
#include <functional>

namespace normals::detail {

// Number of workers for a request: 0 means all hardware threads; never more than one per min_chunk items.
int resolve_thread_count(int requested, std::size_t count, std::size_t min_chunk);

constexpr int max_workers = 64;

// Items per worker below which another worker costs more than it saves for the light per-item work of the
// fast paths: a face or vertex takes ~10-40 ns, and handing a range to a pool thread ~5-100 us (more when it
// has gone to sleep; starting a thread, before the pool, took ~50-100 us and needed 1 << 16).
constexpr std::size_t light_items_per_worker = std::size_t{1} << 13;

// Calls body(worker, begin, end) on contiguous ranges covering [0, count), on up to `threads` workers
// (at most max_workers); worker is in [0, workers) and names each range once. Worker 0 is the calling thread,
// the others a pool's that lasts for the process; body may itself call parallel_for.
void parallel_for(std::size_t count, int threads, std::size_t min_chunk,
                  const std::function<void(int, std::size_t, std::size_t)>& body);

}  // namespace normals::detail
