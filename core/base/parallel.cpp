#include "cambench/base/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace cambench {

void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& work) {
  // The calling thread only waits: `threads` workers do the items, consumed as they come.
  parallel_for_ordered(0, count, threads, work, [](std::size_t) { return true; });
}

std::size_t parallel_for_ordered(std::size_t first, std::size_t count, int threads,
                                 const std::function<void(std::size_t)>& work,
                                 const std::function<bool(std::size_t)>& consume) {
  if (first >= count) return 0;
  std::vector<char> done(count - first, 0);
  std::mutex mutex;
  std::condition_variable ready;
  std::atomic<std::size_t> next{first};
  std::exception_ptr failure;
  const auto run = [&] {
    for (std::size_t k = next++; k < count; k = next++) {
      try {
        work(k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = count;
        ready.notify_one();
        return;
      }
      const std::lock_guard<std::mutex> lock(mutex);
      done[k - first] = 1;
      ready.notify_one();
    }
  };
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), count - first);
  std::vector<std::thread> pool;
  pool.reserve(n);
  for (std::size_t t = 0; t < n; ++t) pool.emplace_back(run);
  std::size_t consumed = 0;
  std::exception_ptr consume_failure;
  try {
    for (std::size_t k = first; k < count; ++k) {
      {
        std::unique_lock<std::mutex> lock(mutex);
        ready.wait(lock, [&] { return done[k - first] || failure; });
        if (!done[k - first]) break;
      }
      if (!consume(k)) break;
      ++consumed;
    }
  } catch (...) {
    consume_failure = std::current_exception();
  }
  next = count;  // whatever stopped the loop, start nothing more
  for (std::thread& t : pool) t.join();
  if (consume_failure) std::rethrow_exception(consume_failure);
  if (failure) std::rethrow_exception(failure);
  return consumed;
}

WorkerPool::WorkerPool(int threads) {
  for (int k = 1; k < threads; ++k) workers_.emplace_back([this] { serve(); });
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkerPool::run(std::size_t count, const std::function<void(std::size_t)>& work) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    work_ = &work;
    count_ = count;
    next_ = 0;
    error_ = nullptr;
    busy_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  wake_.notify_all();
  claim();
  std::unique_lock<std::mutex> lock(mutex_);
  finished_.wait(lock, [this] { return busy_ == 0; });
  work_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

void WorkerPool::claim() {
  for (std::size_t k; (k = next_.fetch_add(1)) < count_;) {
    try {
      (*work_)(k);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

void WorkerPool::serve() {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    claim();
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
    finished_.notify_one();
  }
}

}  // namespace cambench
