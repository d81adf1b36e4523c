// Google Benchmark entry point: records library versions in the JSON context, and exits 1 when a
// benchmark reported an error (SkipWithError), so that a smoke run in ctest catches a benchmark that
// no longer measures what it says.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cambench/astro/build_info.h"

namespace {

// The default display reporter (console, JSON or CSV as --benchmark_format asks), counting errors.
class ErrorCountingReporter final : public benchmark::BenchmarkReporter {
 public:
  ErrorCountingReporter() : inner_(benchmark::CreateDefaultDisplayReporter()) {}
  bool ReportContext(const Context& context) override { return inner_->ReportContext(context); }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.error_occurred) failed_.push_back(run.benchmark_name() + ": " + run.error_message);
    }
    inner_->ReportRuns(runs);
  }
  void Finalize() override { inner_->Finalize(); }
  const std::vector<std::string>& failed() const { return failed_; }

 private:
  std::unique_ptr<benchmark::BenchmarkReporter> inner_;
  std::vector<std::string> failed_;
};

}  // namespace

int main(int argc, char** argv) {
  for (const auto& [name, version] : cambench::library_versions()) benchmark::AddCustomContext(name, version);
#ifdef __VERSION__
  benchmark::AddCustomContext("compiler", __VERSION__);
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // For the test of this exit status: a benchmark that always reports an error.
  if (std::getenv("CAMBENCH_BENCH_SELF_CHECK")) {
    benchmark::RegisterBenchmark("BM_SelfCheckError", [](benchmark::State& state) {
      state.SkipWithError("reported on purpose (CAMBENCH_BENCH_SELF_CHECK)");
    });
  }
  ErrorCountingReporter reporter;
  const std::size_t ran = benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  for (const std::string& f : reporter.failed()) std::cerr << "benchmark failed: " << f << "\n";
  if (ran == 0) std::cerr << "no benchmark matched the filter\n";
  return reporter.failed().empty() && ran > 0 ? 0 : 1;
}
