// Independent work items on a few threads, for jobs whose results do not depend on which thread ran
// them (scenario generation, sweep points, a benchmark's episodes, batched environment steps,
// learning steps over slices of a batch).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace cambench {

// Calls work(k) once for every k in [0, count), on up to `threads` worker threads while the calling
// one waits, in no fixed order (parallel_for_ordered with nothing to consume). After a failure no
// further item is started; the first exception is rethrown once every thread has stopped.
void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& work);

// work(k) for every k in [first, count) on `threads` worker threads, started in index order, while the
// calling thread runs consume(k) in index order, each as soon as item k is done: results reach a file
// in a fixed order whatever the thread count, and a killed process loses only the items still running.
// work(k) must leave its result where consume(k) finds it (the pool orders the two). When consume
// returns false or an item throws, nothing more is started or consumed; the call returns (or rethrows
// the first exception) once every worker has stopped. Returns the number of items consumed.
std::size_t parallel_for_ordered(std::size_t first, std::size_t count, int threads,
                                 const std::function<void(std::size_t)>& work,
                                 const std::function<bool(std::size_t)>& consume);

// Threads kept between calls, for many short batches of items (stepping n environments, one learning
// step's slices), where starting threads for every batch would cost more than the work.
class WorkerPool {
 public:
  // `threads` - 1 workers; the calling thread of run() is the last one. threads <= 1: none.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  // Calls work(k) once for every k in [0, count), on the workers and the calling thread, in no fixed
  // order, and returns when all are done. Every item runs even if one throws; the first exception is
  // then rethrown. Not reentrant: one run() at a time.
  void run(std::size_t count, const std::function<void(std::size_t)>& work);

 private:
  void claim();
  void serve();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  const std::function<void(std::size_t)>* work_ = nullptr;
  std::size_t count_ = 0;
  std::atomic<std::size_t> next_{0};
  int busy_ = 0;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace cambench
