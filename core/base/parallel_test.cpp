// parallel_for, parallel_for_ordered and WorkerPool: every item once, results consumed in order for
// any thread count, and failures reach the caller.
#include "cambench/base/parallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace cambench {
namespace {

TEST(ParallelTest, EveryItemRunsOnce) {
  for (int threads : {1, 2, 7}) {
    std::vector<std::atomic<int>> runs(50);
    parallel_for(runs.size(), threads, [&](std::size_t k) { ++runs[k]; });
    for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
  }
}

TEST(ParallelTest, OrderedConsumesInIndexOrderWhateverFinishesFirst) {
  for (int threads : {1, 2, 5}) {
    std::vector<int> result(40, -1);
    std::vector<std::size_t> consumed;
    const std::size_t n = parallel_for_ordered(
        3, result.size(), threads,
        [&](std::size_t k) {
          // Early items take longest, so later ones finish first.
          std::this_thread::sleep_for(std::chrono::microseconds(40 * (40 - k)));
          result[k] = static_cast<int>(k * k);
        },
        [&](std::size_t k) {
          EXPECT_EQ(result[k], static_cast<int>(k * k));
          consumed.push_back(k);
          return true;
        });
    EXPECT_EQ(n, 37U);
    ASSERT_EQ(consumed.size(), 37U);
    for (std::size_t i = 0; i < consumed.size(); ++i) EXPECT_EQ(consumed[i], i + 3);
  }
}

TEST(ParallelTest, OrderedStopsWhenConsumeSaysSo) {
  std::atomic<int> started{0};
  std::atomic<bool> stopping{false};
  const std::size_t n = parallel_for_ordered(
      0, 1000, 2,
      [&](std::size_t k) {
        ++started;
        while (k > 4 && !stopping) std::this_thread::yield();  // later items wait for the stop
      },
      [&](std::size_t k) {
        if (k < 4) return true;
        stopping = true;
        return false;
      });
  EXPECT_EQ(n, 4U);
  EXPECT_LT(started.load(), 12);  // the items running when it stopped, a few more at most
  EXPECT_EQ(parallel_for_ordered(
                5, 5, 2, [](std::size_t) {}, [](std::size_t) { return true; }),
            0U);
}

TEST(ParallelTest, OrderedRethrowsAFailureOnceTheWorkersStopped) {
  std::vector<std::size_t> consumed;
  EXPECT_THROW(parallel_for_ordered(
                   0, 100, 3,
                   [](std::size_t k) {
                     if (k == 10) throw std::runtime_error("item 10");
                   },
                   [&](std::size_t k) {
                     consumed.push_back(k);
                     return true;
                   }),
               std::runtime_error);
  EXPECT_LE(consumed.size(), 10U);  // nothing at or after the failed item
  // A consumer that throws (a failed write) stops it too, without abandoning a worker.
  EXPECT_THROW(parallel_for_ordered(
                   0, 100, 3, [](std::size_t) {},
                   [](std::size_t k) -> bool {
                     if (k == 2) throw std::runtime_error("write failed");
                     return true;
                   }),
               std::runtime_error);
}

TEST(WorkerPoolTest, EveryItemRunsOnceOnEveryCallWhateverTheThreads) {
  for (int threads : {0, 1, 2, 5}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), std::max(threads, 1));
    for (std::size_t count : {0, 1, 3, 64}) {
      std::vector<std::atomic<int>> runs(count);
      pool.run(count, [&](std::size_t k) { ++runs[k]; });
      for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
    }
  }
}

TEST(WorkerPoolTest, OneThreadRunsOnTheCaller) {
  WorkerPool pool(1);
  const std::thread::id caller = std::this_thread::get_id();
  pool.run(4, [&](std::size_t) { EXPECT_EQ(std::this_thread::get_id(), caller); });
}

TEST(WorkerPoolTest, AFailureIsRethrownAfterEveryItemAndThePoolServesAgain) {
  WorkerPool pool(3);
  std::atomic<int> runs{0};
  EXPECT_THROW(pool.run(20,
                        [&](std::size_t k) {
                          ++runs;
                          if (k == 5) throw std::runtime_error("item 5");
                        }),
               std::runtime_error);
  EXPECT_EQ(runs.load(), 20);
  runs = 0;
  pool.run(10, [&](std::size_t) { ++runs; });
  EXPECT_EQ(runs.load(), 10);
}

}  // namespace
}  // namespace cambench
