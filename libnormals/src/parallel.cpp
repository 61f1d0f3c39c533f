#include "parallel.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace normals::detail {
namespace {

// A thread that takes no asynchronous signal, only the synchronous ones its own work raises (SIGBUS from a
// mapped file, SIGSEGV): a signal sent to the process then reaches a thread of the caller's, which may block
// it for a moment (the writer does, while it registers its temporary file for cleanup); delivered to a pool
// thread in that moment, it would find nothing registered and leave the file behind.
template <class F>
std::thread thread_without_signals(F&& f) {
  sigset_t all;
  sigfillset(&all);
  for (const int synchronous : {SIGBUS, SIGSEGV, SIGFPE, SIGILL, SIGTRAP, SIGSYS}) sigdelset(&all, synchronous);
  struct Restore {
    sigset_t previous;
    ~Restore() { ::pthread_sigmask(SIG_SETMASK, &previous, nullptr); }
  } restore{};
  ::pthread_sigmask(SIG_BLOCK, &all, &restore.previous);  // inherited by the new thread
  return std::thread(std::forward<F>(f));
}

// Threads started once and kept for the process: starting one per call took ~50-100 us, which a small mesh's
// whole pass does not repay. Waking a sleeping one costs about as much on the hypervisors measured, so after
// a job each pool thread, and the caller waiting for them, spins a little (spin_budget) before sleeping: the
// loops of one computation follow one another closely. Only as many threads spin as the machine has (with more
// workers than that, a spinning one would take the time of the one doing the work). One caller at a time: a call while
// the pool is busy (from another thread, or nested inside a job) gets threads of its own, as before the pool.
class WorkerPool {
 public:
  static WorkerPool& instance() {
    static WorkerPool pool;
    return pool;
  }

  ~WorkerPool() {
    if (::getpid() != process_) {  // a forked child: it has none of the threads, only their handles
      for (std::thread& t : threads_) t.detach();
      return;
    }
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  // Runs job(w) for every w in [0, workers), w = 0 on the calling thread; false (nothing run) when busy.
  // job must not throw.
  bool run(int workers, const std::function<void(int)>& job) {
    if (::getpid() != process_) return false;  // forked: the pool's threads stayed in the parent
    bool idle = false;
    if (!busy_.compare_exchange_strong(idle, true)) return false;
    struct Release {
      std::atomic<bool>& busy;
      ~Release() { busy = false; }
    } release{busy_};
    {
      std::lock_guard lock(mutex_);
      while (static_cast<int>(threads_.size()) < workers - 1) {
        const int index = static_cast<int>(threads_.size()) + 1;
        threads_.push_back(thread_without_signals([this, index] { serve(index); }));
      }
      job_ = &job;
      wanted_ = workers;
      remaining_ = workers - 1;
      ++generation_;
    }
    wake_.notify_all();
    job(0);
    if (workers <= hardware_threads_) spin_until([&] { return remaining_ == 0; });
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return remaining_ == 0; });
    return true;
  }

 private:
  static constexpr std::chrono::microseconds spin_budget{100};

  template <class Ready>
  static void spin_until(const Ready& ready) {
    const auto until = std::chrono::steady_clock::now() + spin_budget;
    for (int i = 1; !ready(); ++i) {
      __builtin_ia32_pause();
      if (i % 64 == 0 && std::chrono::steady_clock::now() > until) return;
    }
  }

  void serve(int index) {
    unsigned seen = 0;
    for (;;) {
      if (index < hardware_threads_) spin_until([&] { return generation_ != seen || stopping_; });
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return generation_ != seen || stopping_; });
      if (stopping_) return;
      seen = generation_;
      if (index >= wanted_) continue;
      const std::function<void(int)>* job = job_;
      lock.unlock();
      (*job)(index);
      if (remaining_.fetch_sub(1) == 1) {
        std::lock_guard done_lock(mutex_);
        done_.notify_one();
      }
    }
  }

  // Written under mutex_; the atomics are also read while spinning.
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> threads_;  // pool thread i - 1 runs worker i
  const std::function<void(int)>* job_ = nullptr;
  int wanted_ = 0;                       // workers of the current job
  std::atomic<int> remaining_{0};        // its pool workers not yet done
  std::atomic<unsigned> generation_{0};  // one more per job
  std::atomic<bool> stopping_{false};
  std::atomic<bool> busy_{false};
  const pid_t process_ = ::getpid();
  const int hardware_threads_ = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

// Threads of this call's own, for a call made while the pool is busy.
void run_on_own_threads(int workers, const std::function<void(int)>& job) {
  std::vector<std::thread> threads;
  for (int w = 1; w < workers; ++w) threads.push_back(thread_without_signals([&job, w] { job(w); }));
  job(0);
  for (std::thread& t : threads) t.join();
}

}  // namespace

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
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(workers));
  const std::size_t chunk = (count + static_cast<std::size_t>(workers) - 1) / static_cast<std::size_t>(workers);
  const std::function<void(int)> job = [&](int w) {
    const std::size_t begin = std::min(count, chunk * static_cast<std::size_t>(w));
    try {
      body(w, begin, std::min(count, begin + chunk));
    } catch (...) {
      errors[static_cast<std::size_t>(w)] = std::current_exception();
    }
  };
  if (!WorkerPool::instance().run(workers, job)) run_on_own_threads(workers, job);
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace normals::detail
