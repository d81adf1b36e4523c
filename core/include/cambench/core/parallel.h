// Independent work items on a few threads, for jobs whose results do not depend on which thread ran
// them (scenario generation, sweep points, a benchmark's episodes).
#pragma once

#include <cstddef>
#include <functional>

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

}  // namespace cambench
