// A task farm over the processes of an MPI job (private to the runner): rank 0 hands out items, in
// chunks, to whichever worker thread of ranks 1..N-1 asks next (dynamic load balancing: an episode of
// a planner costs 25x one of noop), gathers each item's result as bytes and consumes them in item
// order, so that what it writes does not depend on N or on the threads per rank.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace cambench {

// Rank 0's side. items[k] is handed to a worker as it is; consume(k, result) runs in order of k on this
// thread as results arrive; consume returning false stops the farm (nothing more handed out, results
// still running are dropped). With no items, releases the workers at once (a run that fails before its
// first episode, or that has nothing left to do, must still tell them). Throws std::runtime_error
// naming the rank when a worker reports a failure, after every worker has stopped. Returns the number
// of items consumed.
std::size_t farm_items(const std::vector<std::pair<std::uint64_t, std::uint64_t>>& items,
                       const std::function<bool(std::size_t, std::string&&)>& consume);

// A worker rank's side: prepare() (reading what the work needs), then `threads` threads, each asking
// rank 0 for an item, computing work(item) and sending back its bytes, until rank 0 says stop. When
// prepare throws, its message goes to rank 0 as this rank's failure and nothing is served; an
// exception from work is sent likewise; the call returns once its threads have stopped.
void serve_items(int threads, const std::function<void()>& prepare,
                 const std::function<std::string(std::pair<std::uint64_t, std::uint64_t>)>& work);

// The farms this process has entered (farm_items and serve_items calls), in the same order on every
// process of a job.
int farms_entered();

// A command's two sides: lead() in this process alone or as rank 0 of a job, serve() on the other
// ranks. The workers wait for rank 0's farm, so when lead fails before entering it, they are released
// before the failure goes on.
template <typename Report, typename Lead, typename Serve>
Report lead_or_serve(int rank, int count, const Lead& lead, const Serve& serve) {
  if (count == 1) return lead();
  if (rank != 0) return serve();
  const int farms = farms_entered();
  try {
    return lead();
  } catch (...) {
    if (farms_entered() == farms) {
      try {
        farm_items({}, nullptr);
      } catch (...) {  // a worker's own failure says less than ours
      }
    }
    throw;
  }
}

}  // namespace cambench
