// Independent work items on a few threads, for jobs whose results do not depend on which thread ran
// them (scenario generation, sweep points).
#pragma once

#include <cstddef>
#include <functional>

namespace cambench {

// Calls work(k) once for every k in [0, count), on up to `threads` threads (the calling one
// included), in no fixed order. After a failure no further item is started; the first exception is
// rethrown once every thread has stopped.
void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& work);

}  // namespace cambench
