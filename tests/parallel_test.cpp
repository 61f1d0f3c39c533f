// The loop every parallel pass goes through: each index once, on the workers asked for, from any caller.
#include "parallel.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <numeric>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <sys/wait.h>

namespace normals::detail {
namespace {

// Each index's worker, -1 where none ran it.
std::vector<int> workers_of(std::size_t count, int threads, std::size_t min_chunk) {
  std::vector<int> worker(count, -1);
  parallel_for(count, threads, min_chunk, [&](int w, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) worker[i] = worker[i] == -1 ? w : -2;
  });
  return worker;
}

TEST(ParallelFor, RunsEveryIndexOnceInContiguousRangesInWorkerOrder) {
  const std::vector<int> worker = workers_of(10, 3, 1);
  EXPECT_EQ(worker, (std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1, 2, 2}));
  EXPECT_EQ(workers_of(10, 3, 4), (std::vector<int>{0, 0, 0, 0, 0, 1, 1, 1, 1, 1}));  // 2 chunks of >= 4
  EXPECT_EQ(workers_of(3, 8, 1), (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(workers_of(0, 4, 1).empty());
}

TEST(ParallelFor, RunsAgainAndAgainOnTheSamePool) {
  for (int round = 0; round < 2000; ++round) {
    const int threads = 1 + round % 5;
    const std::vector<int> worker = workers_of(7, threads, 1);
    for (std::size_t i = 0; i < worker.size(); ++i) ASSERT_GE(worker[i], 0) << round << " " << i;
    const int chunk = (7 + threads - 1) / threads;  // the last worker's range may be empty
    EXPECT_EQ(worker.back(), 6 / chunk) << round;
  }
}

TEST(ParallelFor, NestedCallsAndCallsFromManyThreadsAllFinish) {
  // A body calling parallel_for finds the pool busy and gets threads of its own; so do concurrent callers.
  std::vector<long> sums(8, 0);
  std::vector<std::thread> callers;
  for (int t = 0; t < 4; ++t)
    callers.emplace_back([&sums, t] {
      for (int round = 0; round < 50; ++round)
        parallel_for(2, 2, 1, [&](int, std::size_t begin, std::size_t end) {
          for (std::size_t half = begin; half < end; ++half) {
            std::vector<long> part(4, 0);
            parallel_for(100, 4, 1, [&](int w, std::size_t b, std::size_t e) {
              for (std::size_t i = b; i < e; ++i) part[static_cast<std::size_t>(w)] += static_cast<long>(i);
            });
            sums[2 * static_cast<std::size_t>(t) + half] += std::accumulate(part.begin(), part.end(), 0L);
          }
        });
    });
  for (std::thread& c : callers) c.join();
  EXPECT_EQ(sums, std::vector<long>(8, 50 * 4950));
}

TEST(ParallelFor, RethrowsAWorkersExceptionAndStaysUsable) {
  EXPECT_THROW(parallel_for(100, 4, 1,
                            [](int w, std::size_t, std::size_t) {
                              if (w == 2) throw std::runtime_error("worker 2");
                            }),
               std::runtime_error);
  EXPECT_EQ(workers_of(4, 4, 1), (std::vector<int>{0, 1, 2, 3}));
}

TEST(ParallelFor, WorksInAForkedChild) {
  ASSERT_EQ(workers_of(4, 4, 1), (std::vector<int>{0, 1, 2, 3}));  // the pool's threads exist, in the parent
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(workers_of(4, 4, 1) == std::vector<int>{0, 1, 2, 3} ? 0 : 1);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(ParallelFor, WorkersLeaveProcessSignalsToTheCaller) {
  // A SIGTERM sent to the process while the writer blocks it (registering its temporary file) must wait for
  // the writer, not be taken by a worker; synchronous signals (SIGBUS from a mapped file) stay theirs.
  const auto blocked_on_workers = [](int threads) {
    std::vector<int> term(static_cast<std::size_t>(threads), -1), bus(static_cast<std::size_t>(threads), -1);
    parallel_for(static_cast<std::size_t>(threads), threads, 1, [&](int w, std::size_t, std::size_t) {
      sigset_t mask;
      ::pthread_sigmask(SIG_BLOCK, nullptr, &mask);
      term[static_cast<std::size_t>(w)] = sigismember(&mask, SIGTERM);
      bus[static_cast<std::size_t>(w)] = sigismember(&mask, SIGBUS);
    });
    return std::pair(term, bus);
  };
  const auto [term, bus] = blocked_on_workers(3);  // the pool's threads
  EXPECT_EQ(term, (std::vector<int>{0, 1, 1}));
  EXPECT_EQ(bus, (std::vector<int>{0, 0, 0}));
  // Threads of a call's own, while the pool is busy.
  std::vector<int> nested_term;
  parallel_for(2, 2, 1, [&](int w, std::size_t, std::size_t) {
    if (w == 0) nested_term = blocked_on_workers(2).first;
  });
  EXPECT_EQ(nested_term, (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace normals::detail
