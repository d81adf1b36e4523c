// MPI for the runner: joining a job, and the task farm of task_farm.h. Built without MPI, one process.
#include "cambench/runner/cluster.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "task_farm.h"

#ifdef CAMBENCH_HAVE_MPI
#include <mpi.h>
#endif

namespace cambench {

namespace {

int g_rank = 0;
int g_count = 1;
int g_farms = 0;  // farms this process entered

#ifdef CAMBENCH_HAVE_MPI
bool g_joined = false;
bool g_threads_allowed = false;  // MPI_THREAD_SERIALIZED or better: threads may call MPI one at a time

// Started by a launcher: Open MPI's mpirun, or a PMI/PMIx one (Slurm's srun).
bool started_by_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}
#endif

}  // namespace

bool built_with_mpi() {
#ifdef CAMBENCH_HAVE_MPI
  return true;
#else
  return false;
#endif
}

int process_rank() { return g_rank; }
int process_count() { return g_count; }
int farms_entered() { return g_farms; }

#ifdef CAMBENCH_HAVE_MPI

MpiSession::MpiSession(int* argc, char*** argv) {
  if (!started_by_launcher()) return;
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided);
  g_joined = true;
  g_threads_allowed = provided >= MPI_THREAD_SERIALIZED;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_count);
}

MpiSession::~MpiSession() {
  if (g_joined) MPI_Finalize();
}

bool all_processes_agree(bool ok) {
  if (!g_joined || g_count == 1) return ok;
  // Non-blocking, polled with sleeps: the others may wait here for minutes while rank 0 writes a
  // step's files, and a blocking MPI_Allreduce spins, taking the cores rank 0 needs.
  int mine = ok ? 1 : 0, all = 0;
  MPI_Request request;
  MPI_Iallreduce(&mine, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD, &request);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return all != 0;
}

namespace {

// Every farm has tags of its own: a worker that is done with one farm asks for work in the next one
// while rank 0 may still be gathering the last results of the first, and must not be answered there.
// Every process enters the farms in the same order (one per run or training), and a worker is at
// most one farm ahead of rank 0, so a few tag sets used in turn keep them apart.
struct FarmTags {
  int hello, request, assign;  // assign + the asking thread's index
};
constexpr int kTagSets = 30;      // 30 x 1024 tags: within MPI's guaranteed 32767
constexpr int kMaxThreads = 900;  // a worker's threads (the CLI allows 256)

FarmTags next_farm_tags() {
  const int base = 1024 * (g_farms++ % kTagSets);
  return {base + 1, base + 2, base + 100};
}
constexpr std::uint64_t kStop = std::numeric_limits<std::uint64_t>::max();

enum class RequestKind : unsigned char { kReady = 0, kResult = 1, kFailure = 2 };

// Fixed-size fields in native byte order (every rank runs the same binary on the same kind of node).
template <typename T>
void put(std::string* out, T value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof value);
}
template <typename T>
T take(const std::string& in, std::size_t* at) {
  if (*at + sizeof(T) > in.size())
    throw std::runtime_error("task farm: a message is shorter than its fields");
  T value;
  std::memcpy(&value, in.data() + *at, sizeof value);
  *at += sizeof value;
  return value;
}

