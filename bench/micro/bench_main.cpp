// Google Benchmark entry point that records library versions in the JSON context.
#include <benchmark/benchmark.h>

#include <string>

#include "cambench/core/build_info.h"

int main(int argc, char** argv) {
  for (const auto& [name, version] : cambench::library_versions()) benchmark::AddCustomContext(name, version);
#ifdef __VERSION__
  benchmark::AddCustomContext("compiler", __VERSION__);
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
