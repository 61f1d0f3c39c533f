#include "parallel.h"

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace normals::detail {

int resolve_thread_count(int requested, std::size_t count, std::size_t min_chunk) {
  int threads = requested > 0 ? requested : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::size_t useful = std::max<std::size_t>(1, count / std::max<std::size_t>(1, min_chunk));
  return static_cast<int>(
      std::min<std::size_t>({static_cast<std::size_t>(threads), useful, static_cast<std::size_t>(max_workers)}));
}

void parallel_for(std::size_t count, int threads, std::size_t min_chunk,
                  const std::function<void(int, std::size_t, std::size_t)>& body) {
  const int workers = resolve_thread_count(threads, count, min_chunk);
  if (workers <= 1) {
    if (count > 0) body(0, 0, count);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(workers));
  const std::size_t chunk = (count + static_cast<std::size_t>(workers) - 1) / static_cast<std::size_t>(workers);
  for (int w = 1; w < workers; ++w) {
    const std::size_t begin = std::min(count, chunk * static_cast<std::size_t>(w));
    const std::size_t end = std::min(count, begin + chunk);
    pool.emplace_back([&, w, begin, end] {
      try {
        body(w, begin, end);
      } catch (...) {
        errors[static_cast<std::size_t>(w)] = std::current_exception();
      }
    });
  }
  try {
    body(0, 0, std::min(count, chunk));
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace normals::detail