void send_bytes(const std::string& bytes, int to, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

// The next message with `tag` (from anyone when from < 0); its sender in *source. Waiting polls, a
// few hundred times at once and then with 0.1 ms sleeps: MPI_Probe spins, and a process spinning on
// a core takes it from those doing the work whenever a job has as many processes as cores.
std::string receive_bytes(int from, int tag, int* source) {
  MPI_Status status;
  const int whom = from < 0 ? MPI_ANY_SOURCE : from;
  for (int ready = 0, polls = 0;;) {
    MPI_Iprobe(whom, tag, MPI_COMM_WORLD, &ready, &status);
    if (ready) break;
    if (polls < 256) {
      ++polls;
    } else {
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }
  int size = 0;
  MPI_Get_count(&status, MPI_BYTE, &size);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  MPI_Recv(bytes.data(), size, MPI_BYTE, status.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (source) *source = status.MPI_SOURCE;
  return bytes;
}

}  // namespace

// Items go out in chunks of consecutive ones, smaller as the end nears (guided scheduling: a chunk
// is the remaining items over twice the worker threads, at most kMaxChunk): one round trip to rank 0
// costs about a quarter of a millisecond, much of a short episode, while small chunks at the end keep
// the last workers from idling behind one long one.
constexpr std::size_t kMaxChunk = 32;

std::size_t farm_items(const std::vector<std::pair<std::uint64_t, std::uint64_t>>& items,
                       const std::function<bool(std::size_t, std::string&&)>& consume) {
  const FarmTags tags = next_farm_tags();
  std::string failure;  // the first worker's, "rank R: ..."
  std::exception_ptr consume_failure;
  long active = 0;  // worker threads that have not been told to stop
  for (int k = 1; k < g_count; ++k) {
    int source = 0;
    const std::string hello = receive_bytes(-1, tags.hello, &source);
    std::size_t at = 0;
    const auto threads = take<std::int32_t>(hello, &at);
    active += threads;
    if (threads == 0 && failure.empty()) failure = "rank " + std::to_string(source) + ": " + hello.substr(at);
  }
  const auto workers = static_cast<std::size_t>(std::max(1L, active));
  bool stopping = !failure.empty() || items.empty();
  std::size_t next = 0, consumed = 0;
  std::map<std::size_t, std::string> arrived;
  while (active > 0) {
    int source = 0;
    const std::string request = receive_bytes(-1, tags.request, &source);
    std::size_t at = 0;
    const auto thread = take<std::uint32_t>(request, &at);
    const auto kind = static_cast<RequestKind>(take<unsigned char>(request, &at));
    if (kind == RequestKind::kFailure) {
      if (failure.empty()) failure = "rank " + std::to_string(source) + ": " + request.substr(at);
      stopping = true;
      --active;  // a failed thread stops without an answer
      continue;
    }
    if (kind == RequestKind::kResult && !stopping) {
      // The chunk's first item, its count, each item's size, then their bytes one after another.
      const auto first = take<std::uint64_t>(request, &at);
      const auto count = take<std::uint32_t>(request, &at);
      std::vector<std::uint64_t> sizes(count);
      for (auto& size : sizes) size = take<std::uint64_t>(request, &at);
      for (std::uint32_t k = 0; k < count; ++k) {
        if (at + sizes[k] > request.size()) throw std::runtime_error("task farm: a result is cut short");
        arrived.emplace(static_cast<std::size_t>(first + k), request.substr(at, sizes[k]));
        at += sizes[k];
      }
      try {
        for (auto it = arrived.find(consumed); it != arrived.end(); it = arrived.find(consumed)) {
          std::string bytes = std::move(it->second);
          arrived.erase(it);
          ++consumed;
          if (!consume(consumed - 1, std::move(bytes))) {
            stopping = true;
            break;
          }
        }
      } catch (...) {
        consume_failure = std::current_exception();
        stopping = true;
      }
    }
    std::string answer;
    if (!stopping && next < items.size()) {
      const std::size_t chunk = std::clamp<std::size_t>((items.size() - next) / (2 * workers), 1, kMaxChunk);
      put<std::uint64_t>(&answer, next);
      put<std::uint32_t>(&answer, static_cast<std::uint32_t>(chunk));
      for (std::size_t k = next; k < next + chunk; ++k) {
        put<std::uint64_t>(&answer, items[k].first);
        put<std::uint64_t>(&answer, items[k].second);
      }
      next += chunk;
    } else {
      put<std::uint64_t>(&answer, kStop);
      --active;
    }
    send_bytes(answer, source, tags.assign + static_cast<int>(thread));
  }
  if (consume_failure) std::rethrow_exception(consume_failure);
  if (!failure.empty()) throw std::runtime_error(failure);
  return consumed;
}

void serve_items(int threads, const std::function<void()>& prepare,
                 const std::function<std::string(std::pair<std::uint64_t, std::uint64_t>)>& work) {
  const FarmTags tags = next_farm_tags();
  std::string failure;
  try {
    prepare();
  } catch (const std::exception& e) {
    failure = *e.what() ? e.what() : "this process could not prepare the work";
  }
  const int count = failure.empty() ? (g_threads_allowed ? std::clamp(threads, 1, kMaxThreads) : 1) : 0;
  std::string hello;
  put<std::int32_t>(&hello, count);
  hello += failure;
  send_bytes(hello, 0, tags.hello);
  std::mutex mpi;  // MPI_THREAD_SERIALIZED: one thread in MPI at a time
  const auto serve = [&](std::uint32_t thread) {
    std::string request;  // the first asks for work; the next ones also carry the last chunk's results
    put<std::uint32_t>(&request, thread);
    put<unsigned char>(&request, static_cast<unsigned char>(RequestKind::kReady));
    for (;;) {
      std::string answer;
      {
        const std::lock_guard<std::mutex> lock(mpi);
        send_bytes(request, 0, tags.request);
        answer = receive_bytes(0, tags.assign + static_cast<int>(thread), nullptr);
      }
      std::size_t at = 0;
      const auto first = take<std::uint64_t>(answer, &at);
      if (first == kStop) return;
      const auto chunk = take<std::uint32_t>(answer, &at);
      request.clear();
      put<std::uint32_t>(&request, thread);
      try {
        std::vector<std::string> results;
        for (std::uint32_t k = 0; k < chunk; ++k) {
          const auto begin = take<std::uint64_t>(answer, &at);
          const auto end = take<std::uint64_t>(answer, &at);
          results.push_back(work({begin, end}));
        }
        put<unsigned char>(&request, static_cast<unsigned char>(RequestKind::kResult));
        put<std::uint64_t>(&request, first);
        put<std::uint32_t>(&request, chunk);
        for (const std::string& r : results) put<std::uint64_t>(&request, r.size());
        for (const std::string& r : results) request += r;
      } catch (const std::exception& e) {
        request.resize(sizeof(std::uint32_t));
        put<unsigned char>(&request, static_cast<unsigned char>(RequestKind::kFailure));
        request += e.what();
        const std::lock_guard<std::mutex> lock(mpi);
        send_bytes(request, 0, tags.request);
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < count; ++t) pool.emplace_back(serve, static_cast<std::uint32_t>(t));
  if (count > 0) serve(0);
  for (std::thread& t : pool) t.join();
}

#else  // without MPI: one process, and nothing to farm out

MpiSession::MpiSession(int*, char***) {}
MpiSession::~MpiSession() = default;
bool all_processes_agree(bool ok) { return ok; }

std::size_t farm_items(const std::vector<std::pair<std::uint64_t, std::uint64_t>>&,
                       const std::function<bool(std::size_t, std::string&&)>&) {
  throw std::logic_error("task farm: this cambench was built without MPI");
}

void serve_items(int, const std::function<void()>&,
                 const std::function<std::string(std::pair<std::uint64_t, std::uint64_t>)>&) {
  throw std::logic_error("task farm: this cambench was built without MPI");
}

#endif

}  // namespace cambench
